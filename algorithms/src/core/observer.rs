//! Observers: called by the executor after every iteration (progress bars, logs).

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
