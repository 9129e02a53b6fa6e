//! The [`Problem`] trait (a bounded minimisation problem) and its capability
//! traits: [`SingleObjective`], [`MultiObjective`], [`Parts`], [`Report`], [`Varying`].

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use crate::core::bounds::Bounds;
use crate::core::error::{AlgoError, EvalError};
use crate::core::multi::MultiValue;
use crate::core::variables::{check_types, VariableType};

/// A bounded minimisation problem (of continuous, integer or categorical variables,
/// [`Problem::variable_types`]): the core every problem has (its name,
/// box, objective and descriptions), and the capabilities some have, each a small trait
/// that the executor, the bench and the MPI layer ask for (argmin's split):
///
/// - the objective ([`Problem::objective`]): one cost ([`SingleObjective`]) or several
///   objectives and constraints ([`MultiObjective`]); a problem is one or the other, so
///   none answers a call it cannot serve;
/// - [`Parts`]: independent pieces of one evaluation, for spreading a population over
///   more MPI ranks than it has points;
/// - [`Report`]: named quantities of a design for result files;
/// - [`Varying`]: an objective that changes with the iteration (a Monte Carlo sample
///   redrawn every iteration).
///
/// Callers holding a `dyn Problem` use the helpers on it (`evaluate`, `objectives`,
/// `details`, …), which ask for the capability and fall back to what its absence means
/// (one objective, one part, no metrics, a fixed objective).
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

    /// The objective: `Objective::Single(self)` for a cost, `Objective::Multi(self)`
    /// for several objectives.
    fn objective(&self) -> Objective<'_>;

    /// Known global minimum, where one is known (test functions).
    fn known_optimum(&self) -> Option<f64> {
        None
    }

    /// The best value known where no optimum is proven: a benchmark's best-known value,
    /// found by long runs (the `tmdopt-rw` suite), which a run may beat; the default has
    /// none.
    fn best_known(&self) -> Option<f64> {
        None
    }

    /// Names of the design variables, for messages and reports (`tmd[0].k`); the default
    /// is `x[0]`, `x[1]`, ...
    fn variable_names(&self) -> Vec<String> {
        (0..self.dim()).map(|i| format!("x[{i}]")).collect()
    }

    /// The type of every design variable ([`VariableType`]: continuous, integer or
    /// categorical), in the order of [`Problem::bounds`]; the default is continuous.
    fn variable_types(&self) -> Vec<VariableType> {
        vec![VariableType::Continuous; self.dim()]
    }

    /// Units of the design variables for text output (`N/m`), in the order of
    /// [`Problem::variable_names`]; the default is none (dimensionless).
    fn variable_units(&self) -> Vec<&'static str> {
        vec![""; self.dim()]
    }

    /// Caveats about the set-up itself that the user should see before a run (a coarse
    /// time step), one line each; the default has none.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }

    /// Points the problem suggests for the initial population (for example classical
    /// designs); the default suggests none.
    fn initial_points(&self) -> Vec<Vec<f64>> {
        Vec::new()
    }

    /// Its evaluation in independent parts, if it has more than one.
    fn as_parts(&self) -> Option<&dyn Parts> {
        None
    }

    /// What it reports about a design, if anything.
    fn as_report(&self) -> Option<&dyn Report> {
        None
    }

    /// Its objective's dependence on the iteration, if it changes.
    fn as_varying(&self) -> Option<&dyn Varying> {
        None
    }
}

