//! What a crossing's response means for a design, shared by the problems (`objective`,
//! `robust`, `pareto`) and the application's `simulate` and `study`: the `Performance`
//! numbers of a response, the tuning of each TMD, the NBR 7187 limit of the dynamic
//! amplification, and the warning of a tyre that lost contact under bilateral contact.

use super::model::system::{Contact, Response, Tmd};

/// The NBR 7187 dynamic amplification limit of a road bridge of span `span` (m):
/// `1.4 − 0.007·L` (docs/MODEL.md §5); 1.281 for the paper's 17 m.
///
/// ```
/// assert!((tmdopt_problems::bridge::performance::code_limit_daf(17.0) - 1.281).abs() < 1e-12);
/// ```
pub fn code_limit_daf(span: f64) -> f64 {
    1.4 - 0.007 * span
}

/// Summary of one crossing with a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Performance {
    /// d_max (m).
    pub d_max: f64,
    /// DAF.
    pub daf: f64,
    /// Largest |midspan acceleration| (m/s²).
    pub max_acceleration: f64,
    /// Largest |vertical acceleration| of any deck node (m/s²) and its 1-based node, with
    /// the modes up to the acceleration cut-off; `None` where not computed.
    pub max_deck_acceleration: Option<(f64, usize)>,
    /// Largest |stroke| of any TMD (m); 0 without TMDs.
    pub max_stroke: f64,
    /// Largest |stroke| of every TMD (m).
    pub tmd_max_stroke: Vec<f64>,
    /// Largest |force| of every TMD's spring and damper together on the deck (N,
    /// [`Response::tmd_forces`]): what its anchorage must carry.
    pub tmd_max_force: Vec<f64>,
    /// Smallest contact force of every axle during the crossing (N, compression
    /// positive; [`Response::min_contact_force`]): below zero a bilateral tyre pulled the
    /// road, exactly zero a unilateral one left it.
    pub min_contact_force: Vec<f64>,
    /// Largest |vertical acceleration| of any car body (m/s²): trains of interacting
    /// coaches only (passenger comfort, EN 1990 A2.4.4.3); `None` for a vehicle without
    /// car bodies.
    pub max_car_body_acceleration: Option<f64>,
}

impl Performance {
    /// Whether any tyre lost contact: its force fell to zero or below (a bilateral tyre
    /// that pulls the road, a unilateral one in the air; [`Response::contact_lost`]).
    pub fn contact_lost(&self) -> bool {
        self.min_contact_force.iter().any(|f| *f <= 0.0)
    }
}

/// How a TMD is tuned, in the dimensionless terms of the classical designs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// f = ω_TMD/ω₁, with ω_TMD = √(k/m) and ω₁ the bridge's first circular frequency.
    pub frequency_ratio: f64,
    /// ζ = c/(2√(k·m)); +∞ for a TMD without spring (k = 0) but with damping, 0 for
    /// neither.
    pub damping_ratio: f64,
}

/// The tuning of every TMD against the bridge's first mode (`omega1`: rad/s).
pub fn tuning(tmds: &[Tmd], omega1: f64) -> Vec<Tuning> {
    tmds.iter()
        .map(|t| Tuning {
            frequency_ratio: (t.k / t.mass).sqrt() / omega1,
            damping_ratio: match (t.k > 0.0, t.c > 0.0) {
                (true, _) => t.c / (2.0 * (t.k * t.mass).sqrt()),
                (false, true) => f64::INFINITY,
                (false, false) => 0.0,
            },
        })
        .collect()
}

/// The warning for a crossing whose tyres went tensile (`min_force`: N per axle) under
/// bilateral contact; `None` if none did, or with [`Contact::Unilateral`], where a tyre
/// that leaves the road is the model at work, not a caveat.
pub fn contact_warning(contact: Contact, min_force: &[f64]) -> Option<String> {
    if contact == Contact::Unilateral || min_force.iter().all(|f| *f > 0.0) {
        return None;
    }
    let kn: Vec<String> = min_force
        .iter()
        .map(|f| format!("{:.1}", f / 1e3))
        .collect();
    Some(format!(
        "a tyre lost contact: the smallest contact force per axle is [{}] kN; the \
         bilateral model glues the tyres to the road, so this result is not physical \
         (contact = \"unilateral\" lets tyres leave the road)",
        kn.join(", ")
    ))
}

/// The largest |value| of a history (0 for none).
fn peak(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| f64::max(m, x.abs()))
}

/// The largest |force| of every TMD's spring, of its damper and of both together on the
/// deck over the crossing (N), as `(spring, damper, total)` lists in TMD order.
pub fn tmd_max_forces(r: &Response, tmds: &[Tmd]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    // The forces of [`Response::tmd_forces`], k·s and c·ṡ, without building their
    // histories: this runs for every design a Pareto or robust problem evaluates.
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for (j, t) in tmds.iter().enumerate() {
        let (s, v) = (&r.stroke[j], &r.stroke_velocity[j]);
        out.0.push(peak(s.iter().map(|s| t.k * s)));
        out.1.push(peak(v.iter().map(|v| t.c * v)));
        out.2
            .push(peak(s.iter().zip(v).map(|(s, v)| t.k * s + t.c * v)));
    }
    out
}

/// Performance from a response, the static deflection (m) and the TMDs it was computed
/// with.
pub fn summarise(r: &Response, d_static: f64, tmds: &[Tmd]) -> Performance {
    let d_max = r.d_max();
    Performance {
        d_max,
        daf: d_max / d_static,
        max_acceleration: r
            .midspan_acceleration
            .iter()
            .fold(0.0, |m, a| f64::max(m, a.abs())),
        max_deck_acceleration: r.max_deck_acceleration(),
        max_stroke: r
            .stroke
            .iter()
            .flatten()
            .fold(0.0, |m, s| f64::max(m, s.abs())),
        tmd_max_stroke: r
            .stroke
            .iter()
            .map(|s| s.iter().fold(0.0, |m, v| f64::max(m, v.abs())))
            .collect(),
        tmd_max_force: tmd_max_forces(r, tmds).2,
        min_contact_force: r.min_contact_force(),
        max_car_body_acceleration: r
            .max_body_acceleration()
            .into_iter()
            // NaN-propagating: a diverged body is the largest.
            .reduce(|m, a| if a > m || a.is_nan() { a } else { m }),
    }
}
