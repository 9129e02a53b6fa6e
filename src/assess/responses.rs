//! The responses of one crossing that `assess` judges and tabulates.

use serde::Serialize;

/// The responses of one crossing (or the largest over an envelope's trains).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Responses {
    /// d_max (mm).
    pub dynamic_max_mm: f64,
    /// DAF.
    pub daf: f64,
    /// Largest |deck acceleration| (m/s²).
    pub max_deck_acceleration: f64,
    /// Largest car-body acceleration (m/s²): trains of interacting coaches only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_car_body_acceleration_m_s2: Option<f64>,
    /// Smallest wheel-load ratio Q/Q₀: trains of interacting coaches only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_wheel_load_ratio: Option<f64>,
}

impl Responses {
    /// The worse of two: the larger responses, the smaller wheel-load ratio.
    pub(crate) fn max(self, o: Responses) -> Responses {
        let pick = |a: Option<f64>, b: Option<f64>, f: fn(f64, f64) -> f64| match (a, b) {
            (Some(a), Some(b)) => Some(f(a, b)),
            (a, b) => a.or(b),
        };
        Responses {
            dynamic_max_mm: self.dynamic_max_mm.max(o.dynamic_max_mm),
            daf: self.daf.max(o.daf),
            max_deck_acceleration: self.max_deck_acceleration.max(o.max_deck_acceleration),
            max_car_body_acceleration_m_s2: pick(
                self.max_car_body_acceleration_m_s2,
                o.max_car_body_acceleration_m_s2,
                f64::max,
            ),
            min_wheel_load_ratio: pick(self.min_wheel_load_ratio, o.min_wheel_load_ratio, f64::min),
        }
    }
}
