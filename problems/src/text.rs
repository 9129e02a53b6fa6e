//! Plain-text numbers for reports.

/// A number in 4 significant digits (`2.014e7`, `0.3838`, `1.226`).
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".into(); // also −0
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}
