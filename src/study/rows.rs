//! What the paper study computes, shared by its run (`paper`), its report (`report`)
//! and its figures (`figures`): the budgets, the two speeds and one row per design.

use tmdopt_algorithms::RunResult;
use tmdopt_problems::bridge::model::system::{Response, Tmd};
use tmdopt_problems::bridge::objective::{Performance, Tuning};

use super::recommend::OutOfSample;

/// Budgets of a study.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub(crate) struct Budgets {
    pub(crate) population: usize,
    pub(crate) iterations: u64,
    pub(crate) validation_profiles: u64,
}

/// 90 km/h and 50 km/h (m/s).
pub(crate) const FAST: f64 = 25.0;
pub(crate) const SLOW: f64 = 50.0 / 3.6;

/// One design evaluated on the optimisation profile.
pub(crate) struct Row {
    /// Identifier: `s1-woa-90kmh`, `s1-den-hartog-90kmh`.
    pub(crate) id: String,
    pub(crate) case: String,
    pub(crate) optimizer: String,
    pub(crate) speed: f64,
    pub(crate) masses: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) perf: Performance,
    pub(crate) run: Option<RunResult>,
    pub(crate) response: Response,
    /// The TMDs of the design and their tuning.
    pub(crate) tmds: Vec<Tmd>,
    pub(crate) tuning: Vec<Tuning>,
    /// Variables at a bound of the search box (`tmd[0].c = 0 (lower)`).
    pub(crate) at_bounds: Vec<String>,
    /// On the fresh validation roads (90 km/h designs).
    pub(crate) oos: Option<OutOfSample>,
}
