//! `tmdopt bench`: optimisers × problems × independent runs, with statistics, tables and
//! figures.
//!
//! Fairness: every optimiser gets the same budget (equal evaluations by default) and, for
//! a given problem and run index, the same seed (common random numbers), derived from the
//! master seed and the problem's label. Runs execute in parallel; each finished run is
//! appended at once to `runs.jsonl` (and `runs.csv`), so an interrupted bench keeps what
//! it finished and `--resume` skips it. Summaries are computed from the records only, so
//! a resumed bench summarises exactly like an uninterrupted one.

use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Budget, BudgetLimits, Executor, Problem, TracePoint};

use crate::config::{read_toml, take_name};
use crate::error::InputError;
use crate::output::write_atomic;
use crate::plots::{box_chart, line_chart, Band, Chart, Series};
use crate::registry::{build_optimizer, build_problem, Params};
use crate::stats::{mann_whitney, mean_std, quantile};

/// Flags of `tmdopt bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Bench config (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Keep the runs already in OUT/runs.jsonl and do only the missing ones.
    #[arg(long)]
    pub resume: bool,
    /// Check the config and print the plan; run nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// A bench config as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBenchConfig {
    /// Master seed; every run's seed derives from it. Defaults to 0.
    #[serde(default)]
    pub master_seed: u64,
    /// Independent runs per (problem, optimiser).
    pub runs: usize,
    /// Common budget of every run (equal evaluations is the fair default).
    pub budget: Budget,
    /// Label of the optimiser the others are tested against (Wilcoxon rank-sum).
    /// Defaults to the first optimiser.
    pub reference: Option<String>,
    /// A run succeeds when its best cost is within this of the problem's target
    /// (known optimum, or `target` in the problem's table). Defaults to 1e-4.
    #[serde(default = "default_tolerance")]
    pub success_tolerance: f64,
    /// `[[problem]]`: `name` (or `names = [...]`), optional `label` and `target`, then
    /// the problem's own parameters.
    pub problem: Vec<Params>,
    /// `[[optimizer]]`: `name`, optional `label` (the same optimiser may appear twice with
    /// different parameters under different labels), then its parameters.
    pub optimizer: Vec<Params>,
}

fn default_tolerance() -> f64 {
    1e-4
}

struct Entry {
    label: String,
    name: String,
    params: Params,
    target: Option<f64>,
}

/// A checked bench.
pub struct BenchPlan {
    raw: RawBenchConfig,
    problems: Vec<(Entry, Box<dyn Problem>)>,
    optimizers: Vec<Entry>,
    budget: BudgetLimits,
    reference: String,
}

/// One finished run, as stored in `runs.jsonl`. Field names are a public contract.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Problem label.
    pub problem: String,
    /// Optimiser label.
    pub label: String,
    /// Optimiser name.
    pub optimizer: String,
    /// Run index, 0-based.
    pub run: usize,
    /// Seed of the run.
    pub seed: u64,
    /// Best cost (`null` if nothing was evaluated).
    pub best_cost: Option<f64>,
    /// Best point.
    pub best_x: Vec<f64>,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Iterations completed.
    pub iterations: u64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Termination reason.
    pub termination: String,
    /// Best cost vs evaluations, one point per improvement.
    pub trace: Vec<TracePoint>,
}

fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of run `run` on problem `label`: the same for every optimiser.
pub fn run_seed(master: u64, problem: &str, run: usize) -> u64 {
    splitmix(splitmix(master ^ fnv(problem)).wrapping_add(run as u64))
}

fn take_string(t: &mut Params, key: &str, field: &str) -> Result<Option<String>, InputError> {
    match t.remove(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(InputError::new(format!(
            "{field}.{key}: expected a string, got {v}"
        ))),
    }
}

