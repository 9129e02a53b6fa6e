//! The files `tmdopt simulate --out DIR` writes for a bridge crossing.

use std::path::Path;

use serde::Serialize;
use tmdopt_problems::bridge::model::system::Response;

use super::report::SimulateReport;
use crate::output::{csv_bytes, write_atomic};
use crate::plots::{line_chart, Chart, Series};

/// A row of `midspan.csv`.
#[derive(Serialize)]
struct MidspanRow {
    time_s: f64,
    dynamic_mm: f64,
    static_mm: f64,
    acceleration_m_s2: f64,
}

/// A row of `envelope.csv`.
#[derive(Serialize)]
struct EnvelopeRow {
    node: usize,
    x_m: f64,
    max_deflection_mm: f64,
}

/// `midspan.csv`, `envelope.csv`, the figures, with a sweep `sweep.csv` and its figures,
/// and `result.json` last.
pub(super) fn write_files(
    dir: &Path,
    report: &SimulateReport,
    resp: &Response,
    stat: &[f64],
    node_x: &[f64],
) -> anyhow::Result<()> {
    let hist: Vec<MidspanRow> = resp
        .time
        .iter()
        .zip(&resp.midspan)
        .zip(stat)
        .zip(&resp.midspan_acceleration)
        .map(|(((&time_s, d), st), &acceleration_m_s2)| MidspanRow {
            time_s,
            dynamic_mm: d * 1e3,
            static_mm: st * 1e3,
            acceleration_m_s2,
        })
        .collect();
    write_atomic(&dir.join("midspan.csv"), &csv_bytes(&hist)?)?;
    let env: Vec<EnvelopeRow> = resp
        .node_max
        .iter()
        .enumerate()
        .map(|(i, d)| EnvelopeRow {
            node: i + 1,
            x_m: node_x[i],
            max_deflection_mm: d * 1e3,
        })
        .collect();
    write_atomic(&dir.join("envelope.csv"), &csv_bytes(&env)?)?;
    write_figures(dir, resp, stat, node_x)?;
    if let Some(rows) = &report.sweep {
        super::sweep::write_sweep(dir, rows)?;
    }
    // The index last: a failure before it leaves no result.json for files that are
    // missing (and the folder's previous result.json, if any, stays whole).
    write_atomic(
        &dir.join("result.json"),
        serde_json::to_string_pretty(report)?.as_bytes(),
    )?;
    Ok(())
}

/// `midspan.svg` (dynamic and static midspan deflection vs time) and `envelope.svg`
/// (largest deflection of every node).
fn write_figures(dir: &Path, resp: &Response, stat: &[f64], node_x: &[f64]) -> std::io::Result<()> {
    let hist = |v: &[f64]| -> Vec<(f64, f64)> {
        resp.time
            .iter()
            .zip(v)
            .map(|(t, d)| (*t, d * 1e3))
            .collect()
    };
    line_chart(
        &dir.join("midspan.svg"),
        &Chart {
            title: "Midspan deflection",
            x_label: "time (s)",
            y_label: "downward deflection (mm)",
            log_y: false,
        },
        &[
            Series {
                name: "dynamic",
                points: hist(&resp.midspan),
            },
            Series {
                name: "static",
                points: hist(stat),
            },
        ],
        &[],
    )?;
    let nodes: Vec<(f64, f64)> = resp
        .node_max
        .iter()
        .enumerate()
        .map(|(i, d)| (node_x[i], d * 1e3))
        .collect();
    line_chart(
        &dir.join("envelope.svg"),
        &Chart {
            title: "Maximum deflection per node",
            x_label: "position along the span (m)",
            y_label: "max downward deflection (mm)",
            log_y: false,
        },
        &[Series {
            name: "dynamic",
            points: nodes,
        }],
        &[],
    )
}
