//! Classical single-TMD designs (docs/MODEL.md §4), with the Rana–Soong modal mass: the first
//! bridge mode normalised to 1 at the TMD node; its modal mass is the structure mass M,
//! μ = m/M, ω the bridge's first circular frequency.
//!
//! - Den Hartog: f = 1/(1+μ), ζ = √(3μ / (8(1+μ))) (the paper's form,
//!   [`crate::tmd::den_hartog_paper`]).
//! - Warburton (white-noise base): f = √(1−μ/2)/(1+μ), ζ = √(μ(1−μ/4) / (4(1+μ)(1−μ/2)))
//!   ([`crate::tmd::warburton`]).
//! - k = m·ω²·f², c = 2ζ·m·f·ω.
//!
//! ## References
//! - J. P. Den Hartog (1956). *Mechanical Vibrations*, 4th ed. McGraw-Hill.
//! - G. B. Warburton (1982). Optimum absorber parameters for various combinations of
//!   response and excitation parameters. *Earthq. Eng. Struct. Dyn.* 10, 381–401.
//! - R. Rana, T. T. Soong (1998). Parametric study and simplified design of tuned mass
//!   dampers. *Engineering Structures* 20(3), 193–204.

use super::beam::Beam;
use super::system::Tmd;
use crate::tmd;
use crate::validate::positive;
use crate::ModelError;

/// A classical design method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Den Hartog (harmonic force).
    DenHartog,
    /// Warburton (white-noise base excitation).
    Warburton,
}

/// A designed TMD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    /// 1-based node.
    pub node: usize,
    /// TMD mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
    /// Mass ratio μ = m/M.
    pub mu: f64,
    /// Frequency ratio f = ω_TMD/ω.
    pub f: f64,
    /// Damping ratio ζ.
    pub zeta: f64,
    /// Modal mass M of the first mode normalised to 1 at the node (kg).
    pub modal_mass: f64,
    /// Bridge first circular frequency ω (rad/s).
    pub omega: f64,
}

impl From<Design> for Tmd {
    /// The designed TMD as the crossing takes it.
    fn from(d: Design) -> Tmd {
        Tmd {
            at: d.node,
            mass: d.mass,
            k: d.k,
            c: d.c,
        }
    }
}

/// The design of `method` for a TMD of `mass` (kg) at the node of `nodes` where the
/// first mode moves most (the smallest modal mass: the antinode among them; the first of
/// equal ones); `None` when none of them can take one (supports, nodes the first mode
/// does not move).
pub fn antinode_design(beam: &Beam, method: Method, mass: f64, nodes: &[usize]) -> Option<Design> {
    nodes
        .iter()
        .filter_map(|&n| design(beam, method, mass, n).ok())
        .fold(None, |best: Option<Design>, d| match best {
            Some(b) if b.modal_mass <= d.modal_mass => Some(b),
            _ => Some(d),
        })
}

/// Designs a TMD of `mass` (kg) at 1-based `node`.
pub fn design(beam: &Beam, method: Method, mass: f64, node: usize) -> Result<Design, ModelError> {
    positive("mass", mass, "kg")?;
    if beam.is_support(node) {
        return Err(ModelError::param(
            "node",
            format!("node {node} is a support and does not move"),
        ));
    }
    let d = beam.vertical_dof(node).ok_or_else(|| {
        ModelError::param(
            "node",
            format!(
                "node {node} must be an interior node in 2..={}",
                beam.nodes() - 1
            ),
        )
    })?;
    let (w, phi) = beam.modes();
    let phi_node = phi[(d, 0)];
    if phi_node.abs() < 1e-12 {
        return Err(ModelError::param(
            "node",
            format!("node {node} does not move in the first mode"),
        ));
    }
    // φ is mass-normalised (φᵀMφ = 1); scaling it to 1 at the node gives modal mass 1/φ_node².
    let modal_mass = 1.0 / (phi_node * phi_node);
    let mu = mass / modal_mass;
    let (f, zeta) = match method {
        Method::DenHartog => tmd::den_hartog_paper(mu),
        Method::Warburton => tmd::warburton(mu),
    };
    let omega = w[0];
    Ok(Design {
        node,
        mass,
        k: mass * omega * omega * f * f,
        c: 2.0 * zeta * mass * f * omega,
        mu,
        f,
        zeta,
        modal_mass,
        omega,
    })
}
