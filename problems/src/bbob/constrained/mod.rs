//! COCO's `bbob-constrained` suite: 54 functions, each a BBOB-style objective with
//! linear inequality constraints `g(x) ≤ 0`, exactly as COCO (cocoex 2.8.4) computes them.
//!
//! Function `f` (1..=54) combines objective type `⌈f/6⌉` (sphere, separable ellipsoid,
//! linear slope, rotated ellipsoid, discus, bent cigar, different powers, separable and
//! rotated Rastrigin; see [`objective`](self)) with `m` active linear constraints,
//! `m = 1, 2, 6, 6 + ⌊D/2⌋, 6 + D, 6 + 3D` for `(f − 1) mod 6 = 0 … 5`, and `⌊m/2⌋`
//! inactive ones: [`BbobConstrained::constraint_count`] is `m + ⌊m/2⌋`. The domain is
//! `[−5, 5]^D`, all variables continuous, values dimensionless.
//!
//! A point `x` is evaluated as in COCO: `z = T(x − x_opt)`, `f(x) = c·F(z)` and
//! `g(x) = G(z)`, where `x_opt` is the legacy optimum of seed `f + 10⁴·instance`, `T` the
//! per-coordinate disguise (`T_osz` for types 2, 4, 5; `T_asy^0.2` for type 6;
//! `T_asy^0.2 ∘ T_osz` for types 8, 9; the identity otherwise), `c` the type's scale (10,
//! 10⁻⁴ or 100) and `G` the linear constraints of [`constraints`](self). Type 3's objective
//! takes `x` itself (COCO shifts only its constraints). The optimum is `x_opt`, on the
//! boundary of the feasible set, with value [`Problem::known_optimum`] = COCO's
//! `best_value` (`c·F(0)`; type 3: `c·F(x_opt)`), which is not a rounded `f_opt`.
//! [`Problem::initial_points`] is COCO's feasible `initial_solution`.
//! [`tmdopt_algorithms::SingleObjective::evaluate`] is the objective alone, without
//! penalty, as COCO's `problem(x)`; a point with a NaN coordinate gives NaN everywhere.
//!
//! Checked against cocoex 2.8.4 with `scripts/coco_suites_reference.py` (see the tests).
//!
//! ## References
//! - P. Dufossé, N. Hansen, D. Brockhoff, P. R. Sampaio, A. Atamna, A. Auger (2022).
//!   Building scalable test problems for benchmarking constrained optimizers. *The
//!   bbob-constrained test suite* (COCO documentation,
//!   <https://numbbo.github.io/coco-doc/bbob-constrained/>), and COCO's
//!   `suite_cons_bbob.c`, `suite_cons_bbob_problems.c`, `c_linear.c`
//!   (<https://github.com/numbbo/coco>).

mod coco_random;
mod constraints;
mod inverse;
mod objective;

use tmdopt_algorithms::{Bounds, EvalError, MultiValue, Problem, SingleObjective};

use super::transforms::{asy_factors, t_asy, t_osz, unif, xopt};
use super::BbobConfig;
use crate::error::ConfigError;
use constraints::Linear;
use objective::Objective;

/// Number of `bbob-constrained` functions.
pub const COUNT: u32 = 54;

/// The objective type of each group of six functions (index `⌈f/6⌉ − 1`).
pub const OBJECTIVES: [&str; 9] = [
    "sphere",
    "separable ellipsoid",
    "linear slope",
    "rotated ellipsoid",
    "discus",
    "bent cigar",
    "different powers",
    "separable Rastrigin",
    "rotated Rastrigin",
];

/// The per-coordinate nonlinear disguise `T`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Disguise {
    None,
    Osz,
    Asy,
    OszAsy,
}

/// One `bbob-constrained` problem: function, dimension and instance.
#[derive(Debug, Clone)]
pub struct BbobConstrained {
    function: u32,
    objective: Objective,
    constraints: Vec<Linear>,
    xopt: Vec<f64>,
    disguise: Disguise,
    /// `T_asy^0.2` factors.
    asy: Vec<f64>,
    scale: f64,
    best_value: f64,
    initial: Vec<f64>,
    bounds: Vec<Bounds>,
}

/// `T_asy` of one coordinate with factor `c`.
fn asy_uv(v: f64, c: f64) -> f64 {
    if v > 0.0 {
        v.powf(1.0 + c * v.sqrt())
    } else {
        v
    }
}

