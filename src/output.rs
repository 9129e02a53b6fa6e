//! Output files: written atomically (temporary file in the same folder, then rename), so
//! an interrupted run never leaves a half-written result.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use tmdopt_algorithms::{RunResult, TracePoint};

use crate::config::{RawRunConfig, RunConfig};

/// Writes `bytes` to `path` atomically. An error names the path:
/// `cannot write DIR/report.md: Permission denied (os error 13)`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_via_temp(path, bytes)
        .map_err(|e| std::io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display())))
}

fn write_via_temp(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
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

/// The JSON document of one `tmdopt run`. Field names are a public contract: the run's
/// [`RunResult`] (`best_x`, `best_cost`, `evaluations`, `iterations`, `wall_s`,
/// `termination`, `error`, `trace`) with what identifies the run around it.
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
    /// Known optimum of the problem, if any.
    pub known_optimum: Option<f64>,
    /// What the run produced.
    #[serde(flatten)]
    pub result: &'a RunResult,
    /// The config as run (with the effective seed).
    pub config: &'a RawRunConfig,
    /// Design variables of the best point at one of their bounds (the optimum may lie
    /// beyond: widen the bounds).
    pub at_bounds: Vec<tmdopt_algorithms::AtBound>,
    /// The problem's details of the best point ([`tmdopt_algorithms::Problem::details`];
    /// bridge-tmd: `dynamic_max_mm`, `static_max_mm`, `daf`, `code_limit_daf`,
    /// `max_acceleration` (= `max_acceleration_m_s2`), `max_stroke_mm`,
    /// `tmd_max_stroke_mm`, `tmd_frequency_ratio`, `tmd_damping_ratio`,
    /// `min_contact_force_n`, `contact_lost`, `warnings`).
    #[serde(flatten)]
    pub metrics: serde_json::Map<String, serde_json::Value>,
}

impl<'a> RunReport<'a> {
    /// Builds the report of a finished run: the best point's bounds check and details
    /// come from the run's problem.
    pub fn new(cfg: &'a RunConfig, result: &'a RunResult) -> Self {
        let problem = cfg.problem.as_ref();
        let (at_bounds, metrics) = if result.best_x.is_empty() {
            (Vec::new(), Default::default())
        } else {
            (
                tmdopt_algorithms::at_bounds(problem, &result.best_x),
                problem.details(&result.best_x),
            )
        };
        Self {
            tmdopt_version: crate::VERSION,
            optimizer: &cfg.optimizer_name,
            problem: &cfg.problem_name,
            dim: problem.dim(),
            seed: cfg.raw.seed,
            known_optimum: problem.known_optimum(),
            result,
            config: &cfg.raw,
            at_bounds,
            metrics,
        }
    }
}

/// Rows as CSV bytes, with a header from the row type's field names.
pub fn csv_bytes<T: Serialize>(rows: &[T]) -> std::io::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| std::io::Error::other(e.to_string()))
}

/// A Markdown table: a header row, the separator, then the rows.
pub fn markdown_table<S: AsRef<str>>(header: &[&str], rows: &[Vec<S>]) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for r in rows {
        let cells: Vec<&str> = r.iter().map(|c| c.as_ref()).collect();
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    s
}

/// The convergence trace as CSV: `evaluations,best_cost`, one row per improvement.
pub fn trace_csv(trace: &[TracePoint]) -> std::io::Result<Vec<u8>> {
    #[derive(Serialize)]
    struct Row {
        evaluations: u64,
        best_cost: String,
    }
    let rows: Vec<Row> = trace
        .iter()
        .map(|p| Row {
            evaluations: p.evaluations,
            best_cost: format!("{:e}", p.best_cost),
        })
        .collect();
    csv_bytes(&rows)
}
