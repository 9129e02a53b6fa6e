//! Shear buildings with TMDs under earthquake ground motion: the `building-tmd` problem.
//!
//! A plugin of the problem catalogue: this module, its config types ([`config`]) and one
//! line in [`crate::catalogue`]; nothing in the framework or the bridge knows it.
//!
//! - [`model`]: the building, its TMDs, matrices, modes and responses;
//! - [`stationary`]: exact RMS responses to stationary white-noise, Kanai–Tajimi or
//!   Clough–Penzien ground motion (Lyapunov equation);
//! - [`history`]: exact time-domain responses to a sampled record;
//! - [`record`]: record files (CSV, PEER AT2); [`synthetic`]: seeded synthetic records;
//! - [`classical`]: Den Hartog, Warburton, Sadek et al. and Tsai–Lin tunings;
//! - [`problem`]: the optimisation problem; [`pareto`]: the same with several objectives
//!   (TMD mass, response, stroke); [`simulate`]: one analysis of a config.

pub mod build;
pub mod config;
pub mod limits;
mod measures;
pub mod pareto;
pub mod problem;
pub mod record;
pub mod simulate;
pub mod structure;
pub mod tmd_config;

/// The physics, from [`tmdopt_structures::building`].
pub use tmdopt_structures::building::{classical, history, model, stationary, synthetic};

#[cfg(test)]
mod tests;
