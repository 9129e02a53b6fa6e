//! IOHprofiler logs, in the layout of IOHexperimenter's `Analyzer` logger, which
//! IOHanalyzer reads.
//!
//! For one algorithm, a folder holds per function `IOHprofiler_f{id}_{name}.json` (suite,
//! function id and name, `maximization: false`, the algorithm's name and info, and per
//! dimension a scenario with the data file's path and one entry per run: instance,
//! evaluations, best `{evals, y, x}`) and `data_f{id}_{name}/IOHprofiler_f{id}_DIM{d}.dat`
//! (per run a block with the header `evaluations raw_y`, a row at every improvement of
//! the best cost and one at the last evaluation).
//!
//! As the `ioh` package does for its own problems, `raw_y` and `best.y` are
//! `f − f_opt` when the problem knows its optimum (BBOB: COCO's f_opt), otherwise `f`.
//! Two deliberate differences from `ioh` 0.4.2 (checked by `tests/ioh.rs` against a log
//! it wrote): every strict improvement gets a row (`ioh` skips improvements below 1e-10,
//! its default `OnDeltaImprovement` trigger), and numbers are written exactly (shortest
//! round-trip form) rather than with 10 decimals, which would write every value below
//! 5e-11, BBOB's final targets included, as 0.
//!
//! Function ids: BBOB functions keep their BBOB id (1–24) and `ioh`'s names, in the
//! suite `BBOB`. Every other problem is in the suite `tmdopt`, with an id above 1000: in
//! `tmdopt run` the id its catalogue entry carries (`ProblemEntry::ioh_id`: fixed per
//! entry, so a new entry renumbers nothing), named by its catalogue name; in a bench
//! 1000 + its position among the bench's problems, named by its label (so that two
//! labels of one problem, like the three paper scenarios, stay apart).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::RunResult;

use crate::output::write_atomic;

/// Ids of the suite `tmdopt` start above this, so that a bench mixing BBOB and other
/// problems never gives two functions one id (IOHanalyzer groups runs by id).
pub const TMDOPT_IDS: u32 = 1000;

/// Which function a log belongs to.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct IohFunction {
    /// `BBOB` or `tmdopt`.
    pub suite: String,
    /// Function id.
    pub id: u32,
    /// Function name (part of the file names).
    pub name: String,
}

impl IohFunction {
    /// A BBOB function (`bbob-f8`, or an alias such as `bbob-rosenbrock`) keeps its id and
    /// `ioh`'s name; `None` for other problems.
    pub fn bbob(problem_name: &str) -> Option<Self> {
        let canonical = tmdopt_problems::catalogue::find(problem_name)?
            .name
            .as_str();
        let id: u32 = canonical.strip_prefix("bbob-f")?.parse().ok()?;
        let name = tmdopt_problems::bbob::IOH_NAMES.get((id as usize).checked_sub(1)?)?;
        Some(Self {
            suite: "BBOB".into(),
            id,
            name: name.to_string(),
        })
    }

    /// The function of a `tmdopt run` on the catalogue problem `problem_name`.
    pub fn of_problem(problem_name: &str) -> Self {
        Self::bbob(problem_name).unwrap_or_else(|| {
            let id =
                tmdopt_problems::catalogue::find(problem_name).map_or(TMDOPT_IDS, |e| e.ioh_id);
            Self {
                suite: "tmdopt".into(),
                id,
                name: file_safe(problem_name),
            }
        })
    }

    /// The function of the bench problem at `index` (0-based) with `label`.
    pub fn of_bench_problem(problem_name: &str, label: &str, index: usize) -> Self {
        Self::bbob(problem_name).unwrap_or_else(|| Self {
            suite: "tmdopt".into(),
            id: TMDOPT_IDS + index as u32 + 1,
            name: file_safe(label),
        })
    }

    fn stem(&self) -> String {
        format!("f{}_{}", self.id, self.name)
    }
}

pub(crate) fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// The best point of a run, as in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Best {
    /// Evaluation at which it was found (1-based).
    pub evals: u64,
    /// Its value (`f − f_opt` when the optimum is known).
    pub y: f64,
    /// The point: integer and categorical values as JSON integers.
    pub x: Vec<serde_json::Value>,
}

