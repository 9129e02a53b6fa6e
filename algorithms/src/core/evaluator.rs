//! The one place where evaluations are counted.
//!
//! Every cost an optimiser sees comes through an [`Evaluator`]. It enforces the evaluation
//! budget exactly (a population is cut short rather than overspending), maps NaN to
//! `+inf`, keeps the best point ever evaluated and the convergence trace, and turns a
//! problem's error into a [`Stop`]. On a problem with integer or categorical variables it
//! rounds every point to valid values before the problem sees it
//! ([`crate::core::variables`]): what is evaluated, logged and kept is the rounded point.
//! Batches are evaluated in parallel; the bookkeeping is done afterwards in index order,
//! so the outcome does not depend on the thread count.
//!
//! On a cost with constraints ([`crate::SingleObjective::constraints`]) the best point
//! follows Deb's feasibility rules (Deb 2000): a feasible point beats an infeasible one,
//! two feasible points compare by cost, two infeasible ones by total violation
//! `Σ max(0, g_i)`. The best cost is the best *feasible* cost (`+inf` while no point was
//! feasible, when the best point is the least violating one), and the trace records
//! feasible improvements only. A caller that asks for costs alone
//! ([`Evaluator::evaluate_batch_into`]) gets `+inf` for an infeasible point; the
//! constraint-handling optimisers ask for the values ([`Evaluator::evaluate_multi_into`]).

use serde::{Deserialize, Serialize};

use crate::core::error::{EvalError, Stop};
use crate::core::multi::{total_violation, Archive, MultiValue};
use crate::core::observer::EvaluationLog;
use crate::core::problem::{Bounds, Problem};
use crate::core::variables::{has_discrete, repair, VariableType};
use crate::indicators::hypervolume;

/// One point of the convergence trace: the best cost after `evaluations` evaluations.
/// A point is recorded at every improvement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TracePoint {
    /// Evaluations spent when the improvement happened.
    pub evaluations: u64,
    /// Best cost so far.
    pub best_cost: f64,
}

/// One point of a multi-objective run's trace: the archive after a batch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrontTracePoint {
    /// Evaluations spent after the batch.
    pub evaluations: u64,
    /// Points in the non-dominated archive.
    pub front_size: usize,
    /// The archive's hypervolume with the run's reference point (`None` without one, or
    /// while the archive holds no feasible point).
    pub hypervolume: Option<f64>,
}

/// Counting, budget-enforcing wrapper around a [`Problem`].
pub struct Evaluator<'p> {
    problem: &'p dyn Problem,
    max_evaluations: Option<u64>,
    parallel: bool,
    evaluations: u64,
    best_x: Vec<f64>,
    best_cost: f64,
    last_cost: f64,
    trace: Vec<TracePoint>,
    results: Vec<Result<f64, EvalError>>,
    archive: Archive,
    reference: Option<Vec<f64>>,
    front_trace: Vec<FrontTracePoint>,
    multi_results: Vec<Result<MultiValue, EvalError>>,
    log: Option<&'p mut dyn EvaluationLog>,
    types: Vec<VariableType>,
    /// Whether any variable is discrete: points are then rounded into `repaired`.
    discrete: bool,
    repaired: Vec<Vec<f64>>,
    /// Number of constraints of a single-objective problem (0: unconstrained).
    constraints: usize,
    /// The best point's constraint values (a constrained cost).
    best_g: Vec<f64>,
    /// Its total violation (`+inf` before the first evaluation, 0 once one was feasible).
    best_violation: f64,
}

impl<'p> Evaluator<'p> {
    /// Wraps `problem`; `max_evaluations = None` means no limit. With `parallel`, batches go
    /// through [`crate::SingleObjective::evaluate_batch`] (rayon); otherwise points are evaluated in turn.
    pub fn new(problem: &'p dyn Problem, max_evaluations: Option<u64>, parallel: bool) -> Self {
        let types = problem.variable_types();
        let constraints = if problem.objectives() == 1 {
            problem.constraints()
        } else {
            0
        };
        Self {
            problem,
            max_evaluations,
            parallel,
            evaluations: 0,
            best_x: Vec::new(),
            best_cost: f64::INFINITY,
            last_cost: f64::INFINITY,
            trace: Vec::new(),
            results: Vec::new(),
            archive: Archive::default(),
            reference: None,
            front_trace: Vec::new(),
            multi_results: Vec::new(),
            log: None,
            discrete: has_discrete(&types),
            types,
            repaired: Vec::new(),
            constraints,
            best_g: Vec::new(),
            best_violation: f64::INFINITY,
        }
    }