impl RawBenchConfig {
    /// Validates: non-empty lists, `runs >= 1`, unique labels, every problem and
    /// optimiser buildable, a valid budget and reference.
    pub fn check(self) -> Result<BenchPlan, InputError> {
        if self.runs == 0 {
            return Err(InputError::new("runs: must be at least 1, got 0"));
        }
        if self.problem.is_empty() {
            return Err(InputError::new(
                "problem: the list is empty; add at least one [[problem]]",
            ));
        }
        if self.optimizer.is_empty() {
            return Err(InputError::new(
                "optimizer: the list is empty; add at least one [[optimizer]]",
            ));
        }
        if !(self.success_tolerance.is_finite() && self.success_tolerance >= 0.0) {
            return Err(InputError::new(format!(
                "success_tolerance: must be a finite number >= 0, got {}",
                self.success_tolerance
            )));
        }
        let budget = self.budget.check()?;
        let mut problems = Vec::new();
        let mut seen = HashSet::new();
        for (i, t) in self.problem.iter().enumerate() {
            let field = format!("problem[{i}]");
            let mut t = t.clone();
            let label = take_string(&mut t, "label", &field)?;
            let target = match t.remove("target") {
                None => None,
                Some(v) => Some(
                    v.as_float()
                        .or(v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| {
                            InputError::new(format!("{field}.target: expected a number, got {v}"))
                        })?,
                ),
            };
            let names: Vec<String> = match t.remove("names") {
                Some(toml::Value::Array(a)) => a
                    .into_iter()
                    .map(|v| {
                        v.as_str().map(str::to_string).ok_or_else(|| {
                            InputError::new(format!("{field}.names: expected strings, got {v}"))
                        })
                    })
                    .collect::<Result<_, _>>()?,
                Some(v) => {
                    return Err(InputError::new(format!(
                        "{field}.names: expected a list of names, got {v}"
                    )))
                }
                None => vec![take_name(&mut t, &field)?],
            };
            if label.is_some() && names.len() > 1 {
                return Err(InputError::new(format!(
                    "{field}.label: a label names one problem, not a list of {}",
                    names.len()
                )));
            }
            for name in names {
                let label = label.clone().unwrap_or_else(|| name.clone());
                if !seen.insert(label.clone()) {
                    return Err(InputError::new(format!(
                        "{field}.label: \"{label}\" is used twice"
                    )));
                }
                let p = build_problem(&name, &t, self.master_seed)
                    .map_err(|e| InputError::new(format!("{field}: {e}")))?;
                problems.push((
                    Entry {
                        label,
                        name,
                        params: t.clone(),
                        target,
                    },
                    p,
                ));
            }
        }
        let mut optimizers = Vec::new();
        let mut seen = HashSet::new();
        for (i, t) in self.optimizer.iter().enumerate() {
            let field = format!("optimizer[{i}]");
            let mut t = t.clone();
            let label = take_string(&mut t, "label", &field)?;
            let name = take_name(&mut t, &field)?;
            let label = label.unwrap_or_else(|| name.clone());
            if !seen.insert(label.clone()) {
                return Err(InputError::new(format!("{field}.label: \"{label}\" is used twice; give each [[optimizer]] its own label")));
            }
            build_optimizer(&name, &t).map_err(|e| InputError::new(format!("{field}: {e}")))?;
            optimizers.push(Entry {
                label,
                name,
                params: t,
                target: None,
            });
        }
        let reference = match &self.reference {
            Some(r) if optimizers.iter().any(|o| &o.label == r) => r.clone(),
            Some(r) => {
                let known: Vec<&str> = optimizers.iter().map(|o| o.label.as_str()).collect();
                return Err(InputError::new(format!(
                    "reference: \"{r}\" is not an optimiser label; known: {}",
                    known.join(", ")
                )));
            }
            None => optimizers[0].label.clone(),
        };
        Ok(BenchPlan {
            raw: self,
            problems,
            optimizers,
            budget,
            reference,
        })
    }
}

const CSV_HEADER: [&str; 11] = [
    "problem",
    "label",
    "optimizer",
    "run",
    "seed",
    "best_cost",
    "evaluations",
    "iterations",
    "wall_s",
    "termination",
    "best_x",
];

