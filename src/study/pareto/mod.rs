//! `tmdopt study pareto`: how much TMD mass the paper bridge needs, and what each extra
//! tonne buys. For scenarios 1–3 (docs/MODEL.md §4 layouts) NSGA-II finds the front of total TMD
//! mass (0.5–10% of the bridge's mass) against the mean d_max over the robust sample of
//! `configs/paper-robust.toml` (random bridge, truck, speed and road) and the largest
//! TMD stroke over the sample. The report gives the fronts (figures), each front's knee,
//! the smallest mass whose design keeps DAF ≤ 1.281 on 95% of a fresh validation sample,
//! and where the paper's 3% scenario-1 design sits against the front.

mod report;

use serde::Serialize;
use tmdopt_algorithms::{Budget, Executor, FrontPoint, OptimizerConfig, Problem};
use tmdopt_problems::bridge::config::BridgeTmdConfig;

use crate::error::InputError;
use crate::output::{check_writable_dir, claim_out_dir, write_atomic};
use crate::progress::{Progress, ProgressObserver};
use crate::registry::DiskFiles;
use crate::study::robust::PAPER_ROBUST;
use crate::study::StudyArgs;

/// The scenario-1 WOA optimum of the paper case (configs/designs/paper-s1-optimum.toml):
/// k (N/m), c (N·s/m) of 4 498.2 kg at midspan.
const PAPER_S1: (f64, f64, f64) = (4498.2, 2.014e7, 5.02e3);

/// The study's sizes: full or `--quick`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Sizes {
    /// Members of the optimisation sample.
    pub samples: usize,
    /// Members of the validation sample.
    pub validation_samples: usize,
    /// NSGA-II population.
    pub population: usize,
    /// NSGA-II generations after the first.
    pub generations: u64,
    /// Front points checked on the validation sample (spread over the mass range).
    pub checked_points: usize,
}

const FULL: Sizes = Sizes {
    samples: 50,
    validation_samples: 200,
    population: 60,
    generations: 50,
    checked_points: 25,
};

const QUICK: Sizes = Sizes {
    samples: 2,
    validation_samples: 4,
    population: 8,
    generations: 2,
    checked_points: 4,
};

/// One point of a front as reported.
#[derive(Debug, Clone, Serialize)]
pub struct ReportedPoint {
    /// Total TMD mass (kg).
    pub tmd_mass_kg: f64,
    /// Mean d_max over the sample (mm).
    pub mean_dynamic_max_mm: f64,
    /// Largest TMD stroke over the sample (mm).
    pub max_stroke_mm: f64,
    /// Every TMD's (node-ordered) mass, k and c, as `tmdopt simulate --tmd` takes them.
    pub tmds: serde_json::Map<String, serde_json::Value>,
}

/// One scenario's result.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioFront {
    /// docs/MODEL.md §4 layout.
    pub scenario: u32,
    /// The non-dominated designs, by mass.
    pub front: Vec<ReportedPoint>,
    /// The knee of mass vs mean d_max (largest distance to the line between the ends, both
    /// normalised to the front's range).
    pub knee: Option<ReportedPoint>,
    /// Checked points: (mass kg, share of validation members with DAF > 1.281).
    pub validation: Vec<(f64, f64)>,
    /// The smallest checked mass with a share ≤ 5% (kg), if any.
    pub smallest_reliable_mass_kg: Option<f64>,
    /// Wall time of the optimisation (s).
    pub wall_s: f64,
}

/// Everything the study writes to `pareto.json`.
#[derive(Debug, Serialize)]
pub struct ParetoResults {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// Seed of every run.
    pub seed: u64,
    /// Whether `--quick`.
    pub quick: bool,
    /// Sizes used.
    pub sizes: Sizes,
    /// The DAF limit (NBR 7187, 17 m).
    pub daf_limit: f64,
    /// Fronts of scenarios 1–3.
    pub scenarios: Vec<ScenarioFront>,
    /// The paper's scenario-1 design on the same sample: (mass, mean d_max, max stroke).
    pub paper_design: [f64; 3],
    /// The scenario-1 front's lightest design with a mean d_max at most the paper
    /// design's, if any.
    pub lighter_equal_design: Option<ReportedPoint>,
}

