//! The report, figure and HTML page of `tmdopt study rail`.

use std::path::Path;

use super::{RailResults, ADEQUATE, BALLASTED_LIMIT};
use crate::output::markdown_table;
use crate::plots::{line_chart, Chart, Series};
use crate::text::number;

/// `deck_acceleration_by_speed.svg`: per design, the largest deck acceleration over the
/// trains at each speed under interaction.
pub(super) fn figure(out: &Path, r: &RailResults) -> std::io::Result<()> {
    let series: Vec<Series> = r
        .designs
        .iter()
        .map(|d| Series {
            name: &d.design,
            points: d.by_speed.iter().map(|(v, a, _)| (*v, *a)).collect(),
        })
        .collect();
    line_chart(
        &out.join("deck_acceleration_by_speed.svg"),
        &Chart {
            title: "Deck acceleration under interaction (largest over the trains)",
            x_label: "speed (m/s)",
            y_label: "deck acceleration (m/s²)",
            log_y: false,
            log_x: false,
        },
        &series,
        &[],
    )
}

/// A number, or – for none (the bare bridge's tuning).
fn dash(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        number(v)
    }
}

fn percent(v: f64) -> String {
    format!("{:+.1} %", 100.0 * v)
}

/// `report.md`.
pub(super) fn report(r: &RailResults, wall: f64) -> String {
    let mut s =
        String::from("# Rail study: does train–bridge interaction change the TMD design?\n\n");
    if r.quick {
        s += "**Quick run** (`--quick`): one train, three speeds and a tiny budget; the numbers show the format only.\n\n";
    }
    let verdict = if r.moving_forces_adequate {
        "adequate"
    } else {
        "not adequate"
    };
    s += &format!(
        "**The TMD designed under moving forces is {verdict} under interaction**: its largest deck acceleration \
         under interaction is {} that of the design optimised under interaction (adequate: within {:.0} %). \
         The design with EN 1991-2's Δζ = {:.3} % is {}.\n\n",
        percent(r.moving_forces_excess),
        100.0 * ADEQUATE,
        r.delta_zeta_percent,
        percent(r.delta_zeta_excess),
    );
    let rows: Vec<Vec<String>> = r
        .designs
        .iter()
        .map(|d| {
            vec![
                d.design.clone(),
                dash(d.frequency_ratio),
                dash(d.damping_ratio),
                number(d.interaction_deck_acceleration_m_s2),
                format!("{} at {} m/s", d.interaction_worst.0, d.interaction_worst.1),
                number(d.moving_forces_deck_acceleration_m_s2),
                number(d.delta_zeta_deck_acceleration_m_s2),
                number(d.max_car_body_acceleration_m_s2),
                number(d.min_wheel_load_ratio),
                if d.interaction_deck_acceleration_m_s2 <= BALLASTED_LIMIT {
                    "yes".into()
                } else {
                    "no".into()
                },
            ]
        })
        .collect();
    s += &markdown_table(
        &[
            "design",
            "f_TMD/f₁",
            "ζ_TMD",
            "deck acc., interaction (m/s²)",
            "worst case",
            "deck acc., moving forces (m/s²)",
            "deck acc., moving forces + Δζ (m/s²)",
            "car body (m/s²)",
            "min Q/Q₀",
            "≤ 3.5 m/s²",
        ],
        &rows,
    );
    s += "\nEvery design is evaluated on every crossing of the envelope under each model; `interaction` are the \
          axles as ICE 3 coaches (bodies and bogies in bounce and pitch, primary and secondary suspensions, \
          linearised Hertz contact on the track's support; docs/MODEL.md §10) on smooth track. \
          3.5 m/s² is EN 1990 A2.4.4.2.1(4)'s limit for ballasted track; the car-body acceleration is passenger \
          comfort (EN 1990 A2.4.4.3: 1.0 m/s² very good, 1.3 good, 2.0 acceptable) and Q/Q₀ the smallest \
          wheel load over its static value.\n\n";
    let opt: Vec<Vec<String>> = r
        .optimised
        .iter()
        .map(|o| {
            vec![
                serde_json::to_value(o.model)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default(),
                number(o.best_cost),
                o.evaluations.to_string(),
                format!("{:.1}", o.wall_s),
            ]
        })
        .collect();
    s += "## The optimisations\n\n";
    s += &format!(
        "CMA-ES (population {}, {} iterations, seed {}, Den Hartog's and Warburton's designs in the first \
         population), objective the largest deck acceleration over {} at {} speeds from {} to {} m/s, each \
         under its own model. Wall time of the study {:.1} s; one crossing step by step (the first train at the \
         first speed) took {:.3} s with interaction and {:.4} s as moving forces (which the optimisation \
         evaluates by superposition of the axles, README \"Railway\").\n\n",
        r.sizes.population,
        r.sizes.iterations,
        r.seed,
        r.sizes.trains.join(", "),
        r.sizes.speeds.len(),
        r.sizes.speeds.first().copied().unwrap_or(f64::NAN),
        r.sizes.speeds.last().copied().unwrap_or(f64::NAN),
        wall,
        r.crossing_s.0,
        r.crossing_s.1,
    );
    s += &markdown_table(
        &["model", "best cost (m/s²)", "evaluations", "wall (s)"],
        &opt,
    );
    s += "\nFigures: `deck_acceleration_by_speed.svg`. Every number, and every design's k and c, in `rail.json`.\n";
    s
}

/// `report.html`: the verdict and the table first.
pub(super) fn html(out: &Path, report: &str, seed: u64, quick: bool) -> anyhow::Result<()> {
    let lines: Vec<&str> = report.lines().skip(1).collect();
    let split = lines
        .iter()
        .position(|l| l.starts_with("## "))
        .unwrap_or(lines.len());
    crate::html::write(
        out,
        &crate::html::Report {
            title: "tmdopt study: TMD design under moving forces and train–bridge interaction".into(),
            subtitle: format!(
                "tmdopt {} · seed {seed}{}",
                crate::VERSION,
                if quick { " · quick run" } else { "" }
            ),
            decision: Some(format!(
                "## What interaction changes\n\n{}",
                lines[..split].join("\n")
            )),
            body: lines[split..].join("\n"),
            figures: vec![(
                "deck_acceleration_by_speed.svg".into(),
                "largest deck acceleration over the trains at each speed, under interaction, per design"
                    .into(),
            )],
            inputs: vec![(
                "the study".into(),
                format!(
                    "tmdopt study rail --seed {seed}{}\n(configs/rail-hslm-tmd.toml's bridge and TMD; every design in rail.json)",
                    if quick { " --quick" } else { "" }
                ),
            )],
            checks: crate::html::CHECKS.into(),
        },
    )?;
    Ok(())
}
