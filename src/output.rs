//! Output files: written atomically (temporary file in the same folder, then rename), so
//! an interrupted run never leaves a half-written result.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use tmdopt_algorithms::{RunResult, TracePoint};

use crate::config::RawRunConfig;

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// The JSON document of one `tmdopt run`. Field names are a public contract.
#[derive(Debug, Serialize)]
pub struct RunReport<'a> {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// Optimiser name.
    pub optimizer: &'a str,
    /// Problem name.
    pub problem: &'a str,
    /// Problem dimension.
    pub dim: usize,
    /// Run seed.
    pub seed: u64,
    /// Best point.
    pub best_x: &'a [f64],
    /// Best cost (`null` when nothing was evaluated).
    pub best_cost: Option<f64>,
    /// Known optimum of the problem, if any.
    pub known_optimum: Option<f64>,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Iterations completed.
    pub iterations: u64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Why the run ended (`max-evaluations`, `max-iterations`, `target-reached`,
    /// `max-seconds`, `converged`, `problem-error`, `optimizer-error`).
    pub termination: &'static str,
    /// Error message for `problem-error` / `optimizer-error`.
    pub error: Option<&'a str>,
    /// The config as run (with the effective seed).
    pub config: &'a RawRunConfig,
    /// The problem's named metrics of the best point (bridge-tmd: `dynamic_max_mm`,
    /// `static_max_mm`, `daf`, `code_limit_daf`, `max_acceleration`, `max_stroke_mm`).
    #[serde(flatten)]
    pub metrics: std::collections::BTreeMap<String, f64>,
}

impl<'a> RunReport<'a> {
    /// Builds the report of a finished run.
    pub fn new(
        raw: &'a RawRunConfig,
        problem: &'a str,
        optimizer: &'a str,
        dim: usize,
        known_optimum: Option<f64>,
        r: &'a RunResult,
        metrics: Vec<(String, f64)>,
    ) -> Self {
        Self {
            tmdopt_version: crate::VERSION,
            optimizer,
            problem,
            dim,
            seed: raw.seed,
            best_x: &r.best_x,
            best_cost: r.best_cost.is_finite().then_some(r.best_cost),
            known_optimum,
            evaluations: r.evaluations,
            iterations: r.iterations,
            wall_s: r.wall_s,
            termination: r.termination.as_str(),
            error: r.error.as_deref(),
            config: raw,
            metrics: metrics.into_iter().collect(),
        }
    }
}

/// The convergence trace as CSV: `evaluations,best_cost`, one row per improvement.
pub fn trace_csv(trace: &[TracePoint]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["evaluations", "best_cost"])
        .expect("in-memory write");
    for p in trace {
        w.write_record([p.evaluations.to_string(), format!("{:e}", p.best_cost)])
            .expect("in-memory write");
    }
    w.into_inner().expect("in-memory write")
}
