//! The vehicle–pavement–bridge–TMD problem (SPEC.md). [`model`] is the physics and knows
//! nothing about optimisation.

pub mod model;
