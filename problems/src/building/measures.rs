//! What `building-tmd` reads of a design's response: the roof's, and the largest of each
//! kind over floors, storeys or TMDs, as RMS and peak values per record.

use super::model::{rows_of, Building, Quantity};

/// The responses of one design to one excitation summarised over the building: the
/// roof's, and the largest of each kind over floors, storeys or TMDs. Displacements (m),
/// accelerations (m/s²), forces (N).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measures {
    /// Roof displacement relative to the ground.
    pub top: f64,
    /// Largest storey drift.
    pub drift: f64,
    /// Largest TMD stroke.
    pub stroke: f64,
    /// Largest absolute floor acceleration.
    pub acceleration: f64,
    /// Base shear.
    pub base_shear: f64,
    /// Largest drift ratio (drift / storey height; NaN without heights).
    pub drift_ratio: f64,
}

impl Measures {
    /// The measures of a response vector of [`super::model::System::responses`] (RMS or
    /// peak of every response) of `building` with `tmds` TMDs.
    pub(super) fn of(v: &[f64], building: &Building, tmds: usize) -> Self {
        let n = building.floors();
        let max_of = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let drift = &v[rows_of(Quantity::Drift, n, tmds)];
        Self {
            top: v[n - 1],
            drift: max_of(drift),
            stroke: max_of(&v[rows_of(Quantity::Stroke, n, tmds)]),
            acceleration: max_of(&v[rows_of(Quantity::Acceleration, n, tmds)]),
            base_shear: v[rows_of(Quantity::BaseShear, n, tmds)][0],
            drift_ratio: building.heights().map_or(f64::NAN, |h| {
                drift.iter().zip(h).map(|(d, h)| d / h).fold(0.0, f64::max)
            }),
        }
    }

    /// Every field NaN: the peaks of a stationary excitation.
    pub(super) const NAN: Self = Self {
        top: f64::NAN,
        drift: f64::NAN,
        stroke: f64::NAN,
        acceleration: f64::NAN,
        base_shear: f64::NAN,
        drift_ratio: f64::NAN,
    };
}

/// The responses of one design to one excitation (one record, or the stationary
/// process).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    /// RMS: over the process (stationary) or over the record's samples.
    pub rms: Measures,
    /// Peaks over the record's samples (NaN for stationary excitation).
    pub peak: Measures,
}
