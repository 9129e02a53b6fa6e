//! The paper study's `report.md` and `results.json` (a typed document: its field names
//! are a public contract).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use tmdopt_problems::bridge::model::system::Response;
use tmdopt_problems::bridge::objective::Performance;

use super::recommend::{OutOfSample, Recommendation};
use super::robust::RobustResults;
use super::rows::{Budgets, Row, FAST, SLOW};
use crate::output::write_atomic;
use crate::text::number;

pub(crate) struct Ctx {
    pub(crate) b: Budgets,
    pub(crate) quick: bool,
    pub(crate) seed: u64,
    pub(crate) limit: f64,
    pub(crate) wall: f64,
}

/// k (N/m) and c (N·s/m) of every TMD in the units `--tmd` takes, exact enough to paste.
fn kc(x: &[f64]) -> (String, String) {
    let k: Vec<String> = x.iter().step_by(2).map(|k| format!("{k:.5e}")).collect();
    let c: Vec<String> = x
        .iter()
        .skip(1)
        .step_by(2)
        .map(|c| format!("{c:.5e}"))
        .collect();
    (k.join(" / "), c.join(" / "))
}

fn joined(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter().map(number).collect::<Vec<_>>().join(" / ")
}

/// The study's figures and their captions.
pub(crate) const FIGURES: [(&str, &str); 4] = [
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
];

