//! Command line: parse (clap), validate (config `check`), run. Exit codes: 0 success,
//! 1 a run that failed while running (its best result is still reported), 2 bad input.

use std::path::PathBuf;

use anyhow::Context as _;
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
    Design(crate::simulate::DesignArgs),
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
        Command::Design(args) => crate::simulate::design_cmd(args),
        Command::Study(args) => crate::study::study(args),
        Command::List => {
            println!("optimizers:");
            for o in registry::optimizers() {
                println!("  {:<14} {}", o.name, o.summary);
            }
            println!("problems:");
            for (n, d) in registry::problem_names() {
                println!("  {n:<24} {d}");
            }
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
    let mut progress = ProgressObserver::new(
        &format!("{} on {}", cfg.optimizer_name, cfg.problem_name),
        true,
    );
    let result = Executor::new(cfg.problem.as_ref(), cfg.budget.clone(), cfg.raw.seed)
        .observe(&mut progress)
        .run(cfg.optimizer.as_mut())
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    let report = RunReport::new(
        &cfg.raw,
        &cfg.problem_name,
        &cfg.optimizer_name,
        cfg.problem.dim(),
        cfg.problem.known_optimum(),
        &result,
        if result.best_x.is_empty() {
            Vec::new()
        } else {
            cfg.problem.metrics(&result.best_x)
        },
    );
    let json = serde_json::to_string_pretty(&report)?;
    if let Some(dir) = &args.out {
        write_atomic(&dir.join("result.json"), json.as_bytes())
            .with_context(|| format!("writing {}", dir.join("result.json").display()))?;
        write_atomic(&dir.join("trace.csv"), &trace_csv(&result.trace))
            .with_context(|| format!("writing {}", dir.join("trace.csv").display()))?;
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
        println!("best x       {:?}", result.best_x);
        println!("evaluations  {}", result.evaluations);
        println!("iterations   {}", result.iterations);
        println!("wall time    {:.3} s", result.wall_s);
        println!("termination  {}", result.termination.as_str());
    }
    if let Some(e) = &result.error {
        eprintln!("error: run stopped: {e} (best result so far reported)");
    }
    Ok(
        if result.termination == Termination::ProblemError
            || result.termination == Termination::OptimizerError
        {
            1
        } else {
            0
        },
    )
}
