//! Command line: parse (clap), validate (config `check`), run. Exit codes: 0 success,
//! 1 a run that failed while running (its best result is still reported), 2 bad input.

use std::path::PathBuf;

use clap::{CommandFactory as _, Parser, Subcommand};
use tmdopt_algorithms::{Executor, Termination};

use crate::config::RawRunConfig;
use crate::error::InputError;
use crate::output::{
    check_writable_dir, check_writable_file, claim_out_dir, trace_csv, write_atomic, RunReport,
};
use crate::progress::{Progress, ProgressArgs, ProgressObserver};
use crate::registry;

/// Tuned-mass-damper optimisation for road bridges, on a general metaheuristic framework.
#[derive(Debug, Parser)]
#[command(name = "tmdopt", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// The most memory a model may ask for (16G, 512M, bytes), checked before it is
    /// allocated; also TMDOPT_MAX_MEMORY. Default 8G.
    #[arg(long, global = true, value_name = "SIZE", value_parser = tmdopt_problems::memory::parse_size)]
    pub max_memory: Option<u64>,
}

/// Subcommands. Flag values may be negative numbers (`--speed -5` reaches the check that
/// says what is wrong with it, instead of being taken for a flag).
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one optimiser on one problem, as a TOML config says.
    #[command(allow_negative_numbers = true)]
    Run(RunArgs),
    /// Evaluate a config's problem at the points of a CSV file (one cost per line).
    #[command(allow_negative_numbers = true)]
    Evaluate(crate::evaluate::EvaluateArgs),
    /// Simulate one crossing of the bridge (the paper case without arguments).
    #[command(allow_negative_numbers = true, after_help = crate::simulate::out_help())]
    Simulate(crate::simulate::SimulateArgs),
    /// Judge a TMD design before building it: response against speed with and without
    /// it, detuning, fresh roads (road bridges) or the HSLM envelope (rail), a verdict.
    #[command(allow_negative_numbers = true)]
    Assess(crate::assess::AssessArgs),
    /// Classical TMD designs: Den Hartog and Warburton for a bridge (the paper's, or the
    /// one of --config), also Sadek and Tsai–Lin for a building config.
    #[command(allow_negative_numbers = true)]
    Design(crate::design::DesignArgs),
    /// Benchmark optimisers × problems × runs: runs.csv/jsonl, summary.csv/md, figures.
    #[command(after_help = crate::bench::OUT_HELP)]
    Bench(crate::bench::BenchArgs),
    /// Run a whole case study (`paper`) and write its report, figures and results.
    #[command(allow_negative_numbers = true)]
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
    /// Write result.json and trace.csv into this folder. A folder holding another run's
    /// result (another config or seed) is refused unless --force.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the results of another run in --out.
    #[arg(long, requires = "out")]
    pub force: bool,
    /// Append the run to an IOHprofiler log in DIR (IOHanalyzer's format: one JSON file
    /// per function, a data folder per function; see docs/OUTPUTS.md).
    #[arg(long, value_name = "DIR")]
    pub ioh: Option<PathBuf>,
    /// Append the run to COCO's experiment data in DIR, the folder of this optimiser (as
    /// `cocoex.Observer("bbob")` writes it; `python -m cocopp DIR` reads it). For
    /// problems with a known optimum (BBOB); not with --resume.
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    pub coco: Option<PathBuf>,
    /// Save the run's state to FILE every `--checkpoint-every` iterations and on Ctrl-C
    /// (atomically). Every optimiser of `tmdopt list` supports it unless it says
    /// "no checkpoints".
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Iterations between checkpoints (at least 1).
    #[arg(long, default_value_t = 10)]
    pub checkpoint_every: u64,
    /// Continue the run saved in FILE (same config and seed); the result is the one of
    /// the uninterrupted run.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Progress on standard error.
    #[command(flatten)]
    pub progress: ProgressArgs,
}

/// Entry point of the binary; returns the process exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    // MPI (feature `mpi`, under a launcher) lives until every output is written.
    let outcome = {
        let _session = crate::cluster::start();
        dispatch(cli)
    };
    match outcome {
        Ok(code) => code,
        // A reader that closed the pipe (`| head`) ends the program quietly, as ripgrep.
        Err(e) if matches!(e.downcast_ref(), Some(crate::stdout::StdoutError::Closed)) => 0,
        // Every rank checks the same input: rank 0 says what is wrong and its exit code 2
        // is the job's. The other ranks leave quietly with 0: a launcher aborts the job at
        // the first non-zero exit, which could otherwise kill rank 0 before its message.
        Err(e) if crate::cluster::is_worker() && e.downcast_ref::<InputError>().is_some() => 0,
        Err(e) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                errln!("error: {input}");
                2
            } else {
                errln!("error: {e:#}");
                1
            }
        }
    }
}

