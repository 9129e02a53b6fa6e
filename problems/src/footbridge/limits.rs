//! Limits on a `footbridge-tmd` design as constraints (`[problem.constraints]`): a mass
//! budget, a stroke, an acceleration or a comfort class the crowd check must meet,
//! instead of a penalty or a hand-tuned objective.
//!
//! Each limit `L` on a quantity `q` becomes one constraint `g = q/L − 1 <= 0`
//! (dimensionless, as the bridge's limits: `g = 0.1` is 10 % over). A comfort class
//! `CLn` is one constraint over both directions: `g = max_d a_d / a_{n,d} − 1`, `a_{n,d}`
//! the class's upper limit in direction `d` by the check's method (HiVoSS Table 4-6,
//! Sétra Table 2.2). With `cost = "tmd-mass"` the design is the lightest one that meets
//! the limits: the question a footbridge designer asks of a TMD.

use serde::{Deserialize, Serialize};
use tmdopt_structures::footbridge::crowd::{CrowdResult, DeckTmd};
use tmdopt_structures::footbridge::guidelines::{ComfortClass, Direction, Method};

use crate::bridge::limits::positive_limit as positive;
use crate::error::ConfigError;

/// `[problem.constraints]` of `footbridge-tmd`: each given limit is a constraint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootLimitsConfig {
    /// The TMDs' total mass (kg).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_mass: Option<f64>,
    /// The largest |stroke| of any TMD over the cases (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_stroke_mm: Option<f64>,
    /// The largest vertical peak acceleration over the cases (m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_vertical_acceleration_m_s2: Option<f64>,
    /// The largest lateral peak acceleration over the cases (m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_lateral_acceleration_m_s2: Option<f64>,
    /// A comfort class every case must reach: `"CL1"`, `"CL2"` or `"CL3"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comfort_class: Option<ComfortClass>,
}

/// One limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FootLimit {
    /// Total TMD mass (kg).
    Mass(f64),
    /// Largest |stroke| (mm).
    Stroke(f64),
    /// Largest acceleration in a direction (m/s²).
    Acceleration(Direction, f64),
    /// A comfort class in every direction the check covers.
    Comfort(ComfortClass),
}

impl FootLimitsConfig {
    /// Whether no limit is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// The limits, in the order of the keys; errors name the key and the value.
    pub fn check(&self) -> Result<Vec<FootLimit>, ConfigError> {
        let mut out = Vec::new();
        if let Some(v) = self.max_mass {
            out.push(FootLimit::Mass(positive("max_mass", v)?));
        }
        if let Some(v) = self.max_stroke_mm {
            out.push(FootLimit::Stroke(positive("max_stroke_mm", v)?));
        }
        for (key, v, d) in [
            (
                "max_vertical_acceleration_m_s2",
                self.max_vertical_acceleration_m_s2,
                Direction::Vertical,
            ),
            (
                "max_lateral_acceleration_m_s2",
                self.max_lateral_acceleration_m_s2,
                Direction::Lateral,
            ),
        ] {
            if let Some(v) = v {
                out.push(FootLimit::Acceleration(d, positive(key, v)?));
            }
        }
        if let Some(c) = self.comfort_class {
            if c == ComfortClass::Cl4 {
                return Err(ConfigError::param(
                    "constraints.comfort_class",
                    "CL4 is unacceptable discomfort, not a limit: give \"CL1\", \"CL2\" or \"CL3\"",
                ));
            }
            out.push(FootLimit::Comfort(c));
        }
        Ok(out)
    }
}

impl FootLimit {
    /// The constraint's name in outputs (its config key).
    pub fn name(&self) -> &'static str {
        match self {
            FootLimit::Mass(_) => "max_mass",
            FootLimit::Stroke(_) => "max_stroke_mm",
            FootLimit::Acceleration(Direction::Vertical, _) => "max_vertical_acceleration_m_s2",
            FootLimit::Acceleration(Direction::Lateral, _) => "max_lateral_acceleration_m_s2",
            FootLimit::Comfort(_) => "comfort_class",
        }
    }

    /// Whether the limit is on the response (not the mass alone).
    pub fn on_response(&self) -> bool {
        !matches!(self, FootLimit::Mass(_))
    }

    /// `g = q/L − 1` of the crowd check `r` of `tmds` by `method`.
    pub fn constraint(&self, r: &CrowdResult, tmds: &[DeckTmd], method: Method) -> f64 {
        match *self {
            FootLimit::Mass(l) => tmds.iter().map(|t| t.tmd.mass).sum::<f64>() / l - 1.0,
            FootLimit::Stroke(l) => {
                let s = r
                    .cases
                    .iter()
                    .flat_map(|c| c.strokes.iter().copied())
                    .fold(0.0f64, f64::max);
                1e3 * s / l - 1.0
            }
            FootLimit::Acceleration(d, l) => r.max_acceleration(d) / l - 1.0,
            FootLimit::Comfort(c) => {
                let n = c as usize;
                r.cases
                    .iter()
                    .map(|case| {
                        case.acceleration / ComfortClass::limits(method, case.direction)[n] - 1.0
                    })
                    .fold(-1.0, f64::max)
            }
        }
    }
}

#[cfg(test)]
mod tests;
