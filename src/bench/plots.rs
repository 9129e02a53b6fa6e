//! The bench's figures: convergence (median and 25–75% band) and final-cost box plots.

use std::collections::BTreeMap;
use std::path::Path;

use tmdopt_algorithms::stats::quantile;
use tmdopt_algorithms::TracePoint;

use super::config::BenchPlan;
use super::runner::RunRecord;
use super::summary::{finals, runs_of};
use crate::plots::{box_chart, line_chart, Band, Chart, Series};

pub(crate) fn file_label(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Best cost after `e` evaluations from a per-improvement trace (None before the first).
fn best_at(trace: &[TracePoint], e: f64) -> Option<f64> {
    let i = trace.partition_point(|p| (p.evaluations as f64) <= e);
    (i > 0).then(|| trace[i - 1].best_cost)
}

/// Median curve and 25–75% band of one optimiser.
type Curves = (Vec<(f64, f64)>, Vec<(f64, f64, f64)>);

pub(crate) fn write_plots(
    dir: &Path,
    plan: &BenchPlan,
    records: &[RunRecord],
) -> std::io::Result<()> {
    for (p, _) in &plan.problems {
        let mut series_pts: BTreeMap<usize, Curves> = BTreeMap::new();
        let mut groups = Vec::new();
        let max_e = records
            .iter()
            .filter(|r| r.problem == p.label)
            .map(|r| r.result.evaluations)
            .max()
            .unwrap_or(1) as f64;
        // A multi-objective problem is drawn as hypervolume (minus its "cost").
        let multi = records.iter().any(|r| r.problem == p.label && r.is_multi());
        let sign = if multi { -1.0 } else { 1.0 };
        let all_positive = !multi
            && records.iter().filter(|r| r.problem == p.label).all(|r| {
                r.result
                    .trace
                    .iter()
                    .all(|t| t.best_cost - r.offset() > 0.0)
            });
        for (oi, o) in plan.optimizers.iter().enumerate() {
            let runs = runs_of(records, &p.label, &o.label);
            if runs.is_empty() {
                continue;
            }
            let traces: Vec<Vec<TracePoint>> = runs.iter().map(|r| r.cost_trace()).collect();
            let mut med = Vec::new();
            let mut band = Vec::new();
            for k in 0..=100 {
                // Log-spaced: the x axis is logarithmic (runs span decades of evaluations).
                let e = max_e.powf(k as f64 / 100.0).round();
                let vals: Vec<f64> = traces
                    .iter()
                    .zip(&runs)
                    .filter_map(|(t, r)| best_at(t, e).map(|c| sign * (c - r.offset())))
                    .collect();
                if vals.len() == runs.len() {
                    med.push((e, quantile(&vals, 0.5)));
                    band.push((e, quantile(&vals, 0.25), quantile(&vals, 0.75)));
                }
            }
            series_pts.insert(oi, (med, band));
            let f = finals(records, &p.label, &o.label);
            groups.push((o.label.as_str(), f.into_iter().map(|c| sign * c).collect()));
        }
        let series: Vec<Series> = series_pts
            .iter()
            .map(|(oi, (m, _))| Series {
                name: &plan.optimizers[*oi].label,
                points: m.clone(),
            })
            .collect();
        let bands: Vec<Band> = series_pts
            .iter()
            .map(|(oi, (_, b))| Band {
                name: &plan.optimizers[*oi].label,
                points: b.clone(),
            })
            .collect();
        let what = if multi {
            "hypervolume"
        } else if !p.instances.is_empty() {
            "best f − f_opt"
        } else {
            "best cost"
        };
        let title = format!("{}: median {what} (25–75% band)", p.label);
        line_chart(
            &dir.join(format!("convergence_{}.svg", file_label(&p.label))),
            &Chart {
                title: &title,
                x_label: "evaluations",
                y_label: what,
                log_y: all_positive,
                log_x: true,
            },
            &series,
            &bands,
        )?;
        let title = format!("{}: final {what}", p.label);
        box_chart(
            &dir.join(format!("final_{}.svg", file_label(&p.label))),
            &Chart {
                title: &title,
                x_label: "optimiser",
                y_label: if multi {
                    "final hypervolume"
                } else {
                    "final best cost"
                },
                log_y: all_positive,
                log_x: false,
            },
            &groups,
        )?;
    }
    Ok(())
}