impl BbobConstrained {
    /// Function `function` (1..=54) from its config (dimension ≥ 2, instance ≥ 1);
    /// errors name the field.
    pub fn new(function: u32, config: &BbobConfig) -> Result<Self, ConfigError> {
        crate::bbob::check_function("bbob-constrained", function, COUNT)?;
        config.check()?;
        let (d, instance) = (config.dim, config.instance);
        let kind = (function - 1) / 6 + 1;
        let objective = Objective::new(function, d, instance);
        let xo = xopt(d, i64::from(function) + 10_000 * instance as i64);
        // feasible_direction_set_length: the gradient at the optimum, scaled so that
        // x_opt + p stays inside the domain.
        let mut p = objective.gradient_at_zero();
        let mut maxrel = 0.0_f64;
        for (pi, oi) in p.iter().zip(&xo) {
            maxrel = maxrel.max(pi / (5.0 - oi));
            maxrel = maxrel.max(pi / (-5.0 - oi));
        }
        let r2 = i64::from(function) + 20_000 * instance as i64;
        let u = unif(1, r2 + 412)[0];
        let k = (0.75 + u * 0.25) / maxrel;
        p.iter_mut().for_each(|v| *v *= k);
        let constraints = constraints::draw(function, instance, &p);
        let disguise = match kind {
            2 | 4 | 5 => Disguise::Osz,
            6 => Disguise::Asy,
            8 | 9 => Disguise::OszAsy,
            _ => Disguise::None,
        };
        let asy = asy_factors(0.2, d);
        let scale = match kind {
            1 | 3 | 8 | 9 => 10.0,
            7 => 100.0,
            _ => 1e-4,
        };
        let best_value = scale
            * if kind == 3 {
                objective.value(&xo)
            } else {
                objective.value(&vec![0.0; d])
            };
        let osz_inv = |y: f64| inverse::brentinv(&t_osz, y);
        let asy_inv = |i: usize, y: f64| inverse::brentinv(&|v| asy_uv(v, asy[i]), y);
        let initial = match disguise {
            Disguise::None => p.iter().zip(&xo).map(|(a, b)| a + b).collect(),
            Disguise::Osz => inverse::initial_solution(&p, &xo, &|_, y| osz_inv(y)),
            Disguise::Asy => inverse::initial_solution(&p, &xo, &asy_inv),
            Disguise::OszAsy => inverse::initial_solution(&p, &xo, &|i, y| osz_inv(asy_inv(i, y))),
        };
        Ok(Self {
            function,
            objective,
            constraints,
            xopt: xo,
            disguise,
            asy,
            scale,
            best_value,
            initial,
            bounds: vec![
                Bounds {
                    lower: -5.0,
                    upper: 5.0
                };
                d
            ],
        })
    }

    /// The function number, 1..=54.
    pub fn function(&self) -> u32 {
        self.function
    }

    /// The number of constraints, `m + ⌊m/2⌋` (active and inactive).
    pub fn constraint_count(&self) -> usize {
        self.constraints.len()
    }

    /// The number of active constraints `m` (those through the optimum).
    pub fn active_count(&self) -> usize {
        constraints::active_count(self.function, self.bounds.len())
    }

    /// The optimum `x_opt` (COCO's best parameter).
    pub fn optimum_point(&self) -> &[f64] {
        &self.xopt
    }

    /// COCO's `best_value`, the objective at the optimum.
    pub fn optimum_value(&self) -> f64 {
        self.best_value
    }

    /// COCO's `initial_solution`, a feasible point.
    pub fn initial_solution(&self) -> &[f64] {
        &self.initial
    }

    /// `z = T(x − x_opt)`.
    fn inner(&self, x: &[f64]) -> Vec<f64> {
        let mut z: Vec<f64> = x.iter().zip(&self.xopt).map(|(a, b)| a - b).collect();
        if matches!(self.disguise, Disguise::Osz | Disguise::OszAsy) {
            z.iter_mut().for_each(|v| *v = t_osz(*v));
        }
        if matches!(self.disguise, Disguise::Asy | Disguise::OszAsy) {
            t_asy(&mut z, &self.asy);
        }
        z
    }

    /// The objective at `z` (type 3: at `x`).
    fn cost(&self, x: &[f64], z: &[f64]) -> f64 {
        let at = if (self.function - 1) / 6 == 2 { x } else { z };
        self.scale * self.objective.value(at)
    }

    /// The objective and the constraint values at `x` (of [`Problem::dim`]
    /// coordinates): `(f, g)`, feasible when every `g_k ≤ 0`.
    ///
    /// # Panics
    /// If `x` has the wrong length.
    pub fn values(&self, x: &[f64]) -> (f64, Vec<f64>) {
        assert_eq!(x.len(), self.bounds.len(), "point of the wrong dimension");
        if x.iter().any(|v| v.is_nan()) {
            return (f64::NAN, vec![f64::NAN; self.constraints.len()]);
        }
        let z = self.inner(x);
        let g = self.constraints.iter().map(|c| c.value(&z)).collect();
        (self.cost(x, &z), g)
    }

    /// An error if `x` has the wrong length.
    fn check(&self, x: &[f64]) -> Result<(), EvalError> {
        if x.len() != self.bounds.len() {
            return Err(EvalError::new(format!(
                "{}: point has {} coordinates, expected {}",
                self.name(),
                x.len(),
                self.bounds.len()
            )));
        }
        Ok(())
    }
}

impl Problem for BbobConstrained {
    fn name(&self) -> String {
        format!("bbob-constrained-f{}", self.function)
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn known_optimum(&self) -> Option<f64> {
        Some(self.best_value)
    }

    fn initial_points(&self) -> Vec<Vec<f64>> {
        vec![self.initial.clone()]
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }
}

impl SingleObjective for BbobConstrained {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.check(x)?;
        if x.iter().any(|v| v.is_nan()) {
            return Ok(f64::NAN);
        }
        Ok(self.cost(x, &self.inner(x)))
    }

    fn constraints(&self) -> usize {
        self.constraints.len()
    }

    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        self.check(x)?;
        let (f, g) = self.values(x);
        Ok(MultiValue {
            objectives: vec![f],
            constraints: g,
        })
    }
}

#[cfg(test)]
mod tests;
