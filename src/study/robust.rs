//! The robust part of `tmdopt study paper` (docs/MODEL.md §6): the robust design of
//! `configs/paper-robust.toml`, the deterministic optimum of the same TMD layout, and the
//! bridge without TMD, compared on a fresh validation sample.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use tmdopt_algorithms::stats::{mean_std, quantile};
use tmdopt_problems::bridge::config::{code_limit_daf, BridgeTmdConfig, UncertaintyConfig};
use tmdopt_problems::catalogue::params_from;

use super::optimise;
use super::recommend::OutOfSample;
use crate::config::{parse_toml, RawRunConfig};
use crate::error::InputError;
use crate::plots::{line_chart, Chart, Series};
use crate::progress::Progress;
use crate::registry::DiskFiles;
use crate::text::number;
use tmdopt_problems::bridge::model::system::Tmd;
use tmdopt_problems::bridge::objective::{tuning, Performance, Tuning};

/// The shipped robust case, compiled in so that the study runs from any folder.
pub const PAPER_ROBUST: &str = include_str!("../../configs/paper-robust.toml");

/// Size of the validation sample and its seed (disjoint from the optimisation sample's).
const VALIDATION: usize = 200;
const VALIDATION_SEED: u64 = 0x5EED_F7A1;

/// Distribution summary of one design on the validation sample.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Distribution {
    /// Design name.
    pub design: String,
    /// mean, std, 5%, 50%, 95% of d_max (mm).
    pub d_max_mm: [f64; 5],
    /// mean, std, 5%, 50%, 95% of DAF.
    pub daf: [f64; 5],
    /// Share of samples with DAF above the code limit.
    pub share_above_limit: f64,
    /// Largest TMD stroke over the sample (mm; 0 without TMD).
    pub max_stroke_mm: f64,
    /// Samples in which a tyre lost contact.
    pub samples_contact_lost: usize,
    /// Sorted d_max (mm), for the CDF figure.
    #[serde(skip)]
    pub sorted_d_max_mm: Vec<f64>,
}

fn describe(design: &str, perf: &[Performance], limit: f64) -> Distribution {
    let d: Vec<f64> = perf.iter().map(|p| p.d_max).collect();
    let daf: Vec<f64> = perf.iter().map(|p| p.daf).collect();
    let o = OutOfSample::of(perf, limit);
    let five = |v: &[f64]| {
        let (m, s) = mean_std(v);
        [m, s, quantile(v, 0.05), quantile(v, 0.5), quantile(v, 0.95)]
    };
    let mm: Vec<f64> = d.iter().map(|x| x * 1e3).collect();
    let mut sorted = mm.clone();
    sorted.sort_by(f64::total_cmp);
    Distribution {
        design: design.into(),
        d_max_mm: five(&mm),
        daf: five(&daf),
        share_above_limit: o.share_above_limit,
        max_stroke_mm: o.max_stroke_mm,
        samples_contact_lost: o.samples_contact_lost,
        sorted_d_max_mm: sorted,
    }
}

/// The robust design as the recommendation sees it.
pub struct RobustDesign {
    /// Its TMDs.
    pub tmds: Vec<Tmd>,
    /// Their tuning on the nominal bridge.
    pub tuning: Vec<Tuning>,
    /// On the validation sample.
    pub oos: OutOfSample,
    /// What the validation sample is.
    pub sample: String,
}