/// A problem's objective: one cost or several objectives.
#[derive(Clone, Copy)]
pub enum Objective<'a> {
    /// One cost to minimise.
    Single(&'a dyn SingleObjective),
    /// Several objectives and constraints.
    Multi(&'a dyn MultiObjective),
}

/// A problem with one cost.
pub trait SingleObjective: Send + Sync {
    /// Cost of `x` (lower is better). `x` lies within [`Problem::bounds`].
    /// A NaN is treated by the framework as `+inf`; an `Err` stops the run.
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError>;

    /// Costs of many points, written to `out` (same length as `xs`). The default runs
    /// [`SingleObjective::evaluate`] in parallel with rayon; results are independent of
    /// the thread count because each point is evaluated on its own.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        xs.par_iter()
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = self.evaluate(x));
    }

    /// Number of inequality constraints `g(x) <= 0` on the cost; the default has none.
    /// A constrained problem also overrides [`SingleObjective::evaluate_constrained`];
    /// its [`SingleObjective::evaluate`] is then the cost alone, which the framework
    /// never takes as the result without the constraints.
    fn constraints(&self) -> usize {
        0
    }

    /// Names of the constraints for outputs (`max_stroke_mm`), in the order of
    /// [`SingleObjective::evaluate_constrained`]'s values; the default is `g[0]`, `g[1]`,
    /// ...
    fn constraint_names(&self) -> Vec<String> {
        (0..self.constraints()).map(|i| format!("g[{i}]")).collect()
    }

    /// The cost of `x` (the one objective) and its constraint values, feasible when all
    /// are `<= 0` (as many as [`SingleObjective::constraints`]). The default is the cost
    /// with no constraint.
    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        Ok(MultiValue::new(vec![self.evaluate(x)?]))
    }

    /// [`SingleObjective::evaluate_constrained`] of many points, in parallel like
    /// [`SingleObjective::evaluate_batch`].
    fn evaluate_constrained_batch(
        &self,
        xs: &[Vec<f64>],
        out: &mut [Result<MultiValue, EvalError>],
    ) {
        xs.par_iter()
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = self.evaluate_constrained(x));
    }
}

/// A problem with several objectives (and inequality constraints), run by an optimiser
/// that handles them ([`crate::Optimizer::multi_objective`]).
pub trait MultiObjective: Send + Sync {
    /// Number of objectives (at least 2).
    fn objectives(&self) -> usize;

    /// Names of the objectives for outputs (`f1`, `tmd_mass`); the default is `f1`, `f2`,
    /// ...
    fn objective_names(&self) -> Vec<String> {
        (1..=self.objectives()).map(|i| format!("f{i}")).collect()
    }

    /// Number of inequality constraints `g(x) <= 0`; the default has none.
    fn constraints(&self) -> usize {
        0
    }

    /// Every objective and constraint of `x`.
    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError>;

    /// [`MultiObjective::evaluate_multi`] of many points, in parallel like
    /// [`SingleObjective::evaluate_batch`].
    fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        xs.par_iter()
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = self.evaluate_multi(x));
    }

    /// The hypervolume reference point, where it has a conventional one (ZDT: (1.1,
    /// 1.1)); the default has none.
    fn reference_point(&self) -> Option<Vec<f64>> {
        None
    }

    /// About `n` points of the true Pareto front, where it is known (test problems): for
    /// IGD and for checking a reference point; the default knows none.
    fn known_front(&self, n: usize) -> Option<Vec<Vec<f64>>> {
        let _ = n;
        None
    }
}

/// Independent parts of every evaluation, so that one population can be spread over more
/// processes than it has points (MPI): the members of a Monte Carlo sample. Combining the
/// parts of `x`, in part order, gives exactly the problem's cost of `x` (bit for bit: a
/// distributed run equals a run in one process).
pub trait Parts: Send + Sync {
    /// Number of parts (at least 1).
    fn parts(&self) -> usize;

    /// The numbers of design `x` on part `part` (`0 <= part < parts()`) that
    /// [`Parts::combine_parts`] turns into its cost.
    fn evaluate_part(&self, x: &[f64], part: usize) -> Result<Vec<f64>, EvalError>;

    /// [`Parts::evaluate_part`] of every one of `xs` on the same `part`, written to `out`
    /// (same length as `xs`): a problem whose designs share the work of a part (the
    /// robust bridge runs them through the member's crossing together) overrides it, with
    /// results equal to [`Parts::evaluate_part`]'s bit for bit. The default evaluates
    /// each in parallel with rayon.
    fn evaluate_part_batch(
        &self,
        xs: &[Vec<f64>],
        part: usize,
        out: &mut [Result<Vec<f64>, EvalError>],
    ) {
        xs.par_iter()
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = self.evaluate_part(x, part));
    }

    /// The cost of `x` from the numbers of each of its parts, in part order (every part
    /// evaluated without error).
    fn combine_parts(&self, x: &[f64], parts: &[Vec<f64>]) -> Result<f64, EvalError>;
}

