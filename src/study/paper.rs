//! `tmdopt study paper`: the source paper's case study, end to end.
//!
//! At 90 km/h: the static crossing, the bridge without TMD, scenarios 1–3 optimised with
//! WOA and with GA (same population and generations), the Den Hartog and Warburton
//! designs; at 50 km/h: scenarios 1–3 with WOA. Then every 90 km/h design is checked
//! out of sample on fresh road profiles. Writes `report.md`, `results.json` and SVG
//! figures into the output folder.

use std::time::Instant;

use rayon::prelude::*;
use tmdopt_algorithms::at_bounds;
use tmdopt_algorithms::RunResult;
use tmdopt_problems::bridge::config::{code_limit_daf, BridgeTmdConfig, RoadConfig};
use tmdopt_problems::bridge::model::classical::Method;
use tmdopt_problems::bridge::model::system::Tmd;
use tmdopt_problems::bridge::objective::{summarise, tuning, BridgeTmd, Performance};

use super::recommend::{recommend, Candidate, OutOfSample};
use super::report::{write_json, write_report, Ctx};
use super::rows::{Budgets, Row, FAST, SLOW};
use super::{figures, optimise, robust, StudyArgs};
use crate::error::InputError;
use crate::output::{check_writable_dir, claim_out_dir, write_atomic};
use crate::progress::Progress;
use crate::registry::DiskFiles;
use crate::text::number;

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
    let tmds = p.tmds_at(&x);
    let perf = summarise(&response, p.d_static(), &tmds);
    let scenario = case.trim_start_matches("scenario ");
    Ok(Row {
        id: format!(
            "s{scenario}-{optimizer}-{:.0}kmh",
            p.crossing().speed() * 3.6
        ),
        tuning: tuning(&tmds, p.crossing().beam().omega1()),
        at_bounds: at_bounds(p, &x)
            .iter()
            .map(|a| format!("{} = {} ({:?})", a.variable, number(a.value), a.bound).to_lowercase())
            .collect(),
        tmds,
        oos: None,
        case: case.into(),
        optimizer: optimizer.into(),
        speed: p.crossing().speed(),
        masses: p.tmd_specs().iter().map(|t| t.mass).collect(),
        perf,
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
    let out = args.out_dir();
    check_writable_dir("--out", &out)?;
    claim_out_dir(&out, "results.json", &args.identity(), args.force)?;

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
    // WOA and GA on every scenario at 90 km/h, then WOA at 50 km/h, in that order.
    let runs = fast
        .iter()
        .enumerate()
        .flat_map(|(i, p)| ["woa", "ga"].map(|opt| (i, p, opt, "90 km/h")))
        .chain(
            slow.iter()
                .enumerate()
                .map(|(i, p)| (i, p, "woa", "50 km/h")),
        );
    for (i, p, opt, speed) in runs {
        let label = format!("S{} {opt} {speed}", i + 1);
        let r = optimise(
            p,
            opt,
            b.population,
            b.iterations,
            args.seed,
            &label,
            progress,
        )?;
        let x = r.best_x.clone();
        rows.push(row(p, &format!("scenario {}", i + 1), opt, x, Some(r))?);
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
    let limit = code_limit_daf(fast[0].crossing().beam().span());
    let samples: Vec<Vec<Performance>> = (1..=b.validation_profiles)
        .into_par_iter()
        .map(|seed| -> anyhow::Result<Vec<Performance>> {
            let p = problem(1, FAST, seed)?;
            designs
                .iter()
                .map(|(_, _, tmds)| {
                    let r = p.crossing().simulate_with(tmds, false)?;
                    Ok(summarise(&r, p.d_static(), tmds))
                })
                .collect()
        })
        .collect::<anyhow::Result<_>>()?;
    let oos: Vec<(String, OutOfSample)> = designs
        .iter()
        .enumerate()
        .map(|(j, (name, _, _))| {
            let perf: Vec<Performance> = samples.iter().map(|s| s[j].clone()).collect();
            (name.clone(), OutOfSample::of(&perf, limit))
        })
        .collect();
    for ((_, o), (_, i, _)) in oos.iter().zip(&designs).skip(1) {
        rows[*i].oos = Some(o.clone());
    }

    // The robust case is minutes long: part of the full study, skipped with --quick.
    let robust = if args.quick {
        None
    } else {
        Some(robust::run(&out, args.seed, progress)?)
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
        Some((section, _, _)) => format!("{report}\n{section}"),
        None => format!("{report}\n## Robust design under uncertainty\n\nSkipped in a quick run (`configs/paper-robust.toml` takes minutes).\n"),
    };
    let fresh = format!("{} fresh class C roads at 90 km/h", b.validation_profiles);
    let candidates: Vec<Candidate> = rows
        .iter()
        .filter_map(|r| {
            Some(Candidate {
                id: r.id.clone(),
                label: format!("{} ({})", r.case, r.optimizer),
                tmds: &r.tmds,
                tuning: &r.tuning,
                oos: r.oos.as_ref()?,
                sample: fresh.clone(),
            })
        })
        .collect();
    let robust_candidate = robust.as_ref().map(|(_, _, d)| Candidate {
        id: "robust".into(),
        label: "the robust design".into(),
        tmds: &d.tmds,
        tuning: &d.tuning,
        oos: &d.oos,
        sample: d.sample.clone(),
    });
    let bridge_mass = fast[0].crossing().beam().total_mass();
    let recommendation = recommend(
        &candidates,
        robust_candidate.as_ref(),
        limit,
        bridge_mass,
        FAST,
    );
    let body = report.clone();
    let decision = recommendation.as_ref().map(|(_, section)| section.clone());
    let report = match &recommendation {
        Some((_, section)) => format!("{report}\n{section}"),
        None => report,
    };
    // The figures, then the data, then report.md (which links both) last: a failure on
    // the way leaves no report linking files that were never written.
    let span = fast[0].crossing().beam().span();
    figures::write_figures(&out, &rows, &no_tmd_fast, &static_fast, span)?;
    write_json(
        &out,
        &ctx,
        &rows,
        &oos,
        (&no_tmd_fast, static_fast.d_static()),
        (&no_tmd_slow, static_slow.d_static()),
        robust.map(|r| r.1),
        recommendation.map(|r| r.0),
    )?;
    write_atomic(&out.join("report.md"), report.as_bytes())?;
    let mut figures = super::report::FIGURES
        .iter()
        .map(|(f, c)| (f.to_string(), c.to_string()))
        .collect::<Vec<_>>();
    if !args.quick {
        figures.push((
            "robust_cdf.svg".into(),
            "the distribution of d_max of the three designs under uncertainty".into(),
        ));
    }
    crate::html::write(
        &out,
        &crate::html::Report {
            title: "tmdopt study: paper case".into(),
            subtitle: format!(
                "tmdopt {} · seed {} · wall time {:.1} s{}",
                crate::VERSION,
                args.seed,
                wall,
                if args.quick { " · quick run" } else { "" }
            ),
            decision,
            body: body
                .split_once('\n')
                .map_or(body.as_str(), |(_, rest)| rest)
                .to_string(),
            figures,
            inputs: vec![(
                "the study".into(),
                format!(
                    "tmdopt study paper --seed {}{}\n(the built-in paper case: docs/MODEL.md)",
                    args.seed,
                    if args.quick { " --quick" } else { "" }
                ),
            )],
            checks: crate::html::CHECKS.into(),
        },
    )?;
    errln!("study written to {} in {:.1} s", out.display(), wall);
    Ok(0)
}