fn csv_row(r: &RunRecord) -> Vec<String> {
    vec![
        r.problem.clone(),
        r.label.clone(),
        r.optimizer.clone(),
        r.run.to_string(),
        r.seed.to_string(),
        r.best_cost.map_or(String::new(), |c| format!("{c:e}")),
        r.evaluations.to_string(),
        r.iterations.to_string(),
        r.wall_s.to_string(),
        r.termination.clone(),
        r.best_x
            .iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(" "),
    ]
}

/// Reads the complete records of a `runs.jsonl` (a line cut by an interruption is dropped).
fn read_records(path: &Path) -> Vec<RunRecord> {
    std::fs::read_to_string(path)
        .map(|s| {
            s.lines()
                .filter_map(|l| serde_json::from_str(l).ok())
                .collect()
        })
        .unwrap_or_default()
}

/// Runs `tmdopt bench`.
pub fn bench(args: BenchArgs) -> anyhow::Result<i32> {
    let raw: RawBenchConfig = read_toml(&args.config)?;
    let origin = args.config.display().to_string();
    let plan = raw
        .check()
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    if args.dry_run {
        println!(
            "{origin}: {} problems x {} optimisers x {} runs = {} runs",
            plan.problems.len(),
            plan.optimizers.len(),
            plan.raw.runs,
            plan.problems.len() * plan.optimizers.len() * plan.raw.runs
        );
        return Ok(0);
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| InputError::new(format!("--out: {}: {e}", args.out.display())))?;
    let manifest_path = args.out.join("bench-config.json");
    let manifest = serde_json::to_string_pretty(
        &serde_json::json!({"tmdopt_version": crate::VERSION, "config": plan.raw}),
    )?;
    let jsonl = args.out.join("runs.jsonl");
    let mut done: Vec<RunRecord> = Vec::new();
    if args.resume {
        if let Ok(old) = std::fs::read_to_string(&manifest_path) {
            let old: serde_json::Value = serde_json::from_str(&old).unwrap_or_default();
            if old["config"] != serde_json::to_value(&plan.raw)? {
                return Err(InputError::new(format!(
                    "--resume: {} was written for another config; use a new --out or drop --resume",
                    manifest_path.display()
                ))
                .into());
            }
        }
        done = read_records(&jsonl);
    }
    write_atomic(&manifest_path, manifest.as_bytes())?;
    // Rewrite the kept records cleanly (drops a line cut short by an interruption).
    let mut text = String::new();
    for r in &done {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    write_atomic(&jsonl, text.as_bytes())?;
    let done_keys: HashSet<(String, String, usize)> = done
        .iter()
        .map(|r| (r.problem.clone(), r.label.clone(), r.run))
        .collect();

    let mut jobs = Vec::new();
    for (pi, (p, _)) in plan.problems.iter().enumerate() {
        for (oi, o) in plan.optimizers.iter().enumerate() {
            for run in 0..plan.raw.runs {
                if !done_keys.contains(&(p.label.clone(), o.label.clone(), run)) {
                    jobs.push((pi, oi, run));
                }
            }
        }
    }
    let total = plan.problems.len() * plan.optimizers.len() * plan.raw.runs;
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "bench [{elapsed_precise}] {wide_bar} {pos}/{len} runs ({eta} left)",
        )
        .expect("valid template"),
    );
    bar.set_position((total - jobs.len()) as u64);
    let sink = Mutex::new(std::fs::OpenOptions::new().append(true).open(&jsonl)?);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    jobs.par_iter().for_each(|&(pi, oi, run)| {
        if failure.lock().expect("no panics hold it").is_some() {
            return;
        }
        let (p, problem) = &plan.problems[pi];
        let o = &plan.optimizers[oi];
        let seed = run_seed(plan.raw.master_seed, &p.label, run);
        let outcome = build_optimizer(&o.name, &o.params)
            .map_err(|e| e.to_string())
            .and_then(|mut opt| {
                Executor::new(problem.as_ref(), plan.budget.clone(), seed)
                    .run(opt.as_mut())
                    .map_err(|e| e.to_string())
            });
        match outcome {
            Ok(r) => {
                let rec = RunRecord {
                    problem: p.label.clone(),
                    label: o.label.clone(),
                    optimizer: o.name.clone(),
                    run,
                    seed,
                    best_cost: r.best_cost.is_finite().then_some(r.best_cost),
                    best_x: r.best_x,
                    evaluations: r.evaluations,
                    iterations: r.iterations,
                    wall_s: r.wall_s,
                    termination: r.termination.as_str().to_string(),
                    trace: r.trace,
                };
                let line = serde_json::to_string(&rec).expect("records serialise") + "\n";
                let mut f = sink.lock().expect("no panics hold it");
                if let Err(e) = f.write_all(line.as_bytes()).and_then(|_| f.flush()) {
                    *failure.lock().expect("no panics hold it") =
                        Some(format!("writing {}: {e}", jsonl.display()));
                }
            }
            Err(e) => {
                *failure.lock().expect("no panics hold it") =
                    Some(format!("{} / {} run {run}: {e}", p.label, o.label))
            }
        }
        bar.inc(1);
    });
    bar.finish_and_clear();
    if let Some(e) = failure.into_inner().expect("no panics hold it") {
        anyhow::bail!(e);
    }

    let records = read_records(&jsonl);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(CSV_HEADER)?;
    let mut sorted = records.clone();
    let order = |r: &RunRecord| {
        (
            plan.problems
                .iter()
                .position(|(p, _)| p.label == r.problem)
                .unwrap_or(usize::MAX),
            plan.optimizers
                .iter()
                .position(|o| o.label == r.label)
                .unwrap_or(usize::MAX),
            r.run,
        )
    };
    sorted.sort_by_key(order);
    for r in &sorted {
        w.write_record(csv_row(r))?;
    }
    write_atomic(&args.out.join("runs.csv"), &w.into_inner()?)?;
    let summary = summarise(&plan, &sorted);
    write_summary(&args.out, &plan, &summary)?;
    write_plots(&args.out, &plan, &sorted)?;
    eprintln!(
        "bench: {} runs ({} new) written to {}",
        sorted.len(),
        jobs.len(),
        args.out.display()
    );
    Ok(0)
}

