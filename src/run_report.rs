//! `tmdopt run --out DIR`'s `convergence.svg` and `report.html`: the best design first
//! (its variables with their units, its cost and the problem's details of it), then the
//! convergence (or the front), then the config.

use std::path::Path;

use tmdopt_algorithms::RunResult;

use crate::config::RunConfig;
use crate::output::RunReport;
use crate::plots::{line_chart, Chart, Series};
use crate::text::number;

/// Writes `convergence.svg` (one objective) and `report.html` into `dir`.
pub fn write(
    dir: &Path,
    cfg: &RunConfig,
    result: &RunResult,
    report: &RunReport,
) -> anyhow::Result<()> {
    let multi = cfg.problem.objectives() > 1;
    let optimum = cfg.problem.known_optimum();
    let mut figures = Vec::new();
    if multi {
        let names = cfg.problem.objective_names();
        if names.len() == 2 {
            figures.push((
                "front.svg".to_string(),
                "the final non-dominated front".to_string(),
            ));
        } else {
            for a in 0..names.len() {
                for b in a + 1..names.len() {
                    figures.push((
                        format!("front_{}_{}.svg", names[a], names[b]),
                        format!("the front: {} against {}", names[a], names[b]),
                    ));
                }
            }
        }
    } else if !result.trace.is_empty() {
        let shift = optimum.unwrap_or(0.0);
        let mut points: Vec<(f64, f64)> = result
            .trace
            .iter()
            .map(|t| (t.evaluations as f64, t.best_cost - shift))
            .collect();
        if let Some(last) = points.last().copied() {
            if (result.evaluations as f64) > last.0 {
                points.push((result.evaluations as f64, last.1));
            }
        }
        let log_y = points.iter().all(|p| p.1 > 0.0);
        let y_label = if optimum.is_some() {
            "best f − f_opt"
        } else {
            "best cost"
        };
        let title = format!(
            "{} on {}: best so far",
            cfg.optimizer_name, cfg.problem_name
        );
        line_chart(
            &dir.join("convergence.svg"),
            &Chart {
                title: &title,
                x_label: "evaluations",
                y_label,
                log_y,
                log_x: true,
            },
            &[Series {
                name: &cfg.optimizer_name,
                points,
            }],
            &[],
        )?;
        figures.push((
            "convergence.svg".to_string(),
            "the best cost against evaluations (a point at every improvement)".to_string(),
        ));
    }
    let mut d = String::new();
    if multi {
        d += &format!(
            "## Result\n\n{} designs on the final front ({} evaluations; `front.csv` lists them).\n",
            result.front.len(),
            result.evaluations
        );
    } else {
        d += &format!(
            "## Best design\n\nBest cost **{}** after {} evaluations ({}).",
            number(result.best_cost),
            result.evaluations,
            result.termination.as_str()
        );
        if let Some(o) = optimum {
            d += &format!(
                " Known optimum {}: best − optimum = {:.3e}.",
                number(o),
                result.best_cost - o
            );
        }
        d += "\n\n| variable | value | unit |\n|---|---:|---|\n";
        let names = cfg.problem.variable_names();
        let units = cfg.problem.variable_units();
        for (i, v) in result.best_x.iter().enumerate() {
            d += &format!(
                "| {} | {} | {} |\n",
                names.get(i).map_or("?", |n| n.as_str()),
                number(*v),
                units.get(i).copied().unwrap_or("")
            );
        }
        let details = crate::text::detail_lines(&report.metrics);
        if !details.is_empty() {
            d += "\nOf this design:\n\n";
            for l in details {
                d += &format!("- {l}\n");
            }
        }
        for a in &report.at_bounds {
            d += &format!(
                "\n**At a bound**: {} = {} is at its {} bound; the optimum may lie beyond it.\n",
                a.variable,
                number(a.value),
                match a.bound {
                    tmdopt_algorithms::BoundSide::Lower => "lower",
                    tmdopt_algorithms::BoundSide::Upper => "upper",
                }
            );
        }
    }
    if let Some(e) = &result.error {
        d += &format!("\n**The run stopped early**: {e} (the best result so far is reported).\n");
    }
    let body = format!(
        "## Run\n\n| | |\n|---|---|\n| problem | {} (dimension {}) |\n| optimiser | {} |\n| seed | {} |\n| evaluations | {} |\n| iterations | {} |\n| wall time | {} s |\n| termination | {} |\n",
        cfg.problem_name,
        cfg.problem.dim(),
        cfg.optimizer_name,
        cfg.raw.seed,
        result.evaluations,
        result.iterations,
        number(result.wall_s),
        result.termination.as_str()
    );
    crate::html::write(
        dir,
        &crate::html::Report {
            title: format!("tmdopt run: {} on {}", cfg.optimizer_name, cfg.problem_name),
            subtitle: format!("tmdopt {} · seed {}", crate::VERSION, cfg.raw.seed),
            decision: Some(d),
            body,
            figures,
            inputs: vec![(
                "the run config (as read)".into(),
                toml::to_string(&cfg.raw).unwrap_or_else(|e| format!("(not printable: {e})")),
            )],
            checks: crate::html::CHECKS.into(),
        },
    )?;
    Ok(())
}