/// Runs the robust case, showing `progress`; returns the report section, its JSON and
/// the robust design, and writes `robust_cdf.svg`.
pub fn run(
    dir: &Path,
    seed: u64,
    progress: Progress,
) -> anyhow::Result<(String, RobustResults, RobustDesign)> {
    let mut raw: RawRunConfig = parse_toml(PAPER_ROBUST, "configs/paper-robust.toml")?;
    raw.seed = seed;
    let mut params = raw.problem.clone();
    params.remove("name");
    let cfg: BridgeTmdConfig = params_from(&serde_json::to_value(&params)?)
        .map_err(|e| InputError::problem("problem", e))?;
    let u = cfg
        .uncertainty
        .clone()
        .ok_or_else(|| InputError::new("configs/paper-robust.toml: no [problem.uncertainty]"))?;
    let population = raw
        .optimizer
        .get("population")
        .and_then(|v| v.as_integer())
        .unwrap_or(100) as usize;
    let iterations = raw.budget.max_iterations.unwrap_or(200);

    let robust = cfg
        .build_robust(&u, seed)
        .map_err(|e| InputError::problem("problem", e))?;
    let r_rob = optimise(
        &robust,
        "woa",
        population,
        iterations,
        seed,
        "robust woa",
        progress,
    )?;
    // The deterministic optimum of the same layout: nominal bridge, one road, 90 km/h.
    let det_problem = BridgeTmdConfig {
        uncertainty: None,
        ..cfg.clone()
    }
    .build(&DiskFiles)
    .map_err(|e| InputError::problem("problem", e))?;
    let r_det = optimise(
        &det_problem,
        "woa",
        population,
        300,
        seed,
        "deterministic woa",
        progress,
    )?;

    let validation = cfg
        .build_robust(
            &UncertaintyConfig {
                samples: VALIDATION,
                seed: Some(VALIDATION_SEED),
                ..u.clone()
            },
            seed,
        )
        .map_err(|e| InputError::problem("problem", e))?;
    let limit = code_limit_daf(cfg.bridge.span);
    let mut dists = Vec::new();
    let mut robust_oos = None;
    for (name, x) in [
        ("robust", Some(r_rob.best_x.as_slice())),
        ("deterministic", Some(r_det.best_x.as_slice())),
        ("no TMD", None),
    ] {
        let perf = validation.sample_performance(x)?;
        dists.push(describe(name, &perf, limit));
        robust_oos.get_or_insert_with(|| OutOfSample::of(&perf, limit));
    }
    let tmds = det_problem.tmds_at(&r_rob.best_x);
    let design = RobustDesign {
        tuning: tuning(&tmds, det_problem.crossing().beam().omega1()),
        tmds,
        oos: robust_oos.expect("three designs"),
        sample: format!("{VALIDATION} samples of uncertain bridge, speed and road"),
    };

    let series: Vec<Series> = dists
        .iter()
        .map(|d| Series {
            name: &d.design,
            points: d
                .sorted_d_max_mm
                .iter()
                .enumerate()
                .map(|(i, v)| (*v, (i + 1) as f64 / d.sorted_d_max_mm.len() as f64))
                .collect(),
        })
        .collect();
    line_chart(
        &dir.join("robust_cdf.svg"),
        &Chart {
            title: "d_max on the validation sample (CDF)",
            x_label: "d_max (mm)",
            y_label: "share of samples ≤ d_max",
            log_y: false,
            log_x: false,
        },
        &series,
        &[],
    )?;

    let mut s = String::new();
    let _ = writeln!(s, "## Robust design under uncertainty\n");
    let _ = writeln!(s, "`configs/paper-robust.toml`: three TMDs of 4498.2 kg at nodes 15, 18, 21; E, ρ ~ N(CoV 10%), ζ₁ ~ N(CoV 20%), speed ~ U(50, 90) km/h, G_d(n₀) ~ N(256e-6 m³, CoV 20%), fresh road phases per sample; objective: mean d_max over S = {} samples (common random numbers); WOA {} × {} = {} evaluations ({} crossings) in {:.1} s. The deterministic optimum of the same layout (nominal bridge, road seed 0, 90 km/h, WOA {} × 300) took {:.1} s.\n", robust.samples(), population, iterations, r_rob.evaluations, r_rob.evaluations as usize * robust.samples(), r_rob.wall_s, population, r_det.wall_s);
    let fmt_x = |x: &[f64]| {
        let t = tuning(
            &det_problem.tmds_at(x),
            det_problem.crossing().beam().omega1(),
        );
        x.chunks(2)
            .zip(t)
            .map(|(kc, t)| {
                format!(
                    "k = {:.6e} N/m, c = {:.6e} N·s/m (f = {}, ζ = {})",
                    kc[0],
                    kc[1],
                    number(t.frequency_ratio),
                    number(t.damping_ratio)
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let _ = writeln!(s, "- robust design: {}", fmt_x(&r_rob.best_x));
    let _ = writeln!(s, "- deterministic design: {}\n", fmt_x(&r_det.best_x));
    let _ = writeln!(s, "Validation on {VALIDATION} fresh samples (seed {VALIDATION_SEED}, not used in either optimisation):\n");
    let _ = writeln!(s, "| design | d_max mean (mm) | std | 5% | 50% | 95% | DAF mean | std | 5% | 50% | 95% | share DAF > {limit:.3} | max stroke (mm) | contact lost |");
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for d in &dists {
        let (a, b) = (d.d_max_mm, d.daf);
        let _ = writeln!(s, "| {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1}% | {:.3} | {} of {VALIDATION} |", d.design, a[0], a[1], a[2], a[3], a[4], b[0], b[1], b[2], b[3], b[4], d.share_above_limit * 100.0, d.max_stroke_mm, d.samples_contact_lost);
    }
    let _ = writeln!(s, "\nFigure: [robust_cdf.svg](robust_cdf.svg), the distribution of d_max of the three designs.");
    let v = RobustResults {
        samples: robust.samples(),
        population,
        iterations,
        robust: RobustRun {
            x: r_rob.best_x.clone(),
            objective_mm: Some(r_rob.best_cost),
            evaluations: r_rob.evaluations,
            wall_s: r_rob.wall_s,
        },
        deterministic: RobustRun {
            x: r_det.best_x.clone(),
            objective_mm: None,
            evaluations: r_det.evaluations,
            wall_s: r_det.wall_s,
        },
        validation: Validation {
            samples: VALIDATION,
            seed: VALIDATION_SEED,
            designs: dists,
        },
    };
    Ok((s, v, design))
}

/// One optimisation of the robust section.
#[derive(Debug, Clone, Serialize)]
pub struct RobustRun {
    /// Design vector (k (N/m), c (N·s/m) per TMD).
    pub x: Vec<f64>,
    /// The robust objective (mm): mean d_max over the sample; absent for the
    /// deterministic design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective_mm: Option<f64>,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Wall time (s).
    pub wall_s: f64,
}

/// The validation sample and every design's distribution on it.
#[derive(Debug, Clone, Serialize)]
pub struct Validation {
    /// Sample size.
    pub samples: usize,
    /// Seed of the sample.
    pub seed: u64,
    /// The designs.
    pub designs: Vec<Distribution>,
}

/// The robust section of `results.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RobustResults {
    /// Sample size S of the optimisation.
    pub samples: usize,
    /// WOA population.
    pub population: usize,
    /// WOA iterations.
    pub iterations: u64,
    /// The robust design.
    pub robust: RobustRun,
    /// The deterministic optimum of the same layout.
    pub deterministic: RobustRun,
    /// Validation.
    pub validation: Validation,
}
