//! [`Bounds`]: the closed interval of one design variable.

use serde::{Deserialize, Serialize};

use crate::core::error::AlgoError;

/// Closed interval `[lower, upper]` of one design variable. Always finite, `lower <= upper`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower bound (inclusive).
    pub lower: f64,
    /// Upper bound (inclusive).
    pub upper: f64,
}

impl Bounds {
    /// Checked constructor: both ends finite and `lower <= upper`.
    ///
    /// ```
    /// use tmdopt_algorithms::Bounds;
    /// assert!(Bounds::new(0.0, 1.0).is_ok());
    /// assert!(Bounds::new(2.0, 1.0).is_err());
    /// assert!(Bounds::new(f64::NAN, 1.0).is_err());
    /// ```
    pub fn new(lower: f64, upper: f64) -> Result<Self, AlgoError> {
        if !lower.is_finite() || !upper.is_finite() {
            return Err(AlgoError::InvalidProblem(format!(
                "bounds must be finite, got [{lower}, {upper}]"
            )));
        }
        if lower > upper {
            return Err(AlgoError::InvalidProblem(format!(
                "bounds min {lower} > max {upper}"
            )));
        }
        Ok(Self { lower, upper })
    }

    /// Width `upper - lower`.
    pub fn width(&self) -> f64 {
        self.upper - self.lower
    }

    /// `v` clamped into the interval.
    pub fn clamp(&self, v: f64) -> f64 {
        v.clamp(self.lower, self.upper)
    }

    /// Whether `v` lies in the closed interval.
    pub fn contains(&self, v: f64) -> bool {
        v >= self.lower && v <= self.upper
    }
}
