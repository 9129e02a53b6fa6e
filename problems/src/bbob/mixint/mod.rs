//! COCO's `bbob-mixint` suite: the 24 BBOB functions on a mixed-integer domain, exactly
//! as COCO (cocoex 2.8.4) computes them, in dimensions 5 to 45 (multiples of 5).
//!
//! With `k = D/5`, variables `0..k` take the values `{0, 1}`, `k..2k` `{0..3}`, `2k..3k`
//! `{0..7}`, `3k..4k` `{0..15}` (integer variables, [`VariableType::Integer`]) and
//! `4k..5k` are continuous in `[−5, 5]`. A point `x` is evaluated as COCO's
//! `transform_vars_discretize` does: an integer coordinate is rounded (`⌊x + ½⌋`) and
//! clamped into its bounds, and its `n` values are mapped onto `n` equally spaced points
//! of `[−4, 4]` inset by `8/(n + 1)` from the ends, shifted so that the lattice point
//! nearest the BBOB optimum maps exactly onto it; continuous coordinates pass unchanged
//! (not clamped). The value is `c_f` times the BBOB function [`Bbob`] of the same
//! number, dimension and instance, with COCO's scaling factors `c_f`
//! ([`SCALING`]). The optimum is attained on the lattice: [`Problem::known_optimum`] =
//! `c_f·f_opt`, COCO's `best_value`.
//!
//! COCO builds dimensions 80 and 160 on its `bbob-largescale` functions (block
//! rotations, permutations, a `40/D` normalisation), which are not implemented here;
//! those dimensions (any `D ≥ 50`) are refused.
//!
//! Checked against cocoex 2.8.4 with `scripts/coco_suites_reference.py` (see the tests).
//!
//! ## References
//! - T. Tušar, D. Brockhoff, N. Hansen (2019). Mixed-integer benchmark problems for
//!   single- and bi-objective optimization. *GECCO '19*, 718–726.
//!   doi:10.1145/3321707.3321868. COCO's `suite_bbob_mixint.c` and
//!   `transform_vars_discretize.c` (<https://github.com/numbbo/coco>).

use tmdopt_algorithms::{Bounds, EvalError, Problem, SingleObjective, VariableType};

use super::{Bbob, BbobConfig, COUNT};
use crate::error::ConfigError;

/// COCO's scaling factor of each function (index `f − 1`,
/// `suite_bbob_mixint_scaling_factors`).
pub const SCALING: [f64; 24] = [
    1.0, 1e-3, 1e-1, 1e-1, 1.0, 1e-2, 1.0, 1e-2, 1e-2, 1e-3, 1e-2, 1e-4, 1e-1, 1.0, 1e-1, 1.0,
    10.0, 1.0, 10.0, 1e-1, 1.0, 1.0, 10.0, 1e-1,
];

/// The numbers of values of the integer variables of the four integer blocks.
pub const ARITIES: [usize; 4] = [2, 4, 8, 16];

/// The dimensions from which COCO uses `bbob-largescale` inner functions (refused).
pub const LARGESCALE_DIM: usize = 50;

/// The inner region `[−4, 4]` onto which the integer values are mapped.
const INNER: (f64, f64) = (-4.0, 4.0);

/// One `bbob-mixint` problem: function, dimension and instance.
#[derive(Debug, Clone)]
pub struct BbobMixint {
    inner: Bbob,
    /// Integer variables (the first `4D/5`).
    integers: usize,
    /// COCO's offset per integer variable.
    offset: Vec<f64>,
    best: Vec<f64>,
    scale: f64,
    bounds: Vec<Bounds>,
}

/// `(inner_l, inner_u)` for `n` values: `[−4, 4]` inset by `8/(n + 1)`.
fn inset(n: usize) -> (f64, f64) {
    let (l, u) = INNER;
    let step = (u - l) / (n as f64 + 1.0);
    (l + step, u - step)
}

