//! The outputs of a multi-objective run: its reference point and hypervolume when the
//! problem has no conventional reference point, the text summary, `front.csv`,
//! `front_trace.csv` and the scatter plots of the front.

use std::path::Path;

use plotters::prelude::*;
use tmdopt_algorithms::indicators::{hypervolume, reference_from_front};
use tmdopt_algorithms::{FrontPoint, Problem, RunResult};

use crate::config::RunConfig;
use crate::error::InputError;
use crate::output::{csv_bytes, reference_source, write_atomic};
use crate::plots::{plot_err, range, tick_label};

/// Margin of a reference point taken from the front itself: its nadir plus 10% of its
/// range (pymoo's and jMetal's usual choice when no reference point is given).
pub const FRONT_MARGIN: f64 = 0.1;

/// Gives a run without a reference point one from its own front (nadir + 10% of the
/// range) and the front's hypervolume with it.
pub fn complete(result: &mut RunResult) -> Result<(), InputError> {
    if result.reference_point.is_some() || result.front.is_empty() {
        return Ok(());
    }
    if result.front.iter().any(|p| p.violation > 0.0) {
        return Ok(()); // no feasible point: no front to measure
    }
    let f = objectives(&result.front);
    let r = reference_from_front(&f, FRONT_MARGIN);
    result.hypervolume =
        Some(hypervolume(&f, &r).map_err(|e| InputError::new(format!("reference_point: {e}")))?);
    result.reference_point = Some(r);
    Ok(())
}

fn objectives(front: &[FrontPoint]) -> Vec<Vec<f64>> {
    front.iter().map(|p| p.objectives.clone()).collect()
}

