//! The [`Optimizer`] trait: one iteration per call, driven by the [`crate::Executor`].

use base64::Engine as _;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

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

/// The evaluations an iteration costs, as [`Optimizer::evaluations_per_iteration`]
/// answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IterationCost {
    /// Evaluations of the first population.
    pub evaluations: u64,
    /// The parameter of the optimiser's table that sets them (`population`,
    /// `population_factor`), for the error message.
    pub field: &'static str,
}

impl IterationCost {
    /// `evaluations` set by `field`.
    pub fn new(evaluations: usize, field: &'static str) -> Option<Self> {
        Some(Self {
            evaluations: evaluations as u64,
            field,
        })
    }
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

    /// What one iteration costs on a problem of `dim` variables (`None`: not known yet),
    /// for the budget check before a run: the evaluations of the first population and
    /// the parameter that sets them. `None` when the cost is not fixed by the parameters
    /// alone (Nelder–Mead's steps, SA's single moves, CMA-ES's default λ, which counts the
    /// variables of nonzero range) or needs `dim` and `dim` is `None`. The default is
    /// `None`.
    fn evaluations_per_iteration(&self, dim: Option<usize>) -> Option<IterationCost> {
        let _ = dim;
        None
    }

    /// Points the first population should contain (for example classical designs),
    /// clamped into the bounds by the optimiser. Methods without a population may use
    /// the first as their start. The default ignores them.
    fn set_initial_points(&mut self, points: Vec<Vec<f64>>) {
        let _ = points;
    }

    /// Whether the optimiser handles problems with several objectives
    /// ([`crate::MultiObjective::objectives`] > 1) through
    /// [`crate::Evaluator::evaluate_multi_into`]. The default is `false`: the executor
    /// then refuses a multi-objective problem before the run starts.
    fn multi_objective(&self) -> bool {
        false
    }

    /// Whether the optimiser can search integer and categorical variables
    /// ([`crate::VariableType`]): through the evaluator's rounding, or in its own way
    /// (CMA-ES with margin). The default is `false`: the executor then refuses a problem
    /// with such variables before the run starts (a simplex or an annealing schedule on
    /// a rounded landscape stalls on its plateaus without saying so).
    fn integer_variables(&self) -> bool {
        false
    }

    /// Whether the optimiser handles the constraints of a single cost
    /// ([`crate::SingleObjective::constraints`]): by the feasibility rules, an
    /// ε-constraint or an augmented Lagrangian. The default is `false`: the executor then
    /// refuses a constrained cost before the run starts (the evaluator's `+inf` for an
    /// infeasible point is a plateau a local method cannot leave).
    fn constraints(&self) -> bool {
        false
    }

    /// Whether [`Optimizer::rescore`] is implemented, so that the optimiser can run on a
    /// problem whose objective changes between iterations. The default is `false`: the
    /// executor then refuses such a problem before the run starts.
    fn can_rescore(&self) -> bool {
        false
    }

    /// Re-evaluates every cost the optimiser keeps from earlier iterations (a leader's
    /// score, a population's fitness) on the current objective, after the problem changed
    /// it ([`crate::Varying`]). Called by the executor before
    /// [`Optimizer::step`], through the counting evaluator.
    fn rescore(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let _ = ctx;
        Err(Stop::Optimizer(format!(
            "{} cannot re-score its memory when the objective changes",
            self.name()
        )))
    }

    /// The optimiser's state between two iterations, for a checkpoint (see
    /// [`OptimizerState::encode`]). The default refuses: an optimiser that cannot be
    /// checkpointed says so in its catalogue entry.
    fn save_state(&self) -> Result<OptimizerState, AlgoError> {
        Err(no_checkpoints(self.name()))
    }

    /// Restores a state from [`Optimizer::save_state`] (after `prepare`, instead of `init`).
    fn load_state(&mut self, state: &OptimizerState) -> Result<(), AlgoError> {
        let _ = state;
        Err(no_checkpoints(self.name()))
    }
}

fn no_checkpoints(name: &str) -> AlgoError {
    AlgoError::param("checkpoint", format!("{name} does not support checkpoints"))
}

/// An optimiser's state, encoded bit-exactly for a checkpoint.
///
/// The state type derives `Serialize`/`Deserialize` (argmin's solvers do so through its
/// `serde1` feature) and is encoded as MessagePack, which stores every `f64` as its 8
/// IEEE bytes: infinities, NaN payloads and the last bit survive, which JSON numbers do
/// not (`+inf` has no JSON form). In a checkpoint file the bytes appear as one base64
/// string.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct OptimizerState(Vec<u8>);

impl OptimizerState {
    /// Encodes a state.
    ///
    /// ```
    /// use tmdopt_algorithms::OptimizerState;
    /// let s = OptimizerState::encode(&vec![f64::INFINITY, -0.0, 0.1 + 0.2]).unwrap();
    /// let back: Vec<f64> = s.decode("example").unwrap();
    /// assert_eq!(back[0], f64::INFINITY);
    /// assert_eq!(back[1].to_bits(), (-0.0f64).to_bits());
    /// assert_eq!(back[2].to_bits(), (0.1f64 + 0.2).to_bits());
    /// ```
    pub fn encode<T: Serialize>(state: &T) -> Result<Self, AlgoError> {
        rmp_serde::to_vec_named(state)
            .map(Self)
            .map_err(|e| AlgoError::param("checkpoint", format!("cannot encode the state: {e}")))
    }

    /// Decodes a state written by [`OptimizerState::encode`]; `optimizer` names the
    /// expected writer in the error.
    pub fn decode<T: DeserializeOwned>(&self, optimizer: &str) -> Result<T, AlgoError> {
        rmp_serde::from_slice(&self.0)
            .map_err(|e| AlgoError::param("checkpoint", format!("not a {optimizer} state: {e}")))
    }
}

impl From<OptimizerState> for String {
    fn from(s: OptimizerState) -> String {
        base64::engine::general_purpose::STANDARD.encode(&s.0)
    }
}

impl TryFrom<String> for OptimizerState {
    type Error = base64::DecodeError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        base64::engine::general_purpose::STANDARD
            .decode(s.as_bytes())
            .map(Self)
    }
}
