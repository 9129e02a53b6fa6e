//! The range checks every model applies to its parameters, with the same messages
//! everywhere ("must be a positive finite number (kg), got -5").

use crate::ModelError;

/// `v` if it is finite and > 0, else an error naming `field` and the unit.
///
/// ```
/// use tmdopt_structures::validate::positive;
/// assert_eq!(positive("mass", 2.0, "kg"), Ok(2.0));
/// assert_eq!(
///     positive("mass", -5.0, "kg").unwrap_err().to_string(),
///     "mass: must be a positive finite number (kg), got -5"
/// );
/// ```
pub fn positive(field: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ModelError::param(
            field,
            format!("must be a positive finite number ({unit}), got {v}"),
        ));
    }
    Ok(v)
}

/// `v` if it is finite and ≥ 0, else an error naming `field` and the unit.
///
/// ```
/// use tmdopt_structures::validate::non_negative;
/// assert_eq!(non_negative("c", 0.0, "N s/m"), Ok(0.0));
/// assert!(non_negative("c", f64::NAN, "N s/m").is_err());
/// ```
pub fn non_negative(field: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    if !v.is_finite() || v < 0.0 {
        return Err(ModelError::param(
            field,
            format!("must be a finite number >= 0 ({unit}), got {v}"),
        ));
    }
    Ok(v)
}
