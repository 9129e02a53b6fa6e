//! Bridge between argmin 0.11 solvers and the framework.
//!
//! argmin solvers are driven one `next_iter` per [`crate::Optimizer::step`]; their cost
//! function is an [`ArgminCost`] that forwards to the run's [`crate::Evaluator`], so
//! evaluations are counted in one place (argmin's own `cost_count` is kept too and agrees;
//! a test checks it).
//!
//! **Bounds**: points proposed outside the box are evaluated at their projection onto
//! the box (clamping); the solver sees that cost for the point it proposed.
//!
//! **Stops**: argmin's Nelder–Mead unwraps cost errors during its initialisation, so the
//! adapter never returns an error to argmin. When the budget runs out or the problem
//! fails, it records the [`Stop`], returns `+inf` for this and every further request, and
//! the stop is raised once argmin returns.

use std::cell::RefCell;

use argmin::core::{CostFunction, Error as ArgminError, Problem as ArgminProblem};
use argmin::solver::simulatedannealing::Anneal;
use rand_distr::{Distribution, StandardNormal};

use crate::core::error::Stop;
use crate::core::evaluator::Evaluator;
use crate::core::optimizer::Context;
use crate::core::problem::Bounds;
use crate::core::rng::Rng;

/// The argmin-facing cost function of a run.
pub struct ArgminCost<'a, 'p> {
    eval: RefCell<&'a mut Evaluator<'p>>,
    rng: RefCell<&'a mut Rng>,
    bounds: Vec<Bounds>,
    stop: RefCell<Option<Stop>>,
    /// Simulated annealing's neighbourhood: (initial temperature, step as a fraction of
    /// each variable's range at the initial temperature).
    anneal: Option<(f64, f64)>,
}

impl<'a, 'p> ArgminCost<'a, 'p> {
    fn clamped(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.bounds)
            .map(|(v, b)| if v.is_nan() { b.lower } else { b.clamp(*v) })
            .collect()
    }

    fn stopped(&self) -> bool {
        self.stop.borrow().is_some()
    }
}

impl CostFunction for ArgminCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, param: &Vec<f64>) -> Result<f64, ArgminError> {
        if self.stopped() {
            return Ok(f64::INFINITY);
        }
        let x = self.clamped(param);
        match self.eval.borrow_mut().evaluate(&x) {
            Ok(c) => Ok(c),
            Err(stop) => {
                *self.stop.borrow_mut() = Some(stop);
                Ok(f64::INFINITY)
            }
        }
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + argmin::core::SyncAlias,
        f64: argmin::core::SendAlias,
        Self: argmin::core::SyncAlias,
    {
        let xs: Vec<Vec<f64>> = params.iter().map(|p| self.clamped(p.borrow())).collect();
        let mut costs = vec![f64::INFINITY; xs.len()];
        if !self.stopped() {
            if let Err(stop) = self.eval.borrow_mut().evaluate_batch_into(&xs, &mut costs) {
                *self.stop.borrow_mut() = Some(stop);
            }
        }
        Ok(costs)
    }
}

impl Anneal for ArgminCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    type Float = f64;

    /// Gaussian move with a standard deviation of `step · range · sqrt(T / T0)` per
    /// variable, reflected back into the box.
    fn anneal(&self, param: &Vec<f64>, temp: f64) -> Result<Vec<f64>, ArgminError> {
        let (t0, step) = self.anneal.unwrap_or((1.0, 0.1));
        let scale = step * (temp / t0).max(0.0).sqrt();
        let mut rng = self.rng.borrow_mut();
        Ok(param
            .iter()
            .zip(&self.bounds)
            .map(|(v, b)| {
                let z: f64 = StandardNormal.sample(&mut **rng);
                let mut x = v + z * scale * b.width();
                if x > b.upper {
                    x = 2.0 * b.upper - x;
                }
                if x < b.lower {
                    x = 2.0 * b.lower - x;
                }
                b.clamp(x)
            })
            .collect())
    }
}

/// Runs `f` with an argmin problem wrapping the run's evaluator; returns `f`'s value and
/// argmin's cost count, or the [`Stop`] raised meanwhile.
pub(crate) fn with_argmin<R>(
    ctx: &mut Context<'_, '_>,
    anneal: Option<(f64, f64)>,
    f: impl FnOnce(&mut ArgminProblem<ArgminCost<'_, '_>>) -> Result<R, ArgminError>,
) -> Result<(R, u64), Stop> {
    let bounds = ctx.eval.bounds().to_vec();
    let cost = ArgminCost {
        eval: RefCell::new(&mut *ctx.eval),
        rng: RefCell::new(&mut *ctx.rng),
        bounds,
        stop: RefCell::new(None),
        anneal,
    };
    let mut problem = ArgminProblem::new(cost);
    let out = f(&mut problem);
    let count = problem.counts.get("cost_count").copied().unwrap_or(0);
    let cost = problem
        .take_problem()
        .expect("argmin problem is still present");
    if let Some(stop) = cost.stop.into_inner() {
        return Err(stop);
    }
    out.map(|r| (r, count))
        .map_err(|e| Stop::Optimizer(e.to_string()))
}
