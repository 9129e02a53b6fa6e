//! Limits on a `bridge-tmd` design as constraints of the optimisation
//! (`[problem.constraints]`), instead of a penalty in the objective.
//!
//! Each limit `L` on a quantity `q` of the response (the TMDs' largest stroke, the
//! midspan deflection, the midspan or deck acceleration, a car body's acceleration)
//! becomes one constraint `g = q/L − 1 <= 0`: dimensionless, so that the total
//! violation `Σ max(0, g_i)` of the feasibility rules weighs a 10 % excess of a stroke
//! and of an acceleration alike, and `g = 0.1` reads as "10 % over the limit". Over an
//! envelope (`speeds`, `trains`), `q` is its largest value over every crossing: each
//! limit has its own worst case, which need not be the objective's.
//!
//! A constrained design is run by an optimiser with constraint handling (CMA-ES's
//! augmented Lagrangian, DE or L-SHADE with the feasibility rules or ε, GA, WOA,
//! NSGA-II, random search); the result is the best *feasible* design, with its
//! constraint values. Unlike the `stroke-limited` objective's exterior penalty, whose
//! optimum lies slightly beyond the limit by an amount that depends on the weight, the
//! constrained optimum meets the limit exactly when it is active.

use serde::{Deserialize, Serialize};

use super::performance::Performance;
use crate::error::ConfigError;

/// `[problem.constraints]`: upper limits on the response; each given one is a
/// constraint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsConfig {
    /// The largest |stroke| of any TMD (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_stroke_mm: Option<f64>,
    /// The largest downward midspan deflection d_max (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_deflection_mm: Option<f64>,
    /// The largest |midspan acceleration| (m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_m_s2: Option<f64>,
    /// The largest |acceleration| of any deck node, with the modes up to the cut-off
    /// (m/s²; EN 1990 A2.4.4.2.1's deck limits: 3.5 ballasted, 5 direct fastening).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_deck_acceleration_m_s2: Option<f64>,
    /// The largest |vertical acceleration| of any car body (m/s²; EN 1990 A2.4.4.3's
    /// comfort levels: 1.0 very good, 1.3 good, 2.0 acceptable): trains of interacting
    /// coaches only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_car_body_acceleration_m_s2: Option<f64>,
}

/// A response quantity a limit applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The TMDs' largest |stroke| (mm).
    Stroke,
    /// d_max (mm).
    Deflection,
    /// |midspan acceleration| (m/s²).
    Acceleration,
    /// |deck acceleration| (m/s²).
    DeckAcceleration,
    /// |car-body acceleration| (m/s²).
    CarBodyAcceleration,
}

impl Quantity {
    /// The config key (and the constraint's name in outputs).
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Stroke => "max_stroke_mm",
            Quantity::Deflection => "max_deflection_mm",
            Quantity::Acceleration => "max_acceleration_m_s2",
            Quantity::DeckAcceleration => "max_deck_acceleration_m_s2",
            Quantity::CarBodyAcceleration => "max_car_body_acceleration_m_s2",
        }
    }

    /// The quantity of one crossing's performance, in the limit's unit (NaN where the
    /// crossing does not compute it).
    pub fn of(self, p: &Performance) -> f64 {
        match self {
            Quantity::Stroke => p.max_stroke * 1e3,
            Quantity::Deflection => p.d_max * 1e3,
            Quantity::Acceleration => p.max_acceleration,
            Quantity::DeckAcceleration => p.max_deck_acceleration.map_or(f64::NAN, |a| a.0),
            Quantity::CarBodyAcceleration => p.max_car_body_acceleration.unwrap_or(f64::NAN),
        }
    }
}

/// One checked limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// What it limits.
    pub quantity: Quantity,
    /// The limit, in the quantity's unit (> 0).
    pub value: f64,
}

impl Limit {
    /// `g = q/L − 1` over the crossings' performances (their largest `q`; NaN if any is
    /// NaN, which the framework counts as infinitely violated).
    pub fn constraint(&self, performances: &[Performance]) -> f64 {
        let mut q = f64::NEG_INFINITY;
        for p in performances {
            let v = self.quantity.of(p);
            if v.is_nan() {
                return f64::NAN;
            }
            q = q.max(v);
        }
        q / self.value - 1.0
    }
}

impl LimitsConfig {
    /// The given limits in a fixed order (stroke, deflection, acceleration, deck, car
    /// body); each must be a positive finite number (errors name `constraints.<key>`).
    /// `interaction`: whether the vehicles are interacting coaches (for a car-body limit).
    pub fn check(&self, interaction: bool) -> Result<Vec<Limit>, ConfigError> {
        let mut out = Vec::new();
        for (quantity, v) in [
            (Quantity::Stroke, self.max_stroke_mm),
            (Quantity::Deflection, self.max_deflection_mm),
            (Quantity::Acceleration, self.max_acceleration_m_s2),
            (Quantity::DeckAcceleration, self.max_deck_acceleration_m_s2),
            (
                Quantity::CarBodyAcceleration,
                self.max_car_body_acceleration_m_s2,
            ),
        ] {
            let Some(value) = v else { continue };
            let value = positive_limit(quantity.key(), value)?;
            if quantity == Quantity::CarBodyAcceleration && !interaction {
                return Err(ConfigError::param(
                    format!("constraints.{}", quantity.key()),
                    "needs a train of coaches: [problem.vehicle] type = \"train\" with \
                     model = \"interaction\"",
                ));
            }
            out.push(Limit { quantity, value });
        }
        Ok(out)
    }

    /// Whether no limit is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// A limit `v` of `constraints.<key>`: a positive finite number, else an error naming
/// the key and the value (the bridge's, building's and footbridge's limits alike).
pub(crate) fn positive_limit(key: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::param(
            format!("constraints.{key}"),
            format!("must be a positive finite limit, got {v}"),
        ))
    }
}

#[cfg(test)]
mod tests;