/// Summary of one (problem, optimiser).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Problem label.
    pub problem: String,
    /// Optimiser label.
    pub optimizer: String,
    /// Runs.
    pub runs: usize,
    /// Best final cost.
    pub best: f64,
    /// Median final cost.
    pub median: f64,
    /// Mean final cost.
    pub mean: f64,
    /// Standard deviation of the final cost.
    pub std: f64,
    /// Worst final cost.
    pub worst: f64,
    /// Share of runs within the tolerance of the target (when there is one).
    pub success_rate: Option<f64>,
    /// Median evaluations to reach the target, over the successful runs.
    pub median_evals_to_target: Option<f64>,
    /// Median wall time per run (s).
    pub median_wall_s: f64,
    /// Median wall time per evaluation (µs).
    pub time_per_eval_us: f64,
    /// Wilcoxon rank-sum p-value against the reference optimiser.
    pub p_vs_reference: Option<f64>,
    /// `better`, `worse`, `no significant difference` (at 0.05), or `reference`.
    pub vs_reference: String,
}

fn finals(records: &[RunRecord], problem: &str, label: &str) -> Vec<f64> {
    records
        .iter()
        .filter(|r| r.problem == problem && r.label == label)
        .map(|r| r.best_cost.unwrap_or(f64::INFINITY))
        .collect()
}