/// clap's own errors (unknown flag, missing or unparsable value) on one line like every
/// other input error, exit code 2: clap's first paragraph with its lines joined, and
/// where to read more. Help and version go out as clap writes them.
fn usage_error(e: &clap::Error) -> i32 {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return e.exit_code();
    }
    let text = e.render().to_string();
    let first = text.split("\n\n").next().unwrap_or_default();
    let line: Vec<&str> = first
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    // The subcommand whose help to read: the first word naming one.
    let cmd = Cli::command();
    let help = std::env::args()
        .skip(1)
        .find(|a| cmd.get_subcommands().any(|s| s.get_name() == a))
        .map_or("tmdopt --help".to_string(), |s| {
            format!("tmdopt {s} --help")
        });
    errln!("{}; see `{help}`", line.join(" "));
    2
}

fn dispatch(cli: Cli) -> anyhow::Result<i32> {
    crate::environment::apply(cli.max_memory)?;
    // Under MPI only `run` and `bench` use the other ranks; rank 0 does the rest.
    let shared = matches!(
        &cli.command,
        Command::Run(_) | Command::Bench(crate::bench::BenchArgs { action: None, .. })
    );
    if crate::cluster::is_worker() && !shared {
        return Ok(0);
    }
    match cli.command {
        Command::Run(args) => run(args),
        Command::Evaluate(args) => crate::evaluate::evaluate(args),
        Command::Simulate(args) => crate::simulate::simulate(args),
        Command::Design(args) => crate::design::design_cmd(args),
        Command::Assess(args) => crate::assess::assess(args),
        Command::Study(args) => crate::study::study(args),
        Command::Bench(args) => crate::bench::bench(args),
        Command::List => {
            out!("{}", registry::list())?;
            Ok(0)
        }
    }
}

/// The output places of `run`, checked before any work.
fn check_outputs(args: &RunArgs) -> Result<(), InputError> {
    if let Some(dir) = &args.out {
        check_writable_dir("--out", dir)?;
    }
    if let Some(dir) = &args.ioh {
        check_writable_dir("--ioh", dir)?;
    }
    if let Some(dir) = &args.coco {
        check_writable_dir("--coco", dir)?;
    }
    if let Some(path) = &args.checkpoint {
        check_writable_file("--checkpoint", path)?;
    }
    Ok(())
}

