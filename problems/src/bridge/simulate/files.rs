//! The files `tmdopt simulate --out DIR` writes for a bridge crossing, as data for the
//! application to write: `midspan.csv`, `envelope.csv`, their figures, and with a sweep
//! `sweep.csv` and its figures.

use serde::Serialize;

use super::report::SimulateReport;
use crate::bridge::model::system::{Response, Tmd};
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
    tmds: &[Tmd],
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
    if !tmds.is_empty() {
        out.extend(tmd_forces(resp, tmds)?);
    }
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

/// `tmd_forces.csv`: every step's time and, per TMD, its stroke and the forces of its
/// spring, its damper and both on the deck (upward positive); and `tmd_forces.svg`.
fn tmd_forces(resp: &Response, tmds: &[Tmd]) -> Result<[OutputFile; 2], String> {
    let forces: Vec<(Vec<f64>, Vec<f64>)> = tmds
        .iter()
        .enumerate()
        .map(|(j, t)| resp.tmd_forces(j, t))
        .collect();
    let e = |e: csv::Error| e.to_string();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["time_s".to_string()];
    for j in 0..tmds.len() {
        for q in ["stroke_mm", "spring_n", "damper_n", "force_n"] {
            header.push(format!("tmd{j}_{q}"));
        }
    }
    w.write_record(&header).map_err(e)?;
    let mut row = Vec::with_capacity(header.len());
    for (k, t) in resp.time.iter().enumerate() {
        row.clear();
        row.push(*t);
        for (j, (spring, damper)) in forces.iter().enumerate() {
            row.extend([
                resp.stroke[j][k] * 1e3,
                spring[k],
                damper[k],
                spring[k] + damper[k],
            ]);
        }
        w.serialize(&row).map_err(e)?;
    }
    let mut fig = Figure::new(
        "tmd_forces.svg",
        "TMD force on the deck",
        "time (s)",
        "spring + damper force, upward (kN)",
    );
    for (j, (spring, damper)) in forces.iter().enumerate() {
        let pts = resp
            .time
            .iter()
            .zip(spring.iter().zip(damper))
            .map(|(t, (s, d))| (*t, (s + d) * 1e-3))
            .collect();
        fig = fig.with(&format!("tmd[{j}]"), pts);
    }
    Ok([
        OutputFile::Csv {
            name: "tmd_forces.csv".into(),
            bytes: w.into_inner().map_err(|e| e.to_string())?,
        },
        OutputFile::Figure(fig),
    ])
}