/// Per (problem, optimiser) statistics, in config order.
pub fn summarise(plan: &BenchPlan, records: &[RunRecord]) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for (p, problem) in &plan.problems {
        let target = p
            .target
            .or(problem.known_optimum())
            .map(|t| t + plan.raw.success_tolerance);
        let reference = finals(records, &p.label, &plan.reference);
        for o in &plan.optimizers {
            let runs: Vec<&RunRecord> = records
                .iter()
                .filter(|r| r.problem == p.label && r.label == o.label)
                .collect();
            if runs.is_empty() {
                continue;
            }
            let f = finals(records, &p.label, &o.label);
            let (mean, std) = mean_std(&f);
            let hits: Vec<f64> = target
                .map(|t| {
                    runs.iter()
                        .filter_map(|r| {
                            r.trace
                                .iter()
                                .find(|tp| tp.best_cost <= t)
                                .map(|tp| tp.evaluations as f64)
                        })
                        .collect()
                })
                .unwrap_or_default();
            let walls: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
            let per_eval: Vec<f64> = runs
                .iter()
                .map(|r| r.wall_s / r.evaluations.max(1) as f64 * 1e6)
                .collect();
            let (p_value, verdict) = if o.label == plan.reference {
                (None, "reference".to_string())
            } else {
                match mann_whitney(&f, &reference) {
                    Some(m) if m.p < 0.05 => {
                        let half = f.len() as f64 * reference.len() as f64 / 2.0;
                        (
                            Some(m.p),
                            if m.u < half { "better" } else { "worse" }.to_string(),
                        )
                    }
                    Some(m) => (Some(m.p), "no significant difference".to_string()),
                    None => (None, "no significant difference".to_string()),
                }
            };
            rows.push(SummaryRow {
                problem: p.label.clone(),
                optimizer: o.label.clone(),
                runs: runs.len(),
                best: quantile(&f, 0.0),
                median: quantile(&f, 0.5),
                mean,
                std,
                worst: quantile(&f, 1.0),
                success_rate: target.map(|_| hits.len() as f64 / runs.len() as f64),
                median_evals_to_target: (!hits.is_empty()).then(|| quantile(&hits, 0.5)),
                median_wall_s: quantile(&walls, 0.5),
                time_per_eval_us: quantile(&per_eval, 0.5),
                p_vs_reference: p_value,
                vs_reference: verdict,
            });
        }
    }
    rows
}

fn opt_num(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or(String::new(), f)
}

fn write_summary(dir: &Path, plan: &BenchPlan, rows: &[SummaryRow]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "problem",
        "optimizer",
        "runs",
        "best",
        "median",
        "mean",
        "std",
        "worst",
        "success_rate",
        "median_evals_to_target",
        "median_wall_s",
        "time_per_eval_us",
        "p_vs_reference",
        "vs_reference",
    ])?;
    for r in rows {
        w.write_record([
            r.problem.clone(),
            r.optimizer.clone(),
            r.runs.to_string(),
            format!("{:e}", r.best),
            format!("{:e}", r.median),
            format!("{:e}", r.mean),
            format!("{:e}", r.std),
            format!("{:e}", r.worst),
            opt_num(r.success_rate, |v| v.to_string()),
            opt_num(r.median_evals_to_target, |v| v.to_string()),
            r.median_wall_s.to_string(),
            r.time_per_eval_us.to_string(),
            opt_num(r.p_vs_reference, |v| format!("{v:e}")),
            r.vs_reference.clone(),
        ])?;
    }
    write_atomic(&dir.join("summary.csv"), &w.into_inner()?)?;
    let mut s = String::new();
    let b = &plan.budget;
    let _ = writeln!(s, "# tmdopt bench\n");
    let _ = writeln!(
        s,
        "tmdopt {} · master seed {} · {} runs per pair · budget: {} · reference: {} · success: within {:e} of the target\n",
        crate::VERSION,
        plan.raw.master_seed,
        plan.raw.runs,
        [b.max_evaluations.map(|e| format!("{e} evaluations")), b.max_iterations.map(|i| format!("{i} iterations")), b.max_seconds.map(|t| format!("{t} s"))].into_iter().flatten().collect::<Vec<_>>().join(", "),
        plan.reference,
        plan.raw.success_tolerance
    );
    let _ = writeln!(s, "| problem | optimizer | runs | best | median | mean | std | worst | success | median evals to target | median wall (s) | µs/eval | p vs {} | vs {} |", plan.reference, plan.reference);
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4e} | {:.4e} | {:.4e} | {:.2e} | {:.4e} | {} | {} | {:.3} | {:.2} | {} | {} |",
            r.problem,
            r.optimizer,
            r.runs,
            r.best,
            r.median,
            r.mean,
            r.std,
            r.worst,
            opt_num(r.success_rate, |v| format!("{:.0}%", v * 100.0)),
            opt_num(r.median_evals_to_target, |v| format!("{v:.0}")),
            r.median_wall_s,
            r.time_per_eval_us,
            opt_num(r.p_vs_reference, |v| format!("{v:.2e}")),
            r.vs_reference
        );
    }
    write_atomic(&dir.join("summary.md"), s.as_bytes())?;
    Ok(())
}

