//! Helpers of the library's tests: a catalogue optimiser run on a problem, as the tests
//! of the structures' problems (limits, placement) do it, and a bridge config's error.

use tmdopt_algorithms::{solver, Budget, Executor, Problem, RunResult};

use crate::bridge::config::BridgeTmdConfig;
use crate::build::{params_from, NoFiles};

/// The error of the `bridge-tmd` `[problem]` `v`, from reading it or building it (empty
/// when it builds).
pub(crate) fn bridge_error(v: serde_json::Value) -> String {
    match params_from::<BridgeTmdConfig>(&v) {
        Err(e) => e.to_string(),
        Ok(c) => c
            .build(&NoFiles)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default(),
    }
}

/// `optimizer` (its defaults) on `p` for `evaluations` evaluations from `seed`.
pub(crate) fn optimise(p: &dyn Problem, optimizer: &str, evaluations: u64, seed: u64) -> RunResult {
    let mut opt = solver::find(optimizer)
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let budget = Budget {
        max_evaluations: Some(evaluations),
        ..Default::default()
    }
    .check()
    .unwrap();
    Executor::new(p, budget, seed).run(opt.as_mut()).unwrap()
}
