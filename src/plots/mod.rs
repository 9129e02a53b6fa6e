//! SVG figures (plotters): line charts with any number of series, bands and box plots.
//! Files are written atomically.

use std::path::Path;

use plotters::prelude::*;

use crate::output::write_atomic;

mod ecdf;
mod style;

pub use ecdf::ecdf_chart;
pub(crate) use style::{legend, marker, COLORS, LEGEND_WIDTH};

/// One named polyline.
pub struct Series<'a> {
    /// Legend label.
    pub name: &'a str,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// A shaded band between `lower` and `upper` over the same x values, drawn in the colour
/// of the series with the same index (no legend entry of its own).
pub struct Band<'a> {
    /// What the band shows (documentation only; it has no legend entry).
    pub name: &'a str,
    /// (x, lower, upper).
    pub points: Vec<(f64, f64, f64)>,
}

/// Chart options.
pub struct Chart<'a> {
    /// Title.
    pub title: &'a str,
    /// X axis label.
    pub x_label: &'a str,
    /// Y axis label.
    pub y_label: &'a str,
    /// Logarithmic y axis (only positive values are drawn).
    pub log_y: bool,
    /// Logarithmic x axis (only positive values are drawn).
    pub log_x: bool,
}

pub(crate) fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.05
    };
    Some((lo - pad, hi + pad))
}