    /// Number of constraints on a single objective (0: none; a multi-objective problem's
    /// constraints are in its [`MultiValue`]s).
    pub fn constraints(&self) -> usize {
        self.constraints
    }

    /// The best point's constraint values (empty without constraints or before the first
    /// evaluation).
    pub fn best_constraints(&self) -> &[f64] {
        &self.best_g
    }

    /// Whether the best point is feasible (every constraint `<= 0`; `false` before the
    /// first evaluation).
    pub fn best_feasible(&self) -> bool {
        if self.constraints == 0 {
            !self.best_x.is_empty()
        } else {
            self.best_violation == 0.0
        }
    }

    /// The type of every variable (the problem's [`Problem::variable_types`]).
    pub fn variable_types(&self) -> &[VariableType] {
        &self.types
    }

    /// Tells `log` of every evaluation from now on.
    pub fn with_log(mut self, log: Option<&'p mut dyn EvaluationLog>) -> Self {
        self.log = log;
        self
    }

    /// The hypervolume reference point of a multi-objective run: the front trace then
    /// records the archive's hypervolume after every batch. Checked by the executor.
    pub fn with_reference(mut self, reference: Option<Vec<f64>>) -> Self {
        self.reference = reference;
        self
    }

    /// The non-dominated archive of every multi-objective evaluation so far.
    pub fn archive(&self) -> &Archive {
        &self.archive
    }

    /// The archive after every multi-objective batch.
    pub fn front_trace(&self) -> &[FrontTracePoint] {
        &self.front_trace
    }

    /// Restores the archive and its trace saved in a checkpoint.
    pub fn restore_front(&mut self, archive: Archive, front_trace: Vec<FrontTracePoint>) {
        self.archive = archive;
        self.front_trace = front_trace;
    }

    /// Objectives and constraints of a population, in order ([`crate::MultiObjective::evaluate_multi`]),
    /// written to `out` (same length as `xs`): counted, cut short by the budget and
    /// stopped by a failing point exactly like [`Evaluator::evaluate_batch_into`]. NaN
    /// objectives become `+inf`; points not evaluated get `+inf` objectives. Every
    /// evaluated point is offered to the archive, in index order.
    pub fn evaluate_multi_into(
        &mut self,
        xs: &[Vec<f64>],
        out: &mut [MultiValue],
    ) -> Result<(), Stop> {
        assert_eq!(xs.len(), out.len(), "one value slot per point");
        let n = self.allowed(xs.len())?;
        let mut repaired = std::mem::take(&mut self.repaired);
        let xs = self.valid(xs, &mut repaired);
        let mut results = std::mem::take(&mut self.multi_results);
        results.clear();
        results.resize(n, Ok(MultiValue::default()));
        if self.parallel && n > 1 {
            self.problem.evaluate_multi_batch(&xs[..n], &mut results);
        } else {
            for (x, r) in xs[..n].iter().zip(results.iter_mut()) {
                *r = self.problem.evaluate_multi(x);
            }
        }
        let m = self.problem.objectives();
        for o in out.iter_mut() {
            *o = MultiValue::new(vec![f64::INFINITY; m]);
        }
        let mut outcome = Ok(());
        for (i, r) in results.drain(..).enumerate() {
            self.evaluations += 1;
            match r {
                Ok(v) => {
                    let v = v.sanitised();
                    if m == 1 {
                        // One objective: the best point and trace by the feasibility
                        // rules.
                        self.note_constrained(&xs[i], v.objectives[0], &v.constraints);
                    } else {
                        self.archive.insert(&xs[i], &v);
                    }
                    out[i] = v;
                }
                Err(error) => {
                    outcome = Err(Stop::Problem {
                        evaluation: self.evaluations,
                        error,
                    });
                    break;
                }
            }
        }
        self.multi_results = results;
        let len = xs.len();
        self.repaired = repaired;
        if m > 1 {
            self.record_front();
        }
        outcome?;
        if n < len {
            return Err(Stop::Budget);
        }
        Ok(())
    }

