//! The building blocks of the BBOB functions: the 2009 legacy random generators, random
//! rotations, optima, and the transformations `T_osz`, `T_asy^β`, `Λ^α` and `f_pen`.
//!
//! Everything here reproduces the definitions of Hansen et al. (2009) as COCO computes
//! them (its `suite_bbob_legacy_code.c` and `transform_*.c`), including the order of the
//! floating-point operations where that is free to choose, so that the values agree
//! with COCO's to the last few bits.

use std::f64::consts::PI;

/// Matrices are `dim × dim`, row-major: `m[i * dim + j]` is row `i`, column `j`.
pub(crate) type Matrix = Vec<f64>;

/// `n` uniform numbers in (0, 1] from the 2009 legacy generator (a Park–Miller minimal
/// standard generator with a 32-entry shuffle table, Press et al.'s `ran1`), seeded by
/// `seed` (its absolute value; 0 counts as 1).
pub(crate) fn unif(n: usize, seed: i64) -> Vec<f64> {
    // Schrage's method for 16807·s mod (2³¹ − 1) without overflow.
    fn next(s: i64) -> i64 {
        let k = s / 127_773;
        let s = 16_807 * (s - k * 127_773) - 2_836 * k;
        if s < 0 {
            s + 2_147_483_647
        } else {
            s
        }
    }
    let mut state = seed.abs().max(1);
    let mut table = [0_i64; 32];
    // 8 warm-up draws, then the table is filled from the back.
    for i in (0..40).rev() {
        state = next(state);
        if i < 32 {
            table[i] = state;
        }
    }
    let mut current = table[0];
    (0..n)
        .map(|_| {
            state = next(state);
            let k = (current / 67_108_865) as usize;
            current = table[k];
            table[k] = state;
            let r = current as f64 / 2.147483647e9;
            if r == 0.0 {
                1e-99
            } else {
                r
            }
        })
        .collect()
}

/// `n` standard normal numbers by Box–Muller from `2n` legacy uniforms: the first `n`
/// give the radii, the last `n` the angles.
pub(crate) fn gauss(n: usize, seed: i64) -> Vec<f64> {
    let u = unif(2 * n, seed);
    (0..n)
        .map(|i| {
            let g = (-2.0 * u[i].ln()).sqrt() * (2.0 * PI * u[n + i]).cos();
            if g == 0.0 {
                1e-99
            } else {
                g
            }
        })
        .collect()
}

/// The legacy random rotation: a `dim × dim` matrix of normal numbers, filled column by
/// column, made orthonormal by Gram–Schmidt over its columns (in COCO's order).
pub(crate) fn rotation(dim: usize, seed: i64) -> Matrix {
    // Column j of the matrix is g[j·dim .. (j + 1)·dim]; work on contiguous columns.
    let mut cols = gauss(dim * dim, seed);
    for i in 0..dim {
        let (done, rest) = cols.split_at_mut(i * dim);
        let ci = &mut rest[..dim];
        for cj in done.chunks_exact(dim) {
            let mut prod = 0.0;
            for (a, b) in ci.iter().zip(cj) {
                prod += a * b;
            }
            for (a, b) in ci.iter_mut().zip(cj) {
                *a -= prod * b;
            }
        }
        let mut prod = 0.0;
        for a in ci.iter() {
            prod += a * a;
        }
        let norm = prod.sqrt();
        for a in ci.iter_mut() {
            *a /= norm;
        }
    }
    let mut b = vec![0.0; dim * dim];
    for (j, col) in cols.chunks_exact(dim).enumerate() {
        for (i, v) in col.iter().enumerate() {
            b[i * dim + j] = *v;
        }
    }
    b
}

/// The legacy optimum location: uniform on the grid of step 8e-4 in [−4, 4), with 0
/// replaced by −1e-5.
pub(crate) fn xopt(dim: usize, seed: i64) -> Vec<f64> {
    unif(dim, seed)
        .into_iter()
        .map(|u| {
            let x = 8.0 * (1e4 * u).floor() / 1e4 - 4.0;
            if x == 0.0 {
                -1e-5
            } else {
                x
            }
        })
        .collect()
}

