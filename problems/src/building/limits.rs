//! Limits on a `building-tmd` design as constraints (`[problem.constraints]`): a TMD
//! stroke, a drift, a floor acceleration or a mass budget the design must meet, instead
//! of the `stroke-limited` objective's penalty.
//!
//! Each limit `L` on a measure `q` becomes one constraint `g = q/L − 1 <= 0`
//! (dimensionless, as the bridge's and the footbridge's limits). `q` is the measure the
//! objective reads of the same responses: the peak for records (time-domain excitation),
//! the RMS for stationary ground motion; over several records, the problem's
//! `statistic` of the per-record values (mean, mean + κ·std or a quantile), so that a
//! limit holds in the same sense as the objective is minimised.

use serde::{Deserialize, Serialize};
use tmdopt_structures::building::model::{rows_of, Quantity};

use super::measures::Measures;
use crate::bridge::limits::positive_limit as positive;
use crate::error::ConfigError;

/// `[problem.constraints]` of `building-tmd`: each given limit is a constraint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildingLimitsConfig {
    /// The TMDs' total mass (kg).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_mass: Option<f64>,
    /// The largest TMD stroke (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_stroke_mm: Option<f64>,
    /// The roof displacement relative to the ground (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_top_displacement_mm: Option<f64>,
    /// The largest inter-storey drift (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_drift_mm: Option<f64>,
    /// The largest drift ratio, drift / storey height (–; needs the storey heights).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_drift_ratio: Option<f64>,
    /// The largest absolute floor acceleration (m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_m_s2: Option<f64>,
}

/// A measure a limit applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The largest TMD stroke (mm).
    Stroke,
    /// The roof displacement (mm).
    Top,
    /// The largest drift (mm).
    Drift,
    /// The largest drift ratio (–).
    DriftRatio,
    /// The largest floor acceleration (m/s²).
    Acceleration,
}

impl Measure {
    /// The measure of one record's (or the stationary) responses, in the limit's unit.
    pub fn of(self, m: &Measures) -> f64 {
        match self {
            Measure::Stroke => m.stroke * 1e3,
            Measure::Top => m.top * 1e3,
            Measure::Drift => m.drift * 1e3,
            Measure::DriftRatio => m.drift_ratio,
            Measure::Acceleration => m.acceleration,
        }
    }

    /// The response rows it reads, for a building of `floors` floors and `tmds` TMDs.
    pub fn rows(self, floors: usize, tmds: usize) -> Vec<usize> {
        match self {
            Measure::Stroke => rows_of(Quantity::Stroke, floors, tmds).collect(),
            Measure::Top => vec![floors - 1],
            Measure::Drift | Measure::DriftRatio => {
                rows_of(Quantity::Drift, floors, tmds).collect()
            }
            Measure::Acceleration => rows_of(Quantity::Acceleration, floors, tmds).collect(),
        }
    }
}

/// One limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuildingLimit {
    /// The TMDs' total mass (kg).
    Mass(f64),
    /// A measure of the response, with its limit.
    Response(Measure, f64),
}

impl BuildingLimitsConfig {
    /// Whether no limit is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// The limits, in the order of the keys; `heights` says whether the building has
    /// storey heights (for `max_drift_ratio`). Errors name the key and the value.
    pub fn check(&self, heights: bool) -> Result<Vec<BuildingLimit>, ConfigError> {
        let mut out = Vec::new();
        if let Some(v) = self.max_mass {
            out.push(BuildingLimit::Mass(positive("max_mass", v)?));
        }
        for (key, v, m) in [
            ("max_stroke_mm", self.max_stroke_mm, Measure::Stroke),
            (
                "max_top_displacement_mm",
                self.max_top_displacement_mm,
                Measure::Top,
            ),
            ("max_drift_mm", self.max_drift_mm, Measure::Drift),
            ("max_drift_ratio", self.max_drift_ratio, Measure::DriftRatio),
            (
                "max_acceleration_m_s2",
                self.max_acceleration_m_s2,
                Measure::Acceleration,
            ),
        ] {
            if let Some(v) = v {
                if m == Measure::DriftRatio && !heights {
                    return Err(ConfigError::param(
                        "constraints.max_drift_ratio",
                        "needs the storey heights: give building.heights (m)",
                    ));
                }
                out.push(BuildingLimit::Response(m, positive(key, v)?));
            }
        }
        Ok(out)
    }
}

impl BuildingLimit {
    /// The constraint's name in outputs (its config key).
    pub fn name(&self) -> &'static str {
        match self {
            BuildingLimit::Mass(_) => "max_mass",
            BuildingLimit::Response(Measure::Stroke, _) => "max_stroke_mm",
            BuildingLimit::Response(Measure::Top, _) => "max_top_displacement_mm",
            BuildingLimit::Response(Measure::Drift, _) => "max_drift_mm",
            BuildingLimit::Response(Measure::DriftRatio, _) => "max_drift_ratio",
            BuildingLimit::Response(Measure::Acceleration, _) => "max_acceleration_m_s2",
        }
    }
}

#[cfg(test)]
mod tests;
