//! The 24 functions: what each precomputes for one (function, dimension, instance) and
//! how it evaluates a point.
//!
//! Notation of Hansen et al. (2009): `x_opt`, `f_opt`, random rotations `R` and `Q`,
//! `Λ^α = diag(α^((i−1)/(2(D−1))))`. Seeds: `rseed = f + 10⁴·instance` (f4 and f18 use
//! those of f3 and f17); `x_opt` comes from `rseed` (f12: `rseed + 10⁶`); each variant of
//! [`Data`] names the seed of its rotations (`+10⁶` for `rseed + 10⁶`). The comments in
//! [`Model::value`] give the formula; the code follows COCO's order of operations.

use std::cell::RefCell;

use super::transforms::{
    asy_factors, f_pen, f_pen_abs, floor, fopt, gauss, mat_vec, mat_vec_shifted, powers,
    rot_diag_rot, rotation, t_asy, t_osz, unif, xopt, Matrix,
};

/// Everything a function needs beyond `x_opt` and `f_opt`, computed once.
#[derive(Debug, Clone)]
enum Data {
    /// f1.
    Sphere,
    /// f2: `10^(6(i−1)/(D−1))`.
    Ellipsoid { coef: Vec<f64> },
    /// f3: `T_asy^0.2` factors and the diagonal of `Λ^10`.
    Rastrigin { asy: Vec<f64>, cond: Vec<f64> },
    /// f4: `10^((i−1)/(2(D−1)))`.
    BuecheRastrigin { scale: Vec<f64> },
    /// f5: the signed slopes `s_i`.
    LinearSlope { s: Vec<f64> },
    /// f6: `Q Λ^10 R`; `Q`: +10⁶, `R`: rseed.
    AttractiveSector { m: Matrix },
    /// f7: `Λ^10 R` (`R`: rseed, rows scaled), `Q` (+10⁶) and `10^(2(i−1)/(D−1))`.
    StepEllipsoid {
        lr: Matrix,
        q: Matrix,
        coef: Vec<f64>,
    },
    /// f8: `max(1, √D/8)`.
    Rosenbrock { factor: f64 },
    /// f9: `max(1, √D/8)·R`, `R`: rseed.
    RosenbrockRotated { m: Matrix },
    /// f10: `R` (+10⁶) and f2's coefficients.
    EllipsoidRotated { r: Matrix, coef: Vec<f64> },
    /// f11: `R` (+10⁶).
    Discus { r: Matrix },
    /// f12: `R` (+10⁶) and the `T_asy^0.5` factors.
    BentCigar { r: Matrix, asy: Vec<f64> },
    /// f13: `Q Λ^10 R`; `Q`: +10⁶, `R`: rseed.
    SharpRidge { m: Matrix },
    /// f14: `R` (+10⁶) and the exponents `2 + 4(i−1)/(D−1)`.
    DifferentPowers { r: Matrix, exps: Vec<f64> },
    /// f15: `R` (+10⁶), `R Λ^10 Q` (`Q`: rseed) and the `T_asy^0.2` factors.
    RastriginRotated { r: Matrix, m: Matrix, asy: Vec<f64> },
    /// f16: `R` (+10⁶), `R Λ^(1/100) Q` (`Q`: rseed) and the series' `a_k = ½^k`,
    /// `b_k = 3^k`, `f₀ = Σ a_k cos(π b_k)`.
    Weierstrass {
        r: Matrix,
        m: Matrix,
        ak: [f64; 12],
        bk: [f64; 12],
        f0: f64,
    },
    /// f17, f18: `R` (+10⁶), `Λ^α Q` (`Q`: rseed; α = 10, 1000) and the `T_asy^0.5`
    /// factors.
    Schaffers { r: Matrix, m: Matrix, asy: Vec<f64> },
    /// f19: `max(1, √D/8)·R`, `R`: rseed.
    GriewankRosenbrock { m: Matrix },
    /// f20: the signs `1±`, `2|x_opt,i|` and the diagonal of `Λ^10`.
    Schwefel {
        sign: Vec<f64>,
        two_abs: Vec<f64>,
        lambda: Vec<f64>,
    },
    /// f21, f22: the rotation `R` (rseed), and per peak its height `w_i`, the diagonal of its
    /// `C_i = Λ^α_i / α_i^(1/4)` (row `i` of `scales`) and its rotated location `R y_i`
    /// (row `i` of `local`).
    Gallagher {
        r: Matrix,
        heights: Vec<f64>,
        ln_heights: Vec<f64>,
        scales: Vec<f64>,
        local: Vec<f64>,
    },
    /// f23: `Q Λ^100 R`; `Q`: +10⁶, `R`: rseed.
    Katsuura { m: Matrix },
    /// f24: `Λ^100 R` (`R`: rseed, rows scaled), `Q` (+10⁶), the signs of `x_opt`, `μ₀`
    /// (as a vector), `s` and `μ₁`.
    Lunacek {
        lr: Matrix,
        q: Matrix,
        negative: Vec<bool>,
        mu0: Vec<f64>,
        s: f64,
        mu1: f64,
    },
}