/// A linear axis' tick label as plotters writes it, without the minus that rounding
/// leaves on a zero tick (`-0.0` for -2.8e-17).
pub(crate) fn tick_label(v: &f64) -> String {
    let s = plotters::data::float::FloatPrettyPrinter {
        allow_scientific: false,
        min_decimal: 1,
        max_decimal: 5,
    }
    .print(*v);
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A log axis' tick label: a power of ten as `0.01`, `1`, `1000` between 10⁻² and 10⁴
/// and as `1e-5` beyond; anything else to three significant digits.
pub(crate) fn log_tick_label(v: &f64) -> String {
    if !(v.is_finite() && *v > 0.0) {
        return format!("{v}");
    }
    let e = v.log10().round();
    if (v / 10f64.powf(e) - 1.0).abs() < 1e-9 {
        let e = e as i32;
        return if (-2..=4).contains(&e) {
            let p = 10f64.powi(e);
            if e < 0 {
                format!("{p:.*}", (-e) as usize)
            } else {
                format!("{p:.0}")
            }
        } else {
            format!("1e{e}")
        };
    }
    let s = format!("{v:.2e}");
    let (m, x) = s.split_once('e').unwrap_or((&s, "0"));
    let m = m.trim_end_matches('0').trim_end_matches('.');
    match x.parse::<i32>().unwrap_or(0) {
        0 => m.to_string(),
        x => format!("{m}e{x}"),
    }
}

pub(crate) fn plot_err(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// Draws a line chart (with optional bands) into an SVG file.
pub fn line_chart(
    path: &Path,
    chart: &Chart,
    series: &[Series],
    bands: &[Band],
) -> std::io::Result<()> {
    // On a log axis only positive values can be drawn.
    let keep_y = |y: f64| !chart.log_y || y > 0.0;
    let keep_xy = |p: (f64, f64)| keep_y(p.1) && (!chart.log_x || p.0 > 0.0);
    let xs = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .chain(bands.iter().flat_map(|b| b.points.iter().map(|p| p.0)));
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(
            bands
                .iter()
                .flat_map(|b| b.points.iter().flat_map(|p| [p.1, p.2])),
        )
        .filter(|y| keep_y(*y))
        .collect();
    let (x0, x1) = range(xs).unwrap_or((0.0, 1.0));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (plot, side) = root.split_horizontally(900 - LEGEND_WIDTH);
        let mut b = ChartBuilder::on(&plot);
        b.caption(chart.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        macro_rules! draw {
            ($c:expr, $x_tick:expr, $y_tick:expr) => {{
                let mut c = $c;
                c.configure_mesh()
                    .x_desc(chart.x_label)
                    .y_desc(chart.y_label)
                    .x_label_formatter(&$x_tick)
                    .y_label_formatter(&$y_tick)
                    .draw()
                    .map_err(plot_err)?;
                for (i, band) in bands.iter().enumerate() {
                    let col = COLORS[i % COLORS.len()];
                    let upper = band
                        .points
                        .iter()
                        .filter(|p| keep_xy((p.0, p.1)))
                        .map(|p| (p.0, p.2));
                    let lower = band
                        .points
                        .iter()
                        .rev()
                        .filter(|p| keep_xy((p.0, p.1)))
                        .map(|p| (p.0, p.1));
                    c.draw_series(std::iter::once(Polygon::new(
                        upper.chain(lower).collect::<Vec<_>>(),
                        col.mix(0.2),
                    )))
                    .map_err(plot_err)?;
                }
                for (i, s) in series.iter().enumerate() {
                    let col = COLORS[i % COLORS.len()];
                    c.draw_series(LineSeries::new(
                        s.points.iter().copied().filter(|p| keep_xy(*p)),
                        col.stroke_width(2),
                    ))
                    .map_err(plot_err)?;
                    let pts: Vec<(f64, f64)> =
                        s.points.iter().copied().filter(|p| keep_xy(*p)).collect();
                    let every = (pts.len() / 8).max(1);
                    for p in pts.iter().step_by(every) {
                        let at = c.backend_coord(p);
                        marker(&plot, i, at)?;
                    }
                }
                let names: Vec<&str> = series.iter().map(|s| s.name).collect();
                legend(&side, &names)?;
            }};
        }
        let (y0, y1) = if chart.log_y {
            let (lo, hi) = ys
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
            if lo.is_finite() && hi > 0.0 {
                (lo / 2.0, hi * 2.0)
            } else {
                (1e-3, 1.0)
            }
        } else {
            range(ys.into_iter()).unwrap_or((0.0, 1.0))
        };
        let (x0, x1) = if chart.log_x {
            let (lo, hi) = series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
                .filter(|x| *x > 0.0 && x.is_finite())
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            if lo.is_finite() && hi > 0.0 {
                (lo / 1.2, hi * 1.2)
            } else {
                (1.0, 10.0)
            }
        } else {
            (x0, x1)
        };
        match (chart.log_x, chart.log_y) {
            (false, false) => draw!(
                b.build_cartesian_2d(x0..x1, y0..y1).map_err(plot_err)?,
                tick_label,
                tick_label
            ),
            (false, true) => draw!(
                b.build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                    .map_err(plot_err)?,
                tick_label,
                log_tick_label
            ),
            (true, false) => draw!(
                b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(plot_err)?,
                log_tick_label,
                tick_label
            ),
            (true, true) => draw!(
                b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                    .map_err(plot_err)?,
                log_tick_label,
                log_tick_label
            ),
        }
        root.present().map_err(plot_err)?;
    }
    write_atomic(path, svg.as_bytes())
}

/// Box plot of one sample per named group: box = 25–75%, line = median, whiskers =
/// min and max. Log y when every value is positive and `chart.log_y` is set.
pub fn box_chart(path: &Path, chart: &Chart, groups: &[(&str, Vec<f64>)]) -> std::io::Result<()> {
    let stats: Vec<[f64; 5]> = groups
        .iter()
        .map(|(_, v)| {
            let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            [0.0, 0.25, 0.5, 0.75, 1.0].map(|q| tmdopt_algorithms::stats::quantile(&f, q))
        })
        .collect();
    let finite = stats.iter().flatten().copied().filter(|v| v.is_finite());
    let log = chart.log_y && stats.iter().flatten().all(|v| !v.is_finite() || *v > 0.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let n = groups.len().max(1) as f64;
        let mut b = ChartBuilder::on(&root);
        b.caption(chart.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        let names: Vec<String> = groups.iter().map(|g| g.0.to_string()).collect();
        let xfmt = move |x: &f64| -> String {
            let i = x.round();
            if (x - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < names.len() {
                names[i as usize].clone()
            } else {
                String::new()
            }
        };
        macro_rules! draw {
            ($c:expr, $y_tick:expr) => {{
                let mut c = $c;
                c.configure_mesh()
                    .x_desc(chart.x_label)
                    .y_desc(chart.y_label)
                    .x_labels(groups.len() * 2 + 1)
                    .x_label_formatter(&xfmt)
                    .y_label_formatter(&$y_tick)
                    .disable_x_mesh()
                    .draw()
                    .map_err(plot_err)?;
                for (i, s) in stats.iter().enumerate() {
                    if s.iter().any(|v| !v.is_finite()) {
                        continue;
                    }
                    let x = i as f64;
                    let col = COLORS[i % COLORS.len()];
                    c.draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.3, s[1]), (x + 0.3, s[3])],
                        col.mix(0.3).filled(),
                    )))
                    .map_err(plot_err)?;
                    c.draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.3, s[1]), (x + 0.3, s[3])],
                        col.stroke_width(1),
                    )))
                    .map_err(plot_err)?;
                    c.draw_series(std::iter::once(PathElement::new(
                        vec![(x - 0.3, s[2]), (x + 0.3, s[2])],
                        BLACK.stroke_width(2),
                    )))
                    .map_err(plot_err)?;
                    c.draw_series(std::iter::once(PathElement::new(
                        vec![(x, s[0]), (x, s[1])],
                        col.stroke_width(1),
                    )))
                    .map_err(plot_err)?;
                    c.draw_series(std::iter::once(PathElement::new(
                        vec![(x, s[3]), (x, s[4])],
                        col.stroke_width(1),
                    )))
                    .map_err(plot_err)?;
                }
            }};
        }
        if log {
            let (lo, hi) = finite.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            let (lo, hi) = if lo.is_finite() && hi > 0.0 {
                (lo / 2.0, hi * 2.0)
            } else {
                (1e-3, 1.0)
            };
            draw!(
                b.build_cartesian_2d(-0.5..n - 0.5, (lo..hi).log_scale())
                    .map_err(plot_err)?,
                log_tick_label
            );
        } else {
            let (lo, hi) = range(finite).unwrap_or((0.0, 1.0));
            draw!(
                b.build_cartesian_2d(-0.5..n - 0.5, lo..hi)
                    .map_err(plot_err)?,
                tick_label
            );
        }
        root.present().map_err(plot_err)?;
    }
    write_atomic(path, svg.as_bytes())
}

#[cfg(test)]
mod tests;