/// The robust paper problem of `scenario` with `samples` members from `seed`, as a
/// front of `objectives` with the mass free in 0.5–10% of the bridge's mass.
fn problem(
    scenario: u32,
    samples: usize,
    seed: u64,
    objectives: &[&str],
    statistic: &str,
) -> Result<Box<dyn Problem>, InputError> {
    let raw: toml::Table =
        toml::from_str(PAPER_ROBUST).map_err(|e| InputError::new(e.to_string()))?;
    let mut p = raw["problem"].as_table().cloned().unwrap_or_default();
    p.remove("tmd");
    p.remove("name");
    p.insert("scenario".into(), toml::Value::Integer(scenario.into()));
    p.insert(
        "objectives".into(),
        toml::Value::Array(objectives.iter().map(|o| toml::Value::from(*o)).collect()),
    );
    p.insert(
        "mass_bounds".into(),
        toml::Value::Array(vec![0.005.into(), 0.10.into()]),
    );
    let u = p
        .get_mut("uncertainty")
        .and_then(|u| u.as_table_mut())
        .ok_or_else(|| InputError::new("paper-robust.toml has no [problem.uncertainty]"))?;
    u.insert("samples".into(), toml::Value::Integer(samples as i64));
    u.insert("seed".into(), toml::Value::Integer(seed as i64));
    u.insert("statistic".into(), statistic.into());
    let cfg: BridgeTmdConfig = toml::Value::Table(p)
        .try_into()
        .map_err(|e: toml::de::Error| InputError::new(e.to_string()))?;
    cfg.build_problem(seed, &DiskFiles)
        .map_err(|e| InputError::new(format!("study pareto: problem.{e}")))
}

fn reported(p: &dyn Problem, q: &FrontPoint) -> ReportedPoint {
    ReportedPoint {
        tmd_mass_kg: q.objectives[0],
        mean_dynamic_max_mm: q.objectives[1],
        max_stroke_mm: q.objectives[2],
        tmds: p.details(&q.x),
    }
}

/// The knee of a front in (mass, response): after normalising both to [0, 1] over the
/// front, the point farthest from the line through the lightest and the heaviest point
/// (on the side towards the origin).
fn knee(front: &[&FrontPoint]) -> Option<usize> {
    let (lo, hi) = (front.first()?, front.last()?);
    let (m0, m1) = (lo.objectives[0], hi.objectives[0]);
    let (d0, d1) = front
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q.objectives[1]), b.max(q.objectives[1]))
        });
    if !(m1 > m0 && d1 > d0) {
        return None;
    }
    let n = |q: &FrontPoint| {
        (
            (q.objectives[0] - m0) / (m1 - m0),
            (q.objectives[1] - d0) / (d1 - d0),
        )
    };
    let (a, b) = (n(lo), n(hi));
    let dist = |q: &FrontPoint| {
        let (x, y) = n(q);
        // Signed distance to the line a→b, positive below it.
        ((b.0 - a.0) * (a.1 - y) - (b.1 - a.1) * (a.0 - x)) / ((b.0 - a.0).hypot(b.1 - a.1))
    };
    (0..front.len()).max_by(|&i, &j| dist(front[i]).total_cmp(&dist(front[j])))
}