/// One run in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunEntry {
    /// Problem instance (BBOB's instance; 1 for problems without instances).
    pub instance: u64,
    /// Evaluations of the run.
    pub evals: u64,
    /// Its best point.
    pub best: Best,
}

/// One run: its JSON entry and its data rows.
#[derive(Debug, Clone, PartialEq)]
pub struct IohRun {
    /// The JSON entry.
    pub entry: RunEntry,
    /// `(evaluations, raw_y)` rows of the data block.
    pub rows: Vec<(u64, f64)>,
}

impl IohRun {
    /// The log of a finished run of a problem whose variables have `types`; `optimum` is
    /// subtracted from every value when known. `None` when nothing was evaluated.
    pub fn from_result(
        result: &RunResult,
        types: &[tmdopt_algorithms::VariableType],
        optimum: Option<f64>,
        instance: u64,
    ) -> Option<Self> {
        let best = result.trace.last()?;
        let shift = optimum.unwrap_or(0.0);
        let mut rows: Vec<(u64, f64)> = result
            .trace
            .iter()
            .map(|t| (t.evaluations, t.best_cost - shift))
            .collect();
        if best.evaluations < result.evaluations {
            rows.push((result.evaluations, result.last_cost - shift));
        }
        Some(Self {
            entry: RunEntry {
                instance,
                evals: result.evaluations,
                best: Best {
                    evals: best.evaluations,
                    y: best.best_cost - shift,
                    x: {
                        let mut x: Vec<serde_json::Value> =
                            result.best_x.iter().map(|&v| v.into()).collect();
                        crate::output::integers_as_integers(&mut x, types);
                        x
                    },
                },
            },
            rows,
        })
    }
}

/// The algorithm, as in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Algorithm {
    /// Name (the optimiser's label).
    pub name: String,
    /// Free text: the optimiser and its parameters.
    pub info: String,
}

/// One dimension's runs in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Dimension.
    pub dimension: usize,
    /// Data file, relative to the JSON file.
    pub path: String,
    /// The runs, in the order of the data file's blocks.
    pub runs: Vec<RunEntry>,
}

/// The JSON file of one function (field order as `ioh` writes it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FunctionFile {
    /// Version of the writer (tmdopt's).
    pub version: String,
    /// `BBOB` or `tmdopt`.
    pub suite: String,
    /// Function id.
    pub function_id: u32,
    /// Function name.
    pub function_name: String,
    /// Always `false`: tmdopt minimises.
    pub maximization: bool,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// `["evaluations", "raw_y"]`.
    pub attributes: Vec<String>,
    /// One per dimension.
    pub scenarios: Vec<Scenario>,
}

/// The runs of one algorithm, by function and dimension, ready to be written.
#[derive(Debug, Clone)]
pub struct IohLog {
    algorithm: Algorithm,
    functions: BTreeMap<IohFunction, BTreeMap<usize, Vec<IohRun>>>,
}

impl IohLog {
    /// An empty log of the algorithm `name` (`info`: its parameters).
    pub fn new(name: &str, info: &str) -> Self {
        Self {
            algorithm: Algorithm {
                name: name.into(),
                info: info.into(),
            },
            functions: BTreeMap::new(),
        }
    }

    /// Adds a run on `function` in dimension `dim`.
    pub fn add(&mut self, function: &IohFunction, dim: usize, run: IohRun) {
        self.functions
            .entry(function.clone())
            .or_default()
            .entry(dim)
            .or_default()
            .push(run);
    }