fn run(args: RunArgs) -> anyhow::Result<i32> {
    let mut raw: RawRunConfig =
        crate::config::read_config(&args.config, crate::config::FileKind::Run, "run")?;
    if let Some(seed) = args.seed {
        raw.seed = seed;
    }
    if args.checkpoint_every == 0 {
        return Err(InputError::new(
            "--checkpoint-every: must be at least 1 (iterations between checkpoints), got 0",
        )
        .into());
    }
    let progress = Progress::of(args.progress)?;
    let worker = crate::cluster::is_worker();
    // Outputs are checked before any work (building a robust problem already takes
    // seconds), so that an unwritable place fails at once; by rank 0 only under MPI.
    if !worker {
        check_outputs(&args)?;
        if let Some(dir) = &args.out {
            let identity = [("config", serde_json::to_value(&raw)?)];
            claim_out_dir(dir, "result.json", &identity, args.force)?;
        }
    }
    let origin = args.config.display().to_string();
    let mut cfg = raw
        .check()
        .map_err(|e| crate::config::in_file(&args.config, e))?;
    #[cfg(feature = "mpi")]
    if worker {
        return crate::cluster::serve(cfg.problem.as_ref());
    }
    // On rank 0 of several, batches go to every rank (and the workers stop when this
    // goes out of scope, on every path out of `run`).
    let evaluation = crate::cluster::Evaluation::of(cfg.problem.as_ref());
    for w in &cfg.warnings {
        errln!("warning: {origin}: {w}");
    }
    let resume = match &args.resume {
        None => None,
        Some(path) => Some(crate::checkpoint::read(path, &cfg.raw)?),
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
            let written = crate::checkpoint::to_text(&raw_for_ck, c)
                .map_err(anyhow::Error::from)
                .and_then(|text| write_atomic(path, text.as_bytes()).map_err(Into::into));
            if let Err(e) = written {
                write_error = Some(format!("{e:#}"));
            }
        }
    };
    for w in cfg.problem.warnings() {
        errln!("warning: {w}");
    }
    let mut progress = ProgressObserver::new(
        &format!("{} on {}", cfg.optimizer_name, cfg.problem_name),
        progress,
    );
    let multi = cfg.problem.objectives() > 1;
    if multi && args.ioh.is_some() {
        return Err(InputError::new(format!(
            "--ioh: IOHprofiler logs are for one objective; {} has {}",
            cfg.problem_name,
            cfg.problem.objectives()
        ))
        .into());
    }
    let mut coco = crate::coco::for_run(args.coco.as_deref(), &cfg)?;
    let mut exec = Executor::new(evaluation.problem(), cfg.budget.clone(), cfg.raw.seed)
        .reference_point(cfg.raw.reference_point.clone())
        .observe(&mut progress);
    if let Some(log) = coco.as_mut() {
        exec = exec.log_evaluations(log);
    }
    if args.checkpoint.is_some() {
        exec = exec
            .checkpoint_every(args.checkpoint_every, &mut sink)
            .interrupt_on(&interrupted);
    }
    if let Some(ck) = resume {
        exec = exec.resume_from(ck);
    }
    let mut result = exec
        .run(cfg.optimizer.as_mut())
        .map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    if let Some(t) = evaluation.traffic() {
        errln!("{t}");
    }
    if multi {
        crate::front::complete(&mut result)?;
    }
    if let Some(e) = write_error {
        anyhow::bail!(e);
    }
    let report = RunReport::new(&cfg, &result);
    let json = report.to_json()?;
    if let Some(dir) = &args.out {
        if multi {
            crate::front::write_files(dir, cfg.problem.as_ref(), &result)?;
        } else {
            write_atomic(&dir.join("trace.csv"), &trace_csv(&result.trace)?)?;
        }
        crate::run_report::write(dir, &cfg, &result, &report)?;
        // The index last: a failure before it leaves the folder's previous result.json
        // (or none), never one describing files that were not written.
        write_atomic(&dir.join("result.json"), json.as_bytes())?;
    }
    if let Some(dir) = &args.ioh {
        crate::ioh::write_run(dir, &cfg, &result)?;
    }
    if let (Some(dir), Some(log)) = (&args.coco, coco) {
        crate::coco::finish_run(dir, &cfg, log)?;
    }
    if args.json {
        outln!("{json}")?;
    } else if multi {
        out!("{}", crate::front::text(&cfg, &result))?;
    } else {
        outln!(
            "problem      {} (dim {})",
            cfg.problem_name,
            cfg.problem.dim()
        )?;
        outln!("optimizer    {}", cfg.optimizer_name)?;
        outln!("seed         {}", cfg.raw.seed)?;
        outln!("best cost    {:.10e}", result.best_cost)?;
        if let (Some(f), Some(v)) = (result.feasible, result.max_violation) {
            outln!(
                "feasible     {} (largest violation {v:.3e})",
                ["no", "yes"][f as usize]
            )?;
        }
        if let Some(opt) = cfg.problem.known_optimum() {
            outln!(
                "optimum      {opt:.10e} (best - optimum = {:.3e})",
                result.best_cost - opt
            )?;
        }
        let names = cfg.problem.variable_names();
        let units = cfg.problem.variable_units();
        for (i, v) in result.best_x.iter().enumerate() {
            let unit = units.get(i).copied().unwrap_or("");
            outln!(
                "  {:<10} {} {unit}",
                names.get(i).map_or("?", |n| n.as_str()),
                crate::text::number(*v)
            )?;
        }
        for line in crate::text::detail_lines(&report.metrics) {
            outln!("  {line}")?;
        }
        outln!("evaluations  {}", result.evaluations)?;
        outln!("iterations   {}", result.iterations)?;
        outln!("wall time    {:.3} s", result.wall_s)?;
        outln!("termination  {}", result.termination.as_str())?;
    }
    let setup = cfg.problem.warnings();
    for w in crate::text::warnings_of(&report.metrics) {
        if !setup.contains(&w) {
            errln!("warning: {w}");
        }
    }
    for a in &report.at_bounds {
        errln!(
            "warning: {} = {} is at its {} bound; the optimum may lie beyond it",
            a.variable,
            crate::text::number(a.value),
            match a.bound {
                tmdopt_algorithms::BoundSide::Lower => "lower",
                tmdopt_algorithms::BoundSide::Upper => "upper",
            }
        );
    }
    if result.feasible == Some(false) {
        errln!("warning: no evaluated point was feasible; best_x is the least violating one");
    }
    if let Some(e) = &result.error {
        errln!("error: run stopped: {e} (best result so far reported)");
    }
    Ok(match result.termination {
        Termination::ProblemError | Termination::OptimizerError => 1,
        Termination::Interrupted => {
            if let Some(p) = &args.checkpoint {
                errln!("interrupted; continue with: --resume {}", p.display());
            }
            130
        }
        _ => 0,
    })
}