/// Runs the study.
pub fn run(args: &StudyArgs, progress: Progress) -> anyhow::Result<i32> {
    let out = args.out_dir();
    check_writable_dir("--out", &out)?;
    claim_out_dir(&out, "pareto.json", &args.identity(), args.force)?;
    let sizes = if args.quick { QUICK } else { FULL };
    let limit = tmdopt_problems::bridge::config::code_limit_daf(17.0);
    let start = std::time::Instant::now();
    let mut scenarios = Vec::new();
    let mut paper_design = [0.0; 3];
    let mut lighter_equal_design = None;
    for scenario in 1..=3u32 {
        let t0 = std::time::Instant::now();
        let p = problem(
            scenario,
            sizes.samples,
            args.seed,
            &["tmd-mass", "dynamic-max", "stroke"],
            "mean",
        )?;
        let budget = Budget {
            max_iterations: Some(sizes.generations + 1),
            ..Default::default()
        }
        .check()
        .map_err(|e| InputError::algo("budget", e))?;
        let mut nsga2 = tmdopt_algorithms::solver::nsga2::Nsga2Config {
            population: sizes.population,
            ..Default::default()
        }
        .check()
        .map(tmdopt_algorithms::solver::nsga2::Nsga2Config::build)
        .map_err(|e| InputError::algo("optimizer", e))?;
        let mut bar = ProgressObserver::new(&format!("scenario {scenario}"), progress);
        let r = Executor::new(p.as_ref(), budget, args.seed)
            .observe(&mut bar)
            .run(nsga2.as_mut())?;
        if let Some(e) = r.error {
            anyhow::bail!("study pareto: scenario {scenario}: {e}");
        }
        let wall_s = t0.elapsed().as_secs_f64();
        let mut front: Vec<&FrontPoint> = r.front.iter().collect();
        front.sort_by(|a, b| a.objectives[0].total_cmp(&b.objectives[0]));
        // The 2-D trade-off of mass and response: the points no lighter point beats.
        let mut best = f64::INFINITY;
        let trade: Vec<&FrontPoint> = front
            .iter()
            .copied()
            .filter(|q| {
                let keep = q.objectives[1] < best;
                best = best.min(q.objectives[1]);
                keep
            })
            .collect();
        let knee = knee(&trade).map(|i| reported(p.as_ref(), trade[i]));
        // Validation: the share of fresh members with DAF above the limit, for points
        // spread over the mass range.
        let check = problem(
            scenario,
            sizes.validation_samples,
            args.seed ^ 0x005E_ED0F_F00D,
            &["tmd-mass", "daf"],
            "exceedance",
        )?;
        let k = sizes.checked_points.min(trade.len());
        let picks: Vec<&FrontPoint> = (0..k)
            .map(|i| trade[i * (trade.len() - 1) / (k - 1).max(1)])
            .collect();
        let xs: Vec<Vec<f64>> = picks.iter().map(|q| q.x.clone()).collect();
        let mut values = vec![Err(tmdopt_algorithms::EvalError::new("not evaluated")); xs.len()];
        check.evaluate_multi_batch(&xs, &mut values);
        let validation: Vec<(f64, f64)> = values
            .into_iter()
            .map(|v| v.map(|v| (v.objectives[0], v.objectives[1])))
            .collect::<Result<_, _>>()
            .map_err(|e| anyhow::anyhow!("study pareto: validation: {e}"))?;
        let smallest_reliable_mass_kg = validation
            .iter()
            .filter(|(_, share)| *share <= 0.05)
            .map(|(m, _)| *m)
            .fold(None, |a: Option<f64>, m| Some(a.map_or(m, |a| a.min(m))));
        if scenario == 1 {
            let (m, k, c) = PAPER_S1;
            let w1 = tmdopt_problems::bridge::config::BeamConfig::default()
                .check()?
                .omega1();
            let wt = (k / m).sqrt();
            let x = vec![m, wt / w1, c / (2.0 * m * wt)];
            let v = p.evaluate_multi(&x)?;
            paper_design = [v.objectives[0], v.objectives[1], v.objectives[2]];
            lighter_equal_design = trade
                .iter()
                .find(|q| q.objectives[1] <= paper_design[1])
                .map(|q| reported(p.as_ref(), q));
        }
        scenarios.push(ScenarioFront {
            scenario,
            front: trade.iter().map(|q| reported(p.as_ref(), q)).collect(),
            knee,
            validation,
            smallest_reliable_mass_kg,
            wall_s,
        });
    }
    let results = ParetoResults {
        tmdopt_version: crate::VERSION,
        seed: args.seed,
        quick: args.quick,
        sizes,
        daf_limit: limit,
        scenarios,
        paper_design,
        lighter_equal_design,
    };
    // The figures, then the data, then report.md (which links the figures) last.
    report::figures(&out, &results)?;
    write_atomic(
        &out.join("pareto.json"),
        serde_json::to_string_pretty(&results)?.as_bytes(),
    )?;
    let report = report::report(&results, start.elapsed().as_secs_f64());
    write_atomic(&out.join("report.md"), report.as_bytes())?;
    write_html(&out, &report, args.seed, args.quick)?;
    out!("{report}")?;
    errln!(
        "study written to {} in {:.1} s",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(0)
}

/// `report.html`: the fronts' table and the comparison with the paper's design first
/// (what mass buys what), then the set-up, the two front figures and the inputs.
fn write_html(out: &std::path::Path, report: &str, seed: u64, quick: bool) -> anyhow::Result<()> {
    let lines: Vec<&str> = report.lines().skip(1).collect();
    let start = lines.iter().position(|l| l.starts_with('|'));
    let end = lines.iter().position(|l| l.starts_with("Figures:"));
    let (decision, body) = match (start, end) {
        (Some(a), Some(b)) if a < b => (
            Some(format!(
                "## What the fronts say\n\n{}",
                lines[a..b].join("\n")
            )),
            lines[..a].join("\n"),
        ),
        _ => (None, lines.join("\n")),
    };
    crate::html::write(
        out,
        &crate::html::Report {
            title: "tmdopt study: Pareto fronts of TMD mass, robust d_max and stroke".into(),
            subtitle: format!(
                "tmdopt {} · seed {seed}{}",
                crate::VERSION,
                if quick { " · quick run" } else { "" }
            ),
            decision,
            body,
            figures: vec![
                (
                    "front_mass_dmax.svg".into(),
                    "the fronts: total TMD mass against mean d_max, per scenario".into(),
                ),
                (
                    "front_mass_stroke.svg".into(),
                    "the same designs: total TMD mass against the largest stroke".into(),
                ),
            ],
            inputs: vec![(
                "the study".into(),
                format!(
                    "tmdopt study pareto --seed {seed}{}\n(configs/paper-robust.toml's bridge, truck and road; every design in pareto.json)",
                    if quick { " --quick" } else { "" }
                ),
            )],
            checks: crate::html::CHECKS.into(),
        },
    )?;
    Ok(())
}
