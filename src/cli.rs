//! Command line: parse (clap), validate (config `check`), run. Exit codes: 0 success,
//! 1 a run that failed while running (its best result is still reported), 2 bad input.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use tmdopt_algorithms::{Executor, Termination};

use crate::config::{read_toml, RawRunConfig};
use crate::error::InputError;
use crate::output::{trace_csv, write_atomic, RunReport};
use crate::progress::ProgressObserver;
use crate::registry;

/// Tuned-mass-damper optimisation for road bridges, on a general metaheuristic framework.
#[derive(Debug, Parser)]
#[command(name = "tmdopt", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one optimiser on one problem, as a TOML config says.
    Run(RunArgs),
    /// Simulate one crossing of the bridge (the paper case without arguments).
    Simulate(crate::simulate::SimulateArgs),
    /// Classical TMD design (Den Hartog, Warburton) for the paper's bridge.
    Design(crate::design::DesignArgs),
    /// Benchmark optimisers × problems × runs: runs.csv/jsonl, summary.csv/md, figures.
    Bench(crate::bench::BenchArgs),
    /// Run a whole case study (`paper`) and write its report, figures and results.
    Study(crate::study::StudyArgs),
    /// List the optimisers and problems a config can name.
    List,
}

/// `tmdopt run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Config file (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Seed, overriding the config's `seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Write result.json and trace.csv into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Save the run's state to FILE every `--checkpoint-every` iterations and on Ctrl-C
    /// (atomically). Every optimiser of `tmdopt list` supports it unless it says
    /// "no checkpoints".
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Iterations between checkpoints.
    #[arg(long, default_value_t = 10)]
    pub checkpoint_every: u64,
    /// Continue the run saved in FILE (same config and seed); the result is the one of
    /// the uninterrupted run.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
}

/// A checkpoint file: the run's config and its [`tmdopt_algorithms::Checkpoint`].
#[derive(serde::Serialize, serde::Deserialize)]
struct CheckpointFile {
    tmdopt_version: String,
    config: RawRunConfig,
    checkpoint: tmdopt_algorithms::Checkpoint,
}

/// Entry point of the binary; returns the process exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                eprintln!("error: {input}");
                2
            } else {
                eprintln!("error: {e:#}");
                1
            }
        }
    }
}

fn dispatch(cli: Cli) -> anyhow::Result<i32> {
    match cli.command {
        Command::Run(args) => run(args),
        Command::Simulate(args) => crate::simulate::simulate(args),
        Command::Design(args) => crate::design::design_cmd(args),
        Command::Study(args) => crate::study::study(args),
        Command::Bench(args) => crate::bench::bench(args),
        Command::List => {
            print!("{}", registry::list());
            Ok(0)
        }
    }
}

fn run(args: RunArgs) -> anyhow::Result<i32> {
    let mut raw: RawRunConfig = read_toml(&args.config)?;
    if let Some(seed) = args.seed {
        raw.seed = seed;
    }
    let origin = args.config.display().to_string();
    let mut cfg = raw
        .check()
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    let resume = match &args.resume {
        None => None,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                InputError::new(format!("--resume: {}: cannot read: {e}", path.display()))
            })?;
            let file: CheckpointFile = serde_json::from_str(&text).map_err(|e| {
                InputError::new(format!(
                    "--resume: {}: not a tmdopt checkpoint: {e}",
                    path.display()
                ))
            })?;
            if serde_json::to_value(&file.config)? != serde_json::to_value(&cfg.raw)? {
                return Err(InputError::new(format!(
                    "--resume: {} was written for another config or seed",
                    path.display()
                ))
                .into());
            }
            Some(file.checkpoint)
        }
    };
    let interrupted = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    if args.checkpoint.is_some() {
        let flag = interrupted.clone();
        // A second Ctrl-C while the first is being handled ends the process at once.
        let _ = ctrlc::set_handler(move || {
            if flag.swap(true, std::sync::atomic::Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    }
    let mut write_error: Option<String> = None;
    let ck_path = args.checkpoint.clone();
    let raw_for_ck = cfg.raw.clone();
    let mut sink = |c: &tmdopt_algorithms::Checkpoint| {
        if let Some(path) = &ck_path {
            let file = CheckpointFile {
                tmdopt_version: crate::VERSION.into(),
                config: raw_for_ck.clone(),
                checkpoint: c.clone(),
            };
            let text = serde_json::to_string(&file).expect("checkpoints serialise");
            if let Err(e) = write_atomic(path, text.as_bytes()) {
                write_error = Some(e.to_string());
            }
        }
    };
    for w in cfg.problem.warnings() {
        eprintln!("warning: {w}");
    }
    let mut progress = ProgressObserver::new(
        &format!("{} on {}", cfg.optimizer_name, cfg.problem_name),
        true,
    );
    let mut exec = Executor::new(cfg.problem.as_ref(), cfg.budget.clone(), cfg.raw.seed)
        .observe(&mut progress);
    if args.checkpoint.is_some() {
        exec = exec
            .checkpoint_every(args.checkpoint_every, &mut sink)
            .interrupt_on(&interrupted);
    }
    if let Some(ck) = resume {
        exec = exec.resume_from(ck);
    }
    let result = exec
        .run(cfg.optimizer.as_mut())
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    if let Some(e) = write_error {
        anyhow::bail!(e);
    }
    let report = RunReport::new(&cfg, &result);
    let json = serde_json::to_string_pretty(&report)?;
    if let Some(dir) = &args.out {
        write_atomic(&dir.join("result.json"), json.as_bytes())?;
        write_atomic(&dir.join("trace.csv"), &trace_csv(&result.trace)?)?;
    }
    if args.json {
        println!("{json}");
    } else {
        println!(
            "problem      {} (dim {})",
            cfg.problem_name,
            cfg.problem.dim()
        );
        println!("optimizer    {}", cfg.optimizer_name);
        println!("seed         {}", cfg.raw.seed);
        println!("best cost    {:.10e}", result.best_cost);
        let names = cfg.problem.variable_names();
        let units = cfg.problem.variable_units();
        for (i, v) in result.best_x.iter().enumerate() {
            let unit = units.get(i).copied().unwrap_or("");
            println!(
                "  {:<10} {} {unit}",
                names.get(i).map_or("?", |n| n.as_str()),
                crate::text::number(*v)
            );
        }
        for line in crate::text::detail_lines(&report.metrics) {
            println!("  {line}");
        }
        println!("evaluations  {}", result.evaluations);
        println!("iterations   {}", result.iterations);
        println!("wall time    {:.3} s", result.wall_s);
        println!("termination  {}", result.termination.as_str());
    }
    let setup = cfg.problem.warnings();
    for w in crate::text::warnings_of(&report.metrics) {
        if !setup.contains(&w) {
            eprintln!("warning: {w}");
        }
    }
    for a in &report.at_bounds {
        eprintln!(
            "warning: {} = {} is at its {} bound; the optimum may lie beyond it",
            a.variable,
            crate::text::number(a.value),
            match a.bound {
                tmdopt_algorithms::BoundSide::Lower => "lower",
                tmdopt_algorithms::BoundSide::Upper => "upper",
            }
        );
    }
    if let Some(e) = &result.error {
        eprintln!("error: run stopped: {e} (best result so far reported)");
    }
    Ok(match result.termination {
        Termination::ProblemError | Termination::OptimizerError => 1,
        Termination::Interrupted => {
            if let Some(p) = &args.checkpoint {
                eprintln!("interrupted; continue with: --resume {}", p.display());
            }
            130
        }
        _ => 0,
    })
}
