//! The paper study's `report.md` and `results.json` (a typed document: its field names
//! are a public contract).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use tmdopt_problems::bridge::model::system::Response;
use tmdopt_problems::bridge::objective::Performance;

use super::paper::{Budgets, Row, FAST, SLOW};
use super::robust::RobustResults;
use crate::output::write_atomic;

pub(crate) struct Ctx {
    pub(crate) b: Budgets,
    pub(crate) quick: bool,
    pub(crate) seed: u64,
    pub(crate) limit: f64,
    pub(crate) wall: f64,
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

pub(crate) fn write_report(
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

/// Performance of a design on the optimisation road.
#[derive(Debug, Serialize)]
struct PerformanceJson {
    /// d_max (mm).
    d_max_mm: f64,
    /// DAF.
    daf: f64,
    /// Largest |midspan acceleration| (m/s²).
    max_acceleration: f64,
    /// Largest TMD stroke (mm).
    max_stroke_mm: f64,
}

impl From<&Performance> for PerformanceJson {
    fn from(p: &Performance) -> Self {
        Self {
            d_max_mm: p.d_max * 1e3,
            daf: p.daf,
            max_acceleration: p.max_acceleration,
            max_stroke_mm: p.max_stroke * 1e3,
        }
    }
}

/// The bridge without TMD at one speed.
#[derive(Debug, Serialize)]
struct Baseline {
    /// Static max deflection (mm).
    static_max_mm: f64,
    /// Dynamic max deflection without TMD (mm).
    no_tmd_max_mm: f64,
    /// DAF without TMD.
    no_tmd_daf: f64,
}

impl Baseline {
    fn of((resp, d_static): (&Response, f64)) -> Self {
        Self {
            static_max_mm: d_static * 1e3,
            no_tmd_max_mm: resp.d_max() * 1e3,
            no_tmd_daf: resp.d_max() / d_static,
        }
    }
}

/// One design of the study.
#[derive(Debug, Serialize)]
struct RunJson<'a> {
    case: &'a str,
    design: &'a str,
    /// Speed (m/s).
    speed: f64,
    /// TMD masses (kg).
    masses: &'a [f64],
    /// Design vector (k (N/m), c (N·s/m) per TMD).
    x: &'a [f64],
    performance: PerformanceJson,
    evaluations: Option<u64>,
    wall_s: Option<f64>,
}

/// Median and 5%/95% quantiles.
#[derive(Debug, Serialize)]
struct Spread {
    median: f64,
    p05: f64,
    p95: f64,
}

/// A design on the validation profiles.
#[derive(Debug, Serialize)]
struct OutOfSample {
    d_max_mm: Spread,
    daf: Spread,
}

/// `results.json` of `tmdopt study paper`.
#[derive(Debug, Serialize)]
struct Results<'a> {
    tmdopt_version: &'static str,
    quick: bool,
    seed: u64,
    budgets: Budgets,
    code_limit_daf: f64,
    wall_s: f64,
    /// `"90km/h"` and `"50km/h"`.
    baselines: BTreeMap<&'static str, Baseline>,
    runs: Vec<RunJson<'a>>,
    out_of_sample: BTreeMap<&'a str, OutOfSample>,
    robust: Option<RobustResults>,
}

/// Writes `results.json`.
pub(crate) fn write_json(
    dir: &Path,
    ctx: &Ctx,
    rows: &[Row],
    oos: &[(String, [f64; 6])],
    fast: (&Response, f64),
    slow: (&Response, f64),
    robust: Option<RobustResults>,
) -> anyhow::Result<()> {
    let results = Results {
        tmdopt_version: crate::VERSION,
        quick: ctx.quick,
        seed: ctx.seed,
        budgets: ctx.b,
        code_limit_daf: ctx.limit,
        wall_s: ctx.wall,
        baselines: BTreeMap::from([
            ("90km/h", Baseline::of(fast)),
            ("50km/h", Baseline::of(slow)),
        ]),
        runs: rows
            .iter()
            .map(|r| RunJson {
                case: &r.case,
                design: &r.optimizer,
                speed: r.speed,
                masses: &r.masses,
                x: &r.x,
                performance: (&r.perf).into(),
                evaluations: r.run.as_ref().map(|x| x.evaluations),
                wall_s: r.run.as_ref().map(|x| x.wall_s),
            })
            .collect(),
        out_of_sample: oos
            .iter()
            .map(|(n, v)| {
                (
                    n.as_str(),
                    OutOfSample {
                        d_max_mm: Spread {
                            median: v[0],
                            p05: v[1],
                            p95: v[2],
                        },
                        daf: Spread {
                            median: v[3],
                            p05: v[4],
                            p95: v[5],
                        },
                    },
                )
            })
            .collect(),
        robust,
    };
    let path = dir.join("results.json");
    write_atomic(&path, serde_json::to_string_pretty(&results)?.as_bytes())?;
    Ok(())
}
