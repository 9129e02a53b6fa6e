//! Shear buildings with TMDs under earthquake ground motion (docs/MODEL.md, the
//! building).
//!
//! - [`model`]: the building, its TMDs, matrices, modes and responses;
//! - [`stationary`]: exact RMS responses to stationary white-noise, Kanai–Tajimi or
//!   Clough–Penzien ground motion (Lyapunov equation);
//! - [`history`]: exact time-domain responses to a sampled record;
//! - [`synthetic`]: seeded synthetic records;
//! - [`classical`]: Den Hartog, Warburton, Sadek et al. and Tsai–Lin tunings.

pub mod classical;
pub mod history;
pub mod model;
pub mod stationary;
pub mod synthetic;
