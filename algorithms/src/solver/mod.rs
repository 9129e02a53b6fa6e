//! The optimisers. Each has a raw `...Config` (serde, documented defaults) whose
//! `check()` gives validated parameters, and a type implementing [`crate::Optimizer`].

pub mod argmin_adapter;
pub mod ga;
pub mod neldermead;
pub mod pso;
pub mod random;
pub mod sa;
pub mod woa;

use rand::Rng as _;

use crate::core::problem::Bounds;
use crate::core::rng::Rng;

/// A point drawn uniformly in the box.
pub(crate) fn uniform_point(bounds: &[Bounds], rng: &mut Rng) -> Vec<f64> {
    bounds
        .iter()
        .map(|b| b.lower + rng.random::<f64>() * b.width())
        .collect()
}

/// Clamps every coordinate into its bounds.
pub(crate) fn clamp_point(x: &mut [f64], bounds: &[Bounds]) {
    for (v, b) in x.iter_mut().zip(bounds) {
        *v = if v.is_nan() { b.lower } else { b.clamp(*v) };
    }
}

/// The initial population: the given points first (clamped), then uniform ones.
pub(crate) fn initial_population(
    n: usize,
    seeds: &[Vec<f64>],
    bounds: &[Bounds],
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    let mut pop: Vec<Vec<f64>> = seeds
        .iter()
        .take(n)
        .map(|s| {
            let mut x = s.clone();
            x.resize(bounds.len(), 0.0);
            clamp_point(&mut x, bounds);
            x
        })
        .collect();
    while pop.len() < n {
        pop.push(uniform_point(bounds, rng));
    }
    pop
}

/// Bit-exact encoding of floats for checkpoints (JSON has no inf or NaN).
pub(crate) fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Inverse of [`bits`].
pub(crate) fn unbits(v: &[u64]) -> Vec<f64> {
    v.iter().map(|b| f64::from_bits(*b)).collect()
}

/// Reads a checkpoint state into `T`.
pub(crate) fn state_from<T: serde::de::DeserializeOwned>(
    name: &str,
    v: serde_json::Value,
) -> Result<T, crate::AlgoError> {
    serde_json::from_value(v)
        .map_err(|e| crate::AlgoError::param("checkpoint", format!("not a {name} state: {e}")))
}

/// Validation helper: `value >= min` for a count parameter.
pub(crate) fn check_count(
    field: &str,
    value: usize,
    min: usize,
) -> Result<usize, crate::AlgoError> {
    if value < min {
        return Err(crate::AlgoError::param(
            field,
            format!("must be at least {min}, got {value}"),
        ));
    }
    Ok(value)
}

/// Validation helper: a finite number in `[lo, hi]`.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, crate::AlgoError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(crate::AlgoError::param(
            field,
            format!("must be a finite number in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests;
