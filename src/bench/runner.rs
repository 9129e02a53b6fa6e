//! Running the bench's cells in parallel and keeping their records.

use std::io::Write as _;
use std::path::Path;
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Executor, RunResult, TracePoint};

use super::config::{run_seed, BenchPlan};
use crate::output::path_error;
use crate::progress::{Counter, Progress};
use crate::registry::build_optimizer;

/// One finished run, as stored in `runs.jsonl`: what identifies it, then its
/// [`RunResult`] (`best_cost` (`null` if nothing was evaluated), `best_x`,
/// `evaluations`, `iterations`, `wall_s`, `termination`, `error`, `trace`). Field names
/// are a public contract.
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
    /// The problem instance of the run (benches with `instances = [...]` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instance: Option<u64>,
    /// The instance's known optimum (with `instance` only): final costs, targets and
    /// curves of such problems are gaps `f − f_opt`, comparable across instances.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub known_optimum: Option<f64>,
    /// The run's COCO data (benches with `coco = true`, problems with a known optimum).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coco: Option<crate::coco::CocoRunData>,
    /// What the run produced.
    #[serde(flatten)]
    pub result: RunResult,
}

impl RunRecord {
    /// Whether the run is multi-objective: it has a front (and, in a bench, its
    /// hypervolume with the problem's reference point).
    pub fn is_multi(&self) -> bool {
        self.result.hypervolume.is_some() || !self.result.front.is_empty()
    }

    /// The best cost, `+inf` when nothing was evaluated; on a per-run instance, its gap
    /// to the instance's optimum. For a multi-objective run minus the final front's
    /// hypervolume (lower is better, like a cost; 0 for a front outside the reference
    /// box), so that every statistic and test of the bench applies unchanged.
    pub fn final_cost(&self) -> f64 {
        if self.is_multi() {
            return -self.result.hypervolume.unwrap_or(0.0);
        }
        self.result.best_cost - self.offset()
    }

    /// The costs against evaluations, one point per improvement, as [`RunRecord::final_cost`]
    /// counts them (per-run offsets not removed): the trace, or for a multi-objective run
    /// minus the archive's hypervolume after each batch where it grew.
    pub fn cost_trace(&self) -> Vec<TracePoint> {
        if !self.is_multi() {
            return self.result.trace.clone();
        }
        let mut out: Vec<TracePoint> = Vec::new();
        for t in &self.result.front_trace {
            let c = -t.hypervolume.unwrap_or(0.0);
            if out.last().map_or(true, |l| c < l.best_cost) {
                out.push(TracePoint {
                    evaluations: t.evaluations,
                    best_cost: c,
                });
            }
        }
        out
    }

    /// What is subtracted from this run's costs to compare them with other runs: the
    /// instance's optimum for per-run instances, 0 otherwise.
    pub fn offset(&self) -> f64 {
        match (self.instance, self.known_optimum) {
            (Some(_), Some(f)) => f,
            _ => 0.0,
        }
    }
}

pub(crate) const CSV_HEADER: [&str; 12] = [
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
    "hypervolume",
];

pub(crate) fn csv_row(r: &RunRecord) -> Vec<String> {
    vec![
        r.problem.clone(),
        r.label.clone(),
        r.optimizer.clone(),
        r.run.to_string(),
        r.seed.to_string(),
        if r.result.best_cost.is_finite() {
            format!("{:e}", r.result.best_cost)
        } else {
            String::new()
        },
        r.result.evaluations.to_string(),
        r.result.iterations.to_string(),
        r.result.wall_s.to_string(),
        r.result.termination.as_str().to_string(),
        r.result
            .best_x
            .iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(" "),
        r.result
            .hypervolume
            .map_or(String::new(), |h| format!("{h:e}")),
    ]
}