fn file_label(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Best cost after `e` evaluations from a per-improvement trace (None before the first).
fn best_at(trace: &[TracePoint], e: f64) -> Option<f64> {
    let i = trace.partition_point(|p| (p.evaluations as f64) <= e);
    (i > 0).then(|| trace[i - 1].best_cost)
}

/// Median curve and 25–75% band of one optimiser.
type Curves = (Vec<(f64, f64)>, Vec<(f64, f64, f64)>);

fn write_plots(dir: &Path, plan: &BenchPlan, records: &[RunRecord]) -> std::io::Result<()> {
    for (p, _) in &plan.problems {
        let mut series_pts: BTreeMap<usize, Curves> = BTreeMap::new();
        let mut groups = Vec::new();
        let max_e = records
            .iter()
            .filter(|r| r.problem == p.label)
            .map(|r| r.evaluations)
            .max()
            .unwrap_or(1) as f64;
        let all_positive = records
            .iter()
            .filter(|r| r.problem == p.label)
            .all(|r| r.trace.iter().all(|t| t.best_cost > 0.0));
        for (oi, o) in plan.optimizers.iter().enumerate() {
            let runs: Vec<&RunRecord> = records
                .iter()
                .filter(|r| r.problem == p.label && r.label == o.label)
                .collect();
            if runs.is_empty() {
                continue;
            }
            let mut med = Vec::new();
            let mut band = Vec::new();
            for k in 0..=100 {
                let e = 1.0 + (max_e - 1.0) * k as f64 / 100.0;
                let vals: Vec<f64> = runs.iter().filter_map(|r| best_at(&r.trace, e)).collect();
                if vals.len() == runs.len() {
                    med.push((e, quantile(&vals, 0.5)));
                    band.push((e, quantile(&vals, 0.25), quantile(&vals, 0.75)));
                }
            }
            series_pts.insert(oi, (med, band));
            groups.push((o.label.as_str(), finals(records, &p.label, &o.label)));
        }
        let series: Vec<Series> = series_pts
            .iter()
            .map(|(oi, (m, _))| Series {
                name: &plan.optimizers[*oi].label,
                points: m.clone(),
            })
            .collect();
        let bands: Vec<Band> = series_pts
            .iter()
            .map(|(oi, (_, b))| Band {
                name: &plan.optimizers[*oi].label,
                points: b.clone(),
            })
            .collect();
        let title = format!("{}: median best cost (25–75% band)", p.label);
        line_chart(
            &dir.join(format!("convergence_{}.svg", file_label(&p.label))),
            &Chart {
                title: &title,
                x_label: "evaluations",
                y_label: "best cost",
                log_y: all_positive,
            },
            &series,
            &bands,
        )?;
        let title = format!("{}: final cost", p.label);
        box_chart(
            &dir.join(format!("final_{}.svg", file_label(&p.label))),
            &Chart {
                title: &title,
                x_label: "optimiser",
                y_label: "final best cost",
                log_y: all_positive,
            },
            &groups,
        )?;
    }
    Ok(())
}