    fn record_front(&mut self) {
        let hypervolume = match &self.reference {
            Some(r) if self.archive.feasible() => {
                let f: Vec<Vec<f64>> = self
                    .archive
                    .points()
                    .iter()
                    .map(|p| p.objectives.clone())
                    .collect();
                hypervolume(&f, r).ok()
            }
            _ => None,
        };
        self.front_trace.push(FrontTracePoint {
            evaluations: self.evaluations,
            front_size: self.archive.len(),
            hypervolume,
        });
    }

    /// Bounds of the problem.
    pub fn bounds(&self) -> &[Bounds] {
        self.problem.bounds()
    }

    /// Dimension of the problem.
    pub fn dim(&self) -> usize {
        self.problem.dim()
    }

    /// Evaluations spent so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Evaluations still allowed (`u64::MAX` without a limit).
    pub fn remaining(&self) -> u64 {
        self.max_evaluations
            .map_or(u64::MAX, |m| m.saturating_sub(self.evaluations))
    }

    /// Best cost ever evaluated (`+inf` before the first evaluation).
    pub fn best_cost(&self) -> f64 {
        self.best_cost
    }

    /// Best point ever evaluated (empty before the first evaluation).
    pub fn best_x(&self) -> &[f64] {
        &self.best_x
    }

    /// Convergence trace: one point per improvement.
    pub fn trace(&self) -> &[TracePoint] {
        &self.trace
    }

    /// Cost of the last evaluation (`+inf` before the first; a failed evaluation leaves
    /// it unchanged). IOHprofiler logs end each run with it.
    pub fn last_cost(&self) -> f64 {
        self.last_cost
    }

    /// Restores the counters, best point, trace and last cost saved in a checkpoint.
    pub fn restore(
        &mut self,
        evaluations: u64,
        best_x: Vec<f64>,
        best_cost: f64,
        trace: Vec<TracePoint>,
        last_cost: f64,
    ) {
        self.evaluations = evaluations;
        self.best_x = best_x;
        self.best_cost = best_cost;
        self.trace = trace;
        self.last_cost = last_cost;
    }

    /// Restores the best point's constraint values saved in a checkpoint (after
    /// [`Evaluator::restore`]).
    pub fn restore_constraints(&mut self, best_g: Vec<f64>) {
        self.best_violation = if self.best_x.is_empty() {
            f64::INFINITY
        } else {
            total_violation(&best_g)
        };
        self.best_g = best_g;
    }

    /// How many of a batch of `len` points the budget allows; `Err(Stop::Budget)` when
    /// it allows none of a non-empty batch.
    fn allowed(&self, len: usize) -> Result<usize, Stop> {
        let n = len.min(usize::try_from(self.remaining()).unwrap_or(usize::MAX));
        if n == 0 && len > 0 {
            return Err(Stop::Budget);
        }
        Ok(n)
    }

    /// The points as the problem sees them: `xs` itself when every variable is
    /// continuous, else `buf` (a buffer kept between batches) filled with copies whose
    /// discrete coordinates are rounded.
    fn valid<'a>(&self, xs: &'a [Vec<f64>], buf: &'a mut Vec<Vec<f64>>) -> &'a [Vec<f64>] {
        if !self.discrete {
            return xs;
        }
        buf.resize_with(xs.len(), Vec::new);
        let bounds = self.problem.bounds();
        for (r, x) in buf.iter_mut().zip(xs) {
            r.clone_from(x);
            repair(r, &self.types, bounds);
        }
        &buf[..xs.len()]
    }

    /// Cost of one point.
    pub fn evaluate(&mut self, x: &[f64]) -> Result<f64, Stop> {
        if self.remaining() == 0 {
            return Err(Stop::Budget);
        }
        let x = if self.discrete {
            let mut x = x.to_vec();
            repair(&mut x, &self.types, self.problem.bounds());
            std::borrow::Cow::Owned(x)
        } else {
            std::borrow::Cow::Borrowed(x)
        };
        if self.constraints > 0 {
            let r = self.problem.evaluate_multi(&x);
            return self.record_constrained(&x, r);
        }
        let r = self.problem.evaluate(&x);
        self.record(&x, r)
    }

