//! The nine objective functions of `bbob-constrained` in the inner coordinates `z`
//! (before COCO's nonlinear disguise `T` and the outer shift), and their gradients at
//! `z = 0`, from which one constraint is built.
//!
//! COCO's `suite_cons_bbob_problems.c` (`f_<type>_c_linear_cons_bbob_problem_allocate`):
//! function `f` (1..=54) has type `⌈f/6⌉`; with `r₂ = f + 2·10⁴·instance`, `x₂` the
//! legacy optimum drawn from `r₂` and `M` the legacy rotation of seed `r₂ + 10⁶`:
//!
//! | type | F(z) − f_opt | gradient at 0 (any positive multiple) |
//! |---|---|---|
//! | 1 | sphere `‖z − x₂‖²` | `2(0 − x₂)` |
//! | 2 | ellipsoid `Σ 10^(6i/(D−1)) (z − x₂)_i²` | `2·10^(6i/(D−1))(0 − x₂)_i` |
//! | 3 | linear slope of `z` (slopes from `x₂`) | `−s` |
//! | 4 | ellipsoid of `M(z − x₂)` | `Mᵀ ∇ell` |
//! | 5 | discus of `M(z − x₂)` | `Mᵀ ∇disc` |
//! | 6 | bent cigar of `M(z − x₂')`, `x₂'` from `r₂ + 10⁶` | `Mᵀ ∇bc` |
//! | 7 | different powers of `M(z − x₂ˢ)`, `x₂ˢ = 10⁻²x₂/‖x₂‖` | `Mᵀ(½ e_i/S |y_i|^(e_i−1) sign y_i)` |
//! | 8 | Rastrigin of `z − x_r` | `2(10π sin 2πy + y)` |
//! | 9 | Rastrigin of `Mz − x_r` | `Mᵀ 2(10π sin 2πy + y)` |
//!
//! `x_r` has the integer coordinates `trunc(10u_i − 5)` of legacy uniforms of seed `r₂`
//! (`(i mod 9) − 4` if they are all 0). `f_opt` is BBOB's of the number `f` (f4 and f18
//! take the seeds of 3 and 17).

use super::super::functions::{ellipsoid, rastrigin, sub};
use super::super::transforms::{
    fopt, mat_vec, mat_vec_shifted, powers, rotation, unif, xopt, Matrix,
};

/// The raw function of a type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Raw {
    Sphere,
    Ellipsoid,
    LinearSlope,
    EllipsoidRotated,
    Discus,
    BentCigar,
    DifferentPowers,
    Rastrigin,
    RastriginRotated,
}

/// One objective, everything precomputed.
#[derive(Debug, Clone)]
pub(super) struct Objective {
    raw: Raw,
    dim: usize,
    /// The shift inside the formula (`x₂`, `x₂'`, `x₂ˢ` or `x_r`; unused by type 3).
    shift: Vec<f64>,
    /// `M` (empty for the unrotated types).
    m: Matrix,
    /// Ellipsoid coefficients, linear slopes `s_i` or the exponents of type 7.
    coef: Vec<f64>,
    /// Type 3: the optimum `±5` of the linear slope.
    corner: Vec<f64>,
    fopt: f64,
}

/// The legacy Rastrigin optimum of `bbob-constrained` (`f_rastrigin_cons_compute_xopt`).
fn rastrigin_shift(dim: usize, seed: i64) -> Vec<f64> {
    let x: Vec<f64> = unif(dim, seed)
        .into_iter()
        .map(|u| ((10.0 * u - 5.0) as i64) as f64)
        .collect();
    if x.iter().all(|&v| v == 0.0) {
        (0..dim).map(|i| (i % 9) as f64 - 4.0).collect()
    } else {
        x
    }
}

impl Objective {
    /// The objective of function `function` (1..=54) in `dim ≥ 2` dimensions.
    pub(super) fn new(function: u32, dim: usize, instance: u64) -> Self {
        let d = dim;
        let r2 = i64::from(function) + 20_000 * instance as i64;
        let raw = match (function - 1) / 6 {
            0 => Raw::Sphere,
            1 => Raw::Ellipsoid,
            2 => Raw::LinearSlope,
            3 => Raw::EllipsoidRotated,
            4 => Raw::Discus,
            5 => Raw::BentCigar,
            6 => Raw::DifferentPowers,
            7 => Raw::Rastrigin,
            _ => Raw::RastriginRotated,
        };
        let rotated = matches!(
            raw,
            Raw::EllipsoidRotated
                | Raw::Discus
                | Raw::BentCigar
                | Raw::DifferentPowers
                | Raw::RastriginRotated
        );
        let m = if rotated {
            rotation(d, r2 + 1_000_000)
        } else {
            Vec::new()
        };
        let shift = match raw {
            Raw::BentCigar => xopt(d, r2 + 1_000_000),
            Raw::DifferentPowers => {
                let x = xopt(d, r2);
                let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                x.iter().map(|v| v * (1e-2 / norm)).collect()
            }
            Raw::Rastrigin | Raw::RastriginRotated => rastrigin_shift(d, r2),
            _ => xopt(d, r2),
        };
        let (coef, corner) = match raw {
            Raw::Ellipsoid | Raw::EllipsoidRotated => (powers(1e6, d), Vec::new()),
            Raw::LinearSlope => {
                let corner: Vec<f64> = shift
                    .iter()
                    .map(|&v| if v < 0.0 { -5.0 } else { 5.0 })
                    .collect();
                let s = powers(100f64.sqrt(), d)
                    .into_iter()
                    .zip(&corner)
                    .map(|(p, b)| if *b > 0.0 { p } else { -p })
                    .collect();
                (s, corner)
            }
            Raw::DifferentPowers => (
                (0..d)
                    .map(|i| 2.0 + 4.0 * i as f64 / (d as f64 - 1.0))
                    .collect(),
                Vec::new(),
            ),
            _ => (Vec::new(), Vec::new()),
        };
        Self {
            raw,
            dim,
            shift,
            m,
            coef,
            corner,
            fopt: fopt(function, instance),
        }
    }

