//! `tmdopt evaluate`: the cost of a config's problem at given points (an engineer's
//! handful of candidate designs, or a researcher's check against another code).
//!
//! The points file is CSV with one column per design variable, in the order of the
//! problem's variables (`tmdopt run` prints them); an optional first line of names is a
//! header (recognised because none of its fields is a number). Every row is checked
//! before anything is evaluated: the number of columns, that every field is a finite
//! number, and that it lies in the problem's bounds; the first bad row is reported by
//! row and column (1-based, counting the header as row 1 when there is one), exit code 2.
//! Output: one cost per line, or with `--json` one object with `problem`, `dim`, `costs`
//! and `metrics` (the problem's details of every point, as in `run --json`), and the
//! version, seed and config that produced them. A problem with constraints `g(x) <= 0`
//! prints the cost of every point whether feasible or not; `--json` adds `constraints`
//! (the values of every point, one list per point) and `feasible`. An integer or
//! categorical variable takes whole numbers only.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{EvalError, Problem};

use crate::config::take_name;
use crate::error::{io_message, InputError};
use crate::registry::{self, Params};

/// Flags of `tmdopt evaluate`.
#[derive(Debug, clap::Args)]
pub struct EvaluateArgs {
    /// Config file (TOML): its `[problem]` (and `seed`) is used; a `tmdopt run` config
    /// works as it is (`[optimizer]` and `[budget]` are ignored).
    #[arg(long)]
    pub config: PathBuf,
    /// CSV of points: one row per point, one column per variable, optional header line.
    #[arg(long)]
    pub points: PathBuf,
    /// Print one JSON object instead of one cost per line.
    #[arg(long)]
    pub json: bool,
    /// Also append the points, in file order, as one run to COCO's experiment data in
    /// DIR (as `cocoex.Observer("bbob")` writes it; algorithm `points`). For problems
    /// with a known optimum (BBOB).
    #[arg(long, value_name = "DIR")]
    pub coco: Option<PathBuf>,
}

/// The config as `evaluate` reads it: a run config whose optimiser and budget are
/// optional and unused.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEvaluateConfig {
    /// Seed (problems that draw a sample from it, like the robust bridge). Defaults to 0.
    #[serde(default)]
    pub seed: u64,
    /// `[problem]`: `name` plus the problem's parameters.
    pub problem: Params,
    /// Ignored (so that a run config can be used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimizer: Option<Params>,
    /// Ignored (so that a run config can be used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<Params>,
}

/// The JSON document of `tmdopt evaluate --json`. Field names are a public contract.
#[derive(Debug, Serialize)]
pub struct EvaluateReport<'a> {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// Problem name.
    pub problem: &'a str,
    /// Problem dimension.
    pub dim: usize,
    /// Seed the problem was built with.
    pub seed: u64,
    /// Known optimum of the problem, if any.
    pub known_optimum: Option<f64>,
    /// The points, in file order.
    pub points: &'a [Vec<f64>],
    /// Cost of every point (`null` where the evaluation failed or is not finite).
    pub costs: Vec<Option<f64>>,
    /// The problem's details of every point ([`tmdopt_algorithms::Report::details`]; empty objects for
    /// problems without any).
    pub metrics: Vec<serde_json::Map<String, serde_json::Value>>,
    /// Failed evaluations: `{row, error}` (row as in the file).
    pub errors: Vec<RowError>,
    /// The constraint values `g_i` of every point (`g_i <= 0` is feasible; a problem
    /// with constraints only; empty where the evaluation failed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constraints: Option<Vec<Vec<f64>>>,
    /// Names of the constraints, in the order of every `constraints` list.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constraint_names: Option<Vec<String>>,
    /// Whether every point is feasible (a problem with constraints only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feasible: Option<Vec<bool>>,
    /// The config as read.
    pub config: &'a RawEvaluateConfig,
}

/// A point whose evaluation failed.
#[derive(Debug, Serialize)]
pub struct RowError {
    /// Row in the file (1-based, header included).
    pub row: usize,
    /// The problem's message.
    pub error: String,
}

/// Parses the points file: `(first data row's line number, points)`. Errors name the file,
/// the row and the column.
pub fn parse_points(
    text: &str,
    origin: &str,
    problem: &dyn Problem,
) -> Result<(usize, Vec<Vec<f64>>), InputError> {
    let dim = problem.dim();
    let names = problem.variable_names();
    let bounds = problem.bounds();
    let types = problem.variable_types();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut points = Vec::new();
    let mut first_row = 1;
    let mut header_line = None;
    for (i, record) in reader.records().enumerate() {
        let record =
            record.map_err(|e| InputError::new(format!("{origin}: not valid CSV: {e}")))?;
        let row = record.position().map_or(i + 1, |p| p.line() as usize);
        let header = i == 0 && record.iter().all(|f| f.parse::<f64>().is_err());
        if header {
            first_row = row + 1;
            header_line = Some(record.iter().collect::<Vec<_>>().join(","));
        }
        if record.len() != dim {
            return Err(InputError::new(format!(
                "{origin}: row {row}: expected {dim} columns ({}), got {}",
                names.join(", "),
                record.len()
            )));
        }
        if header {
            continue;
        }
        let mut x = Vec::with_capacity(dim);
        for (j, field) in record.iter().enumerate() {
            let column = j + 1;
            let name = &names[j];
            let v: f64 = field.parse().map_err(|_| {
                InputError::new(format!(
                    "{origin}: row {row}, column {column} ({name}): not a number: \"{field}\""
                ))
            })?;
            let b = bounds[j];
            if !v.is_finite() || !b.contains(v) {
                return Err(InputError::new(format!(
                    "{origin}: row {row}, column {column} ({name}): {v} is outside the bounds [{}, {}]",
                    b.lower, b.upper
                )));
            }
            if let Some(t) = types.get(j).filter(|t| t.is_discrete() && v.fract() != 0.0) {
                return Err(InputError::new(format!(
                    "{origin}: row {row}, column {column} ({name}): {v} is not a whole number ({name} is {})",
                    t.label()
                )));
            }
            x.push(v);
        }
        points.push(x);
    }
    if let (true, Some(h)) = (points.is_empty(), &header_line) {
        return Err(InputError::new(format!(
            "{origin}: no points: its only row (\"{h}\") has no number, so it was read as a header of names; give one row of {dim} numbers per point"
        )));
    }
    if points.is_empty() {
        return Err(InputError::new(format!(
            "{origin}: no points (an empty file)"
        )));
    }
    Ok((first_row, points))
}