    /// Costs of a population, in order. If the budget allows only the first `n < len`
    /// points, those are evaluated and recorded and `Err(Stop::Budget)` is returned.
    pub fn evaluate_batch(&mut self, xs: &[Vec<f64>]) -> Result<Vec<f64>, Stop> {
        let mut costs = vec![0.0; xs.len()];
        self.evaluate_batch_into(xs, &mut costs)?;
        Ok(costs)
    }

    /// As [`Evaluator::evaluate_batch`], writing into `costs` (same length as `xs`).
    pub fn evaluate_batch_into(&mut self, xs: &[Vec<f64>], costs: &mut [f64]) -> Result<(), Stop> {
        assert_eq!(xs.len(), costs.len(), "one cost slot per point");
        if self.constraints > 0 {
            // Costs alone: an infeasible point's is +inf (the caller cannot tell).
            let mut values = vec![MultiValue::default(); xs.len()];
            let outcome = self.evaluate_multi_into(xs, &mut values);
            for (c, v) in costs.iter_mut().zip(&values) {
                *c = if v.constraints.len() == self.constraints && v.violation() == 0.0 {
                    v.objectives[0]
                } else {
                    f64::INFINITY
                };
            }
            return outcome;
        }
        let n = self.allowed(xs.len())?;
        let mut repaired = std::mem::take(&mut self.repaired);
        let xs = self.valid(xs, &mut repaired);
        let mut results = std::mem::take(&mut self.results);
        results.clear();
        results.resize(n, Ok(f64::INFINITY));
        if self.parallel && n > 1 {
            self.problem.evaluate_batch(&xs[..n], &mut results);
        } else {
            for (x, r) in xs[..n].iter().zip(results.iter_mut()) {
                *r = self.problem.evaluate(x);
            }
        }
        let mut outcome = Ok(());
        for (i, r) in results.drain(..).enumerate() {
            match self.record(&xs[i], r) {
                Ok(c) => costs[i] = c,
                Err(stop) => {
                    outcome = Err(stop);
                    break;
                }
            }
        }
        self.results = results;
        let len = xs.len();
        self.repaired = repaired;
        outcome?;
        for c in &mut costs[n..] {
            *c = f64::INFINITY;
        }
        if n < len {
            return Err(Stop::Budget);
        }
        Ok(())
    }

    /// Re-evaluates the best point after the objective changed and makes its new cost the
    /// best (even if it is worse: a cost from another objective is not comparable), with a
    /// trace point. Counted like any evaluation; nothing to do before the first one.
    pub fn rescore_best(&mut self) -> Result<(), Stop> {
        if self.best_x.is_empty() {
            return Ok(());
        }
        if self.remaining() == 0 {
            return Err(Stop::Budget);
        }
        let x = std::mem::take(&mut self.best_x);
        self.best_cost = f64::INFINITY;
        let outcome = if self.constraints > 0 {
            self.best_violation = f64::INFINITY;
            let r = self.problem.evaluate_multi(&x);
            self.record_constrained(&x, r)
        } else {
            let r = self.problem.evaluate(&x);
            self.record(&x, r)
        };
        if self.best_x.is_empty() {
            // The point failed: keep it as the best so far, with an infinite cost.
            self.best_x = x;
        }
        outcome.map(|_| ())
    }

    fn record(&mut self, x: &[f64], r: Result<f64, EvalError>) -> Result<f64, Stop> {
        self.evaluations += 1;
        let cost = match r {
            Ok(c) if c.is_nan() => f64::INFINITY,
            Ok(c) => c,
            Err(error) => {
                return Err(Stop::Problem {
                    evaluation: self.evaluations,
                    error,
                })
            }
        };
        self.note(x, cost);
        Ok(cost)
    }

    fn record_constrained(
        &mut self,
        x: &[f64],
        r: Result<MultiValue, EvalError>,
    ) -> Result<f64, Stop> {
        self.evaluations += 1;
        match r {
            Ok(v) => {
                let v = v.sanitised();
                let cost = v.objectives.first().copied().unwrap_or(f64::INFINITY);
                self.note_constrained(x, cost, &v.constraints);
                Ok(if v.violation() == 0.0 {
                    cost
                } else {
                    f64::INFINITY
                })
            }
            Err(error) => Err(Stop::Problem {
                evaluation: self.evaluations,
                error,
            }),
        }
    }