/// Reads the complete records of a `runs.jsonl` (a line cut by an interruption is
/// dropped); none when the file does not exist.
pub(crate) fn read_records(path: &Path) -> std::io::Result<Vec<RunRecord>> {
    match std::fs::read_to_string(path) {
        Ok(s) => Ok(s
            .lines()
            .filter_map(|l| serde_json::from_str(l).ok())
            .collect()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
        Err(e) => Err(path_error("cannot read", path, &e)),
    }
}

/// The cells `(problem, optimiser, run)` of the plan that `done` does not hold yet, in
/// config order, each with its number `k` in that order (counting every cell, done or
/// not: the shard rule's `k`).
pub(crate) fn missing_cells(
    plan: &BenchPlan,
    done: &[RunRecord],
) -> Vec<(usize, (usize, usize, usize))> {
    let done: std::collections::HashSet<(&str, &str, usize)> = done
        .iter()
        .map(|r| (r.problem.as_str(), r.label.as_str(), r.run))
        .collect();
    let mut jobs = Vec::new();
    let mut k = 0;
    for (pi, (p, _)) in plan.problems.iter().enumerate() {
        for (oi, o) in plan.optimizers.iter().enumerate() {
            for run in 0..plan.raw.runs {
                if !done.contains(&(p.label.as_str(), o.label.as_str(), run)) {
                    jobs.push((k, (pi, oi, run)));
                }
                k += 1;
            }
        }
    }
    jobs
}

/// Runs one cell `(problem, optimiser, run)` of the plan: its record, or why it failed
/// (naming the cell).
pub(crate) fn run_cell(
    plan: &BenchPlan,
    (pi, oi, run): (usize, usize, usize),
) -> Result<RunRecord, String> {
    let (p, problem) = &plan.problems[pi];
    let (instance, problem) = match p.instance(run) {
        Some((i, q)) => (Some(*i), q),
        None => (None, problem),
    };
    let o = &plan.optimizers[oi];
    let seed = run_seed(plan.raw.master_seed, &p.label, run);
    let mut coco = match (plan.raw.coco, problem.known_optimum()) {
        (true, Some(fopt)) => {
            let f = crate::ioh::IohFunction::of_bench_problem(&p.name, &p.label, pi);
            let suite = if f.suite == "BBOB" { "bbob" } else { "tmdopt" };
            let inst = instance.unwrap_or_else(|| crate::ioh::instance_of(&p.params));
            Some(crate::coco::CocoRun::new(
                suite,
                f.id,
                problem.dim(),
                inst,
                fopt,
            ))
        }
        _ => None,
    };
    let result = build_optimizer(&o.name, &o.params, "optimizer")
        .map_err(|e| e.to_string())
        .and_then(|mut opt| {
            let mut exec = Executor::new(problem.as_ref(), plan.budget.clone(), seed)
                .reference_point(p.reference_point.clone());
            if let Some(log) = coco.as_mut() {
                exec = exec.log_evaluations(log);
            }
            exec.run(opt.as_mut()).map_err(|e| e.to_string())
        })
        .map_err(|e| format!("{} / {} run {run}: {e}", p.label, o.label))?;
    Ok(RunRecord {
        problem: p.label.clone(),
        label: o.label.clone(),
        optimizer: o.name.clone(),
        run,
        seed,
        instance,
        known_optimum: instance.and_then(|_| problem.known_optimum()),
        coco: coco.and_then(crate::coco::CocoRun::finish),
        result,
    })
}

/// Where finished runs go, from any thread: each record appended to `runs.jsonl` as one
/// complete line and flushed at once; and the first failure, after which no new cell
/// should start.
pub(crate) struct Sink<'a> {
    path: &'a Path,
    file: Mutex<std::fs::File>,
    failure: Mutex<Option<String>>,
}

impl<'a> Sink<'a> {
    /// Appends to `path` (which exists: the folder was prepared).
    pub(crate) fn open(path: &'a Path) -> std::io::Result<Self> {
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| path_error("cannot write", path, &e))?;
        Ok(Self {
            path,
            file: Mutex::new(file),
            failure: Mutex::new(None),
        })
    }

    /// Appends one record, given as its JSON (without the newline).
    pub(crate) fn append(&self, json: &[u8]) {
        let mut f = self.file.lock().expect("no panics hold it");
        let written = f
            .write_all(json)
            .and_then(|_| f.write_all(b"\n"))
            .and_then(|_| f.flush());
        drop(f);
        if let Err(e) = written {
            self.fail(path_error("cannot write", self.path, &e).to_string());
        }
    }

    /// Records why the bench stops (the first reason is kept).
    pub(crate) fn fail(&self, why: String) {
        self.failure
            .lock()
            .expect("no panics hold it")
            .get_or_insert(why);
    }

    /// Whether something failed.
    pub(crate) fn failed(&self) -> bool {
        self.failure.lock().expect("no panics hold it").is_some()
    }

    /// The first failure, if any, as the bench's error.
    pub(crate) fn finish(self) -> anyhow::Result<()> {
        match self.failure.into_inner().expect("no panics hold it") {
            Some(e) => anyhow::bail!(e),
            None => Ok(()),
        }
    }
}

/// Runs `jobs` in parallel, appending each record to `jsonl` as soon as it finishes.
/// `already` of `total` runs are done; the progress counts from there.
pub(crate) fn run_cells(
    plan: &BenchPlan,
    jobs: &[(usize, usize, usize)],
    already: usize,
    total: usize,
    jsonl: &Path,
    progress: Progress,
) -> anyhow::Result<()> {
    let bar = Counter::new(progress, "bench", total as u64, "runs", already as u64);
    let sink = Sink::open(jsonl)?;
    jobs.par_iter().for_each(|&cell| {
        if sink.failed() {
            return;
        }
        match run_cell(plan, cell) {
            Ok(rec) => sink.append(&serde_json::to_vec(&rec).expect("records serialise")),
            Err(e) => sink.fail(e),
        }
        bar.inc();
    });
    bar.finish();
    sink.finish()
}
