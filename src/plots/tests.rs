//! Tick labels and legends of the charts.
use super::*;

/// The texts of an SVG file (titles, tick labels, legend entries).
fn texts(path: &Path) -> Vec<String> {
    let svg = std::fs::read_to_string(path).unwrap();
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(body.trim().to_string())
        })
        .collect()
}

#[test]
fn zero_ticks_have_no_minus() {
    assert_eq!(tick_label(&-2.8e-17), "0.0");
    assert_eq!(tick_label(&-0.0), "0.0");
    assert_eq!(tick_label(&-0.1), "-0.1");
    assert_eq!(tick_label(&0.25), "0.25");
    assert_eq!(tick_label(&-1.05), "-1.05");
}

/// A chart over a range through zero (the midspan history: -0.3..0.7 mm) has a legend
/// entry per series and a plain `0.0` tick.
#[test]
fn line_charts_have_legends_and_clean_ticks() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.svg");
    let wave: Vec<(f64, f64)> = (0..=300)
        .map(|i| {
            let t = i as f64 / 300.0;
            (t, 0.2 + 0.5 * (9.0 * t).sin())
        })
        .collect();
    let flat: Vec<(f64, f64)> = wave.iter().map(|p| (p.0, 0.31)).collect();
    line_chart(
        &path,
        &Chart {
            title: "t",
            x_label: "time (s)",
            y_label: "deflection (mm)",
            log_y: false,
            log_x: false,
        },
        &[
            Series {
                name: "dynamic",
                points: wave,
            },
            Series {
                name: "static",
                points: flat,
            },
        ],
        &[],
    )
    .unwrap();
    let t = texts(&path);
    assert!(t.contains(&"dynamic".to_string()), "{t:?}");
    assert!(t.contains(&"static".to_string()), "{t:?}");
    assert!(t.contains(&"0.0".to_string()), "{t:?}");
    assert!(t.contains(&"-0.2".to_string()), "{t:?}");
    assert!(
        !t.iter()
            .any(|s| s.starts_with("-0") && s.trim_start_matches(['-', '0', '.']).is_empty()),
        "{t:?}"
    );
}
