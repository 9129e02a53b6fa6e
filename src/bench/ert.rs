//! The bench's COCO measures: aRT per (problem, optimiser, target) in `ert.csv`, and
//! runtime ECDFs per dimension and BBOB function group (`ecdf_{d}D_{group}.svg`) or, for
//! a problem without a known optimum, per problem over relative targets
//! (`ecdf_{label}.svg`). Definitions in [`crate::coco::art`].

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::config::BenchPlan;
use super::runner::RunRecord;
use super::summary::runs_of;
use crate::coco::art::{self, Runtime};
use crate::output::{csv_bytes, write_atomic};
use crate::plots::{ecdf_chart, Series};

/// The runs of one (problem, optimiser) as the measures see them.
pub(crate) struct Performance {
    pub(crate) problem: String,
    pub(crate) dim: usize,
    /// BBOB's function number, for the function groups.
    pub(crate) bbob: Option<u32>,
    /// Relative targets (no known optimum) rather than gaps.
    pub(crate) relative: bool,
    pub(crate) optimizer: usize,
    pub(crate) runs: Vec<Runtime>,
}

/// One row of `ert.csv`.
#[derive(Debug, Serialize)]
pub(crate) struct ErtRow {
    problem: String,
    dim: usize,
    optimizer: String,
    target: f64,
    /// Empty when no run reached the target (aRT infinite).
    art: Option<f64>,
    successes: usize,
    runs: usize,
    /// `gap` (f − f_opt) or `relative` ((f − f_best)/|f_best|).
    target_kind: &'static str,
}

fn band(plan: &BenchPlan) -> [f64; 2] {
    plan.raw.target_band.unwrap_or([1.0, 1e-6])
}

/// The measures' view of every single-objective (problem, optimiser) of the bench.
pub(crate) fn measures(plan: &BenchPlan, records: &[RunRecord]) -> Vec<Performance> {
    let mut out = Vec::new();
    for (p, problem) in &plan.problems {
        let all: Vec<&RunRecord> = records.iter().filter(|r| r.problem == p.label).collect();
        if all.is_empty() || all.iter().any(|r| r.is_multi()) {
            continue;
        }
        let known = !p.instances.is_empty() || problem.known_optimum().is_some();
        let shift = |r: &RunRecord| {
            if p.instances.is_empty() {
                problem.known_optimum().unwrap_or(0.0)
            } else {
                r.offset()
            }
        };
        let best = all
            .iter()
            .map(|r| r.result.best_cost)
            .fold(f64::INFINITY, f64::min);
        let scale = if best != 0.0 && best.is_finite() {
            best.abs()
        } else {
            1.0
        };
        let bbob = crate::ioh::IohFunction::bbob(&p.name).map(|f| f.id);
        for (oi, o) in plan.optimizers.iter().enumerate() {
            let runs: Vec<Runtime> = runs_of(records, &p.label, &o.label)
                .into_iter()
                .map(|r| Runtime {
                    trace: r
                        .result
                        .trace
                        .iter()
                        .map(|t| {
                            let v = if known {
                                t.best_cost - shift(r)
                            } else {
                                (t.best_cost - best) / scale
                            };
                            (t.evaluations, v)
                        })
                        .collect(),
                    evaluations: r.result.evaluations,
                })
                .collect();
            if runs.is_empty() {
                continue;
            }
            out.push(Performance {
                problem: p.label.clone(),
                dim: problem.dim(),
                bbob,
                relative: !known,
                optimizer: oi,
                runs,
            });
        }
    }
    out
}

/// The aRT targets of a measure: COCO's 10², …, 10⁻⁸, or the band's decades.
pub(crate) fn art_targets(plan: &BenchPlan, relative: bool) -> Vec<f64> {
    if !relative {
        return art::standard_targets();
    }
    let [hi, lo] = band(plan);
    let (a, b) = (hi.log10().floor() as i32, lo.log10().ceil() as i32);
    (b..=a).rev().map(|k| 10f64.powi(k)).collect()
}