/// The optimum value `f_opt` of `function` (1..=24; bbob-constrained passes its own
/// 1..=54) in `instance`: a Cauchy-distributed number (ratio of two normals) rounded to
/// 2 decimals and clipped to [−1000, 1000].
/// Functions 4 and 18 use the seeds of functions 3 and 17.
pub(crate) fn fopt(function: u32, instance: u64) -> f64 {
    let base: i64 = match function {
        4 => 3,
        18 => 17,
        f => i64::from(f),
    };
    let seed = base + 10_000 * instance as i64;
    let g1 = gauss(1, seed)[0];
    let g2 = gauss(1, seed + 1)[0];
    let v = (100.0 * 100.0 * g1 / g2 + 0.5).floor() / 100.0;
    v.clamp(-1000.0, 1000.0)
}

/// `T_osz`, the oscillation: `sign(x)·exp(x̂ + 0.049(sin(c₁x̂) + sin(c₂x̂)))` with
/// `x̂ = ln|x|`, `(c₁, c₂) = (10, 7.9)` for `x > 0` and `(5.5, 3.1)` for `x < 0`;
/// `T_osz(0) = 0`. The arguments of the sines are COCO's (`t = ln|x|/0.1`); COCO then
/// takes `exp(t + 0.49(…))^0.1`, here `exp(0.1·(t + 0.49(…)))`, the same number to an
/// ulp or two for a third less time.
#[inline]
pub(crate) fn t_osz(x: f64) -> f64 {
    if x > 0.0 {
        let t = x.ln() / 0.1;
        (0.1 * (t + 0.49 * (t.sin() + (0.79 * t).sin()))).exp()
    } else if x < 0.0 {
        let t = (-x).ln() / 0.1;
        -(0.1 * (t + 0.49 * ((0.55 * t).sin() + (0.31 * t).sin()))).exp()
    } else {
        0.0
    }
}

/// `⌊y⌋`, exactly, without a libm call (the baseline x86-64 target has no rounding
/// instruction): doubles of magnitude ≥ 2⁵² are integers already.
#[inline]
pub(crate) fn floor(y: f64) -> f64 {
    if y.abs() < 4_503_599_627_370_496.0 {
        let t = (y as i64) as f64;
        if t > y {
            t - 1.0
        } else {
            t
        }
    } else {
        y
    }
}

/// The exponent factors `β·i/(D − 1)` of `T_asy^β`, for `i = 0..D`.
pub(crate) fn asy_factors(beta: f64, dim: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| beta * i as f64 / (dim as f64 - 1.0))
        .collect()
}

/// `T_asy^β` in place: `x_i ↦ x_i^(1 + β·i/(D−1)·√x_i)` for `x_i > 0`, unchanged
/// otherwise; `factors` from [`asy_factors`].
#[inline]
pub(crate) fn t_asy(x: &mut [f64], factors: &[f64]) {
    for (xi, &c) in x.iter_mut().zip(factors) {
        if *xi > 0.0 {
            *xi = xi.powf(1.0 + c * xi.sqrt());
        }
    }
}

/// `f_pen`, the boundary penalty: `Σ max(0, |x_i| − 5)²`.
#[inline]
pub(crate) fn f_pen(x: &[f64]) -> f64 {
    let mut p = 0.0;
    for &xi in x {
        let over = xi - 5.0;
        let under = -5.0 - xi;
        if over > 0.0 {
            p += over * over;
        } else if under > 0.0 {
            p += under * under;
        }
    }
    p
}

/// `Σ max(0, |x_i| − bound)²`, the penalty some functions compute themselves (on the
/// original or a scaled variable).
#[inline]
pub(crate) fn f_pen_abs(x: &[f64], bound: f64) -> f64 {
    let mut p = 0.0;
    for &xi in x {
        let t = xi.abs() - bound;
        if t > 0.0 {
            p += t * t;
        }
    }
    p
}

/// `pow(base, i/(D − 1))` for `i = 0..D`: the diagonal of `Λ^α` for `base = √α`.
pub(crate) fn powers(base: f64, dim: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| base.powf(i as f64 / (dim as f64 - 1.0)))
        .collect()
}

