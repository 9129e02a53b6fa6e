//! The vehicle–pavement–bridge–TMD problem (SPEC.md). [`model`] is the physics and knows
//! nothing about optimisation; [`objective`] turns it into a [`tmdopt_algorithms::Problem`].

pub mod model;
pub mod objective;
pub mod robust;
