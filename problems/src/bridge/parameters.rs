//! Designs of `bridge-tmd` that are not `(k, c)` per TMD: a frequency spread
//! ([`super::spread`]) or a mass budget ([`super::budget`]). Each maps its own variables
//! to the TMDs of a design; [`super::objective::BridgeTmd`] asks it through this one type.

use tmdopt_algorithms::{Bounds, VariableType};

use super::budget::Budget;
use super::model::beam::Beam;
use super::model::classical::Method;
use super::model::system::Tmd;
use super::spread::Spread;
use super::tmd_spec::TmdSpec;
use crate::error::ConfigError;

/// The parameterisation of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Parameters {
    /// `[problem.spread]`: `(r, β, ζ[, s])`.
    Spread(Spread),
    /// `[problem.mass_budget]`: `(f, ζ[, w])` per TMD, their nodes and their number.
    Budget(Budget),
}

impl Parameters {
    /// Bounds of the variables.
    pub fn bounds(&self) -> &[Bounds] {
        match self {
            Parameters::Spread(s) => &s.bounds,
            Parameters::Budget(b) => &b.bounds,
        }
    }

    /// The TMDs of design `x`.
    pub fn tmds(&self, x: &[f64]) -> Vec<Tmd> {
        match self {
            Parameters::Spread(s) => s.tmds(x),
            Parameters::Budget(b) => b.tmds(x),
        }
    }

    /// Names of the variables.
    pub fn variable_names(&self) -> Vec<String> {
        match self {
            Parameters::Spread(s) => s.variable_names(),
            Parameters::Budget(b) => b.variable_names(),
        }
    }

    /// Types of the variables.
    pub fn variable_types(&self) -> Vec<VariableType> {
        match self {
            Parameters::Spread(s) => vec![VariableType::Continuous; s.bounds.len()],
            Parameters::Budget(b) => b.variable_types(),
        }
    }

    /// The layout of every possible TMD, for the checks of
    /// [`super::objective::BridgeTmd::new`].
    pub fn specs(&self) -> Vec<TmdSpec> {
        match self {
            Parameters::Spread(s) => TmdSpec::of_spread(s),
            Parameters::Budget(b) => b.specs(),
        }
    }

    /// Whether every design has the same TMD nodes (superposition precomputes the loads
    /// at them).
    pub fn fixed_nodes(&self) -> bool {
        match self {
            Parameters::Spread(_) => true,
            Parameters::Budget(b) => b.fixed_nodes(),
        }
    }

    /// The classical seed of `method` on `beam`.
    pub fn classical(&self, beam: &Beam, method: Method) -> Result<Vec<f64>, ConfigError> {
        match self {
            Parameters::Spread(s) => s.classical(beam, method),
            Parameters::Budget(b) => b.classical(beam, method),
        }
    }
}
