//! `tmdopt bench`: optimisers × problems × independent runs, with statistics, tables and
//! figures.
//!
//! Fairness: every optimiser gets the same budget (equal evaluations by default) and, for
//! a given problem and run index, the same seed (common random numbers), derived from the
//! master seed and the problem's label. Runs execute in parallel; each finished run is
//! appended at once to `runs.jsonl` (and `runs.csv`), so an interrupted bench keeps what
//! it finished and `--resume` skips it. Summaries are computed from the records only, so
//! a resumed bench summarises exactly like an uninterrupted one. An output folder that
//! already holds runs is refused unless `--resume` (same config) or `--force` (`folder`).

use std::path::PathBuf;

use crate::cluster::Role;
use crate::error::InputError;
use crate::output::check_writable_dir;

mod coco;
pub mod config;
mod ert;
mod estimate;
mod folder;
mod ioh;
mod layout;
mod plots;
#[cfg(feature = "mpi")]
mod queue;
mod report;
mod runner;
mod shard;
mod summary;

pub use config::{run_seed, BenchPlan, RawBenchConfig};
pub use runner::RunRecord;
pub use shard::Shard;
pub use summary::{summarise, SummaryRow};

/// What `tmdopt bench --help` says about the output folder.
pub const OUT_HELP: &str = "\
Output folder: OUT/bench-config.json records the config; each finished run is appended to
OUT/runs.jsonl at once; at the end OUT/report.html shows the summary, aRT (ert.csv),
ECDFs and figures. With `ioh = true` in the config, OUT/ioh/LABEL/ holds the
IOHprofiler log of each optimiser (IOHanalyzer reads it); with `coco = true`,
OUT/coco/LABEL/ its COCO data (`python -m cocopp OUT/coco/*`). A folder that already holds runs is refused (exit code 2) unless
  --resume  it holds runs of the same config: keep them and do only the missing ones;
  --force   remove the runs, summaries and figures there and start afresh.
A folder holding another bench (its bench-config.json records a different config, or
runs.jsonl has runs without one) can only be started afresh with --force.
With --shard I/N (job arrays: I = 0..N-1), only cells k with k mod N = I (config order:
problem, optimiser, run) are run, with the unsharded bench's seeds, into
OUT/shard-I-of-N/ only; `tmdopt bench merge --out OUT` then checks that the shards cover
every cell once and writes every output of the unsharded bench.";

/// Flags of `tmdopt bench`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchArgs {
    /// Bench config (TOML).
    #[arg(long, required = true)]
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Keep the runs already in OUT/runs.jsonl and do only the missing ones (the same
    /// config only).
    #[arg(long)]
    pub resume: bool,
    /// Start afresh in an OUT that already holds runs (of this or another bench),
    /// removing them.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Run only shard I of N (0 <= I < N) into OUT/shard-I-of-N/; `tmdopt bench merge`
    /// joins the shards.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Check the config and print the plan; run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Progress on standard error.
    #[command(flatten)]
    pub progress: crate::progress::ProgressArgs,
    /// `merge`: join the shards of a bench.
    #[command(subcommand)]
    pub action: Option<BenchAction>,
}

/// Subcommands of `tmdopt bench`.
#[derive(Debug, clap::Subcommand)]
pub enum BenchAction {
    /// Join the shards of a sharded bench (`--shard I/N`): check that they are of one
    /// config and hold every cell exactly once, then write the runs, summary, tables,
    /// figures and IOHprofiler logs of the unsharded bench.
    Merge(MergeArgs),
}

/// Flags of `tmdopt bench merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Where the merged bench is written.
    #[arg(long)]
    pub out: PathBuf,
    /// Shard folders (OUT/shard-I-of-N), or folders holding them; OUT's own shard
    /// folders when none is given.
    #[arg(value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
}

