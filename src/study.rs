//! `tmdopt study paper`: the source paper's case study, end to end.
//!
//! At 90 km/h: the static crossing, the bridge without TMD, scenarios 1–3 optimised with
//! WOA and with GA (same population and generations), the Den Hartog and Warburton
//! designs; at 50 km/h: scenarios 1–3 with WOA. Then every 90 km/h design is checked
//! out of sample on fresh road profiles. Writes `report.md`, `results.json` and SVG
//! figures into the output folder.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::json;
use tmdopt_algorithms::{Budget, Executor, RunResult};
use tmdopt_problems::bridge::model::classical::Method;
use tmdopt_problems::bridge::model::system::{Response, Tmd};
use tmdopt_problems::bridge::objective::{summarise, BridgeTmd, Performance};

use crate::error::InputError;
use crate::output::write_atomic;
use crate::plots::{line_chart, Chart, Series};
use crate::progress::ProgressObserver;
use crate::registry::build_optimizer;
use crate::simulate::{BridgeTmdConfig, RoadConfig};

/// Flags of `tmdopt study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Which study: `paper` (the source paper's case study).
    #[arg(default_value = "paper")]
    pub name: String,
    /// Output folder. Defaults to `study-paper`.
    #[arg(long, default_value = "study-paper")]
    pub out: PathBuf,
    /// Small budgets for a first look or CI (the report says so).
    #[arg(long)]
    pub quick: bool,
    /// Seed of every optimisation run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Budgets of a study.
#[derive(Debug, Clone, Copy, serde::Serialize)]
struct Budgets {
    population: usize,
    iterations: u64,
    validation_profiles: u64,
}

/// 90 km/h and 50 km/h (m/s).
const FAST: f64 = 25.0;
const SLOW: f64 = 50.0 / 3.6;

/// One design evaluated on the optimisation profile.
struct Row {
    case: String,
    optimizer: String,
    speed: f64,
    masses: Vec<f64>,
    x: Vec<f64>,
    perf: Performance,
    run: Option<RunResult>,
    response: Response,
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
    .build()
}

/// One optimisation run with `population` agents and `iterations` iterations, with a
/// progress bar; a failed evaluation is an error.
pub(crate) fn optimise(
    p: &dyn tmdopt_algorithms::Problem,
    optimizer: &str,
    population: usize,
    iterations: u64,
    seed: u64,
    label: &str,
) -> anyhow::Result<RunResult> {
    let mut params = toml::Table::new();
    params.insert("population".into(), toml::Value::Integer(population as i64));
    let mut opt = build_optimizer(optimizer, &params)?;
    let budget = Budget {
        max_iterations: Some(iterations),
        ..Default::default()
    }
    .check()?;
    let mut bar = ProgressObserver::new(label, true);
    let r = Executor::new(p, budget, seed)
        .observe(&mut bar)
        .run(opt.as_mut())?;
    if let Some(e) = &r.error {
        anyhow::bail!("{label}: {e}");
    }
    Ok(r)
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

fn percentile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[i]
    }
}

/// Runs `tmdopt study`.
pub fn study(args: StudyArgs) -> anyhow::Result<i32> {
    if args.name != "paper" {
        return Err(InputError::new(format!(
            "study: unknown study \"{}\"; known: paper",
            args.name
        ))
        .into());
    }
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
    std::fs::create_dir_all(&args.out)
        .map_err(|e| InputError::new(format!("--out: {}: {e}", args.out.display())))?;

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
            let r = optimise(p, opt, b.population, b.iterations, args.seed, &label)?;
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
        let r = optimise(p, "woa", b.population, b.iterations, args.seed, &label)?;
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
                    percentile(&d, 0.5),
                    percentile(&d, 0.05),
                    percentile(&d, 0.95),
                    percentile(&f, 0.5),
                    percentile(&f, 0.05),
                    percentile(&f, 0.95),
                ],
            )
        })
        .collect();

    let limit = 1.4 - 0.007 * fast[0].crossing().beam().span();
    // The robust case is minutes long: part of the full study, skipped with --quick.
    let robust = if args.quick {
        None
    } else {
        Some(crate::robust_study::run(&args.out, args.seed)?)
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
    write_atomic(&args.out.join("report.md"), report.as_bytes())?;
    write_json(
        &args.out,
        &ctx,
        &rows,
        &oos,
        (&no_tmd_fast, static_fast.d_static()),
        (&no_tmd_slow, static_slow.d_static()),
        robust.map(|r| r.1),
    )?;
    write_figures(&args.out, &rows, &no_tmd_fast, &static_fast)?;
    eprintln!("study written to {} in {:.1} s", args.out.display(), wall);
    Ok(0)
}

struct Ctx {
    b: Budgets,
    quick: bool,
    seed: u64,
    limit: f64,
    wall: f64,
}

fn kc(x: &[f64]) -> (String, String) {
    let k: Vec<String> = x
        .iter()
        .step_by(2)
        .map(|k| format!("{:.0}", k / 1e3))
        .collect();
    let c: Vec<String> = x
        .iter()
        .skip(1)
        .step_by(2)
        .map(|c| format!("{:.2}", c / 1e3))
        .collect();
    (k.join(" / "), c.join(" / "))
}