/// What a problem reports about a design, for result files.
pub trait Report: Send + Sync {
    /// Named quantities of a design for reports (for example `("daf", 1.4)`); the
    /// default has none.
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let _ = x;
        Vec::new()
    }

    /// Everything the problem reports about a design for a result file, by JSON field
    /// name: the [`Report::metrics`] as numbers by default; a problem adds flags and
    /// per-item lists (per axle, per TMD). A `"warnings"` array of strings is shown to the
    /// user (physically doubtful results: a tyre that lost contact).
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        metrics_as_details(self.metrics(x))
    }
}

/// Metrics as a details map (numbers by name).
fn metrics_as_details(m: Vec<(String, f64)>) -> serde_json::Map<String, serde_json::Value> {
    m.into_iter()
        .map(|(k, v)| (k, serde_json::Value::from(v)))
        .collect()
}

/// An objective that changes with the iteration (a Monte Carlo sample refreshed every
/// iteration). Costs from different iterations are then not comparable, so the executor
/// re-evaluates the best point on the new objective before every iteration and has the
/// optimiser re-score what it keeps ([`crate::Optimizer::rescore`]): designs are only
/// ever compared on the same objective.
pub trait Varying: Send + Sync {
    /// Called by the executor before every iteration (`iteration` = iterations completed
    /// so far), outside any parallel section: the problem updates itself. The objective
    /// may change at `start_iteration(i)` for `i >= 1`; iteration 0 runs on the objective
    /// the optimiser's `init` saw.
    fn start_iteration(&self, iteration: u64) -> Result<(), EvalError>;
}

