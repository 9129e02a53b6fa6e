//! Runtime ECDF figures.

use std::path::Path;

use plotters::prelude::*;

use super::{legend, log_tick_label, marker, plot_err, tick_label, Series, COLORS, LEGEND_WIDTH};
use crate::output::write_atomic;

/// A runtime ECDF (cocopp's figure): the fraction of (function, instance, target) pairs
/// reached against evaluations / dimension, log x axis, y from 0 to 1, one step curve
/// per series, the legend beside the chart.
pub fn ecdf_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    series: &[Series],
) -> std::io::Result<()> {
    let x1 = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(10.0f64, f64::max);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (plot, side) = root.split_horizontally(900 - LEGEND_WIDTH);
        let mut c = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((0.5..x1 * 1.5).log_scale(), 0.0..1.0)
            .map_err(plot_err)?;
        c.configure_mesh()
            .x_desc(x_label)
            .y_desc("fraction of (function, instance, target) pairs")
            .x_label_formatter(&log_tick_label)
            .y_label_formatter(&tick_label)
            .draw()
            .map_err(plot_err)?;
        for (i, s) in series.iter().enumerate() {
            let col = COLORS[i % COLORS.len()];
            let mut steps = Vec::with_capacity(2 * s.points.len());
            for (k, p) in s.points.iter().enumerate() {
                if k > 0 {
                    steps.push((p.0, s.points[k - 1].1));
                }
                steps.push(*p);
            }
            c.draw_series(LineSeries::new(steps, col.stroke_width(2)))
                .map_err(plot_err)?;
            if let Some(last) = s.points.last() {
                let at = c.backend_coord(last);
                marker(&plot, i, at)?;
            }
        }
        let names: Vec<&str> = series.iter().map(|s| s.name).collect();
        legend(&side, &names)?;
        root.present().map_err(plot_err)?;
    }
    write_atomic(path, svg.as_bytes())
}
