//! The vehicle–pavement–bridge–TMD problem (docs/MODEL.md). [`model`] is the physics (the
//! `tmdopt-structures` crate, which knows nothing about optimisation); [`objective`] turns it into a [`tmdopt_algorithms::Problem`],
//! [`robust`] into a robust one over a random sample, [`pareto`] into one of several
//! objectives (TMD mass, response, stroke), and [`config`] is the TOML schema of all.

pub mod budget;
pub mod config;
pub mod limits;
/// The physics, from [`tmdopt_structures::bridge`].
pub use tmdopt_structures::bridge as model;
pub mod objective;
pub mod parameters;
pub mod pareto;
pub mod performance;
pub mod placement;
pub mod robust;
pub mod simulate;
pub mod speeds;
pub mod spread;
pub mod time_step;
pub mod tmd_spec;