impl BbobMixint {
    /// Function `function` (1..=24) from its config; errors name the field. The
    /// dimension must be a multiple of 5 below [`LARGESCALE_DIM`].
    pub fn new(function: u32, config: &BbobConfig) -> Result<Self, ConfigError> {
        crate::bbob::check_function("bbob-mixint", function, COUNT)?;
        let d = config.dim;
        if d == 0 || d % 5 != 0 {
            return Err(ConfigError::param(
                "dim",
                format!("bbob-mixint needs a positive multiple of 5 dimensions, got {d}"),
            ));
        }
        if d >= LARGESCALE_DIM {
            return Err(ConfigError::param(
                "dim",
                format!(
                    "bbob-mixint in {d} dimensions is built on COCO's bbob-largescale \
                     functions, which are not implemented; dimensions 5 to 45 (multiples \
                     of 5) are, got {d}"
                ),
            ));
        }
        let inner = Bbob::new(function, config)?;
        let k = d / 5;
        let integers = 4 * k;
        let xi = inner.optimum_point();
        let mut bounds = Vec::with_capacity(d);
        let mut offset = vec![0.0; integers];
        let mut best = xi.to_vec();
        for i in 0..d {
            if i < integers {
                let n = ARITIES[i / k];
                let (lo, up) = (0.0, (n - 1) as f64);
                let (il, iu) = inset(n);
                // transform_vars_discretize: the lattice point nearest the optimum
                // (1e-7 against rounding), clamped.
                let o = lo + (up - lo) * (xi[i] - il) / (iu - il);
                let o = (o + 1e-7 + 0.5).floor().clamp(lo, up);
                best[i] = o;
                offset[i] = (il + (iu - il) * (o - lo) / (up - lo)) - xi[i];
                bounds.push(Bounds {
                    lower: lo,
                    upper: up,
                });
            } else {
                bounds.push(Bounds {
                    lower: -5.0,
                    upper: 5.0,
                });
            }
        }
        Ok(Self {
            inner,
            integers,
            offset,
            best,
            scale: SCALING[function as usize - 1],
            bounds,
        })
    }

    /// The function number, 1..=24.
    pub fn function(&self) -> u32 {
        self.inner.bbob_id()
    }

    /// The number of integer variables, `4D/5` (the first ones).
    pub fn integer_count(&self) -> usize {
        self.integers
    }

    /// A minimiser (COCO's best parameter): integers on the lattice, the continuous
    /// coordinates those of the BBOB optimum.
    pub fn optimum_point(&self) -> &[f64] {
        &self.best
    }

    /// COCO's `best_value`, `c_f·f_opt`.
    pub fn optimum_value(&self) -> f64 {
        self.scale * self.inner.optimum_value()
    }

    /// COCO's `initial_solution`: the middle of each variable's range, integers rounded
    /// up (1, 2, 4, 8 for the four blocks, 0 for the continuous variables).
    pub fn initial_solution(&self) -> Vec<f64> {
        self.bounds
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let mid = b.lower + (b.upper - b.lower) / 2.0;
                if i < self.integers {
                    (mid + 0.5).floor()
                } else {
                    mid
                }
            })
            .collect()
    }

    /// The value at `x` (of [`Problem::dim`] coordinates; integer coordinates are
    /// rounded and clamped, a NaN anywhere gives NaN).
    ///
    /// # Panics
    /// If `x` has the wrong length ([`SingleObjective::evaluate`] returns an error instead).
    pub fn value(&self, x: &[f64]) -> f64 {
        assert_eq!(x.len(), self.bounds.len(), "point of the wrong dimension");
        if x.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        let mut z = x.to_vec();
        for (i, zi) in z.iter_mut().enumerate().take(self.integers) {
            let Bounds { lower, upper } = self.bounds[i];
            let (il, iu) = inset((upper - lower) as usize + 1);
            let v = (x[i] + 0.5).floor().clamp(lower, upper);
            *zi = il + (iu - il) * (v - lower) / (upper - lower) - self.offset[i];
        }
        self.scale * self.inner.value(&z)
    }
}

impl Problem for BbobMixint {
    fn name(&self) -> String {
        format!("bbob-mixint-f{}", self.function())
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn known_optimum(&self) -> Option<f64> {
        Some(self.optimum_value())
    }

    fn variable_types(&self) -> Vec<VariableType> {
        (0..self.bounds.len())
            .map(|i| {
                if i < self.integers {
                    VariableType::Integer
                } else {
                    VariableType::Continuous
                }
            })
            .collect()
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }
}

impl SingleObjective for BbobMixint {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        if x.len() != self.bounds.len() {
            return Err(EvalError::new(format!(
                "{}: point has {} coordinates, expected {}",
                self.name(),
                x.len(),
                self.bounds.len()
            )));
        }
        Ok(self.value(x))
    }

    /// Sequential, like [`Bbob`]'s: an evaluation costs about a microsecond.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            *o = self.evaluate(x);
        }
    }
}

#[cfg(test)]
mod tests;
