//! The bench's tables: `runs.csv`, `summary.csv`, `summary.md`.

use std::path::Path;

use super::config::BenchPlan;
use super::runner::{csv_row, RunRecord, CSV_HEADER};
use super::summary::SummaryRow;
use crate::output::{csv_bytes, markdown_table, write_atomic};

/// `runs.csv`: one row per run, in config order.
pub(crate) fn write_runs_csv(dir: &Path, records: &[RunRecord]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(CSV_HEADER)?;
    for r in records {
        w.write_record(csv_row(r))?;
    }
    let path = dir.join("runs.csv");
    write_atomic(&path, &w.into_inner()?)?;
    Ok(())
}

fn opt_num(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or(String::new(), f)
}

/// `summary.csv` (one row per (problem, optimiser), the [`SummaryRow`] fields) and
/// `summary.md` (the same as a Markdown table, with the bench's settings).
pub(crate) fn write_summary(
    dir: &Path,
    plan: &BenchPlan,
    rows: &[SummaryRow],
) -> anyhow::Result<()> {
    let path = dir.join("summary.csv");
    write_atomic(&path, &csv_bytes(rows)?)?;
    let b = &plan.budget;
    let limits = [
        b.max_evaluations.map(|e| format!("{e} evaluations")),
        b.max_evaluations_per_dim
            .map(|e| format!("{e} evaluations per variable")),
        b.max_iterations.map(|i| format!("{i} iterations")),
        b.max_seconds.map(|t| format!("{t} s")),
    ];
    let mut s = format!(
        "# tmdopt bench\n\ntmdopt {} · master seed {} · {} runs per pair · budget: {} · reference: {} · success: within {:e} of the target\n\n",
        crate::VERSION,
        plan.raw.master_seed,
        plan.raw.runs,
        limits.into_iter().flatten().collect::<Vec<_>>().join(", "),
        plan.reference,
        plan.raw.success_tolerance
    );
    let p_vs = format!("p vs {}", plan.reference);
    let vs = format!("vs {}", plan.reference);
    let header = [
        "problem",
        "optimizer",
        "runs",
        "best",
        "median",
        "mean",
        "std",
        "worst",
        "success",
        "median evals to target",
        "median wall (s)",
        "µs/eval",
        p_vs.as_str(),
        vs.as_str(),
        "indicator",
    ];
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.problem.clone(),
                r.optimizer.clone(),
                r.runs.to_string(),
                format!("{:.4e}", r.best),
                format!("{:.4e}", r.median),
                format!("{:.4e}", r.mean),
                format!("{:.2e}", r.std),
                format!("{:.4e}", r.worst),
                opt_num(r.success_rate, |v| format!("{:.0}%", v * 100.0)),
                opt_num(r.median_evals_to_target, |v| format!("{v:.0}")),
                format!("{:.3}", r.median_wall_s),
                format!("{:.2}", r.time_per_eval_us),
                opt_num(r.p_vs_reference, |v| format!("{v:.2e}")),
                r.vs_reference.clone(),
                r.indicator.to_string(),
            ]
        })
        .collect();
    s.push_str(&markdown_table(&header, &table));
    let path = dir.join("summary.md");
    write_atomic(&path, s.as_bytes())?;
    Ok(())
}
