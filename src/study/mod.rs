//! `tmdopt study NAME`: whole case studies, end to end, with a report.
//!
//! - `paper` ([`paper`]): the source paper's case study at 90 and 50 km/h, classical
//!   designs, out-of-sample checks, and the robust design of docs/MODEL.md §6 ([`robust`]).
//! - `pareto` ([`pareto`]): the fronts of TMD mass vs robust d_max vs stroke of
//!   scenarios 1–3.
//! - `rail` ([`rail`]): the rail example's TMD optimised under moving forces, moving
//!   forces with EN 1991-2's Δζ and train–bridge interaction, each evaluated under
//!   interaction.
//!
//! [`report`] writes `report.md` and the typed `results.json`; [`figures`] the SVGs;
//! [`recommend`] chooses the design to build.

use std::path::PathBuf;

use tmdopt_algorithms::{Budget, Executor, Problem, RunResult};

use crate::error::InputError;
use crate::progress::{Progress, ProgressArgs, ProgressObserver};
use crate::registry::build_optimizer;

pub mod figures;
pub mod paper;
pub mod pareto;
pub mod rail;
pub mod recommend;
pub mod report;
pub mod robust;
mod rows;

/// A study `tmdopt study` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StudyName {
    /// The source paper's case study (docs/MODEL.md §4–§6).
    Paper,
    /// TMD mass vs robust d_max vs stroke fronts of scenarios 1–3 (NSGA-II).
    Pareto,
    /// The rail example's TMD under moving forces, Δζ and train–bridge interaction.
    Rail,
}

/// Flags of `tmdopt study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Which study.
    #[arg(value_enum, ignore_case = true, default_value = "paper")]
    pub name: StudyName,
    /// Output folder. Defaults to `study-NAME` (`study-paper`, `study-pareto`,
    /// `study-rail`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Small budgets for a first look or CI (the report says so).
    #[arg(long)]
    pub quick: bool,
    /// Seed of every optimisation run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Overwrite another study's results in the output folder (one of another seed or
    /// budget is refused without it).
    #[arg(long)]
    pub force: bool,
    /// Progress on standard error.
    #[command(flatten)]
    pub progress: ProgressArgs,
}

impl StudyArgs {
    /// What the study's results record of its arguments: a folder holding other values is
    /// another study's ([`crate::output::claim_out_dir`]).
    pub fn identity(&self) -> [(&'static str, serde_json::Value); 2] {
        [
            ("seed", serde_json::Value::from(self.seed)),
            ("quick", serde_json::Value::from(self.quick)),
        ]
    }

    /// The output folder: `--out`, or `study-NAME`.
    pub fn out_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            PathBuf::from(match self.name {
                StudyName::Paper => "study-paper",
                StudyName::Pareto => "study-pareto",
                StudyName::Rail => "study-rail",
            })
        })
    }
}

/// Runs `tmdopt study`.
pub fn study(args: StudyArgs) -> anyhow::Result<i32> {
    match args.name {
        StudyName::Paper => paper::run(&args, Progress::of(args.progress)?),
        StudyName::Pareto => pareto::run(&args, Progress::of(args.progress)?),
        StudyName::Rail => rail::run(&args, Progress::of(args.progress)?),
    }
}

/// One optimisation run with `population` agents and `iterations` iterations, showing
/// `progress`, from the problem's initial points; a failed evaluation is an error.
pub(crate) fn optimise(
    p: &dyn Problem,
    optimizer: &str,
    population: usize,
    iterations: u64,
    seed: u64,
    label: &str,
    progress: Progress,
) -> anyhow::Result<RunResult> {
    let mut params = toml::Table::new();
    params.insert("population".into(), toml::Value::Integer(population as i64));
    let mut opt = build_optimizer(optimizer, &params, "optimizer")?;
    // As `run` does: a problem's own starting designs (`seed_classical`) come first.
    opt.set_initial_points(p.initial_points());
    let budget = Budget {
        max_iterations: Some(iterations),
        ..Default::default()
    }
    .check()
    .map_err(|e| InputError::algo("budget", e))?;
    let mut bar = ProgressObserver::new(label, progress);
    let r = Executor::new(p, budget, seed)
        .observe(&mut bar)
        .run(opt.as_mut())?;
    if let Some(e) = &r.error {
        anyhow::bail!("{label}: {e}");
    }
    Ok(r)
}
