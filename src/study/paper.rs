//! `tmdopt study paper`: the source paper's case study, end to end.
//!
//! At 90 km/h: the static crossing, the bridge without TMD, scenarios 1–3 optimised with
//! WOA and with GA (same population and generations), the Den Hartog and Warburton
//! designs; at 50 km/h: scenarios 1–3 with WOA. Then every 90 km/h design is checked
//! out of sample on fresh road profiles. Writes `report.md`, `results.json` and SVG
//! figures into the output folder.

use std::time::Instant;

use rayon::prelude::*;
use tmdopt_algorithms::stats::quantile;
use tmdopt_algorithms::RunResult;
use tmdopt_problems::bridge::config::{code_limit_daf, BridgeTmdConfig, RoadConfig};
use tmdopt_problems::bridge::model::classical::Method;
use tmdopt_problems::bridge::model::system::{Response, Tmd};
use tmdopt_problems::bridge::objective::{summarise, BridgeTmd, Performance};

use super::report::{write_json, write_report, Ctx};
use super::{figures, optimise, robust, StudyArgs};
use crate::error::InputError;
use crate::output::{check_writable_dir, write_atomic};
use crate::progress::Progress;
use crate::registry::DiskFiles;

/// Budgets of a study.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub(crate) struct Budgets {
    pub(crate) population: usize,
    pub(crate) iterations: u64,
    pub(crate) validation_profiles: u64,
}

/// 90 km/h and 50 km/h (m/s).
pub(crate) const FAST: f64 = 25.0;
pub(crate) const SLOW: f64 = 50.0 / 3.6;

/// One design evaluated on the optimisation profile.
pub(crate) struct Row {
    pub(crate) case: String,
    pub(crate) optimizer: String,
    pub(crate) speed: f64,
    pub(crate) masses: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) perf: Performance,
    pub(crate) run: Option<RunResult>,
    pub(crate) response: Response,
}

fn problem(scenario: u32, speed: f64, road_seed: u64) -> Result<BridgeTmd, InputError> {
    BridgeTmdConfig {
        scenario: Some(scenario),
        speed,
        road: RoadConfig {
            seed: road_seed,
            ..RoadConfig::default()
        },
        ..BridgeTmdConfig::default()
    }
    .build(&DiskFiles)
    .map_err(|e| InputError::problem("problem", e))
}

fn row(
    p: &BridgeTmd,
    case: &str,
    optimizer: &str,
    x: Vec<f64>,
    run: Option<RunResult>,
) -> anyhow::Result<Row> {
    let response = p.response(&x)?;
    Ok(Row {
        case: case.into(),
        optimizer: optimizer.into(),
        speed: p.crossing().speed(),
        masses: p.tmd_specs().iter().map(|t| t.mass).collect(),
        perf: summarise(&response, p.d_static()),
        x,
        run,
        response,
    })
}