    /// The bookkeeping of one counted cost and its constraint values, by the
    /// feasibility rules: the log and the last cost see `+inf` for an infeasible point
    /// (its cost is not a result); the best point is the best feasible one, else the
    /// least violating one.
    fn note_constrained(&mut self, x: &[f64], cost: f64, g: &[f64]) {
        let violation = total_violation(g);
        let feasible = violation == 0.0;
        self.last_cost = if feasible { cost } else { f64::INFINITY };
        if let Some(log) = self.log.as_mut() {
            log.evaluated(self.evaluations, x, self.last_cost);
        }
        let better = if feasible {
            self.best_violation > 0.0 || cost < self.best_cost
        } else {
            violation < self.best_violation
        };
        if !better {
            return;
        }
        if feasible && cost < self.best_cost {
            self.trace.push(TracePoint {
                evaluations: self.evaluations,
                best_cost: cost,
            });
        }
        self.best_cost = self.last_cost;
        self.best_violation = violation;
        self.best_x.clear();
        self.best_x.extend_from_slice(x);
        self.best_g.clear();
        self.best_g.extend_from_slice(g);
    }

    /// The bookkeeping of one counted cost: last cost, best point, trace.
    fn note(&mut self, x: &[f64], cost: f64) {
        self.last_cost = cost;
        if let Some(log) = self.log.as_mut() {
            log.evaluated(self.evaluations, x, cost);
        }
        if cost < self.best_cost {
            self.best_cost = cost;
            self.best_x.clear();
            self.best_x.extend_from_slice(x);
            self.trace.push(TracePoint {
                evaluations: self.evaluations,
                best_cost: cost,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::problem::FnProblem;

    fn line() -> FnProblem {
        FnProblem::new(
            "line",
            vec![Bounds::new(-1.0, 1.0).unwrap()],
            |x: &[f64]| {
                if x[0] > 0.9 {
                    Err(EvalError::new("diverged"))
                } else if x[0] < -0.9 {
                    Ok(f64::NAN)
                } else {
                    Ok(x[0])
                }
            },
        )
    }

    #[test]
    fn budget_cuts_a_batch_short_and_counts_exactly() {
        let p = line();
        let mut ev = Evaluator::new(&p, Some(3), true);
        let xs: Vec<Vec<f64>> = (0..5).map(|i| vec![0.1 * i as f64]).collect();
        let mut costs = vec![0.0; 5];
        assert_eq!(ev.evaluate_batch_into(&xs, &mut costs), Err(Stop::Budget));
        assert_eq!(ev.evaluations(), 3);
        assert_eq!(&costs[..3], &[0.0, 0.1, 0.2]);
        assert!(costs[3].is_infinite());
        assert_eq!(ev.evaluate(&[0.0]), Err(Stop::Budget));
    }

    /// The last cost is the last evaluation's, not the best (IOHprofiler's final row).
    #[test]
    fn last_cost_is_the_last_evaluation() {
        let p = line();
        let mut ev = Evaluator::new(&p, None, false);
        assert_eq!(ev.last_cost(), f64::INFINITY);
        ev.evaluate_batch(&[vec![0.5], vec![-0.5], vec![0.25]])
            .unwrap();
        assert_eq!((ev.best_cost(), ev.last_cost()), (-0.5, 0.25));
        ev.evaluate(&[-0.95]).unwrap();
        assert_eq!(ev.last_cost(), f64::INFINITY);
    }

    #[test]
    fn nan_counts_as_infinity_and_errors_stop() {
        let p = line();
        let mut ev = Evaluator::new(&p, None, false);
        assert_eq!(ev.evaluate(&[-0.95]), Ok(f64::INFINITY));
        assert_eq!(ev.evaluate(&[0.5]), Ok(0.5));
        let err = ev.evaluate_batch(&[vec![0.2], vec![0.95], vec![0.0]]);
        assert!(matches!(err, Err(Stop::Problem { evaluation: 4, .. })));
        // The failing point stops the batch: the point after it was never recorded.
        assert_eq!(ev.best_cost(), 0.2);
        assert_eq!(ev.best_x(), &[0.2]);
        assert_eq!(ev.trace().len(), 2);
    }
}