/// `R · diag(λ) · Q` accumulated over the middle index in order, as COCO builds its
/// affine maps (`M[i][j] = Σ_k (R[i][k]·λ_k)·Q[k][j]`).
pub(crate) fn rot_diag_rot(r: &[f64], lambda: &[f64], q: &[f64]) -> Matrix {
    let d = lambda.len();
    let mut m = vec![0.0; d * d];
    for i in 0..d {
        for j in 0..d {
            let mut s = 0.0;
            for k in 0..d {
                s += r[i * d + k] * lambda[k] * q[k * d + j];
            }
            m[i * d + j] = s;
        }
    }
    m
}

/// `out = start + M · x`, each row accumulated from `start` over the columns in order
/// (COCO's affine transformation with offset `start`). Four rows at a time, so that
/// their sums (each still in COCO's order) overlap in the pipeline.
#[inline]
pub(crate) fn mat_vec(m: &[f64], x: &[f64], start: f64, out: &mut [f64]) {
    let d = x.len();
    let done = out.len() / 4 * 4;
    let mut blocks = out.chunks_exact_mut(4);
    let mut rows = m.chunks_exact(4 * d);
    for (o, m4) in (&mut blocks).zip(&mut rows) {
        let (r0, rest) = m4.split_at(d);
        let (r1, rest) = rest.split_at(d);
        let (r2, r3) = rest.split_at(d);
        let mut s = [start; 4];
        for ((((xj, a), b), c), e) in x.iter().zip(r0).zip(r1).zip(r2).zip(r3) {
            s[0] += xj * a;
            s[1] += xj * b;
            s[2] += xj * c;
            s[3] += xj * e;
        }
        o.copy_from_slice(&s);
    }
    for (o, row) in out[done..].iter_mut().zip(m[done * d..].chunks_exact(d)) {
        let mut s = start;
        for (a, b) in x.iter().zip(row) {
            s += a * b;
        }
        *o = s;
    }
}

/// `out = M · (x − shift)` with the products `M[i][j]·(x_j − shift_j)` summed in order
/// from 0 (COCO's shift followed by its affine map); `tmp` (length `D`) receives
/// `x − shift`.
#[inline]
pub(crate) fn mat_vec_shifted(
    m: &[f64],
    x: &[f64],
    shift: &[f64],
    tmp: &mut [f64],
    out: &mut [f64],
) {
    for ((t, a), b) in tmp.iter_mut().zip(x).zip(shift) {
        *t = a - b;
    }
    mat_vec(m, tmp, 0.0, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotations are orthonormal: `RᵀR = I` to rounding (1e-12 ≫ D·ε for D ≤ 40).
    #[test]
    fn rotations_are_orthonormal() {
        for d in [2, 3, 5, 10, 40] {
            let r = rotation(d, 1_000_001 + d as i64);
            for i in 0..d {
                for j in 0..d {
                    let dot: f64 = (0..d).map(|k| r[k * d + i] * r[k * d + j]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-12, "d {d} ({i}, {j}): {dot}");
                }
            }
        }
    }

    /// `T_osz` is odd-ish (sign preserving), the identity at 0 and close to it on scale 1
    /// (|T_osz(x)/x − 1| < 0.1 by the 0.049 amplitude), and monotone.
    #[test]
    fn t_osz_is_a_monotone_perturbation_of_the_identity() {
        assert_eq!(t_osz(0.0), 0.0);
        let mut last = f64::NEG_INFINITY;
        for k in -2000..=2000 {
            let x = k as f64 * 0.005;
            let t = t_osz(x);
            assert!(t >= last, "T_osz not monotone at {x}");
            last = t;
            if x != 0.0 {
                assert!((t / x - 1.0).abs() < 0.11, "T_osz({x}) = {t}");
            }
        }
    }

    /// The legacy uniforms lie in (0, 1], and `f_opt` is clipped to ±1000 and rounded to
    /// hundredths.
    #[test]
    fn generators_stay_in_range() {
        assert!(unif(5000, 42).iter().all(|&u| u > 0.0 && u <= 1.0));
        for f in 1..=24 {
            for i in 1..=20 {
                let v = fopt(f, i);
                assert!((-1000.0..=1000.0).contains(&v));
                assert!(((v * 100.0).round() - v * 100.0).abs() < 1e-6, "{v}");
            }
        }
    }
}