/// The front sorted by its first objective (then the others), for tables and lines.
fn sorted(front: &[FrontPoint]) -> Vec<&FrontPoint> {
    let mut s: Vec<&FrontPoint> = front.iter().collect();
    s.sort_by(|a, b| {
        a.objectives
            .iter()
            .zip(&b.objectives)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    s
}

/// The text output of `tmdopt run` for a multi-objective run.
pub fn text(cfg: &RunConfig, result: &RunResult) -> String {
    let p = cfg.problem.as_ref();
    let names = p.objective_names();
    let mut s = format!(
        "problem      {} (dim {}, {} objectives: {})\n",
        cfg.problem_name,
        p.dim(),
        names.len(),
        names.join(", ")
    );
    s += &format!("optimizer    {}\n", cfg.optimizer_name);
    s += &format!("seed         {}\n", cfg.raw.seed);
    s += &format!("front        {} points\n", result.front.len());
    if let (Some(hv), Some(r)) = (result.hypervolume, &result.reference_point) {
        let r: Vec<String> = r.iter().map(|v| crate::text::number(*v)).collect();
        s += &format!(
            "hypervolume  {hv:.6} (reference point [{}], from the {})\n",
            r.join(", "),
            reference_source(cfg)
        );
    }
    let width = names.iter().map(|n| n.len()).max().unwrap_or(0);
    for (j, n) in names.iter().enumerate() {
        let (lo, hi) = result
            .front
            .iter()
            .map(|q| q.objectives[j])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if lo <= hi {
            s += &format!(
                "  {n:<width$} {} … {}\n",
                crate::text::number(lo),
                crate::text::number(hi)
            );
        }
    }
    s += &format!("evaluations  {}\n", result.evaluations);
    s += &format!("iterations   {}\n", result.iterations);
    s += &format!("wall time    {:.3} s\n", result.wall_s);
    s += &format!("termination  {}\n", result.termination.as_str());
    s
}

/// `front.csv` (one row per point, sorted by the first objective: the design variables,
/// the objectives, the constraint violation, the problem's numeric details), `front_trace.csv` and the plots: `front.svg`
/// for two objectives, `front_<a>_<b>.svg` for every pair of three or more.
pub fn write_files(dir: &Path, problem: &dyn Problem, result: &RunResult) -> anyhow::Result<()> {
    let vars = problem.variable_names();
    let names = problem.objective_names();
    // The problem's numeric details of each point follow (bridge-tmd: every TMD's mass,
    // k and c), under the keys of the first point; not those that repeat an objective.
    let details: Vec<String> = result
        .front
        .first()
        .map(|q| {
            problem
                .details(&q.x)
                .into_iter()
                .filter(|(k, v)| v.is_number() && !names.contains(k))
                .map(|(k, _)| k)
                .collect()
        })
        .unwrap_or_default();
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<&str> = vars
        .iter()
        .chain(&names)
        .map(String::as_str)
        .chain(["violation"])
        .chain(details.iter().map(String::as_str))
        .collect();
    w.write_record(&header)?;
    for q in sorted(&result.front) {
        let d = if details.is_empty() {
            Default::default()
        } else {
            problem.details(&q.x)
        };
        let extra = details
            .iter()
            .map(|k| d.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN));
        let row: Vec<String> =
            q.x.iter()
                .chain(&q.objectives)
                .chain([&q.violation])
                .copied()
                .chain(extra)
                .map(|v| format!("{v:e}"))
                .collect();
        w.write_record(&row)?;
    }
    write_atomic(&dir.join("front.csv"), &w.into_inner()?)?;
    #[derive(serde::Serialize)]
    struct Row {
        evaluations: u64,
        front_size: usize,
        hypervolume: Option<f64>,
    }
    let rows: Vec<Row> = result
        .front_trace
        .iter()
        .map(|t| Row {
            evaluations: t.evaluations,
            front_size: t.front_size,
            hypervolume: t.hypervolume,
        })
        .collect();
    write_atomic(&dir.join("front_trace.csv"), &csv_bytes(&rows)?)?;
    let known = problem.known_front(500);
    let m = names.len();
    for a in 0..m {
        for b in a + 1..m {
            let file = if m == 2 {
                "front.svg".to_string()
            } else {
                format!("front_{}_{}.svg", names[a], names[b])
            };
            let pts: Vec<(f64, f64)> = result
                .front
                .iter()
                .map(|q| (q.objectives[a], q.objectives[b]))
                .collect();
            let reference: Vec<(f64, f64)> = known.iter().flatten().map(|q| (q[a], q[b])).collect();
            let title = format!("{} front: {} vs {}", problem.name(), names[b], names[a]);
            scatter(
                &dir.join(file),
                &title,
                (&names[a], &names[b]),
                &[("front", pts), ("true front", reference)],
            )?;
        }
    }
    Ok(())
}

/// A scatter plot of named point sets, each with its own colour and marker (circle,
/// triangle, square, cross), the legend beside the chart; axes labelled `labels`.
pub fn scatter(
    path: &Path,
    title: &str,
    labels: (&str, &str),
    sets: &[(&str, Vec<(f64, f64)>)],
) -> std::io::Result<()> {
    let all = || sets.iter().flat_map(|(_, p)| p.iter());
    let (x0, x1) = range(all().map(|p| p.0)).unwrap_or((0.0, 1.0));
    let (y0, y1) = range(all().map(|p| p.1)).unwrap_or((0.0, 1.0));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (plot, side) = root.split_horizontally(710);
        let mut c = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        c.configure_mesh()
            .x_desc(labels.0)
            .y_desc(labels.1)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .draw()
            .map_err(plot_err)?;
        for (i, (_, pts)) in sets.iter().enumerate() {
            for p in pts {
                let at = c.backend_coord(p);
                crate::plots::marker(&plot, i, at)?;
            }
        }
        let names: Vec<&str> = sets.iter().map(|s| s.0).collect();
        crate::plots::legend(&side, &names)?;
        root.present().map_err(plot_err)?;
    }
    write_atomic(path, svg.as_bytes())
}
