//! Classical TMD tunings for buildings: frequency ratio `f = ω_d/ω₁` and damping ratio
//! `ζ_d` of one TMD from its mass ratio `μ` and the structure's damping ratio `ξ`.
//!
//! `μ = m_d / M₁`, with `M₁ = φᵀ M φ` the first mode's modal mass for the mode normalised
//! to 1 at the TMD's floor; then `k = m_d (f ω₁)²` and `c = 2 ζ_d m_d f ω₁`.
//!
//! - Den Hartog (1956), undamped main mass, harmonic force: `f = 1/(1+μ)`,
//!   `ζ_d = √(3μ / (8(1+μ)³))`.
//! - Warburton (1982), undamped main mass, white-noise base acceleration, minimum RMS
//!   relative displacement: `f = √(1 − μ/2)/(1+μ)`,
//!   `ζ_d = √(μ(1 − μ/4) / (4(1+μ)(1 − μ/2)))`.
//! - Sadek et al. (1997), damped main mass under earthquakes (equal damping of the two
//!   modes of the tuned pair): for an SDOF `f = (1 − ξ√(μ/(1+μ)))/(1+μ)`,
//!   `ζ_d = ξ/(1+μ) + √(μ/(1+μ))`. For a building they use their own mass ratio:
//!   the first mode scaled to a unit participation factor, `μ_S = m_d/M̄₁` with its
//!   generalised mass `M̄₁` and `Φ` its amplitude at the TMD's floor, and
//!   `f = (1 − ξ√(μ_SΦ/(1+μ_SΦ)))/(1+μ_SΦ)`, `ζ_d = Φ(ξ/(1+μ_S) + √(μ_S/(1+μ_S)))`
//!   (as in the public implementations of their method; for an SDOF `Φ = 1`).
//! - Tsai & Lin (1993), damped main mass, harmonic support excitation (curve fit):
//!   `f = √(1 − μ/2)/(1+μ) + √(1 − 2ξ²) − 1 − (2.375 − 1.034√μ − 0.426μ) ξ√μ
//!   − (3.730 − 16.903√μ + 20.496μ) ξ²√μ`,
//!   `ζ_d = √(3μ / (8(1+μ)(1 − μ/2))) + (0.151ξ − 0.170ξ²) + (0.163ξ + 4.980ξ²)μ`.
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

use super::model::{Building, Tmd};
use crate::tmd;
use crate::ModelError;

/// A classical tuning rule for buildings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Den Hartog (1956).
    DenHartog,
    /// Warburton (1982), white-noise base acceleration.
    Warburton,
    /// Sadek et al. (1997).
    Sadek,
    /// Tsai & Lin (1993).
    TsaiLin,
}

impl Rule {
    /// Every rule, in the order reports list them.
    pub const ALL: [Rule; 4] = [Rule::DenHartog, Rule::Warburton, Rule::Sadek, Rule::TsaiLin];

    /// `(f, ζ_d)` for mass ratio `mu` and structural damping ratio `xi` ([`crate::tmd`]).
    pub fn ratios(self, mu: f64, xi: f64) -> (f64, f64) {
        match self {
            Rule::DenHartog => tmd::den_hartog(mu),
            Rule::Warburton => tmd::warburton(mu),
            Rule::Sadek => tmd::sadek(mu, xi),
            Rule::TsaiLin => tmd::tsai_lin(mu, xi),
        }
    }
}

/// A classical design and the quantities it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// The TMD (floor, mass (kg), k (N/m), c (N·s/m)).
    pub tmd: Tmd,
    /// Mass ratio μ to the first mode's modal mass at the floor.
    pub mu: f64,
    /// Frequency ratio f = ω_d/ω₁.
    pub f: f64,
    /// TMD damping ratio ζ_d.
    pub zeta: f64,
    /// First mode's modal mass at the floor (kg).
    pub modal_mass: f64,
    /// First circular frequency of the bare building (rad/s).
    pub omega: f64,
}

/// The `rule`'s TMD of `mass` (kg) on `floor` (1-based) of `building`. Fails (naming
/// `mass`) unless `0 < μ < 1`, where every rule is defined.
pub fn tune(
    building: &Building,
    rule: Rule,
    mass: f64,
    floor: usize,
) -> Result<Tuning, ModelError> {
    let n = building.floors();
    super::model::check_floor("floor", floor, n)?;
    let modes = building.modes();
    let phi = modes.shapes.column(0);
    let modal_mass = 1.0 / (phi[floor - 1] * phi[floor - 1]);
    let mu = mass / modal_mass;
    if !(mass.is_finite() && mass > 0.0 && mu < 1.0) {
        return Err(ModelError::param(
            "mass",
            format!(
                "{mass} kg is mu = {mu:.3} of the first mode's modal mass at floor {floor} ({modal_mass:.0} kg); the rules need 0 < mu < 1"
            ),
        ));
    }
    let omega = modes.omega[0];
    let xi = building.damping().zeta();
    let (f, zeta) = match rule {
        Rule::Sadek => {
            // Unit participation factor: φ̄ = L φ with L = φᵀM1 (φ mass-normalised), so
            // M̄₁ = L² and Φ = L φ_f.
            let l: f64 = phi.iter().zip(building.masses()).map(|(p, m)| p * m).sum();
            let (mu_s, big_phi) = (mass / (l * l), l * phi[floor - 1]);
            let mp = mu_s * big_phi;
            (
                (1.0 - xi * (mp / (1.0 + mp)).sqrt()) / (1.0 + mp),
                big_phi * (xi / (1.0 + mu_s) + (mu_s / (1.0 + mu_s)).sqrt()),
            )
        }
        _ => rule.ratios(mu, xi),
    };
    Ok(Tuning {
        tmd: Tmd {
            at: floor,
            mass,
            k: mass * (f * omega).powi(2),
            c: 2.0 * zeta * mass * f * omega,
        },
        mu,
        f,
        zeta,
        modal_mass,
        omega,
    })
}