/// What the capabilities' absence means, for callers holding a `dyn Problem`.
impl dyn Problem + '_ {
    /// The cost of `x`; a multi-objective problem has none ([`EvalError::not_scalar`]).
    pub fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        match self.objective() {
            Objective::Single(p) => p.evaluate(x),
            Objective::Multi(p) => Err(EvalError::not_scalar(&self.name(), p.objectives())),
        }
    }

    /// [`SingleObjective::evaluate_batch`]; every result an error for a multi-objective
    /// problem.
    pub fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        match self.objective() {
            Objective::Single(p) => p.evaluate_batch(xs, out),
            Objective::Multi(_) => out
                .iter_mut()
                .zip(xs)
                .for_each(|(o, x)| *o = self.evaluate(x)),
        }
    }

    /// Number of objectives: 1 for a cost.
    pub fn objectives(&self) -> usize {
        match self.objective() {
            Objective::Single(_) => 1,
            Objective::Multi(p) => p.objectives(),
        }
    }

    /// Names of the objectives: `cost` for one.
    pub fn objective_names(&self) -> Vec<String> {
        match self.objective() {
            Objective::Single(_) => vec!["cost".to_string()],
            Objective::Multi(p) => p.objective_names(),
        }
    }

    /// Number of constraints (of the cost or of the objectives).
    pub fn constraints(&self) -> usize {
        match self.objective() {
            Objective::Single(p) => p.constraints(),
            Objective::Multi(p) => p.constraints(),
        }
    }

    /// Names of a cost's constraints (none for several objectives, whose constraints are
    /// unnamed).
    pub fn constraint_names(&self) -> Vec<String> {
        match self.objective() {
            Objective::Single(p) => p.constraint_names(),
            Objective::Multi(_) => Vec::new(),
        }
    }

    /// Every objective and constraint of `x`: the one cost (and its constraints) for a
    /// single objective.
    pub fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        match self.objective() {
            Objective::Single(p) if p.constraints() > 0 => p.evaluate_constrained(x),
            Objective::Single(p) => Ok(MultiValue::new(vec![p.evaluate(x)?])),
            Objective::Multi(p) => p.evaluate_multi(x),
        }
    }

    /// [`MultiObjective::evaluate_multi`] of many points, in parallel.
    pub fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        match self.objective() {
            Objective::Single(p) if p.constraints() > 0 => p.evaluate_constrained_batch(xs, out),
            // Through the problem's own batch evaluation (a vectorised path, a caller's
            // batch function), not point by point.
            Objective::Single(p) => {
                let mut costs = vec![Ok(0.0); xs.len()];
                p.evaluate_batch(xs, &mut costs);
                for (o, c) in out.iter_mut().zip(costs) {
                    *o = c.map(|f| MultiValue::new(vec![f]));
                }
            }
            Objective::Multi(p) => p.evaluate_multi_batch(xs, out),
        }
    }

    /// The conventional hypervolume reference point, if any.
    pub fn reference_point(&self) -> Option<Vec<f64>> {
        match self.objective() {
            Objective::Single(_) => None,
            Objective::Multi(p) => p.reference_point(),
        }
    }

    /// About `n` points of the true Pareto front, if known.
    pub fn known_front(&self, n: usize) -> Option<Vec<Vec<f64>>> {
        match self.objective() {
            Objective::Single(_) => None,
            Objective::Multi(p) => p.known_front(n),
        }
    }

    /// Named quantities of a design (none without [`Report`]).
    pub fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        self.as_report().map_or_else(Vec::new, |r| r.metrics(x))
    }

    /// Everything reported about a design (nothing without [`Report`]).
    pub fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        self.as_report()
            .map_or_else(serde_json::Map::new, |r| r.details(x))
    }

    /// Number of parts of an evaluation: 1 without [`Parts`].
    pub fn parts(&self) -> usize {
        self.as_parts().map_or(1, |p| p.parts())
    }

    /// [`Parts::evaluate_part`]; without parts, the one part is the cost.
    pub fn evaluate_part(&self, x: &[f64], part: usize) -> Result<Vec<f64>, EvalError> {
        match self.as_parts() {
            Some(p) => p.evaluate_part(x, part),
            None => Ok(vec![self.evaluate(x)?]),
        }
    }

    /// [`Parts::evaluate_part_batch`]; without parts, the costs.
    pub fn evaluate_part_batch(
        &self,
        xs: &[Vec<f64>],
        part: usize,
        out: &mut [Result<Vec<f64>, EvalError>],
    ) {
        match self.as_parts() {
            Some(p) => p.evaluate_part_batch(xs, part, out),
            None => xs
                .par_iter()
                .zip(out.par_iter_mut())
                .for_each(|(x, o)| *o = self.evaluate(x).map(|f| vec![f])),
        }
    }

    /// [`Parts::combine_parts`]; without parts, the one part's cost.
    pub fn combine_parts(&self, x: &[f64], parts: &[Vec<f64>]) -> Result<f64, EvalError> {
        match self.as_parts() {
            Some(p) => p.combine_parts(x, parts),
            None => parts
                .first()
                .and_then(|p| p.first().copied())
                .ok_or_else(|| EvalError::new("combine_parts: no part was evaluated")),
        }
    }

    /// [`Varying::start_iteration`]; nothing to do for a fixed objective.
    pub fn start_iteration(&self, iteration: u64) -> Result<(), EvalError> {
        self.as_varying()
            .map_or(Ok(()), |v| v.start_iteration(iteration))
    }

    /// Whether the objective may change between iterations ([`Varying`]).
    pub fn objective_varies(&self) -> bool {
        self.as_varying().is_some()
    }
}

/// Which end of its bounds a variable sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundSide {
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// A design variable at one of its bounds: the optimum may lie beyond it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtBound {
    /// Its name ([`Problem::variable_names`]).
    pub variable: String,
    /// Which bound.
    pub bound: BoundSide,
    /// Its value.
    pub value: f64,
}