/// Runs `tmdopt study paper`.
pub fn run(args: &StudyArgs, progress: Progress) -> anyhow::Result<i32> {
    let b = if args.quick {
        Budgets {
            population: 10,
            iterations: 12,
            validation_profiles: 6,
        }
    } else {
        Budgets {
            population: 100,
            iterations: 300,
            validation_profiles: 50,
        }
    };
    let start = Instant::now();
    check_writable_dir("--out", &args.out)?;

    // Problems: scenarios 1–3 at both speeds, the paper's road (class C, seed 0).
    let fast: Vec<BridgeTmd> = (1..=3)
        .map(|s| problem(s, FAST, 0))
        .collect::<Result<_, _>>()?;
    let slow: Vec<BridgeTmd> = (1..=3)
        .map(|s| problem(s, SLOW, 0))
        .collect::<Result<_, _>>()?;

    let mut rows: Vec<Row> = Vec::new();
    let no_tmd_fast = fast[0].crossing().simulate(&[])?;
    let static_fast = fast[0].crossing().static_crossing()?;
    let no_tmd_slow = slow[0].crossing().simulate(&[])?;
    let static_slow = slow[0].crossing().static_crossing()?;

    for (method, name) in [
        (Method::DenHartog, "den-hartog"),
        (Method::Warburton, "warburton"),
    ] {
        let x = fast[0].classical(method)?;
        rows.push(row(&fast[0], "scenario 1", name, x, None)?);
    }
    for (i, p) in fast.iter().enumerate() {
        for opt in ["woa", "ga"] {
            let label = format!("S{} {opt} 90 km/h", i + 1);
            let r = optimise(
                p,
                opt,
                b.population,
                b.iterations,
                args.seed,
                &label,
                progress,
            )?;
            rows.push(row(
                p,
                &format!("scenario {}", i + 1),
                opt,
                r.best_x.clone(),
                Some(r),
            )?);
        }
    }
    for (i, p) in slow.iter().enumerate() {
        let label = format!("S{} woa 50 km/h", i + 1);
        let r = optimise(
            p,
            "woa",
            b.population,
            b.iterations,
            args.seed,
            &label,
            progress,
        )?;
        rows.push(row(
            p,
            &format!("scenario {}", i + 1),
            "woa",
            r.best_x.clone(),
            Some(r),
        )?);
    }

    // Out of sample: every 90 km/h design on fresh profiles (seeds 1..=M).
    let designs: Vec<(String, usize, Vec<Tmd>)> =
        std::iter::once(("no TMD".to_string(), 0, Vec::new()))
            .chain(
                rows.iter()
                    .enumerate()
                    .filter(|(_, r)| r.speed == FAST)
                    .map(|(i, r)| {
                        let scen = r.masses.len() as u32;
                        (
                            format!("{} {}", r.case, r.optimizer),
                            i,
                            fast[scen as usize - 1].tmds_at(&r.x),
                        )
                    }),
            )
            .collect();
    let samples: Vec<Vec<(f64, f64)>> = (1..=b.validation_profiles)
        .into_par_iter()
        .map(|seed| -> anyhow::Result<Vec<(f64, f64)>> {
            let p = problem(1, FAST, seed)?;
            designs
                .iter()
                .map(|(_, _, tmds)| {
                    let r = p.crossing().simulate_with(tmds, false)?;
                    Ok((r.d_max(), r.d_max() / p.d_static()))
                })
                .collect()
        })
        .collect::<anyhow::Result<_>>()?;
    let oos: Vec<(String, [f64; 6])> = designs
        .iter()
        .enumerate()
        .map(|(j, (name, _, _))| {
            let mut d: Vec<f64> = samples.iter().map(|s| s[j].0 * 1e3).collect();
            let mut f: Vec<f64> = samples.iter().map(|s| s[j].1).collect();
            d.sort_by(f64::total_cmp);
            f.sort_by(f64::total_cmp);
            (
                name.clone(),
                [
                    quantile(&d, 0.5),
                    quantile(&d, 0.05),
                    quantile(&d, 0.95),
                    quantile(&f, 0.5),
                    quantile(&f, 0.05),
                    quantile(&f, 0.95),
                ],
            )
        })
        .collect();

    let limit = code_limit_daf(fast[0].crossing().beam().span());
    // The robust case is minutes long: part of the full study, skipped with --quick.
    let robust = if args.quick {
        None
    } else {
        Some(robust::run(&args.out, args.seed, progress)?)
    };
    let wall = start.elapsed().as_secs_f64();
    let ctx = Ctx {
        b,
        quick: args.quick,
        seed: args.seed,
        limit,
        wall,
    };
    let report = write_report(
        &ctx,
        &rows,
        &oos,
        (&no_tmd_fast, static_fast.d_static()),
        (&no_tmd_slow, static_slow.d_static()),
    );
    let report = match &robust {
        Some((section, _)) => format!("{report}\n{section}"),
        None => format!("{report}\n## Robust design under uncertainty\n\nSkipped in a quick run (`configs/paper-robust.toml` takes minutes).\n"),
    };
    let path = args.out.join("report.md");
    write_atomic(&path, report.as_bytes())?;
    write_json(
        &args.out,
        &ctx,
        &rows,
        &oos,
        (&no_tmd_fast, static_fast.d_static()),
        (&no_tmd_slow, static_slow.d_static()),
        robust.map(|r| r.1),
    )?;
    let span = fast[0].crossing().beam().span();
    figures::write_figures(&args.out, &rows, &no_tmd_fast, &static_fast, span)?;
    eprintln!("study written to {} in {:.1} s", args.out.display(), wall);
    Ok(0)
}
