//! `[problem]` of `name = "building-tmd"`: the design problem's keys beside the
//! building, TMDs and excitation of [`super::config`].

use serde::{Deserialize, Serialize};

use super::config::{
    BuildingConfig, BuildingParetoObjective, ExcitationConfig, ObjectiveName, StatisticName,
    TmdDesignConfig,
};
use super::limits::BuildingLimitsConfig;

/// `[problem]` of `name = "building-tmd"`. Defaults: the Sadek et al. (1997) 10-storey
/// building with one roof TMD of 3% of the building's mass, Kanai–Tajimi ground motion,
/// objective `rms-top-displacement`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BuildingTmdConfig {
    /// `rms-top-displacement` (default), `rms-drift`, `peak-top-displacement`,
    /// `peak-drift`, `peak-acceleration` or `stroke-limited`.
    pub objective: ObjectiveName,
    /// `[problem.building]`.
    pub building: BuildingConfig,
    /// `[[problem.tmd]]`: the TMDs to design. Without any: one on the roof of 3% of the
    /// building's mass, `k_bounds = [0, 4 m_d ω₁²]`, `c_bounds = [0, 2 m_d ω₁]`.
    pub tmd: Vec<TmdDesignConfig>,
    /// `[problem.excitation]`.
    pub excitation: ExcitationConfig,
    /// Over synthetic records: `mean` (default), `mean+std` or `quantile`.
    pub statistic: StatisticName,
    /// q of `quantile`. Defaults to 0.95.
    pub quantile: f64,
    /// κ of `mean+std`. Defaults to 2.
    pub kappa: f64,
    /// Stroke limit (m) of `stroke-limited`: RMS stroke for stationary excitation, peak
    /// stroke for records.
    pub stroke_limit: Option<f64>,
    /// Penalty weight of `stroke-limited`. Defaults to 100.
    pub stroke_penalty: f64,
    /// Put the classical designs (Den Hartog, Warburton, Sadek, Tsai–Lin) in the initial
    /// population. Defaults to false.
    pub seed_classical: bool,
    /// Several objectives instead of `objective` (2 or 3 of `tmd-mass`,
    /// `rms-top-displacement`, `rms-drift`, `peak-top-displacement`, `peak-drift`,
    /// `peak-acceleration`, `stroke`; see `building::pareto`). Defaults to none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objectives: Option<Vec<BuildingParetoObjective>>,
    /// `[problem.constraints]`: limits on the response and the mass as constraints
    /// ([`super::limits`]). Defaults to none.
    #[serde(skip_serializing_if = "BuildingLimitsConfig::is_empty")]
    pub constraints: BuildingLimitsConfig,
}

impl Default for BuildingTmdConfig {
    fn default() -> Self {
        Self {
            objective: ObjectiveName::RmsTopDisplacement,
            tmd: Vec::new(),
            building: BuildingConfig::default(),
            excitation: ExcitationConfig::default(),
            statistic: StatisticName::Mean,
            quantile: 0.95,
            kappa: 2.0,
            stroke_limit: None,
            stroke_penalty: 100.0,
            seed_classical: false,
            objectives: None,
            constraints: BuildingLimitsConfig::default(),
        }
    }
}
