//! The figures' look: the palette, the markers and the legend beside the chart.

use plotters::prelude::*;

use super::plot_err;

/// Okabe and Ito's palette (2008), distinguishable by colour-blind readers and, with the
/// line widths and markers of [`marker`], in grey; an optimiser keeps its index, so its
/// colour, in every figure of a report.
pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// Width of the legend panel to the right of a chart (px): legends never cover data.
pub(crate) const LEGEND_WIDTH: u32 = 190;

/// Draws a legend (a line and a marker per entry, then its name) into `area`.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    names: &[&str],
) -> std::io::Result<()> {
    for (i, name) in names.iter().enumerate() {
        let col = COLORS[i % COLORS.len()];
        let y = 70 + 24 * i as i32;
        area.draw(&PathElement::new(
            vec![(8, y), (38, y)],
            col.stroke_width(3),
        ))
        .map_err(plot_err)?;
        marker(area, i, (23, y))?;
        let label: String = name.chars().take(22).collect();
        area.draw(&Text::new(label, (46, y - 8), ("sans-serif", 15)))
            .map_err(plot_err)?;
    }
    Ok(())
}

/// Series `i`'s marker at pixel `at`: circle, triangle, square, cross, in turn.
pub(crate) fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    i: usize,
    at: (i32, i32),
) -> std::io::Result<()> {
    let col = COLORS[i % COLORS.len()];
    let r = match (i / COLORS.len() + i) % 4 {
        0 => area.draw(&Circle::new(at, 4, col.filled())),
        1 => area.draw(&TriangleMarker::new(at, 5, col.filled())),
        2 => area.draw(&Rectangle::new(
            [(at.0 - 4, at.1 - 4), (at.0 + 4, at.1 + 4)],
            col.filled(),
        )),
        _ => area.draw(&Cross::new(at, 5, col.stroke_width(2))),
    };
    r.map_err(plot_err)
}