    /// `F(z)`, `f_opt` included (before COCO's final scaling).
    pub(super) fn value(&self, z: &[f64]) -> f64 {
        let d = self.dim;
        let mut a = vec![0.0; d];
        let mut tmp = vec![0.0; d];
        let raw = match self.raw {
            Raw::Sphere => {
                sub(z, &self.shift, &mut a);
                a.iter().map(|v| v * v).fold(0.0, |s, v| s + v)
            }
            Raw::Ellipsoid => {
                sub(z, &self.shift, &mut a);
                ellipsoid(&a, &self.coef)
            }
            Raw::LinearSlope => {
                let mut r = 0.0;
                for ((si, zi), bi) in self.coef.iter().zip(z).zip(&self.corner) {
                    let zi = if zi * bi < 25.0 { *zi } else { *bi };
                    r += 5.0 * si.abs() - si * zi;
                }
                r
            }
            Raw::EllipsoidRotated => {
                mat_vec_shifted(&self.m, z, &self.shift, &mut tmp, &mut a);
                ellipsoid(&a, &self.coef)
            }
            Raw::Discus => {
                mat_vec_shifted(&self.m, z, &self.shift, &mut tmp, &mut a);
                a[1..].iter().fold(1.0e6 * a[0] * a[0], |s, v| s + v * v)
            }
            Raw::BentCigar => {
                mat_vec_shifted(&self.m, z, &self.shift, &mut tmp, &mut a);
                a[1..].iter().fold(a[0] * a[0], |s, v| s + 1.0e6 * v * v)
            }
            Raw::DifferentPowers => {
                mat_vec_shifted(&self.m, z, &self.shift, &mut tmp, &mut a);
                let mut s = 0.0;
                for (v, e) in a.iter().zip(&self.coef) {
                    s += v.abs().powf(*e);
                }
                s.sqrt()
            }
            Raw::Rastrigin => {
                sub(z, &self.shift, &mut a);
                rastrigin(&a)
            }
            Raw::RastriginRotated => {
                mat_vec(&self.m, z, 0.0, &mut tmp);
                sub(&tmp, &self.shift, &mut a);
                rastrigin(&a)
            }
        };
        raw + self.fopt
    }

    /// `∇F(0)` as COCO's `bbob_evaluate_gradient` computes it (up to a positive factor
    /// for type 7, whose length is normalised away by the caller).
    pub(super) fn gradient_at_zero(&self) -> Vec<f64> {
        let d = self.dim;
        let zero = vec![0.0; d];
        let mut y = vec![0.0; d];
        let mut tmp = vec![0.0; d];
        let tau = std::f64::consts::TAU;
        let pi = std::f64::consts::PI;
        // The gradient in the coordinates `y` the raw function sees.
        let grad_y = match self.raw {
            Raw::Sphere => {
                sub(&zero, &self.shift, &mut y);
                return y.iter().map(|v| 2.0 * v).collect();
            }
            Raw::Ellipsoid => {
                sub(&zero, &self.shift, &mut y);
                return y.iter().zip(&self.coef).map(|(v, c)| 2.0 * c * v).collect();
            }
            Raw::LinearSlope => return self.coef.iter().map(|s| -s).collect(),
            Raw::Rastrigin => {
                sub(&zero, &self.shift, &mut y);
                return y
                    .iter()
                    .map(|v| 2.0 * (10.0 * pi * (tau * v).sin() + v))
                    .collect();
            }
            Raw::RastriginRotated => {
                mat_vec(&self.m, &zero, 0.0, &mut tmp);
                sub(&tmp, &self.shift, &mut y);
                y.iter()
                    .map(|v| 2.0 * (10.0 * pi * (tau * v).sin() + v))
                    .collect::<Vec<f64>>()
            }
            _ => {
                mat_vec_shifted(&self.m, &zero, &self.shift, &mut tmp, &mut y);
                match self.raw {
                    Raw::EllipsoidRotated => {
                        y.iter().zip(&self.coef).map(|(v, c)| 2.0 * c * v).collect()
                    }
                    Raw::Discus => (0..d)
                        .map(|i| if i == 0 { 2.0e6 * y[0] } else { 2.0 * y[i] })
                        .collect(),
                    Raw::BentCigar => (0..d)
                        .map(|i| if i == 0 { 2.0 * y[0] } else { 2.0e6 * y[i] })
                        .collect(),
                    _ => {
                        let e = &self.coef;
                        let s: f64 = y.iter().zip(e).fold(0.0, |s, (v, e)| s + v.abs().powf(*e));
                        y.iter()
                            .zip(e)
                            .map(|(v, e)| 0.5 * e / s * v.abs().powf(e - 1.0) * v.signum())
                            .collect()
                    }
                }
            }
        };
        // Mᵀ · grad_y.
        (0..d)
            .map(|j| (0..d).fold(0.0, |s, i| s + self.m[i * d + j] * grad_y[i]))
            .collect()
    }
}