    /// Writes the log into `dir` (created if needed), appending to the runs of the same
    /// algorithm already logged there (so that repeated `tmdopt run --ioh DIR` build one
    /// log). Each file is replaced atomically.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        for (f, dims) in &self.functions {
            let stem = f.stem();
            let json_path = dir.join(format!("IOHprofiler_{stem}.json"));
            let mut file = match std::fs::read_to_string(&json_path) {
                Ok(text) => serde_json::from_str::<FunctionFile>(&text)
                    .ok()
                    .filter(|old| old.algorithm == self.algorithm && old.suite == f.suite)
                    .ok_or_else(|| {
                        std::io::Error::other(format!(
                            "{} holds another algorithm's log (or is not an IOHprofiler file); use another --ioh folder",
                            json_path.display()
                        ))
                    })?,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => FunctionFile {
                    version: crate::VERSION.into(),
                    suite: f.suite.clone(),
                    function_id: f.id,
                    function_name: f.name.clone(),
                    maximization: false,
                    algorithm: self.algorithm.clone(),
                    attributes: vec!["evaluations".into(), "raw_y".into()],
                    scenarios: Vec::new(),
                },
                Err(e) => return Err(crate::output::path_error("cannot read", &json_path, &e)),
            };
            let data_dir = format!("data_{stem}");
            std::fs::create_dir_all(dir.join(&data_dir))
                .map_err(|e| crate::output::path_error("cannot create", dir, &e))?;
            for (&dim, runs) in dims {
                let rel = format!("{data_dir}/IOHprofiler_f{}_DIM{dim}.dat", f.id);
                let dat_path = dir.join(&rel);
                let mut dat = match std::fs::read(&dat_path) {
                    Ok(b) => b,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
                    Err(e) => return Err(crate::output::path_error("cannot read", &dat_path, &e)),
                };
                for run in runs {
                    dat.extend_from_slice(b"evaluations raw_y\n");
                    for (e, y) in &run.rows {
                        dat.extend_from_slice(format!("{e} {}\n", number(*y)).as_bytes());
                    }
                }
                write_atomic(&dat_path, &dat)?;
                let entries = runs.iter().map(|r| r.entry.clone());
                match file.scenarios.iter_mut().find(|s| s.dimension == dim) {
                    Some(s) => s.runs.extend(entries),
                    None => file.scenarios.push(Scenario {
                        dimension: dim,
                        path: rel,
                        runs: entries.collect(),
                    }),
                }
            }
            file.scenarios.sort_by_key(|s| s.dimension);
            let text = serde_json::to_string_pretty(&file).map_err(std::io::Error::other)?;
            write_atomic(&json_path, text.as_bytes())?;
        }
        Ok(())
    }
}

/// A value as IOHanalyzer reads it: exact (shortest round-trip form), `Inf` when
/// infinite.
fn number(y: f64) -> String {
    if y.is_finite() {
        format!("{y:e}")
    } else if y > 0.0 {
        "Inf".into()
    } else {
        "-Inf".into()
    }
}

/// `instance` from a problem's parameter table (BBOB), 1 otherwise.
pub fn instance_of(params: &crate::registry::Params) -> u64 {
    params
        .get("instance")
        .and_then(|v| v.as_integer())
        .and_then(|i| u64::try_from(i).ok())
        .unwrap_or(1)
}

/// A run's optimiser as the logs describe it (IOH's `info`, COCO's comment line):
/// tmdopt's version, the optimiser and its parameters.
pub fn run_info(cfg: &crate::config::RunConfig) -> serde_json::Result<String> {
    let mut params = cfg.raw.optimizer.clone();
    params.remove("name");
    Ok(format!(
        "tmdopt {} {} {}",
        crate::VERSION,
        cfg.optimizer_name,
        serde_json::to_string(&params)?,
    ))
}

/// Appends the run to the IOHprofiler log in `dir`.
pub fn write_run(
    dir: &std::path::Path,
    cfg: &crate::config::RunConfig,
    result: &tmdopt_algorithms::RunResult,
) -> anyhow::Result<()> {
    let mut problem_params = cfg.raw.problem.clone();
    problem_params.remove("name");
    let mut log = IohLog::new(&cfg.optimizer_name, &run_info(cfg)?);
    let function = IohFunction::of_problem(&cfg.problem_name);
    let instance = instance_of(&problem_params);
    let types = cfg.problem.variable_types();
    if let Some(run) = IohRun::from_result(result, &types, cfg.problem.known_optimum(), instance) {
        log.add(&function, cfg.problem.dim(), run);
    }
    log.write(dir)?;
    Ok(())
}

#[cfg(test)]
mod tests;