/// The rows of `ert.csv`.
pub(crate) fn ert_rows(plan: &BenchPlan, perf: &[Performance]) -> Vec<ErtRow> {
    let mut rows = Vec::new();
    for m in perf {
        for t in art_targets(plan, m.relative) {
            let (a, successes) = art::art(&m.runs, t);
            rows.push(ErtRow {
                problem: m.problem.clone(),
                dim: m.dim,
                optimizer: plan.optimizers[m.optimizer].label.clone(),
                target: t,
                art: a.is_finite().then_some(a),
                successes,
                runs: m.runs.len(),
                target_kind: if m.relative { "relative" } else { "gap" },
            });
        }
    }
    rows
}

/// `ert.csv`.
pub(crate) fn write_ert_csv(
    dir: &Path,
    plan: &BenchPlan,
    perf: &[Performance],
) -> anyhow::Result<()> {
    write_atomic(&dir.join("ert.csv"), &csv_bytes(&ert_rows(plan, perf))?)?;
    Ok(())
}

/// The ECDF figures, with their file names and what each shows.
pub(crate) fn write_ecdf_figures(
    dir: &Path,
    plan: &BenchPlan,
    perf: &[Performance],
) -> anyhow::Result<Vec<(String, String)>> {
    let mut figures = Vec::new();
    // Known optima: per dimension, all functions and each BBOB group.
    let mut by_dim: BTreeMap<usize, Vec<&Performance>> = BTreeMap::new();
    for m in perf.iter().filter(|m| !m.relative) {
        by_dim.entry(m.dim).or_default().push(m);
    }
    let targets = art::ecdf_targets();
    for (dim, ms) in &by_dim {
        let mut groups: Vec<(String, Vec<&Performance>)> = vec![("all".into(), ms.clone())];
        for (g, _) in art::BBOB_GROUPS.iter() {
            let sel: Vec<&Performance> = ms
                .iter()
                .copied()
                .filter(|m| m.bbob.and_then(art::bbob_group) == Some(g))
                .collect();
            if !sel.is_empty() {
                groups.push((g.to_string(), sel));
            }
        }
        for (g, sel) in groups {
            let functions: std::collections::BTreeSet<&str> =
                sel.iter().map(|m| m.problem.as_str()).collect();
            let title = format!(
                "{dim}-D, {g}: {} problem{}, 51 targets 1e2..1e-8",
                functions.len(),
                if functions.len() == 1 { "" } else { "s" }
            );
            let file = format!("ecdf_{dim}D_{}.svg", g.replace(' ', "-"));
            draw(dir, &file, &title, plan, &sel, &targets, *dim)?;
            figures.push((file, title));
        }
    }
    // Relative targets: one figure per problem.
    let [hi, lo] = band(plan);
    let rel_targets = art::log_spaced(hi, lo, 51);
    let mut by_problem: BTreeMap<&str, Vec<&Performance>> = BTreeMap::new();
    for m in perf.iter().filter(|m| m.relative) {
        by_problem.entry(m.problem.as_str()).or_default().push(m);
    }
    for (label, ms) in by_problem {
        let title = format!("{label}: 51 relative targets {hi:e}..{lo:e} above the best found");
        let file = format!("ecdf_{}.svg", crate::ioh::file_safe(label));
        draw(dir, &file, &title, plan, &ms, &rel_targets, ms[0].dim)?;
        figures.push((file, title));
    }
    Ok(figures)
}

fn draw(
    dir: &Path,
    file: &str,
    title: &str,
    plan: &BenchPlan,
    ms: &[&Performance],
    targets: &[f64],
    dim: usize,
) -> anyhow::Result<()> {
    let names: Vec<&str> = plan.optimizers.iter().map(|o| o.label.as_str()).collect();
    let series: Vec<Series> = names
        .iter()
        .enumerate()
        .map(|(oi, name)| {
            let runs: Vec<Runtime> = ms
                .iter()
                .filter(|m| m.optimizer == oi)
                .flat_map(|m| m.runs.iter().cloned())
                .collect();
            Series {
                name,
                points: art::ecdf(&runs, targets)
                    .into_iter()
                    .map(|(e, f)| (e / dim as f64, f))
                    .collect(),
            }
        })
        .collect();
    ecdf_chart(&dir.join(file), title, "evaluations / dimension", &series)?;
    Ok(())
}