/// One BBOB function in one dimension and instance, everything precomputed.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    id: u32,
    dim: usize,
    /// The shift `x_opt` inside the formula (unused by some functions).
    shift: Vec<f64>,
    /// The optimum point as COCO reports it.
    best: Vec<f64>,
    fopt: f64,
    data: Data,
}

thread_local! {
    /// Per-thread scratch space of [`with_scratch`]; it grows to `3·D` once and is reused.
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` with three scratch vectors of length `d` (their contents are arbitrary),
/// from a per-thread buffer: after the first evaluation on a thread, nothing is
/// allocated.
#[inline]
fn with_scratch<R>(d: usize, f: impl FnOnce(&mut [f64], &mut [f64], &mut [f64]) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buf) => {
            if buf.len() < 3 * d {
                buf.resize(3 * d, 0.0);
            }
            let (a, rest) = buf[..3 * d].split_at_mut(d);
            let (b, c) = rest.split_at_mut(d);
            f(a, b, c)
        }
        // Only if an evaluation ran inside another on the same thread, which none does.
        Err(_) => {
            let mut buf = vec![0.0; 3 * d];
            let (a, rest) = buf.split_at_mut(d);
            let (b, c) = rest.split_at_mut(d);
            f(a, b, c)
        }
    })
}

/// `out_i = x_i − shift_i`.
#[inline]
pub(super) fn sub(x: &[f64], shift: &[f64], out: &mut [f64]) {
    for ((o, a), b) in out.iter_mut().zip(x).zip(shift) {
        *o = a - b;
    }
}

/// `Σ_k (10^(6k/(D−1))·z_k)·z_k` with the first coefficient exactly 1 (f2, f10).
#[inline]
pub(super) fn ellipsoid(z: &[f64], coef: &[f64]) -> f64 {
    let mut s = z[0] * z[0];
    for (c, zi) in coef.iter().zip(z).skip(1) {
        s += c * zi * zi;
    }
    s
}

/// Rastrigin's `10(D − Σ cos 2πz_i) + Σ z_i²` (f3, f4, f15).
#[inline]
pub(super) fn rastrigin(z: &[f64]) -> f64 {
    let (mut c, mut s) = (0.0, 0.0);
    for &zi in z {
        c += (std::f64::consts::TAU * zi).cos();
        s += zi * zi;
    }
    10.0 * (z.len() as f64 - c) + s
}

/// Rosenbrock's `Σ 100(z_i² − z_{i+1})² + (z_i − 1)²` (f8, f9).
#[inline]
fn rosenbrock(z: &[f64]) -> f64 {
    let (mut s1, mut s2) = (0.0, 0.0);
    for w in z.windows(2) {
        let t = w[0] * w[0] - w[1];
        s1 += t * t;
        let t = w[0] - 1.0;
        s2 += t * t;
    }
    100.0 * s1 + s2
}

/// `max(1, √D/8)`, the scaling of f8, f9 and f19.
fn rosenbrock_factor(dim: usize) -> f64 {
    ((dim as f64).sqrt() / 8.0).max(1.0)
}

/// `(Σ_row m[row][col]) / (2·factor)`, COCO's optimum of f9 and f19 (`z = M x + ½` is 1
/// there; `m` is orthogonal up to `factor`).
fn column_sums_over(m: &[f64], dim: usize, factor: f64) -> Vec<f64> {
    (0..dim)
        .map(|col| {
            let mut s = 0.0;
            for row in 0..dim {
                s += m[row * dim + col];
            }
            s / (2.0 * factor)
        })
        .collect()
}

/// The indices `0..n` ordered by `values` (COCO sorts (value, index) pairs with `qsort`;
/// with distinct values, which the legacy uniforms are in practice, any sort agrees).
fn ranks(values: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..values.len()).collect();
    idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    idx
}

impl Model {
    /// Precomputes function `id` (1..=24) in `dim ≥ 2` dimensions, `instance ≥ 1`
    /// (validated by the caller).
    pub(crate) fn new(id: u32, dim: usize, instance: u64) -> Self {
        debug_assert!((1..=24).contains(&id) && dim >= 2 && instance >= 1);
        let d = dim;
        let inst = instance as i64;
        let rseed = i64::from(id) + 10_000 * inst;
        let sqrt10 = 10f64.sqrt();
        let fopt = fopt(id, instance);
        let plain = |shift: Vec<f64>, data: Data| (shift.clone(), shift, data);
        let (shift, best, data) = match id {
            1 => plain(xopt(d, rseed), Data::Sphere),
            2 => plain(
                xopt(d, rseed),
                Data::Ellipsoid {
                    coef: powers(1e6, d),
                },
            ),
            3 => plain(
                xopt(d, rseed),
                Data::Rastrigin {
                    asy: asy_factors(0.2, d),
                    cond: (0..d)
                        .map(|i| 10f64.powf(0.5 * i as f64 / (d as f64 - 1.0)))
                        .collect(),
                },
            ),
            4 => {
                let mut x = xopt(d, 3 + 10_000 * inst);
                for xi in x.iter_mut().step_by(2) {
                    *xi = xi.abs();
                }
                plain(
                    x,
                    Data::BuecheRastrigin {
                        scale: powers(sqrt10, d),
                    },
                )
            }
            5 => {
                let best: Vec<f64> = xopt(d, rseed)
                    .into_iter()
                    .map(|v| if v < 0.0 { -5.0 } else { 5.0 })
                    .collect();
                let s = powers(10.0, d)
                    .into_iter()
                    .zip(&best)
                    .map(|(p, b)| if *b > 0.0 { p } else { -p })
                    .collect();
                (vec![0.0; d], best, Data::LinearSlope { s })
            }
            6 => plain(
                xopt(d, rseed),
                Data::AttractiveSector {
                    m: rot_diag_rot(
                        &rotation(d, rseed + 1_000_000),
                        &powers(sqrt10, d),
                        &rotation(d, rseed),
                    ),
                },
            ),
            7 => {
                let q = rotation(d, rseed + 1_000_000);
                let mut lr = rotation(d, rseed);
                for i in 0..d {
                    let c = 10f64.powf(i as f64 / (d as f64 - 1.0)).sqrt();
                    for v in &mut lr[i * d..(i + 1) * d] {
                        *v *= c;
                    }
                }
                plain(
                    xopt(d, rseed),
                    Data::StepEllipsoid {
                        lr,
                        q,
                        coef: powers(100.0, d),
                    },
                )
            }
            8 => {
                let x: Vec<f64> = xopt(d, rseed).into_iter().map(|v| v * 0.75).collect();
                plain(
                    x,
                    Data::Rosenbrock {
                        factor: rosenbrock_factor(d),
                    },
                )
            }
            9 => {
                let factor = rosenbrock_factor(d);
                let r = rotation(d, rseed);
                let best = column_sums_over(&r, d, factor);
                let m = r.iter().map(|v| factor * v).collect();
                (vec![0.0; d], best, Data::RosenbrockRotated { m })
            }
            10 => plain(
                xopt(d, rseed),
                Data::EllipsoidRotated {
                    r: rotation(d, rseed + 1_000_000),
                    coef: powers(1e6, d),
                },
            ),
            11 => plain(
                xopt(d, rseed),
                Data::Discus {
                    r: rotation(d, rseed + 1_000_000),
                },
            ),
            12 => plain(
                xopt(d, rseed + 1_000_000),
                Data::BentCigar {
                    r: rotation(d, rseed + 1_000_000),
                    asy: asy_factors(0.5, d),
                },
            ),
            13 => plain(
                xopt(d, rseed),
                Data::SharpRidge {
                    m: rot_diag_rot(
                        &rotation(d, rseed + 1_000_000),
                        &powers(sqrt10, d),
                        &rotation(d, rseed),
                    ),
                },
            ),
            14 => plain(
                xopt(d, rseed),
                Data::DifferentPowers {
                    r: rotation(d, rseed + 1_000_000),
                    exps: (0..d)
                        .map(|i| 2.0 + 4.0 * i as f64 / (d as f64 - 1.0))
                        .collect(),
                },
            ),
            15 => {
                let r = rotation(d, rseed + 1_000_000);
                let m = rot_diag_rot(&r, &powers(sqrt10, d), &rotation(d, rseed));
                plain(
                    xopt(d, rseed),
                    Data::RastriginRotated {
                        r,
                        m,
                        asy: asy_factors(0.2, d),
                    },
                )
            }
            16 => {
                let r = rotation(d, rseed + 1_000_000);
                let m = rot_diag_rot(&r, &powers(1.0 / 100f64.sqrt(), d), &rotation(d, rseed));
                let mut ak = [0.0; 12];
                let mut bk = [0.0; 12];
                let mut f0 = 0.0;
                for k in 0..12 {
                    ak[k] = 0.5f64.powf(k as f64);
                    bk[k] = 3f64.powf(k as f64);
                    f0 += ak[k] * (2.0 * std::f64::consts::PI * bk[k] * 0.5).cos();
                }
                plain(xopt(d, rseed), Data::Weierstrass { r, m, ak, bk, f0 })
            }
            17 | 18 => {
                let (seed, cond) = if id == 17 {
                    (rseed, 10f64)
                } else {
                    (17 + 10_000 * inst, 1000f64)
                };
                let r = rotation(d, seed + 1_000_000);
                let mut m = rotation(d, seed);
                let lambda = powers(cond.sqrt(), d);
                for i in 0..d {
                    for v in &mut m[i * d..(i + 1) * d] {
                        *v *= lambda[i];
                    }
                }
                plain(
                    xopt(d, seed),
                    Data::Schaffers {
                        r,
                        m,
                        asy: asy_factors(0.5, d),
                    },
                )
            }
            19 => {
                let scale = rosenbrock_factor(d);
                let m: Matrix = rotation(d, rseed).into_iter().map(|v| v * scale).collect();
                let best = column_sums_over(&m, d, scale);
                (vec![0.0; d], best, Data::GriewankRosenbrock { m })
            }
            20 => {
                let sign: Vec<f64> = unif(d, rseed)
                    .into_iter()
                    .map(|u| if u - 0.5 < 0.0 { -1.0 } else { 1.0 })
                    .collect();
                // COCO's internal x_opt and its reported optimum differ in the 10th digit
                // (4.2096874637 and 4.2096874633); both are kept.
                let two_abs = sign.iter().map(|_| 2.0 * (0.5 * 4.2096874637f64)).collect();
                let best = sign.iter().map(|s| s * (0.5 * 4.2096874633)).collect();
                (
                    vec![0.0; d],
                    best,
                    Data::Schwefel {
                        sign,
                        two_abs,
                        lambda: powers(sqrt10, d),
                    },
                )
            }
            21 | 22 => {
                let (peaks, maxcond1, b, c) = if id == 21 {
                    (101, 1000f64.sqrt(), 10.0, 5.0)
                } else {
                    (21, 1000.0, 9.8, 4.9)
                };
                let r = rotation(d, rseed);
                let order = ranks(&unif(peaks - 1, rseed));
                let mut cond = vec![maxcond1; peaks];
                let mut heights = vec![10.0; peaks];
                for i in 1..peaks {
                    cond[i] = 1000f64.powf(order[i - 1] as f64 / (peaks - 2) as f64);
                    heights[i] = (i - 1) as f64 / (peaks - 2) as f64 * (9.1 - 1.1) + 1.1;
                }
                let mut scales = vec![0.0; peaks * d];
                for i in 0..peaks {
                    let order = ranks(&unif(d, rseed + 1000 * i as i64));
                    for j in 0..d {
                        scales[i * d + j] = cond[i].powf(order[j] as f64 / (d - 1) as f64 - 0.5);
                    }
                }
                let u = unif(d * peaks, rseed);
                let best: Vec<f64> = (0..d).map(|i| 0.8 * (b * u[i] - c)).collect();
                let mut local = vec![0.0; peaks * d];
                for i in 0..d {
                    for j in 0..peaks {
                        let mut s = 0.0;
                        for k in 0..d {
                            s += r[i * d + k] * (b * u[j * d + k] - c);
                        }
                        if j == 0 {
                            s *= 0.8;
                        }
                        local[j * d + i] = s;
                    }
                }
                (
                    vec![0.0; d],
                    best,
                    Data::Gallagher {
                        r,
                        ln_heights: heights.iter().map(|h| h.ln()).collect(),
                        heights,
                        scales,
                        local,
                    },
                )
            }
            23 => plain(
                xopt(d, rseed),
                Data::Katsuura {
                    m: rot_diag_rot(
                        &rotation(d, rseed + 1_000_000),
                        &powers(100f64.sqrt(), d),
                        &rotation(d, rseed),
                    ),
                },
            ),
            _ => {
                let q = rotation(d, rseed + 1_000_000);
                let mut lr = rotation(d, rseed);
                for i in 0..d {
                    let c = 100f64.sqrt().powf(i as f64 / (d - 1) as f64);
                    for v in &mut lr[i * d..(i + 1) * d] {
                        *v *= c;
                    }
                }
                let mu0 = 2.5;
                let s = 1.0 - 0.5 / (((d + 20) as f64).sqrt() - 4.1);
                let negative: Vec<bool> = gauss(d, rseed).iter().map(|&g| g < 0.0).collect();
                let best = negative
                    .iter()
                    .map(|&n| if n { -(0.5 * mu0) } else { 0.5 * mu0 })
                    .collect();
                (
                    vec![0.0; d],
                    best,
                    Data::Lunacek {
                        lr,
                        q,
                        negative,
                        mu0: vec![mu0; d],
                        s,
                        mu1: -((mu0 * mu0 - 1.0) / s).sqrt(),
                    },
                )
            }
        };
        Self {
            id,
            dim,
            shift,
            best,
            fopt,
            data,
        }
    }

    /// The optimum point (COCO's best parameter).
    pub(crate) fn optimum_point(&self) -> &[f64] {
        &self.best
    }

    /// `f_opt`.
    pub(crate) fn fopt(&self) -> f64 {
        self.fopt
    }

    /// The function's value at `x` (`x.len() == dim`).
    pub(crate) fn value(&self, x: &[f64]) -> f64 {
        debug_assert_eq!(x.len(), self.dim);
        let d = self.dim;
        let xo = &self.shift;
        let fopt = self.fopt;
        with_scratch(d, |a, b, tmp| match &self.data {
            // f1: ‖z‖² + f_opt.
            Data::Sphere => {
                let mut s = 0.0;
                for (xi, oi) in x.iter().zip(xo) {
                    let z = xi - oi;
                    s += z * z;
                }
                s + fopt
            }
            // f2: Σ 10^(6(i−1)/(D−1)) z_i², z = T_osz(x − x_opt).
            Data::Ellipsoid { coef } => {
                sub(x, xo, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                ellipsoid(a, coef) + fopt
            }
            // f3: Rastrigin of z = Λ^10 T_asy^0.2(T_osz(x − x_opt)).
            Data::Rastrigin { asy, cond } => {
                sub(x, xo, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                t_asy(a, asy);
                a.iter_mut().zip(cond).for_each(|(v, c)| *v *= c);
                rastrigin(a) + fopt
            }
            // f4: Rastrigin of z = s T_osz(x − x_opt), s_i = 10^((i−1)/(2(D−1))), ×10 for
            // positive odd-numbered (1-based) coordinates; + 100 f_pen.
            Data::BuecheRastrigin { scale } => {
                sub(x, xo, a);
                for (i, (v, s)) in a.iter_mut().zip(scale).enumerate() {
                    let t = t_osz(*v);
                    let f = if t > 0.0 && i % 2 == 0 { s * 10.0 } else { *s };
                    *v = f * t;
                }
                rastrigin(a) + fopt + 100.0 * f_pen(x)
            }
            // f5: Σ 5|s_i| − s_i z_i, z_i = x_i where x_i x_opt,i < 5², else x_opt,i.
            Data::LinearSlope { s } => {
                let mut r = 0.0;
                for ((si, xi), oi) in s.iter().zip(x).zip(&self.best) {
                    let zi = if xi * oi < 25.0 { xi } else { oi };
                    r += 5.0 * si.abs() - si * zi;
                }
                r + fopt
            }
            // f6: T_osz(Σ (s_i z_i)²)^0.9, z = Q Λ^10 R (x − x_opt), s_i = 100 where
            // z_i x_opt,i > 0.
            Data::AttractiveSector { m } => {
                mat_vec_shifted(m, x, xo, tmp, a);
                let mut r = 0.0;
                for (zi, oi) in a.iter().zip(xo) {
                    if oi * zi > 0.0 {
                        r += 100.0 * 100.0 * zi * zi;
                    } else {
                        r += zi * zi;
                    }
                }
                t_osz(r).powf(0.9) + fopt
            }
            // f7: 0.1 max(|ẑ₁|/10⁴, Σ 10^(2(i−1)/(D−1)) z_i²) + f_pen, z = Q round(ẑ),
            // ẑ = Λ^10 R (x − x_opt).
            Data::StepEllipsoid { lr, q, coef } => {
                let pen = f_pen_abs(x, 5.0);
                mat_vec_shifted(lr, x, xo, tmp, a);
                let first = a[0];
                for v in a.iter_mut() {
                    *v = if v.abs() > 0.5 {
                        floor(*v + 0.5)
                    } else {
                        floor(10.0 * *v + 0.5) / 10.0
                    };
                }
                mat_vec(q, a, 0.0, b);
                let mut r = 0.0;
                for (c, zi) in coef.iter().zip(b.iter()) {
                    r += c * zi * zi;
                }
                let small = first.abs() * 1.0e-4;
                0.1 * (if small >= r { small } else { r }) + pen + fopt
            }
            // f8: Rosenbrock of z = max(1, √D/8)(x − x_opt) + 1.
            Data::Rosenbrock { factor } => {
                for ((v, xi), oi) in a.iter_mut().zip(x).zip(xo) {
                    *v = factor * (xi - oi) - (-1.0);
                }
                rosenbrock(a) + fopt
            }
            // f9: Rosenbrock of z = max(1, √D/8) R x + ½.
            Data::RosenbrockRotated { m } => {
                mat_vec(m, x, 0.5, a);
                rosenbrock(a) + fopt
            }
            // f10: f2 with z = T_osz(R (x − x_opt)).
            Data::EllipsoidRotated { r, coef } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                ellipsoid(a, coef) + fopt
            }
            // f11: 10⁶ z₁² + Σ_{i≥2} z_i², z = T_osz(R (x − x_opt)).
            Data::Discus { r } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                let mut s = 1.0e6 * a[0] * a[0];
                for v in &a[1..] {
                    s += v * v;
                }
                s + fopt
            }
            // f12: z₁² + 10⁶ Σ_{i≥2} z_i², z = R T_asy^0.5(R (x − x_opt)).
            Data::BentCigar { r, asy } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                t_asy(a, asy);
                mat_vec(r, a, 0.0, b);
                let mut s = b[0] * b[0];
                for v in &b[1..] {
                    s += 1.0e6 * v * v;
                }
                s + fopt
            }
            // f13: z₁² + 100 ‖(z₂, …, z_D)‖, z = Q Λ^10 R (x − x_opt).
            Data::SharpRidge { m } => {
                mat_vec_shifted(m, x, xo, tmp, a);
                let mut s = 0.0;
                for v in &a[1..] {
                    s += v * v;
                }
                100.0 * s.sqrt() + a[0] * a[0] + fopt
            }
            // f14: √(Σ |z_i|^(2 + 4(i−1)/(D−1))), z = R (x − x_opt).
            Data::DifferentPowers { r, exps } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                let mut s = 0.0;
                for (v, e) in a.iter().zip(exps) {
                    s += v.abs().powf(*e);
                }
                s.sqrt() + fopt
            }
            // f15: Rastrigin of z = R Λ^10 Q T_asy^0.2(T_osz(R (x − x_opt))).
            Data::RastriginRotated { r, m, asy } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                t_asy(a, asy);
                mat_vec(m, a, 0.0, b);
                rastrigin(b) + fopt
            }
            // f16: 10 (1/D Σ_i Σ_k ½^k cos(2π 3^k (z_i + ½)) − f₀)³ + 10/D f_pen,
            // z = R Λ^(1/100) Q T_osz(R (x − x_opt)).
            Data::Weierstrass { r, m, ak, bk, f0 } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                a.iter_mut().for_each(|v| *v = t_osz(*v));
                mat_vec(m, a, 0.0, b);
                let mut s = 0.0;
                for zi in b.iter() {
                    for (ak, bk) in ak.iter().zip(bk) {
                        s += (2.0 * std::f64::consts::PI * (zi + 0.5) * bk).cos() * ak;
                    }
                }
                10.0 * (s / d as f64 - f0).powf(3.0) + fopt + 10.0 / d as f64 * f_pen(x)
            }
            // f17, f18: (1/(D−1) Σ √s_i + √s_i sin²(50 s_i^(1/5)))² + 10 f_pen with
            // s_i = √(z_i² + z_{i+1}²), z = Λ^α Q T_asy^0.5(R (x − x_opt)).
            Data::Schaffers { r, m, asy } => {
                mat_vec_shifted(r, x, xo, tmp, a);
                t_asy(a, asy);
                mat_vec(m, a, 0.0, b);
                let mut s = 0.0;
                for w in b.windows(2) {
                    let t = w[0] * w[0] + w[1] * w[1];
                    s += t.powf(0.25) * (1.0 + (50.0 * t.powf(0.1)).sin().powf(2.0));
                }
                (s / (d as f64 - 1.0)).powf(2.0) + fopt + 10.0 * f_pen(x)
            }
            // f19: 10/(D−1) Σ (s_i/4000 − cos s_i) + 10, s_i = 100(z_i² − z_{i+1})² +
            // (z_i − 1)², z = max(1, √D/8) R x + ½.
            Data::GriewankRosenbrock { m } => {
                mat_vec(m, x, 0.0, a);
                a.iter_mut().for_each(|v| *v -= -0.5);
                let mut s = 0.0;
                for w in a.windows(2) {
                    let c1 = w[0] * w[0] - w[1];
                    let c2 = 1.0 - w[0];
                    let t = 100.0 * c1 * c1 + c2 * c2;
                    s += t / 4000.0 - t.cos();
                }
                10.0 + 10.0 * s / (d as f64 - 1.0) + fopt
            }
            // f20: −1/(100 D) Σ z_i sin √|z_i| + 4.189828872724339 + 100 f_pen(z/100),
            // z = 100 (Λ^10 (ẑ − 2|x_opt|) + 2|x_opt|), ẑ₁ = x̂₁,
            // ẑ_i = x̂_i + ¼(x̂_{i−1} − 2|x_opt,i−1|), x̂ = 2 · 1± ⊗ x.
            Data::Schwefel {
                sign,
                two_abs,
                lambda,
            } => {
                for ((v, xi), si) in b.iter_mut().zip(x).zip(sign) {
                    *v = 2.0 * (si * xi);
                }
                a[0] = b[0];
                for i in 1..d {
                    a[i] = b[i] + 0.25 * (b[i - 1] - two_abs[i - 1]);
                }
                for ((v, t), l) in a.iter_mut().zip(two_abs).zip(lambda) {
                    *v = 100.0 * ((*v - t) * l - (-t));
                }
                let pen = f_pen_abs(a, 500.0);
                let mut s = 0.0;
                for v in a.iter() {
                    s += v * v.abs().sqrt().sin();
                }
                0.01 * (pen + 418.9828872724339 - s / d as f64) + fopt
            }
            // f21, f22: T_osz(10 − max_i w_i exp(−1/(2D) (x − y_i)ᵀRᵀC_iR(x − y_i)))² + f_pen.
            Data::Gallagher {
                r,
                heights,
                ln_heights,
                scales,
                local,
            } => {
                let pen = f_pen_abs(x, 5.0);
                mat_vec(r, x, 0.0, a);
                let fac = -0.5 / d as f64;
                // max_i h_i exp(fac·q_i) with COCO's values; a peak is skipped without
                // its exp when it cannot win: h_i <= best, or fac·q_i + ln h_i below
                // ln best by 1e-9, far more than the rounding of either side.
                let mut best = 0.0;
                let mut ln_best = f64::NEG_INFINITY;
                for (((h, ln_h), sc), y) in heights
                    .iter()
                    .zip(ln_heights)
                    .zip(scales.chunks_exact(d))
                    .zip(local.chunks_exact(d))
                {
                    if *h <= best {
                        continue;
                    }
                    let mut q = 0.0;
                    for ((ai, si), yi) in a.iter().zip(sc).zip(y) {
                        let t = ai - yi;
                        q += si * t * t;
                    }
                    if fac * q + ln_h < ln_best - 1e-9 {
                        continue;
                    }
                    let v = h * (fac * q).exp();
                    if v > best {
                        best = v;
                        ln_best = v.ln();
                    }
                }
                let t = t_osz(10.0 - best);
                t * t + pen + fopt
            }
            // f23: 10/D² Π_i (1 + i Σ_{j=1}^{32} |2^j z_i − [2^j z_i]| 2^−j)^(10/D^1.2) −
            // 10/D² + f_pen, z = Q Λ^100 R (x − x_opt).
            Data::Katsuura { m } => {
                mat_vec_shifted(m, x, xo, tmp, a);
                let e = 10.0 / (d as f64).powf(1.2);
                let mut prod = 1.0;
                for (i, zi) in a.iter().enumerate() {
                    // 2^j and 2^−j are exact, so `·2^−j` is COCO's `/2^j`.
                    let mut s = 0.0;
                    let (mut p, mut q) = (1.0, 1.0);
                    for _ in 1..33 {
                        p *= 2.0;
                        q *= 0.5;
                        let t = p * zi;
                        s += (t - floor(t + 0.5)).abs() * q;
                    }
                    prod *= (1.0 + (i as f64 + 1.0) * s).powf(e);
                }
                10.0 / (d as f64 * d as f64) * (-1.0 + prod) + fopt + f_pen(x)
            }
            // f24: min(Σ (x̂_i − μ₀)², D + s Σ (x̂_i − μ₁)²) + 10 (D − Σ cos 2πz_i) +
            // 10⁴ f_pen, x̂ = 2 sign(x_opt) ⊗ x, z = Q Λ^100 R (x̂ − μ₀).
            Data::Lunacek {
                lr,
                q,
                negative,
                mu0,
                s,
                mu1,
            } => {
                let pen = f_pen_abs(x, 5.0);
                for ((v, xi), n) in b.iter_mut().zip(x).zip(negative) {
                    *v = if *n { -(2.0 * xi) } else { 2.0 * xi };
                }
                mat_vec_shifted(lr, b, mu0, tmp, a);
                let m0 = mu0[0];
                let (mut s1, mut s2) = (0.0, 0.0);
                for v in b.iter() {
                    s1 += (v - m0) * (v - m0);
                    s2 += (v - mu1) * (v - mu1);
                }
                mat_vec(q, a, 0.0, tmp);
                let mut c = 0.0;
                for z in tmp.iter() {
                    c += (2.0 * std::f64::consts::PI * z).cos();
                }
                let second = d as f64 + s * s2;
                (if s1 <= second { s1 } else { second }) + 10.0 * (d as f64 - c) + 1e4 * pen + fopt
            }
        })
    }

    /// The function number (1..=24).
    pub(crate) fn id(&self) -> u32 {
        self.id
    }
}
