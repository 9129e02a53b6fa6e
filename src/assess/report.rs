//! The assessment's verdict, its Markdown report and its figures.

use std::path::Path;

use super::AssessReport;
use crate::output::write_atomic;
use crate::plots::{box_chart, line_chart, Chart, Series};
use crate::text::number;

/// One sentence: the worst response with the TMDs against the limit, without them, and
/// detuned (`worst_*` = (value, speed m/s)).
pub fn verdict(
    rail: bool,
    limit: f64,
    worst_without: (f64, f64),
    worst_with: (f64, f64),
    detuned: f64,
) -> String {
    let (what, unit) = if rail {
        ("deck acceleration", " m/s²")
    } else {
        ("DAF", "")
    };
    let side = |v: f64| if v <= limit { "meets" } else { "exceeds" };
    format!(
        "With the TMDs the largest {what} is {}{unit} at {} m/s ({} the limit {}{unit}; without them {}{unit} at {} m/s, {} it); detuned by up to ±20% in frequency or ±50% in damping it reaches {}{unit} ({} the limit).",
        number(worst_with.0),
        number(worst_with.1),
        side(worst_with.0),
        number(limit),
        number(worst_without.0),
        number(worst_without.1),
        side(worst_without.0),
        number(detuned),
        side(detuned),
    )
}

/// The Markdown report.
pub fn markdown(r: &AssessReport) -> String {
    let mut s = String::new();
    let unit = if r.kind == "rail" { "m/s²" } else { "-" };
    s += &format!("# Assessment of a TMD design ({} bridge)\n\n", r.kind);
    s += &format!("**Verdict.** {}\n\n", r.verdict);
    s += &format!(
        "Criterion: `{}` ({unit}), limit {} ({}). ",
        r.criterion,
        number(r.limit),
        r.limit_source
    );
    if !r.trains.is_empty() {
        s += &format!("Envelope over {}. ", r.trains.join(", "));
    }
    s += &format!(
        "Approach road: {} m. {} crossings in {} s.\n\n",
        number(r.approach_m),
        r.crossings,
        number(r.wall_s)
    );
    s += "## Response against speed\n\n";
    s += "| speed (m/s) | d_max without (mm) | d_max with (mm) | DAF without | DAF with | deck acc. without (m/s²) | deck acc. with (m/s²) |\n";
    s += "|---:|---:|---:|---:|---:|---:|---:|\n";
    for row in &r.speeds {
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            number(row.speed),
            number(row.without.dynamic_max_mm),
            number(row.with.dynamic_max_mm),
            number(row.without.daf),
            number(row.with.daf),
            number(row.without.max_deck_acceleration),
            number(row.with.max_deck_acceleration)
        );
    }
    if r.speeds
        .iter()
        .any(|row| row.with.max_car_body_acceleration_m_s2.is_some())
    {
        s += &ride_table(r);
    }
    s += &format!(
        "\n## Detuning\n\nThe largest `{}` over the speeds with every TMD's frequency and damping scaled.\n\n",
        r.criterion
    );
    s += "| frequency factor | damping factor | response |\n|---:|---:|---:|\n";
    for d in &r.detuning {
        s += &format!(
            "| {} | {} | {} |\n",
            number(d.frequency_factor),
            number(d.damping_factor),
            number(d.response)
        );
    }
    if let Some(one) = &r.single_tmd {
        s += &super::detuning::markdown(one, &r.detuning, r.config.tmd.len(), unit);
    }
    if let Some(c) = &r.en1991 {
        s += &super::en1991::markdown(c);
    }
    if !r.roads.is_empty() {
        s += &format!(
            "\n## Fresh roads\n\n{} roads per class at {} m/s: DAF quantiles (5%, 50%, 95%) and the share above the limit {}.\n\n",
            r.roads[0].daf_with.len(),
            number(r.config.speed),
            number(r.limit)
        );
        s += "| class | DAF without | DAF with | P(DAF > limit) without | with |\n|---|---|---|---:|---:|\n";
        for row in &r.roads {
            let q = |v: &[f64; 3]| v.map(number).join(", ");
            s += &format!(
                "| {} | {} | {} | {} | {} |\n",
                row.class,
                q(&row.daf_quantiles_without),
                q(&row.daf_quantiles_with),
                number(row.exceedance_without),
                number(row.exceedance_with)
            );
        }
    }
    s
}

/// Trains of interacting coaches: per speed the largest car-body acceleration and the
/// smallest wheel-load ratio over the trains, without and with the TMDs.
fn ride_table(r: &AssessReport) -> String {
    let o = |v: Option<f64>| v.map_or_else(|| "–".to_string(), number);
    let mut s = String::from(
        "\n## Passengers and wheels (train–bridge interaction)\n\nThe largest car-body acceleration \
         (EN 1990 A2.4.4.3, Table A2.9: 1.0 m/s² very good, 1.3 good, 2.0 acceptable) and the smallest \
         wheel load over its static value Q/Q₀ over the trains.\n\n\
         | speed (m/s) | car body without (m/s²) | car body with (m/s²) | Q/Q₀ without | Q/Q₀ with |\n\
         |---:|---:|---:|---:|---:|\n",
    );
    for row in &r.speeds {
        s += &format!(
            "| {} | {} | {} | {} | {} |\n",
            number(row.speed),
            o(row.without.max_car_body_acceleration_m_s2),
            o(row.with.max_car_body_acceleration_m_s2),
            o(row.without.min_wheel_load_ratio),
            o(row.with.min_wheel_load_ratio)
        );
    }
    s
}

