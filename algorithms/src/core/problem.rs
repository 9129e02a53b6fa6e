//! The [`Problem`] trait: a bounded, continuous minimisation problem.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, EvalError};

/// Closed interval `[lower, upper]` of one design variable. Always finite, `lower <= upper`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower bound (inclusive).
    pub lower: f64,
    /// Upper bound (inclusive).
    pub upper: f64,
}

impl Bounds {
    /// Checked constructor: both ends finite and `lower <= upper`.
    ///
    /// ```
    /// use tmdopt_algorithms::Bounds;
    /// assert!(Bounds::new(0.0, 1.0).is_ok());
    /// assert!(Bounds::new(2.0, 1.0).is_err());
    /// assert!(Bounds::new(f64::NAN, 1.0).is_err());
    /// ```
    pub fn new(lower: f64, upper: f64) -> Result<Self, AlgoError> {
        if !lower.is_finite() || !upper.is_finite() {
            return Err(AlgoError::InvalidProblem(format!(
                "bounds must be finite, got [{lower}, {upper}]"
            )));
        }
        if lower > upper {
            return Err(AlgoError::InvalidProblem(format!(
                "bounds min {lower} > max {upper}"
            )));
        }
        Ok(Self { lower, upper })
    }

    /// Width `upper - lower`.
    pub fn width(&self) -> f64 {
        self.upper - self.lower
    }

    /// `v` clamped into the interval.
    pub fn clamp(&self, v: f64) -> f64 {
        v.clamp(self.lower, self.upper)
    }

    /// Whether `v` lies in the closed interval.
    pub fn contains(&self, v: f64) -> bool {
        v >= self.lower && v <= self.upper
    }
}

/// A bounded, continuous minimisation problem.
///
/// Object safe: a registry holds `Box<dyn Problem>`. `Send + Sync` so that a population
/// can be evaluated in parallel; implementations must therefore not depend on the order
/// of evaluations (a noisy function derives its noise from the point, not from a shared
/// stream).
pub trait Problem: Send + Sync {
    /// Short identifier, e.g. `"f1"` or `"bridge-tmd"`.
    fn name(&self) -> String;

    /// Bounds of every design variable; its length is the dimension.
    fn bounds(&self) -> &[Bounds];

    /// Number of design variables.
    fn dim(&self) -> usize {
        self.bounds().len()
    }

    /// Cost of `x` (lower is better). `x` lies within [`Problem::bounds`].
    /// A NaN is treated by the framework as `+inf`; an `Err` stops the run.
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError>;

    /// Costs of many points, written to `out` (same length as `xs`). The default runs
    /// [`Problem::evaluate`] in parallel with rayon; results are independent of the
    /// thread count because each point is evaluated on its own.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        xs.par_iter()
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = self.evaluate(x));
    }

    /// Known global minimum, where one is known (test functions).
    fn known_optimum(&self) -> Option<f64> {
        None
    }

    /// Named quantities of a design for reports (for example `("daf", 1.4)`); the
    /// default has none.
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let _ = x;
        Vec::new()
    }

    /// Called by the executor before every iteration (`iteration` = iterations completed
    /// so far), outside any parallel section. A problem whose objective changes with the
    /// iteration (a Monte Carlo sample refreshed every iteration) updates itself here; the
    /// default does nothing.
    fn start_iteration(&self, iteration: u64) -> Result<(), EvalError> {
        let _ = iteration;
        Ok(())
    }

    /// Whether [`Problem::start_iteration`] may change the objective (a Monte Carlo sample
    /// redrawn every iteration). Costs from different iterations are then not comparable,
    /// so the executor re-evaluates the best point on the new objective before every
    /// iteration and has the optimiser re-score what it keeps
    /// ([`crate::Optimizer::rescore`]): designs are only ever compared on the same
    /// objective. The objective may change at `start_iteration(i)` for `i >= 1`; iteration
    /// 0 runs on the objective the optimiser's `init` saw. The default is `false`.
    fn objective_varies(&self) -> bool {
        false
    }

    /// Points the problem suggests for the initial population (for example classical
    /// designs); the default suggests none.
    fn initial_points(&self) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

/// Checks a problem before a run: non-empty, bounds valid.
pub(crate) fn check_problem(problem: &dyn Problem) -> Result<(), AlgoError> {
    if problem.dim() == 0 {
        return Err(AlgoError::InvalidProblem(format!(
            "{} has no design variables",
            problem.name()
        )));
    }
    for (i, b) in problem.bounds().iter().enumerate() {
        Bounds::new(b.lower, b.upper).map_err(|e| {
            AlgoError::InvalidProblem(format!("{} variable {i}: {e}", problem.name()))
        })?;
    }
    Ok(())
}

type CostFn = dyn Fn(&[f64]) -> Result<f64, EvalError> + Send + Sync;

/// A problem from a closure; handy in tests, examples and for quick experiments.
pub struct FnProblem {
    name: String,
    bounds: Vec<Bounds>,
    f: Box<CostFn>,
    optimum: Option<f64>,
}

impl FnProblem {
    /// A problem named `name` on the box `bounds` with cost `f`.
    pub fn new(
        name: impl Into<String>,
        bounds: Vec<Bounds>,
        f: impl Fn(&[f64]) -> Result<f64, EvalError> + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: name.into(),
            bounds,
            f: Box::new(f),
            optimum: None,
        }
    }

    /// Declares the known global minimum.
    pub fn with_optimum(mut self, optimum: f64) -> Self {
        self.optimum = Some(optimum);
        self
    }
}

impl Problem for FnProblem {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        (self.f)(x)
    }
    fn known_optimum(&self) -> Option<f64> {
        self.optimum
    }
}