fn write_report(
    ctx: &Ctx,
    rows: &[Row],
    oos: &[(String, [f64; 6])],
    fast: (&Response, f64),
    slow: (&Response, f64),
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# tmdopt study: paper case\n");
    let _ = writeln!(
        s,
        "tmdopt {} · seed {} · wall time {:.1} s (both cores)\n",
        crate::VERSION,
        ctx.seed,
        ctx.wall
    );
    if ctx.quick {
        let _ = writeln!(s, "> **Quick run**: {} agents × {} iterations per optimisation and {} validation profiles, far below the paper's 100 × 300. The numbers show that the pipeline works, not the optimum.\n", ctx.b.population, ctx.b.iterations, ctx.b.validation_profiles);
    }
    let _ = writeln!(s, "Bridge: 17 m simply supported, 34 elements; truck: 5-DOF three-axle; road: ISO 8608 class C, seed 0. Objective: d_max, the largest downward midspan deflection. NBR 7187 limit on the DAF: φ = 1.4 − 0.007·L = {:.3}. Optimisers: WOA and GA with {} agents × {} iterations each.\n", ctx.limit, ctx.b.population, ctx.b.iterations);
    for (speed, title, (resp, d_static)) in [(FAST, "90 km/h", fast), (SLOW, "50 km/h", slow)] {
        let _ = writeln!(s, "## {title}\n");
        let _ = writeln!(s, "| case | design | TMD masses (kg) | k (kN/m) | c (kN·s/m) | d_max (mm) | DAF | DAF ≤ {:.3} | evaluations | wall (s) |", ctx.limit);
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        let _ = writeln!(
            s,
            "| static | — | — | — | — | {:.4} | 1.000 | yes | — | — |",
            d_static * 1e3
        );
        let daf0 = resp.d_max() / d_static;
        let _ = writeln!(
            s,
            "| no TMD | — | — | — | — | {:.4} | {:.3} | {} | — | — |",
            resp.d_max() * 1e3,
            daf0,
            if daf0 <= ctx.limit { "yes" } else { "no" }
        );
        for r in rows.iter().filter(|r| r.speed == speed) {
            let (k, c) = kc(&r.x);
            let masses: Vec<String> = r.masses.iter().map(|m| format!("{m:.1}")).collect();
            let (ev, wall) = r.run.as_ref().map_or(("—".into(), "—".into()), |run| {
                (run.evaluations.to_string(), format!("{:.2}", run.wall_s))
            });
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {:.4} | {:.3} | {} | {} | {} |",
                r.case,
                r.optimizer,
                masses.join(" / "),
                k,
                c,
                r.perf.d_max * 1e3,
                r.perf.daf,
                if r.perf.daf <= ctx.limit { "yes" } else { "no" },
                ev,
                wall
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Out of sample (90 km/h)\n");
    let _ = writeln!(s, "Each design above, tuned on road seed 0, driven over {} fresh class C profiles (seeds 1–{}). A design tuned to one profile can be far worse on another.\n", ctx.b.validation_profiles, ctx.b.validation_profiles);
    let _ = writeln!(
        s,
        "| design | d_max median (mm) | d_max 5% | d_max 95% | DAF median | DAF 5% | DAF 95% |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for (name, v) in oos {
        let _ = writeln!(
            s,
            "| {name} | {:.4} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} |",
            v[0], v[1], v[2], v[3], v[4], v[5]
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (f, t) in [
        (
            "envelope.svg",
            "maximum deflection per node: static, no TMD, scenarios 1–3 (WOA)",
        ),
        (
            "midspan.svg",
            "midspan deflection vs time for the same cases",
        ),
        (
            "convergence.svg",
            "best d_max vs evaluations, WOA and GA, scenarios 1–3",
        ),
        (
            "classical.svg",
            "midspan deflection: no TMD, Den Hartog, Warburton and the optimised scenario-1 TMD",
        ),
    ] {
        let _ = writeln!(s, "- [{f}]({f}): {t}");
    }
    s
}

fn perf_json(p: &Performance) -> serde_json::Value {
    json!({"d_max_mm": p.d_max * 1e3, "daf": p.daf, "max_acceleration": p.max_acceleration, "max_stroke_mm": p.max_stroke * 1e3})
}

fn write_json(
    dir: &Path,
    ctx: &Ctx,
    rows: &[Row],
    oos: &[(String, [f64; 6])],
    fast: (&Response, f64),
    slow: (&Response, f64),
    robust: Option<serde_json::Value>,
) -> anyhow::Result<()> {
    let runs: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            json!({
                "case": r.case, "design": r.optimizer, "speed": r.speed, "masses": r.masses, "x": r.x,
                "performance": perf_json(&r.perf),
                "evaluations": r.run.as_ref().map(|x| x.evaluations),
                "wall_s": r.run.as_ref().map(|x| x.wall_s),
            })
        })
        .collect();
    let oos: BTreeMap<&str, serde_json::Value> = oos
        .iter()
        .map(|(n, v)| (n.as_str(), json!({"d_max_mm": {"median": v[0], "p05": v[1], "p95": v[2]}, "daf": {"median": v[3], "p05": v[4], "p95": v[5]}})))
        .collect();
    let v = json!({
        "tmdopt_version": crate::VERSION, "quick": ctx.quick, "seed": ctx.seed, "budgets": ctx.b,
        "code_limit_daf": ctx.limit, "wall_s": ctx.wall,
        "baselines": {
            "90km/h": {"static_max_mm": fast.1 * 1e3, "no_tmd_max_mm": fast.0.d_max() * 1e3, "no_tmd_daf": fast.0.d_max() / fast.1},
            "50km/h": {"static_max_mm": slow.1 * 1e3, "no_tmd_max_mm": slow.0.d_max() * 1e3, "no_tmd_daf": slow.0.d_max() / slow.1},
        },
        "runs": runs,
        "out_of_sample": oos,
        "robust": robust,
    });
    write_atomic(
        &dir.join("results.json"),
        serde_json::to_string_pretty(&v)?.as_bytes(),
    )?;
    Ok(())
}

fn write_figures(
    dir: &Path,
    rows: &[Row],
    no_tmd: &Response,
    stat: &tmdopt_problems::bridge::model::system::StaticResponse,
) -> std::io::Result<()> {
    let le = 17.0 / (no_tmd.node_max.len() - 1) as f64;
    let env = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, d)| (i as f64 * le, d * 1e3))
            .collect()
    };
    let hist = |r: &Response| -> Vec<(f64, f64)> {
        r.time
            .iter()
            .zip(&r.midspan)
            .map(|(t, d)| (*t, d * 1e3))
            .collect()
    };
    let woa_fast: Vec<&Row> = rows
        .iter()
        .filter(|r| r.speed == FAST && r.optimizer == "woa")
        .collect();
    let names: Vec<String> = woa_fast
        .iter()
        .map(|r| format!("{} (WOA)", r.case))
        .collect();

    let mut series = vec![
        Series {
            name: "static",
            points: env(&stat.node_max),
        },
        Series {
            name: "no TMD",
            points: env(&no_tmd.node_max),
        },
    ];
    series.extend(woa_fast.iter().zip(&names).map(|(r, n)| Series {
        name: n,
        points: env(&r.response.node_max),
    }));
    line_chart(
        &dir.join("envelope.svg"),
        &Chart {
            title: "Maximum deflection per node, 90 km/h",
            x_label: "position (m)",
            y_label: "max downward deflection (mm)",
            log_y: false,
        },
        &series,
        &[],
    )?;

    let stat_hist: Vec<(f64, f64)> = no_tmd
        .time
        .iter()
        .zip(&stat.midspan)
        .map(|(t, d)| (*t, d * 1e3))
        .collect();
    let mut series = vec![
        Series {
            name: "static",
            points: stat_hist,
        },
        Series {
            name: "no TMD",
            points: hist(no_tmd),
        },
    ];
    series.extend(woa_fast.iter().zip(&names).map(|(r, n)| Series {
        name: n,
        points: hist(&r.response),
    }));
    line_chart(
        &dir.join("midspan.svg"),
        &Chart {
            title: "Midspan deflection, 90 km/h",
            x_label: "time (s)",
            y_label: "downward deflection (mm)",
            log_y: false,
        },
        &series,
        &[],
    )?;

    let conv_rows: Vec<&Row> = rows
        .iter()
        .filter(|r| r.speed == FAST && r.run.is_some())
        .collect();
    let conv_names: Vec<String> = conv_rows
        .iter()
        .map(|r| format!("{} {}", r.case, r.optimizer))
        .collect();
    let series: Vec<Series> = conv_rows
        .iter()
        .zip(&conv_names)
        .map(|(r, n)| Series {
            name: n,
            points: r
                .run
                .as_ref()
                .map(|run| {
                    // The trace has one point per improvement; extend it to the last evaluation.
                    let mut pts: Vec<(f64, f64)> = run
                        .trace
                        .iter()
                        .map(|p| (p.evaluations as f64, p.best_cost))
                        .collect();
                    pts.push((run.evaluations as f64, run.best_cost));
                    pts
                })
                .unwrap_or_default(),
        })
        .collect();
    line_chart(
        &dir.join("convergence.svg"),
        &Chart {
            title: "Convergence, 90 km/h",
            x_label: "evaluations",
            y_label: "best d_max (mm)",
            log_y: false,
        },
        &series,
        &[],
    )?;

    let mut series = vec![Series {
        name: "no TMD",
        points: hist(no_tmd),
    }];
    let classical: Vec<&Row> = rows
        .iter()
        .filter(|r| r.speed == FAST && r.case == "scenario 1")
        .collect();
    series.extend(classical.iter().map(|r| Series {
        name: &r.optimizer,
        points: hist(&r.response),
    }));
    line_chart(
        &dir.join("classical.svg"),
        &Chart {
            title: "Classical vs optimised single TMD, 90 km/h",
            x_label: "time (s)",
            y_label: "downward deflection (mm)",
            log_y: false,
        },
        &series,
        &[],
    )
}
