//! The paper study's figures: envelopes, midspan histories, convergence, classical vs
//! optimised.

use std::path::Path;

use tmdopt_problems::bridge::model::system::{Response, StaticResponse};

use super::rows::{Row, FAST};
use crate::plots::{line_chart, Chart, Series};

/// Writes `envelope.svg`, `midspan.svg`, `convergence.svg`, `classical.svg`.
pub(crate) fn write_figures(
    dir: &Path,
    rows: &[Row],
    no_tmd: &Response,
    stat: &StaticResponse,
    span: f64,
) -> std::io::Result<()> {
    let le = span / (no_tmd.node_max.len() - 1) as f64;
    let env = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, d)| (i as f64 * le, d * 1e3))
            .collect()
    };
    // Midspan deflection (mm) against the crossing's time steps (s).
    let history = |midspan: &[f64]| -> Vec<(f64, f64)> {
        no_tmd
            .time
            .iter()
            .zip(midspan)
            .map(|(t, d)| (*t, d * 1e3))
            .collect()
    };
    let hist = |r: &Response| history(&r.midspan);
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
            log_x: false,
        },
        &series,
        &[],
    )?;

    let mut series = vec![
        Series {
            name: "static",
            points: history(&stat.midspan),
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
            log_x: false,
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
            // Evaluations span decades (1 to 30 000 in the full study).
            log_x: true,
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
            log_x: false,
        },
        &series,
        &[],
    )
}
