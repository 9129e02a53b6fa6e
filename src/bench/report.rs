//! The bench's tables: `runs.csv`, `summary.csv`, `summary.md`.

use std::path::Path;

use super::config::BenchPlan;
use super::ert::{art_targets, Performance};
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
) -> anyhow::Result<String> {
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
    let constrained = rows.iter().any(|r| r.feasible_rate.is_some());
    let mut header = header.to_vec();
    if constrained {
        header.insert(9, "feasible");
    }
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let mut row = vec![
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
            ];
            if constrained {
                row.insert(
                    9,
                    opt_num(r.feasible_rate, |v| format!("{:.0}%", v * 100.0)),
                );
            }
            row
        })
        .collect();
    s.push_str(&markdown_table(&header, &table));
    let path = dir.join("summary.md");
    write_atomic(&path, s.as_bytes())?;
    Ok(s)
}

/// The aRT table of the report: per (problem, optimiser) the aRT (evaluations) at each
/// target and the runs that reached it.
fn art_table(plan: &BenchPlan, perf: &[Performance]) -> String {
    let mut s = String::new();
    for relative in [false, true] {
        let sel: Vec<&Performance> = perf.iter().filter(|m| m.relative == relative).collect();
        if sel.is_empty() {
            continue;
        }
        let targets = art_targets(plan, relative);
        s += if relative {
            "\n### aRT to relative targets (f − f_best)/|f_best|\n\n"
        } else {
            "\n### aRT to targets f − f_opt\n\n"
        };
        s += "aRT in evaluations (COCO's definition: all evaluations of all runs until the target or their end, over the successful runs), and in brackets the runs that reached the target; ∞ when none did.\n\n";
        let mut header = vec!["problem".to_string(), "optimizer".to_string()];
        header.extend(targets.iter().map(|t| format!("{t:.0e}")));
        let head: Vec<&str> = header.iter().map(String::as_str).collect();
        let table: Vec<Vec<String>> = sel
            .iter()
            .map(|m| {
                let mut row = vec![
                    m.problem.clone(),
                    plan.optimizers[m.optimizer].label.clone(),
                ];
                row.extend(targets.iter().map(|t| {
                    let (a, k) = crate::coco::art::art(&m.runs, *t);
                    if a.is_finite() {
                        format!("{} ({k}/{})", crate::text::number(a), m.runs.len())
                    } else {
                        format!("∞ (0/{})", m.runs.len())
                    }
                }));
                row
            })
            .collect();
        s += &markdown_table(&head, &table);
    }
    s
}

/// `report.html`: the summary with the rank tests, the aRT table, the ECDFs, the
/// convergence and final-cost figures, the machine and the wall time, the config.
pub(crate) fn write_html(
    dir: &Path,
    plan: &BenchPlan,
    records: &[super::runner::RunRecord],
    summary_md: &str,
    perf: &[Performance],
    ecdfs: &[(String, String)],
) -> anyhow::Result<()> {
    let cpu: f64 = records.iter().map(|r| r.result.wall_s).sum();
    let threads = rayon::current_num_threads();
    let body = format!(
        "{}\n\n## Average runtime (aRT)\n{}\n\n## Machine\n\n{} {} · {} threads · the runs took {} s of run time in all (each run's wall time, summed; runs share the threads).\n",
        summary_md
            .split_once("\n\n")
            .map_or(summary_md, |(_, rest)| rest)
            .replacen("tmdopt ", "## Summary\n\ntmdopt ", 1),
        art_table(plan, perf),
        std::env::consts::OS,
        std::env::consts::ARCH,
        threads,
        crate::text::number(cpu)
    );
    let mut figures: Vec<(String, String)> = ecdfs
        .iter()
        .map(|(f, t)| (f.clone(), format!("runtime ECDF, {t}")))
        .collect();
    for (p, _) in &plan.problems {
        let l = super::plots::file_label(&p.label);
        figures.push((
            format!("convergence_{l}.svg"),
            format!(
                "{}: median best cost against evaluations, 25–75% band",
                p.label
            ),
        ));
        figures.push((
            format!("final_{l}.svg"),
            format!(
                "{}: final costs of the runs (box 25–75%, whiskers min–max)",
                p.label
            ),
        ));
    }
    let report = crate::html::Report {
        title: "tmdopt bench".into(),
        subtitle: format!(
            "tmdopt {} · master seed {} · {} runs per pair · {} problems × {} optimisers",
            crate::VERSION,
            plan.raw.master_seed,
            plan.raw.runs,
            plan.problems.len(),
            plan.optimizers.len()
        ),
        decision: None,
        body,
        figures,
        inputs: vec![(
            "bench config (bench-config.json)".into(),
            serde_json::to_string_pretty(&plan.raw)?,
        )],
        checks: format!("{} The COCO data and aRT of a bench are checked against `cocoex` and cocopp (`python/tests/test_coco.py`).", crate::html::CHECKS),
    };
    crate::html::write(dir, &report)?;
    Ok(())
}