/// Runs `tmdopt evaluate`.
pub fn evaluate(args: EvaluateArgs) -> anyhow::Result<i32> {
    let raw: RawEvaluateConfig =
        crate::config::read_config(&args.config, crate::config::FileKind::Run, "evaluate")?;
    let origin = args.config.display().to_string();
    let points_origin = args.points.display().to_string();
    let text = std::fs::read_to_string(&args.points).map_err(|e| {
        InputError::new(format!(
            "--points: cannot read {points_origin}: {}",
            io_message(&e)
        ))
    })?;
    let mut params = raw.problem.clone();
    let name =
        take_name(&mut params, "problem").map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    let problem = registry::build_problem(&name, &params, raw.seed, "problem")
        .map_err(|e| crate::config::in_file(&args.config, e))?;
    if problem.objectives() > 1 {
        return Err(InputError::new(format!(
            "{origin}: problem: {name} has {} objectives; evaluate prints one cost per point",
            problem.objectives()
        ))
        .into());
    }
    for w in problem.warnings() {
        errln!("warning: {w}");
    }
    let (first_row, points) = parse_points(&text, &points_origin, problem.as_ref())?;
    let mut coco = match &args.coco {
        Some(dir) => {
            crate::output::check_writable_dir("--coco", dir)?;
            Some(crate::coco::run_logger(
                "--coco",
                &name,
                &params,
                problem.as_ref(),
            )?)
        }
        None => None,
    };
    let constrained = problem.constraints() > 0;
    let mut results: Vec<Result<f64, EvalError>> = vec![Ok(f64::NAN); points.len()];
    let mut constraints = vec![Vec::new(); points.len()];
    if constrained {
        let mut values = vec![Ok(tmdopt_algorithms::MultiValue::default()); points.len()];
        problem.evaluate_multi_batch(&points, &mut values);
        for ((r, g), v) in results.iter_mut().zip(&mut constraints).zip(values) {
            *r = v.map(|v| {
                *g = v.constraints;
                v.objectives[0]
            });
        }
    } else {
        problem.evaluate_batch(&points, &mut results);
    }
    let mut costs = Vec::with_capacity(points.len());
    let mut errors = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(c) => {
                if let Some(log) = coco.as_mut() {
                    // An infeasible point's cost is not a result (as in a run's log).
                    let infeasible =
                        tmdopt_algorithms::core::multi::total_violation(&constraints[i]) > 0.0;
                    let c = if c.is_nan() || infeasible {
                        f64::INFINITY
                    } else {
                        c
                    };
                    tmdopt_algorithms::EvaluationLog::evaluated(log, i as u64 + 1, &points[i], c);
                }
                costs.push(c)
            }
            Err(e) => {
                costs.push(f64::NAN);
                errors.push(RowError {
                    row: first_row + i,
                    error: e.to_string(),
                });
            }
        }
    }
    if let (Some(dir), Some(log)) = (&args.coco, coco) {
        let info = format!("tmdopt {} evaluate", crate::VERSION);
        crate::coco::append_run(dir, "points", &info, log)?;
    }
    if args.json {
        let report = EvaluateReport {
            tmdopt_version: crate::VERSION,
            problem: &name,
            dim: problem.dim(),
            seed: raw.seed,
            known_optimum: problem.known_optimum(),
            points: &points,
            costs: costs.iter().map(|c| c.is_finite().then_some(*c)).collect(),
            metrics: points.iter().map(|x| problem.details(x)).collect(),
            errors,
            config: &raw,
            feasible: constrained.then(|| {
                constraints
                    .iter()
                    .map(|g| {
                        !g.is_empty() && tmdopt_algorithms::core::multi::total_violation(g) == 0.0
                    })
                    .collect()
            }),
            constraints: constrained.then_some(constraints),
            constraint_names: constrained.then(|| problem.constraint_names()),
        };
        outln!("{}", serde_json::to_string_pretty(&report)?)?;
        return Ok(if report.errors.is_empty() { 0 } else { 1 });
    }
    // Shortest representation that reads back to the same f64.
    let lines: String = costs.iter().map(|c| format!("{c:?}\n")).collect();
    out!("{lines}")?;
    for e in &errors {
        errln!("error: {points_origin}: row {}: {}", e.row, e.error);
    }
    Ok(if errors.is_empty() { 0 } else { 1 })
}
