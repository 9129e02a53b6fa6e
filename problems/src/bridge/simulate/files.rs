//! The files `tmdopt simulate --out DIR` writes for a bridge crossing, as data for the
//! application to write: `midspan.csv`, `envelope.csv`, their figures, and with a sweep
//! `sweep.csv` and its figures.

use serde::Serialize;

use super::report::SimulateReport;
use crate::bridge::model::system::Response;
use crate::structure::output::csv_bytes;
use crate::structure::{Figure, OutputFile};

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

/// Every file of `--out` but `result.json`, in the order they are written.
pub(super) fn files(
    report: &SimulateReport,
    resp: &Response,
    stat: &[f64],
    node_x: &[f64],
) -> Result<Vec<OutputFile>, String> {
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
    let mut out = vec![
        OutputFile::Csv {
            name: "midspan.csv".into(),
            bytes: csv_bytes(&hist)?,
        },
        OutputFile::Csv {
            name: "envelope.csv".into(),
            bytes: csv_bytes(&env)?,
        },
    ];
    out.extend(
        figures(resp, stat, node_x)
            .into_iter()
            .map(OutputFile::Figure),
    );
    if let Some(rows) = &report.sweep {
        out.extend(super::sweep::files(rows)?);
    }
    Ok(out)
}

/// `midspan.svg` (dynamic and static midspan deflection vs time) and `envelope.svg`
/// (largest deflection of every node).
fn figures(resp: &Response, stat: &[f64], node_x: &[f64]) -> [Figure; 2] {
    let hist = |v: &[f64]| -> Vec<(f64, f64)> {
        resp.time
            .iter()
            .zip(v)
            .map(|(t, d)| (*t, d * 1e3))
            .collect()
    };
    let nodes: Vec<(f64, f64)> = resp
        .node_max
        .iter()
        .enumerate()
        .map(|(i, d)| (node_x[i], d * 1e3))
        .collect();
    [
        Figure::new(
            "midspan.svg",
            "Midspan deflection",
            "time (s)",
            "downward deflection (mm)",
        )
        .with("dynamic", hist(&resp.midspan))
        .with("static", hist(stat)),
        Figure::new(
            "envelope.svg",
            "Maximum deflection per node",
            "position along the span (m)",
            "max downward deflection (mm)",
        )
        .with("dynamic", nodes),
    ]
}