pub(crate) fn write_report(
    ctx: &Ctx,
    rows: &[Row],
    oos: &[(String, OutOfSample)],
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
    let _ = writeln!(s, "Bridge: 17 m simply supported, 34 elements; truck: 5-DOF three-axle; road: ISO 8608 class C, seed 0; the front axle starts at the entrance (no approach road, `approach_m = 0`: docs/MODEL.md §5). Objective: d_max, the largest downward midspan deflection. NBR 7187 limit on the DAF: φ = 1.4 − 0.007·L = {:.3}. Optimisers: WOA and GA with {} agents × {} iterations each.\n", ctx.limit, ctx.b.population, ctx.b.iterations);
    for (speed, title, (resp, d_static)) in [(FAST, "90 km/h", fast), (SLOW, "50 km/h", slow)] {
        let _ = writeln!(s, "## {title}\n");
        let _ = writeln!(s, "| case | design | TMD masses (kg) | k (N/m) | c (N·s/m) | f = ω_TMD/ω₁ | ζ | d_max (mm) | DAF | DAF ≤ {:.3} on this road | max stroke (mm) | at a bound | evaluations | wall (s) |", ctx.limit);
        let _ = writeln!(
            s,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        let _ = writeln!(
            s,
            "| static | — | — | — | — | — | — | {:.4} | 1.000 | yes | — | — | — | — |",
            d_static * 1e3
        );
        let daf0 = resp.d_max() / d_static;
        let _ = writeln!(
            s,
            "| no TMD | — | — | — | — | — | — | {:.4} | {:.3} | {} | — | — | — | — |",
            resp.d_max() * 1e3,
            daf0,
            if daf0 <= ctx.limit { "yes" } else { "no" }
        );
        let mut flagged = false;
        for r in rows.iter().filter(|r| r.speed == speed) {
            let (k, c) = kc(&r.x);
            let masses: Vec<String> = r.masses.iter().map(|m| format!("{m:.1}")).collect();
            let (ev, wall) = r.run.as_ref().map_or(("—".into(), "—".into()), |run| {
                (run.evaluations.to_string(), format!("{:.2}", run.wall_s))
            });
            let bound = if r.at_bounds.is_empty() {
                "—".to_string()
            } else {
                flagged = true;
                format!("**{}**", r.at_bounds.join(", "))
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {:.4} | {:.3} | {} | {} | {} | {} | {} |",
                r.case,
                r.optimizer,
                masses.join(" / "),
                k,
                c,
                joined(r.tuning.iter().map(|t| t.frequency_ratio)),
                joined(r.tuning.iter().map(|t| t.damping_ratio)),
                r.perf.d_max * 1e3,
                r.perf.daf,
                if r.perf.daf <= ctx.limit { "yes" } else { "no" },
                joined(r.perf.tmd_max_stroke.iter().map(|s| s * 1e3)),
                bound,
                ev,
                wall
            );
        }
        let _ = writeln!(s, "\n\"On this road\": the one road profile the designs were tuned on; see *Out of sample* for fresh roads. k and c are in the units `simulate --tmd` takes.");
        if flagged {
            let _ = writeln!(s, "\n**At a bound**: the optimiser stopped at an edge of its search box; the optimum may lie beyond it (widen the bounds), or the variable does not matter (c = 0: the TMD needs no damper on this road).");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Out of sample (90 km/h)\n");
    let _ = writeln!(s, "Each design above, tuned on road seed 0, driven over {} fresh class C profiles (seeds 1–{}). A design tuned to one profile can be far worse on another.\n", ctx.b.validation_profiles, ctx.b.validation_profiles);
    let _ = writeln!(
        s,
        "| design | d_max median (mm) | d_max 5% | d_max 95% | DAF median | DAF 5% | DAF 95% | P(DAF > {:.3}) | max stroke (mm) | contact lost |",
        ctx.limit
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for (name, v) in oos {
        let _ = writeln!(
            s,
            "| {name} | {:.4} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} | {:.0}% | {:.3} | {} of {} |",
            v.d_max_mm.median,
            v.d_max_mm.p05,
            v.d_max_mm.p95,
            v.daf.median,
            v.daf.p05,
            v.daf.p95,
            v.share_above_limit * 100.0,
            v.max_stroke_mm,
            v.samples_contact_lost,
            v.samples
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (f, t) in FIGURES {
        let _ = writeln!(s, "- [{f}]({f}): {t}");
    }
    s
}

/// Performance of a design on the optimisation road.
#[derive(Debug, Serialize)]
struct PerformanceJson {
    /// d_max (mm); the same as `dynamic_max_mm`.
    d_max_mm: f64,
    /// d_max (mm).
    dynamic_max_mm: f64,
    /// DAF.
    daf: f64,
    /// Largest |midspan acceleration| (m/s²); the same as `max_acceleration_m_s2`.
    max_acceleration: f64,
    /// Largest |midspan acceleration| (m/s²).
    max_acceleration_m_s2: f64,
    /// Largest TMD stroke (mm).
    max_stroke_mm: f64,
    /// Largest stroke of each TMD (mm).
    tmd_max_stroke_mm: Vec<f64>,
    /// Smallest tyre force per axle (N).
    min_contact_force_n: Vec<f64>,
    /// Whether a tyre force went below zero.
    contact_lost: bool,
}

impl From<&Performance> for PerformanceJson {
    fn from(p: &Performance) -> Self {
        Self {
            d_max_mm: p.d_max * 1e3,
            dynamic_max_mm: p.d_max * 1e3,
            daf: p.daf,
            max_acceleration: p.max_acceleration,
            max_acceleration_m_s2: p.max_acceleration,
            max_stroke_mm: p.max_stroke * 1e3,
            tmd_max_stroke_mm: p.tmd_max_stroke.iter().map(|s| s * 1e3).collect(),
            min_contact_force_n: p.min_contact_force.clone(),
            contact_lost: p.contact_lost(),
        }
    }
}

/// The bridge without TMD at one speed.
#[derive(Debug, Serialize)]
struct Baseline {
    /// Speed (m/s).
    speed_m_s: f64,
    /// Static max deflection (mm).
    static_max_mm: f64,
    /// Dynamic max deflection without TMD (mm).
    no_tmd_max_mm: f64,
    /// DAF without TMD.
    no_tmd_daf: f64,
}

impl Baseline {
    fn of(speed_m_s: f64, (resp, d_static): (&Response, f64)) -> Self {
        Self {
            speed_m_s,
            static_max_mm: d_static * 1e3,
            no_tmd_max_mm: resp.d_max() * 1e3,
            no_tmd_daf: resp.d_max() / d_static,
        }
    }
}

/// One design of the study.
#[derive(Debug, Serialize)]
struct RunJson<'a> {
    /// Identifier (`s1-woa-90kmh`).
    id: &'a str,
    case: &'a str,
    design: &'a str,
    /// Speed (m/s).
    speed: f64,
    /// TMD masses (kg).
    masses: &'a [f64],
    /// Design vector (k (N/m), c (N·s/m) per TMD).
    x: &'a [f64],
    /// Each TMD's f = ω_TMD/ω₁.
    tmd_frequency_ratio: Vec<f64>,
    /// Each TMD's ζ.
    tmd_damping_ratio: Vec<f64>,
    /// Variables at a bound of the search box.
    at_bounds: &'a [String],
    performance: PerformanceJson,
    /// On the fresh roads (90 km/h designs).
    #[serde(skip_serializing_if = "Option::is_none")]
    out_of_sample: Option<&'a OutOfSample>,
    evaluations: Option<u64>,
    wall_s: Option<f64>,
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
    /// By design label (also under each run's `out_of_sample`, by `id`).
    out_of_sample: BTreeMap<&'a str, &'a OutOfSample>,
    robust: Option<RobustResults>,
    /// The design to build ([`Recommendation`]).
    recommendation: Option<Recommendation>,
}

/// Writes `results.json`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_json(
    dir: &Path,
    ctx: &Ctx,
    rows: &[Row],
    oos: &[(String, OutOfSample)],
    fast: (&Response, f64),
    slow: (&Response, f64),
    robust: Option<RobustResults>,
    recommendation: Option<Recommendation>,
) -> anyhow::Result<()> {
    let results = Results {
        tmdopt_version: crate::VERSION,
        quick: ctx.quick,
        seed: ctx.seed,
        budgets: ctx.b,
        code_limit_daf: ctx.limit,
        wall_s: ctx.wall,
        baselines: BTreeMap::from([
            ("90km/h", Baseline::of(FAST, fast)),
            ("50km/h", Baseline::of(SLOW, slow)),
        ]),
        runs: rows
            .iter()
            .map(|r| RunJson {
                id: &r.id,
                case: &r.case,
                design: &r.optimizer,
                speed: r.speed,
                masses: &r.masses,
                x: &r.x,
                tmd_frequency_ratio: r.tuning.iter().map(|t| t.frequency_ratio).collect(),
                tmd_damping_ratio: r.tuning.iter().map(|t| t.damping_ratio).collect(),
                at_bounds: &r.at_bounds,
                performance: (&r.perf).into(),
                out_of_sample: r.oos.as_ref(),
                evaluations: r.run.as_ref().map(|x| x.evaluations),
                wall_s: r.run.as_ref().map(|x| x.wall_s),
            })
            .collect(),
        out_of_sample: oos.iter().map(|(n, v)| (n.as_str(), v)).collect(),
        robust,
        recommendation,
    };
    let path = dir.join("results.json");
    write_atomic(&path, serde_json::to_string_pretty(&results)?.as_bytes())?;
    Ok(())
}
