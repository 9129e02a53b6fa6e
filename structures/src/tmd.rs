//! The classical tuning rules of one TMD, for every structure: the frequency ratio
//! `f = ω_d/ω` and the damping ratio `ζ_d` from the mass ratio `μ = m_d/M` (the TMD's
//! mass over the modal mass of the mode it is tuned to, that mode normalised to 1 where
//! the TMD hangs) and, for the rules of a damped structure, its damping ratio `ξ`. The
//! TMD then has `k = m_d (f ω)²` (N/m) and `c = 2 ζ_d m_d f ω` (N·s/m). The bridge ([`crate::bridge::classical`]) and the
//! building ([`crate::building::classical`]) choose among these and find their own `M`
//! and `ω`.
//!
//! | rule | structure and load | f | ζ_d |
//! |---|---|---|---|
//! | [`den_hartog`] | undamped, harmonic force | 1/(1+μ) | √(3μ / (8(1+μ)³)) |
//! | [`den_hartog_paper`] | the same, as docs/MODEL.md §4 states it | 1/(1+μ) | √(3μ / (8(1+μ))) |
//! | [`warburton`] | undamped, white-noise base acceleration | √(1−μ/2)/(1+μ) | √(μ(1−μ/4) / (4(1+μ)(1−μ/2))) |
//! | [`sadek`] | damped (ξ), earthquakes, SDOF form | (1 − ξ√(μ/(1+μ)))/(1+μ) | ξ/(1+μ) + √(μ/(1+μ)) |
//! | [`tsai_lin`] | damped (ξ), harmonic base (curve fit) | see the function | see the function |
//!
//! Den Hartog's damping is `√(3μ / (8(1+μ)³))` in his book; the paper whose bridge
//! tmdopt reproduces (docs/MODEL.md §4) writes `√(3μ / (8(1+μ)))`, which is 6 % larger
//! at μ = 0.06 (0.1457 against 0.1374). The bridge keeps the paper's form (its case study's numbers depend on
//! it), the building the book's.
//!
//! ## References
//! - J. P. Den Hartog (1956). *Mechanical Vibrations*, 4th ed. McGraw-Hill.
//! - G. B. Warburton (1982). Optimum absorber parameters for various combinations of
//!   response and excitation parameters. *Earthquake Eng. Struct. Dyn.* 10, 381–401.
//! - F. Sadek, B. Mohraz, A. W. Taylor, R. M. Chung (1997). A method of estimating the
//!   parameters of tuned mass dampers for seismic applications. *Earthquake Eng. Struct.
//!   Dyn.* 26, 617–635.
//! - H.-C. Tsai, G.-C. Lin (1993). Optimum tuned-mass dampers for minimizing steady-state
//!   response of support-excited and damped systems. *Earthquake Eng. Struct. Dyn.* 22,
//!   957–973.

/// A tuned mass damper on a structure, the same for every structure: where it hangs
/// (`at`: the 1-based node of a bridge, the floor of a building, 1 for the oscillator's
/// one mass), its mass (kg), spring stiffness (N/m) and damping (N·s/m), with its spring
/// and damper between its mass and that point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tmd {
    /// Where it hangs, 1-based: a bridge's node, a building's floor (1 = lowest).
    pub at: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Spring stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

/// Den Hartog: `(1/(1+μ), √(3μ / (8(1+μ)³)))`.
///
/// ```
/// let (f, z) = tmdopt_structures::tmd::den_hartog(0.06);
/// assert!((f - 0.943396).abs() < 1e-6 && (z - 0.137446).abs() < 1e-6);
/// ```
pub fn den_hartog(mu: f64) -> (f64, f64) {
    (
        1.0 / (1.0 + mu),
        (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt(),
    )
}

/// Den Hartog as docs/MODEL.md §4 (the paper) writes it: `(1/(1+μ), √(3μ / (8(1+μ))))`.
///
/// ```
/// let (f, z) = tmdopt_structures::tmd::den_hartog_paper(0.06);
/// assert!((f - 0.943396).abs() < 1e-6 && (z - 0.145693).abs() < 1e-6);
/// ```
pub fn den_hartog_paper(mu: f64) -> (f64, f64) {
    (1.0 / (1.0 + mu), (3.0 * mu / (8.0 * (1.0 + mu))).sqrt())
}

/// Warburton, white-noise base acceleration, least RMS relative displacement:
/// `(√(1−μ/2)/(1+μ), √(μ(1−μ/4) / (4(1+μ)(1−μ/2))))`.
pub fn warburton(mu: f64) -> (f64, f64) {
    (
        (1.0 - mu / 2.0).sqrt() / (1.0 + mu),
        (mu * (1.0 - mu / 4.0) / (4.0 * (1.0 + mu) * (1.0 - mu / 2.0))).sqrt(),
    )
}

/// Sadek et al. for a damped SDOF structure of damping ratio `xi`:
/// `((1 − ξ√(μ/(1+μ)))/(1+μ), ξ/(1+μ) + √(μ/(1+μ)))`.
pub fn sadek(mu: f64, xi: f64) -> (f64, f64) {
    let r = (mu / (1.0 + mu)).sqrt();
    ((1.0 - xi * r) / (1.0 + mu), xi / (1.0 + mu) + r)
}

/// Tsai & Lin's curve fit for a damped structure of damping ratio `xi` under harmonic
/// support excitation:
/// `f = √(1 − μ/2)/(1+μ) + √(1 − 2ξ²) − 1 − (2.375 − 1.034√μ − 0.426μ) ξ√μ
/// − (3.730 − 16.903√μ + 20.496μ) ξ²√μ`,
/// `ζ_d = √(3μ / (8(1+μ)(1 − μ/2))) + (0.151ξ − 0.170ξ²) + (0.163ξ + 4.980ξ²)μ`.
pub fn tsai_lin(mu: f64, xi: f64) -> (f64, f64) {
    let s = mu.sqrt();
    (
        (1.0 - 0.5 * mu).sqrt() / (1.0 + mu) + (1.0 - 2.0 * xi * xi).sqrt()
            - 1.0
            - (2.375 - 1.034 * s - 0.426 * mu) * xi * s
            - (3.730 - 16.903 * s + 20.496 * mu) * xi * xi * s,
        (3.0 * mu / (8.0 * (1.0 + mu) * (1.0 - 0.5 * mu))).sqrt()
            + (0.151 * xi - 0.170 * xi * xi)
            + (0.163 * xi + 4.980 * xi * xi) * mu,
    )
}