/// The variables of `x` within 1e-9 of the box's width of a bound (a box of zero width
/// reports nothing: there was no choice; nor does a categorical variable, whose first
/// and last choices have nothing beyond them).
pub fn at_bounds(problem: &dyn Problem, x: &[f64]) -> Vec<AtBound> {
    let names = problem.variable_names();
    let types = problem.variable_types();
    let mut out = Vec::new();
    for (i, (b, &v)) in problem.bounds().iter().zip(x).enumerate() {
        let tol = 1e-9 * b.width();
        if tol <= 0.0 || types.get(i) == Some(&VariableType::Categorical) {
            continue;
        }
        let bound = if v <= b.lower + tol {
            BoundSide::Lower
        } else if v >= b.upper - tol {
            BoundSide::Upper
        } else {
            continue;
        };
        out.push(AtBound {
            variable: names.get(i).cloned().unwrap_or_else(|| format!("x[{i}]")),
            bound,
            value: v,
        });
    }
    out
}

/// Checks a problem before a run: non-empty, bounds valid, one type per variable with
/// integer bounds for the discrete ones.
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
    check_types(
        &problem.name(),
        &problem.variable_names(),
        &problem.variable_types(),
        problem.bounds(),
    )
}

type CostFn = dyn Fn(&[f64]) -> Result<f64, EvalError> + Send + Sync;
type ConstraintFn = dyn Fn(&[f64]) -> Vec<f64> + Send + Sync;

/// A problem from a closure; handy in tests, examples and for quick experiments.
pub struct FnProblem {
    name: String,
    bounds: Vec<Bounds>,
    f: Box<CostFn>,
    optimum: Option<f64>,
    types: Option<Vec<VariableType>>,
    constraints: Option<(usize, Box<ConstraintFn>)>,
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
            types: None,
            constraints: None,
        }
    }

    /// Declares `m` inequality constraints `g(x) <= 0` on the cost, their values given by
    /// `g` (a vector of length `m`).
    pub fn with_constraints(
        mut self,
        m: usize,
        g: impl Fn(&[f64]) -> Vec<f64> + Send + Sync + 'static,
    ) -> Self {
        self.constraints = Some((m, Box::new(g)));
        self
    }

    /// Declares the known global minimum.
    pub fn with_optimum(mut self, optimum: f64) -> Self {
        self.optimum = Some(optimum);
        self
    }

    /// Declares the type of every variable (checked against the bounds by the executor).
    pub fn with_types(mut self, types: Vec<VariableType>) -> Self {
        self.types = Some(types);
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
    fn objective(&self) -> Objective<'_> {
        Objective::Single(self)
    }
    fn known_optimum(&self) -> Option<f64> {
        self.optimum
    }
    fn variable_types(&self) -> Vec<VariableType> {
        self.types
            .clone()
            .unwrap_or_else(|| vec![VariableType::Continuous; self.dim()])
    }
}

impl SingleObjective for FnProblem {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        (self.f)(x)
    }
    fn constraints(&self) -> usize {
        self.constraints.as_ref().map_or(0, |c| c.0)
    }
    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let cost = (self.f)(x)?;
        Ok(MultiValue {
            objectives: vec![cost],
            constraints: self
                .constraints
                .as_ref()
                .map_or_else(Vec::new, |c| (c.1)(x)),
        })
    }
}

#[cfg(test)]
mod bound_tests {
    use super::*;

    /// A variable at (or within 1e-9 of the width of) a bound is reported with its side;
    /// interior values and zero-width boxes are not.
    #[test]
    fn variables_at_their_bounds_are_reported() {
        let b = |l, u| Bounds::new(l, u).unwrap();
        let p = FnProblem::new(
            "box",
            vec![b(0.0, 10.0), b(-1.0, 1.0), b(2.0, 2.0), b(0.0, 1.0)],
            |_: &[f64]| Ok(0.0),
        );
        let at = at_bounds(&p, &[0.0, 1.0 - 1e-12, 2.0, 0.5]);
        assert_eq!(
            at,
            vec![
                AtBound {
                    variable: "x[0]".into(),
                    bound: BoundSide::Lower,
                    value: 0.0
                },
                AtBound {
                    variable: "x[1]".into(),
                    bound: BoundSide::Upper,
                    value: 1.0 - 1e-12
                },
            ]
        );
        assert!(at_bounds(&p, &[1e-6, 0.0, 2.0, 1e-6]).is_empty());
    }
}
