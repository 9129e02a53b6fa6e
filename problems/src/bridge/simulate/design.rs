//! `tmdopt design` for a bridge: Den Hartog's or Warburton's TMD on its first mode.

use crate::bridge::config::BeamConfig;
use crate::bridge::model::classical::{design as classical, Method};
use crate::structure::output::{At, TmdDesign};
use crate::structure::toml_input::parse_toml;
use crate::structure::{DesignOutcome, DesignRequest, InputError, Section, TuningRule};

/// The classical design of `request` on the bridge of `section` (the paper's without).
pub(super) fn design(
    section: Option<Section<'_>>,
    request: &DesignRequest,
) -> Result<DesignOutcome, InputError> {
    if request.floor.is_some() {
        return Err(InputError::new(
            "--floor: applies to building configs; a bridge takes --node",
        ));
    }
    let method = match request.method {
        TuningRule::DenHartog => Method::DenHartog,
        TuningRule::Warburton => Method::Warburton,
        m @ (TuningRule::Sadek | TuningRule::TsaiLin) => {
            return Err(InputError::new(format!(
            "--method: {} is a seismic rule for buildings; a bridge takes den-hartog or warburton",
            m.name()
        )))
        }
    };
    let beam = match section {
        // BeamConfig's errors name `bridge.…`; a run config nests it in `problem`.
        Some(s) => parse_toml::<BeamConfig>(s.text, s.origin)?
            .check()
            .map_err(|e| s.error(e))?,
        None => BeamConfig::default()
            .check()
            .map_err(|e| InputError::new(e.to_string()))?,
    };
    let mass = request.mass.unwrap_or(0.03 * beam.total_mass());
    let node = request.node.unwrap_or(beam.reference_node());
    let d = classical(&beam, method, mass, node).map_err(|e| InputError::new(format!("--{e}")))?;
    // μ = mass / modal mass. Den Hartog's and Warburton's rules are derived for a light
    // absorber; past μ = 1 the "damper" outweighs the mode it should damp (and
    // Warburton's formula turns imaginary at μ = 2).
    let light = 0.1 * d.modal_mass;
    if d.mu > 1.0 {
        return Err(InputError::new(format!(
            "--mass: {mass} kg is mu = {:.3} times the first mode's modal mass at node {} ({:.0} kg); a TMD needs mu <= 1 and the classical rules are meant for mu <= 0.1 (at most {light:.0} kg here)",
            d.mu, d.node, d.modal_mass
        )));
    }
    let mut warnings = Vec::new();
    if d.mu > 0.1 {
        warnings.push(format!(
            "--mass: {mass} kg gives mu = {:.3} > 0.1; the classical rules are meant for light TMDs (mu <= 0.1, at most {light:.0} kg here)",
            d.mu
        ));
    }
    let name = request.method.name();
    let r = TmdDesign {
        method: name,
        at: At::Node(d.node),
        mass: d.mass,
        k: d.k,
        c: d.c,
        mu: d.mu,
        f: d.f,
        zeta: d.zeta,
        modal_mass: d.modal_mass,
        omega: d.omega,
        tmdopt_version: crate::VERSION,
    };
    Ok(DesignOutcome {
        json: serde_json::to_string_pretty(&r).map_err(|e| InputError::new(e.to_string()))?,
        text: format!(
            "{name} TMD at node {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})",
            d.node, d.mass, d.k, d.c, d.mu, d.f, d.zeta
        ),
        warnings,
    })
}
