//! `tmdopt bench`: optimisers × problems × independent runs, with statistics, tables and
//! figures.
//!
//! Fairness: every optimiser gets the same budget (equal evaluations by default) and, for
//! a given problem and run index, the same seed (common random numbers), derived from the
//! master seed and the problem's label. Runs execute in parallel; each finished run is
//! appended at once to `runs.jsonl` (and `runs.csv`), so an interrupted bench keeps what
//! it finished and `--resume` skips it. Summaries are computed from the records only, so
//! a resumed bench summarises exactly like an uninterrupted one.

use std::path::PathBuf;

use crate::config::read_toml;
use crate::error::InputError;
use crate::output::{check_writable_dir, write_atomic};

mod config;
mod plots;
mod report;
mod runner;
mod summary;

pub use config::{run_seed, BenchPlan, RawBenchConfig};
pub use runner::RunRecord;
pub use summary::{summarise, SummaryRow};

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

/// Runs `tmdopt bench`.
pub fn bench(args: BenchArgs) -> anyhow::Result<i32> {
    let raw: RawBenchConfig = read_toml(&args.config)?;
    let origin = args.config.display().to_string();
    // Before any work: building the plan's problems can take a while.
    if !args.dry_run {
        check_writable_dir("--out", &args.out)?;
    }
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
        done = runner::read_records(&jsonl)?;
    }
    write_atomic(&manifest_path, manifest.as_bytes())?;
    // Rewrite the kept records cleanly (drops a line cut short by an interruption).
    let mut text = String::new();
    for r in &done {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    write_atomic(&jsonl, text.as_bytes())?;
    let jobs = runner::missing_cells(&plan, &done);
    let total = plan.problems.len() * plan.optimizers.len() * plan.raw.runs;
    runner::run_cells(&plan, &jobs, total - jobs.len(), &jsonl)?;

    let mut records = runner::read_records(&jsonl)?;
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
    records.sort_by_key(order);
    report::write_runs_csv(&args.out, &records)?;
    let summary = summarise(&plan, &records);
    report::write_summary(&args.out, &plan, &summary)?;
    plots::write_plots(&args.out, &plan, &records)?;
    eprintln!(
        "bench: {} runs ({} new) written to {}",
        records.len(),
        jobs.len(),
        args.out.display()
    );
    Ok(0)
}