/// `speed.svg`, `detuning.svg` and, for road bridges, `roads.svg`.
pub fn write_figures(dir: &Path, r: &AssessReport) -> anyhow::Result<()> {
    let rail = r.kind == "rail";
    let judged = |x: &super::Responses| {
        if rail {
            x.max_deck_acceleration
        } else {
            x.daf
        }
    };
    let y_label = if rail {
        "max deck acceleration (m/s²)"
    } else {
        "DAF"
    };
    let limit: Vec<(f64, f64)> = r.speeds.iter().map(|s| (s.speed, r.limit)).collect();
    line_chart(
        &dir.join("speed.svg"),
        &Chart {
            title: "Response against speed",
            x_label: "speed (m/s)",
            y_label,
            log_y: false,
            log_x: false,
        },
        &[
            Series {
                name: "without TMD",
                points: r
                    .speeds
                    .iter()
                    .map(|s| (s.speed, judged(&s.without)))
                    .collect(),
            },
            Series {
                name: "with TMD",
                points: r
                    .speeds
                    .iter()
                    .map(|s| (s.speed, judged(&s.with)))
                    .collect(),
            },
            Series {
                name: "limit",
                points: limit,
            },
        ],
        &[],
    )?;
    let pts = |freq: bool| -> Vec<(f64, f64)> {
        r.detuning
            .iter()
            .filter(|d| {
                if freq {
                    d.damping_factor == 1.0
                } else {
                    d.frequency_factor == 1.0
                }
            })
            .map(|d| {
                (
                    if freq {
                        d.frequency_factor
                    } else {
                        d.damping_factor
                    },
                    d.response,
                )
            })
            .collect()
    };
    line_chart(
        &dir.join("detuning.svg"),
        &Chart {
            title: "Sensitivity to detuning",
            x_label: "factor on the design's TMD frequency or damping",
            y_label,
            log_y: false,
            log_x: false,
        },
        &[
            Series {
                name: "frequency",
                points: pts(true),
            },
            Series {
                name: "damping",
                points: pts(false),
            },
        ],
        &[],
    )?;
    if !r.roads.is_empty() {
        let labels: Vec<(String, Vec<f64>)> = r
            .roads
            .iter()
            .flat_map(|row| {
                [
                    (format!("{} without", row.class), row.daf_without.clone()),
                    (format!("{} with", row.class), row.daf_with.clone()),
                ]
            })
            .collect();
        let groups: Vec<(&str, Vec<f64>)> = labels
            .iter()
            .map(|(l, v)| (l.as_str(), v.clone()))
            .collect();
        box_chart(
            &dir.join("roads.svg"),
            &Chart {
                title: "DAF over fresh roads",
                x_label: "ISO 8608 class",
                y_label: "DAF",
                log_y: false,
                log_x: false,
            },
            &groups,
        )?;
    }
    Ok(())
}

/// Writes `report.md`, which links the figures: after them, so that a failure before it
/// leaves no report linking missing figures.
pub fn write_index(dir: &Path, r: &AssessReport) -> anyhow::Result<()> {
    let md = markdown(r);
    write_atomic(&dir.join("report.md"), md.as_bytes())?;
    // report.html: the verdict and the design first, then the tables, the figures and
    // the design's config.
    let mut decision = format!("## Verdict\n\n**{}**\n\n", r.verdict);
    decision += "| TMD | node | mass (kg) | k (N/m) | c (N·s/m) |\n|---|---:|---:|---:|---:|\n";
    for (i, t) in r.config.tmd.iter().enumerate() {
        decision += &format!(
            "| {} | {} | {} | {:.6e} | {:.6e} |\n",
            i + 1,
            t.node,
            number(t.mass),
            t.k,
            t.c
        );
    }
    decision += &format!(
        "\nCriterion `{}`, limit {} ({}).\n",
        r.criterion,
        number(r.limit),
        r.limit_source
    );
    let body = md
        .lines()
        .skip(1)
        .filter(|l| !l.starts_with("**Verdict.**"))
        .collect::<Vec<_>>()
        .join("\n");
    let mut figures = vec![
        (
            "speed.svg".to_string(),
            "the judged response against speed, without and with the TMDs".to_string(),
        ),
        (
            "detuning.svg".to_string(),
            "the response with every TMD's frequency and damping scaled".to_string(),
        ),
    ];
    if !r.roads.is_empty() {
        figures.push((
            "roads.svg".to_string(),
            "DAF on fresh roads of each class, without and with the TMDs".to_string(),
        ));
    }
    crate::html::write(
        dir,
        &crate::html::Report {
            title: format!("Assessment of a TMD design ({} bridge)", r.kind),
            subtitle: format!(
                "tmdopt {} · {} crossings in {} s",
                crate::VERSION,
                r.crossings,
                number(r.wall_s)
            ),
            decision: Some(decision),
            body,
            figures,
            inputs: vec![(
                "the design's config (as used)".into(),
                toml::to_string(&r.config).unwrap_or_else(|e| format!("(not printable: {e})")),
            )],
            checks: crate::html::CHECKS.into(),
        },
    )?;
    Ok(())
}
