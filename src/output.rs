//! Output files: written atomically (temporary file in the same folder, then rename), so
//! an interrupted run never leaves a half-written result; output folders checked before
//! any work ([`check_writable_dir`]); every I/O error names its path.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use tmdopt_algorithms::{RunResult, TracePoint};

use crate::config::{RawRunConfig, RunConfig};
use crate::error::{io_message, InputError};

/// An I/O error whose message is `what PATH: reason` (`cannot read runs.jsonl: ...`),
/// keeping its kind.
pub fn path_error(what: &str, path: &Path, e: &std::io::Error) -> std::io::Error {
    std::io::Error::new(
        e.kind(),
        format!("{what} {}: {}", path.display(), io_message(e)),
    )
}

/// Writes `bytes` to `path` atomically. An error names the path:
/// `cannot write DIR/report.md: read-only file system`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_via_temp(path, bytes).map_err(|e| path_error("cannot write", path, &e))
}

fn write_via_temp(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = parent_of(path);
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// The folder a file is written into (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Checks, before any work, that outputs can be written into `dir`: creates the folder
/// (and its parents) and writes and removes a probe file. `flag` (`--out`) names the
/// option in the error, which also names the path and the reason, so that an unwritable
/// place fails at once instead of after the computation.
pub fn check_writable_dir(flag: &str, dir: &Path) -> Result<(), InputError> {
    if dir.is_file() {
        return Err(InputError::new(format!(
            "{flag}: {} is a file, not a folder; give a folder (it is created if missing)",
            dir.display()
        )));
    }
    if let Err(e) = std::fs::create_dir_all(dir) {
        // "not a directory" says little: name the file that stands in the way.
        let blocker = dir.ancestors().skip(1).find(|a| a.is_file());
        return Err(InputError::new(match blocker {
            Some(f) => format!(
                "{flag}: cannot create folder {}: {} is a file",
                dir.display(),
                f.display()
            ),
            None => format!(
                "{flag}: cannot create folder {}: {}",
                dir.display(),
                io_message(&e)
            ),
        }));
    }
    let probe = dir.join(format!(".tmdopt-probe-{}", std::process::id()));
    let written = std::fs::File::create(&probe).and_then(|mut f| f.write_all(b"probe"));
    let _ = std::fs::remove_file(&probe);
    written.map_err(|e| {
        InputError::new(format!(
            "{flag}: cannot write into {}: {}",
            dir.display(),
            io_message(&e)
        ))
    })
}

/// Refuses, before any work, an output folder `dir` whose `index` file (`result.json`,
/// `assess.json`, `results.json`) holds the results of another command, config or seed:
/// every `(key, value)` of `identity` must be in it as it is now, else the folder is
/// refused unless `force` (`--force`), naming the folder, the file and the difference.
/// A folder without `index` is free; the same command on the same config overwrites its
/// own (deterministic) results.
pub fn claim_out_dir(
    dir: &Path,
    index: &str,
    identity: &[(&str, serde_json::Value)],
    force: bool,
) -> Result<(), InputError> {
    let path = dir.join(index);
    if force {
        return Ok(());
    }
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(InputError::new(format!(
                "--out: cannot read {}: {}",
                path.display(),
                io_message(&e)
            )))
        }
    };
    let old: Option<serde_json::Value> = serde_json::from_str(&text).ok();
    let why = match &old {
        None => Some(format!("{} is not a tmdopt result", path.display())),
        Some(old) => identity
            .iter()
            .find(|(k, v)| old.get(k) != Some(v))
            .map(|(k, _)| format!("{} records a different {k}", path.display())),
    };
    match why {
        None => Ok(()),
        Some(why) => Err(InputError::new(format!(
            "--out: {} already holds other results ({why}); use --force to overwrite them, or a new --out",
            dir.display()
        ))),
    }
}