/// Runs `tmdopt bench`.
pub fn bench(args: BenchArgs) -> anyhow::Result<i32> {
    if let Some(BenchAction::Merge(m)) = args.action {
        return merge(m);
    }
    let (Some(config), Some(out)) = (args.config, args.out) else {
        return Err(InputError::new(
            "bench: --config and --out are required (or `bench merge`); see `tmdopt bench --help`",
        )
        .into());
    };
    let role = crate::cluster::role();
    let raw: RawBenchConfig =
        crate::config::read_config(&config, crate::config::FileKind::Bench, "bench")?;
    let origin = config.display().to_string();
    let progress = crate::progress::Progress::of(args.progress)?;
    let dir = args.shard.map_or(out.clone(), |s| s.dir(&out));
    // Before any work: building the plan's problems can take a while.
    if !args.dry_run && role != Role::Worker {
        check_writable_dir("--out", &dir)?;
    }
    let plan = raw
        .check()
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    #[cfg(feature = "mpi")]
    if role == Role::Worker {
        return if args.dry_run {
            Ok(0)
        } else {
            queue::work(&plan)
        };
    }
    for w in &plan.warnings {
        errln!("warning: {origin}: {w}");
    }
    let total = plan.problems.len() * plan.optimizers.len() * plan.raw.runs;
    let owned = |k: usize| args.shard.map_or(true, |s| s.owns(k));
    let cells = (0..total).filter(|&k| owned(k)).count();
    if args.dry_run {
        let share = args.shard.map_or(String::new(), |s| {
            format!("; shard {s} runs {cells} of them")
        });
        outln!(
            "{origin}: {} problems x {} optimisers x {} runs = {total} runs{share}",
            plan.problems.len(),
            plan.optimizers.len(),
            plan.raw.runs,
        )?;
        outln!(
            "{origin}: {}",
            estimate::line(&plan, owned, rayon::current_num_threads())
        )?;
        return Ok(0);
    }
    let done = folder::prepare(&dir, &plan.raw, args.shard, args.resume, args.force)?;
    let jsonl = dir.join(layout::RECORDS);
    let jobs: Vec<_> = runner::missing_cells(&plan, &done)
        .into_iter()
        .filter(|&(k, _)| owned(k))
        .map(|(_, cell)| cell)
        .collect();
    match role {
        #[cfg(feature = "mpi")]
        Role::Root { .. } => {
            queue::hand_out(&plan, &jobs, cells - jobs.len(), cells, &jsonl, progress)?
        }
        _ => runner::run_cells(&plan, &jobs, cells - jobs.len(), cells, &jsonl, progress)?,
    }
    if let Some(s) = args.shard {
        errln!(
            "bench: shard {s}: {cells} runs ({} new) written to {}; when every shard is done: tmdopt bench merge --out {}",
            jobs.len(),
            dir.display(),
            out.display()
        );
        return Ok(0);
    }
    let mut records = runner::read_records(&jsonl)?;
    in_config_order(&plan, &mut records);
    finish(&out, &plan, &records)?;
    errln!(
        "bench: {} runs ({} new) written to {}",
        records.len(),
        jobs.len(),
        out.display()
    );
    Ok(0)
}

/// Runs `tmdopt bench merge`.
fn merge(args: MergeArgs) -> anyhow::Result<i32> {
    // The shards first: a merge that cannot happen leaves no folder behind.
    let (plan, mut records) = shard::gather(&args.out, &args.shards)?;
    check_writable_dir("--out", &args.out)?;
    in_config_order(&plan, &mut records);
    folder::prepare_merge(&args.out, &plan.raw, &records)?;
    finish(&args.out, &plan, &records)?;
    errln!(
        "bench merge: {} runs written to {}",
        records.len(),
        args.out.display()
    );
    Ok(0)
}

/// Sorts records into config order: problem, then optimiser, as the config lists them,
/// then run.
fn in_config_order(plan: &BenchPlan, records: &mut [RunRecord]) {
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
}

/// Everything a bench writes from its records (in config order): runs.csv, the figures,
/// the IOHprofiler logs and the summary, last.
fn finish(out: &std::path::Path, plan: &BenchPlan, records: &[RunRecord]) -> anyhow::Result<()> {
    report::write_runs_csv(out, records)?;
    plots::write_plots(out, plan, records)?;
    if plan.raw.ioh {
        ioh::write_logs(out, plan, records)?;
    }
    if plan.raw.coco {
        coco::write_experiments(out, plan, records)?;
    }
    let performance = ert::measures(plan, records);
    ert::write_ert_csv(out, plan, &performance)?;
    let ecdfs = ert::write_ecdf_figures(out, plan, &performance)?;
    // The summary (summary.md names the figures) last: a failure before it leaves no
    // summary of files that were not written.
    let summary = summarise(plan, records);
    let md = report::write_summary(out, plan, &summary)?;
    report::write_html(out, plan, records, &md, &performance, &ecdfs)?;
    Ok(())
}
