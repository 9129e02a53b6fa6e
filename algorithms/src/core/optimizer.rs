//! The [`Optimizer`] trait: one iteration per call, driven by the [`crate::Executor`].

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::evaluator::Evaluator;
use crate::core::problem::Bounds;
use crate::core::rng::Rng;

/// What an optimiser works with during a run: the counting evaluator (bounds, costs) and
/// the run's seeded random generator.
pub struct Context<'e, 'p> {
    /// The only way to evaluate the problem.
    pub eval: &'e mut Evaluator<'p>,
    /// The run's generator. Draw from it only outside parallel sections.
    pub rng: &'e mut Rng,
    /// The budget as far as the optimiser may plan with it.
    pub horizon: Horizon,
}

/// Outcome of one iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepStatus {
    /// Keep going.
    Continue,
    /// The method has converged by its own criterion and cannot make progress.
    Converged,
}

/// A seeded, budgeted, observable minimiser.
///
/// The executor calls [`Optimizer::prepare`] and [`Optimizer::init`] once, then [`Optimizer::step`] until a budget
/// limit is hit, the target is reached, or `step` returns [`StepStatus::Converged`] or a
/// [`Stop`]. An optimiser never counts evaluations, never reads the clock and never seeds
/// a generator itself.
pub trait Optimizer: Send {
    /// Registry name, e.g. `"woa"`.
    fn name(&self) -> &str;

    /// Checks the set-up before anything is evaluated: the problem's bounds and the
    /// budget's horizon (a schedule that needs an iteration limit the budget does not
    /// give is an error here). The default accepts everything.
    fn prepare(&mut self, bounds: &[Bounds], horizon: Horizon) -> Result<(), AlgoError> {
        let _ = (bounds, horizon);
        Ok(())
    }

    /// Starts a run: random initial population, first evaluations.
    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop>;

    /// One iteration (a generation, a move of the swarm, a simplex step).
    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop>;

    /// Points the first population should contain (for example classical designs),
    /// clamped into the bounds by the optimiser. Methods without a population may use
    /// the first as their start. The default ignores them.
    fn set_initial_points(&mut self, points: Vec<Vec<f64>>) {
        let _ = points;
    }

    /// The optimiser's state between two iterations, for a checkpoint; `None` if the
    /// optimiser cannot be checkpointed (the default).
    fn save_state(&self) -> Option<serde_json::Value> {
        None
    }

    /// Restores a state from [`Optimizer::save_state`] (after `prepare`, instead of `init`).
    fn load_state(&mut self, state: serde_json::Value) -> Result<(), AlgoError> {
        let _ = state;
        Err(AlgoError::param(
            "checkpoint",
            format!("{} does not support checkpoints", self.name()),
        ))
    }
}