/// Checks, before any work, that the file `path` can be written (`--checkpoint FILE`):
/// it is not a folder, and its folder passes [`check_writable_dir`].
pub fn check_writable_file(flag: &str, path: &Path) -> Result<(), InputError> {
    if path.is_dir() {
        return Err(InputError::new(format!(
            "{flag}: {} is a folder, not a file",
            path.display()
        )));
    }
    let dir = parent_of(path);
    if dir.is_file() {
        return Err(InputError::new(format!(
            "{flag}: cannot write {}: {} is a file",
            path.display(),
            dir.display()
        )));
    }
    check_writable_dir(flag, dir)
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
    /// Names of the design variables, in the order of `best_x`.
    pub variable_names: Vec<String>,
    /// Their types: `continuous`, `integer` or `categorical` (the index of a choice);
    /// `best_x` writes the values of the last two as JSON integers.
    pub variable_types: Vec<tmdopt_algorithms::VariableType>,
    /// Run seed.
    pub seed: u64,
    /// Known optimum of the problem, if any.
    pub known_optimum: Option<f64>,
    /// The best-known value of a benchmark problem without a proven optimum (the
    /// tmdopt-rw suite); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_known: Option<f64>,
    /// What the run produced.
    #[serde(flatten)]
    pub result: &'a RunResult,
    /// The config as run (with the effective seed).
    pub config: &'a RawRunConfig,
    /// Design variables of the best point at one of their bounds (the optimum may lie
    /// beyond: widen the bounds).
    pub at_bounds: Vec<tmdopt_algorithms::AtBound>,
    /// The problem's details of the best point ([`tmdopt_algorithms::Report::details`];
    /// bridge-tmd: `dynamic_max_mm`, `static_max_mm`, `daf`, `code_limit_daf`,
    /// `max_acceleration` (= `max_acceleration_m_s2`), `max_stroke_mm`,
    /// `tmd_max_stroke_mm`, `tmd_frequency_ratio`, `tmd_damping_ratio`,
    /// `min_contact_force_n`, `contact_lost`, `warnings`).
    #[serde(flatten)]
    pub metrics: serde_json::Map<String, serde_json::Value>,
    /// The objectives of a multi-objective run, in the order of every `objectives` list
    /// of its `front` (absent for one objective).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective_names: Option<Vec<String>>,
    /// Names of a constrained cost's constraints, in the order of `best_constraints`
    /// (absent without constraints).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constraint_names: Option<Vec<String>>,
    /// Where `reference_point` came from: `config`, `problem` or `front` (absent for one
    /// objective).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_point_source: Option<&'static str>,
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
            variable_names: problem.variable_names(),
            variable_types: problem.variable_types(),
            seed: cfg.raw.seed,
            known_optimum: problem.known_optimum(),
            best_known: problem.best_known(),
            result,
            config: &cfg.raw,
            at_bounds,
            metrics,
            objective_names: (problem.objectives() > 1).then(|| problem.objective_names()),
            constraint_names: (problem.objectives() == 1 && problem.constraints() > 0)
                .then(|| problem.constraint_names()),
            reference_point_source: (problem.objectives() > 1).then(|| reference_source(cfg)),
        }
    }
}

impl RunReport<'_> {
    /// The report as pretty JSON, with the integer and categorical values of `best_x`
    /// written as JSON integers (`3`, not `3.0`).
    pub fn to_json(&self) -> serde_json::Result<String> {
        let mut v = serde_json::to_value(self)?;
        if let Some(serde_json::Value::Array(xs)) = v.get_mut("best_x") {
            integers_as_integers(xs, &self.variable_types);
        }
        serde_json::to_string_pretty(&v)
    }
}

/// The values of `xs` whose type is discrete as JSON integers (they are whole numbers:
/// the evaluator rounded them).
pub fn integers_as_integers(
    xs: &mut [serde_json::Value],
    types: &[tmdopt_algorithms::VariableType],
) {
    for (x, t) in xs.iter_mut().zip(types) {
        if let (true, Some(f)) = (t.is_discrete(), x.as_f64()) {
            if f.fract() == 0.0 && f.abs() < 9e15 {
                *x = serde_json::Value::from(f as i64);
            }
        }
    }
}

/// Where a run's reference point came from: `config`, `problem` or `front`.
pub fn reference_source(cfg: &RunConfig) -> &'static str {
    if cfg.raw.reference_point.is_some() {
        "config"
    } else if cfg.problem.reference_point().is_some() {
        "problem"
    } else {
        "front"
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
