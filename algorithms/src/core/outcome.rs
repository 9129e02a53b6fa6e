//! What a run produces: its [`RunResult`], why it ended ([`Termination`]) and the
//! [`Checkpoint`] it can be resumed from.

use serde::{Deserialize, Serialize};

use crate::core::evaluator::{FrontTracePoint, TracePoint};
use crate::core::multi::{Archive, FrontPoint};
use crate::core::optimizer::OptimizerState;
use crate::core::rng::Rng;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Termination {
    /// `budget.max_evaluations` spent.
    MaxEvaluations,
    /// `budget.max_iterations` done.
    MaxIterations,
    /// Best cost at or below `budget.target_cost`.
    TargetReached,
    /// `budget.max_seconds` elapsed.
    MaxSeconds,
    /// The optimiser converged by its own criterion.
    Converged,
    /// An evaluation failed; see [`RunResult::error`].
    ProblemError,
    /// The optimiser failed; see [`RunResult::error`].
    OptimizerError,
    /// Stopped by an interrupt (Ctrl-C); resumable from the last checkpoint.
    Interrupted,
}

impl Termination {
    /// The kebab-case name used in JSON and CSV output.
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::MaxEvaluations => "max-evaluations",
            Termination::MaxIterations => "max-iterations",
            Termination::TargetReached => "target-reached",
            Termination::MaxSeconds => "max-seconds",
            Termination::Converged => "converged",
            Termination::ProblemError => "problem-error",
            Termination::OptimizerError => "optimizer-error",
            Termination::Interrupted => "interrupted",
        }
    }
}

/// Everything a run produced. Serialised (run reports, bench records) with `best_cost`
/// `null` when nothing was evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Best point evaluated (empty if nothing was evaluated).
    pub best_x: Vec<f64>,
    /// Its cost (`+inf` if nothing was evaluated; `null` in JSON).
    #[serde(with = "finite_or_null")]
    pub best_cost: f64,
    /// Evaluations spent, as counted by the [`Evaluator`](crate::Evaluator).
    pub evaluations: u64,
    /// Completed iterations.
    pub iterations: u64,
    /// Wall time of the run (s).
    pub wall_s: f64,
    /// Why the run ended.
    pub termination: Termination,
    /// The error message when `termination` is `problem-error` or `optimizer-error`.
    pub error: Option<String>,
    /// Best cost vs evaluations, one point per improvement.
    pub trace: Vec<TracePoint>,
    /// Cost of the last evaluation (`null` in JSON if nothing was evaluated; read as
    /// `+inf` from records of earlier versions, which lack it).
    #[serde(with = "finite_or_null", default = "infinity")]
    pub last_cost: f64,
    /// A multi-objective run's result: the non-dominated archive of every point it
    /// evaluated (absent for one objective).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub front: Vec<FrontPoint>,
    /// The reference point of [`RunResult::hypervolume`] (absent for one objective or
    /// without a reference point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_point: Option<Vec<f64>>,
    /// The front's hypervolume with [`RunResult::reference_point`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hypervolume: Option<f64>,
    /// The archive after every batch of a multi-objective run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub front_trace: Vec<FrontTracePoint>,
    /// A constrained cost's result: the constraint values `g_i` of `best_x` (absent
    /// without constraints).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub best_constraints: Vec<f64>,
    /// Whether `best_x` is feasible (every `g_i <= 0`; absent without constraints). When
    /// no evaluated point was feasible, `best_x` is the least violating one and
    /// `best_cost` is `null`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feasible: Option<bool>,
    /// The largest violation `max_i max(0, g_i)` at `best_x` (0 when feasible; absent
    /// without constraints).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_violation: Option<f64>,
}

impl RunResult {
    /// Whether the result counts as a solution: feasible, or unconstrained.
    pub fn is_feasible(&self) -> bool {
        self.feasible != Some(false)
    }
}

fn infinity() -> f64 {
    f64::INFINITY
}

/// Everything needed to continue a run exactly where it stopped: taken between two
/// iterations. Floats of the optimiser state are stored bit-exactly by the optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Optimiser name.
    pub optimizer: String,
    /// Seed of the run.
    pub seed: u64,
    /// Completed iterations.
    pub iterations: u64,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Best point so far.
    pub best_x: Vec<f64>,
    /// Its cost (`None`: nothing evaluated yet).
    pub best_cost: Option<f64>,
    /// Convergence trace so far.
    pub trace: Vec<TracePoint>,
    /// Cost of the last evaluation (`None`: nothing evaluated, or a checkpoint of an
    /// earlier version).
    #[serde(default)]
    pub last_cost: Option<f64>,
    /// The run's generator, mid-stream.
    pub rng: Rng,
    /// The optimiser's own state (bit-exact, see [`OptimizerState`]).
    pub state: OptimizerState,
    /// Wall time spent before the checkpoint (s).
    pub elapsed_s: f64,
    /// A multi-objective run's archive so far.
    #[serde(default, skip_serializing_if = "Archive::is_empty")]
    pub front: Archive,
    /// Its trace so far.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub front_trace: Vec<FrontTracePoint>,
    /// The best point's constraint values (a constrained cost).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub best_constraints: Vec<f64>,
}

/// `+inf` (nothing evaluated) as JSON `null` and back; finite values unchanged.
mod finite_or_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        v.is_finite().then_some(*v).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
