//! Observers: called by the executor after every iteration (progress bars, logs), and
//! evaluation logs, told of every counted evaluation (COCO's data files).

/// What an observer is told after each iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationInfo {
    /// Completed iterations.
    pub iteration: u64,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Best cost so far.
    pub best_cost: f64,
    /// Seconds since the run started.
    pub elapsed_s: f64,
    /// The run's iteration limit, if one is known (for a progress bar's length).
    pub max_iterations: Option<u64>,
    /// The run's evaluation limit, if any.
    pub max_evaluations: Option<u64>,
    /// A multi-objective run's archive: its size and hypervolume (`None` without a
    /// reference point); `None` for one objective.
    pub front: Option<(usize, Option<f64>)>,
}

/// Watches a run. Observers must not influence it.
pub trait Observer {
    /// After every completed iteration.
    fn observe(&mut self, info: &IterationInfo);
    /// Once at the end.
    fn finish(&mut self, info: &IterationInfo) {
        let _ = info;
    }
}

/// Sees every evaluation of a single-objective run that the [`crate::Evaluator`] counts,
/// in the order it counts them (a batch in index order, so the log does not depend on
/// the thread count), after NaN was mapped to `+inf`. A failed evaluation stops the run
/// and is not logged. Must not influence the run.
pub trait EvaluationLog: Send {
    /// Evaluation number `evaluation` (1-based) gave `cost` at `x`.
    fn evaluated(&mut self, evaluation: u64, x: &[f64], cost: f64);
}
