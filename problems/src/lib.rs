//! # tmdopt-problems
//!
//! Problems for the tmdopt framework, each listed in the [`catalogue`]:
//! - [`testfns`]: the 23 classical benchmark functions F1–F23 of the WOA paper, and
//!   shifted F1–F13;
//! - [`bbob`]: the 24 noiseless BBOB functions of COCO's `bbob` suite (`bbob-f1` …
//!   `bbob-f24`), any dimension ≥ 2, numbered instances; COCO's `bbob-constrained`
//!   ([`bbob::constrained`], `bbob-constrained-f1` … `f54`) and `bbob-mixint`
//!   ([`bbob::mixint`], `bbob-mixint-f1` … `f24`);
//! - [`bridge`]: the vehicle–pavement–bridge–TMD model of docs/MODEL.md (`bridge-tmd`,
//!   deterministic or robust), with its config schema in [`bridge::config`];
//! - [`building`]: shear buildings with TMDs under earthquake ground motion
//!   (`building-tmd`), with its config schema in [`building::config`];
//! - [`footbridge`]: footbridges under pedestrians (Sétra, HiVoSS, EN 1990 comfort;
//!   `footbridge-tmd`, and a structure for `simulate`, `design` and `assess`);
//! - [`structure`]: one interface per structure ([`structure::Structure`]: simulate,
//!   classical designs, flags, files) for the application's commands;
//! - [`oscillator`]: Den Hartog's single-degree-of-freedom oscillator with a TMD
//!   (`sdof-tmd`, and a structure for `simulate` and `design`);
//! - [`multi`]: multi-objective test problems with known fronts (ZDT1–4, ZDT6, DTLZ1,
//!   DTLZ2).
//!
//! Configuration errors are [`ConfigError`]s whose field paths are relative to the
//! problem's section; evaluation failures are the framework's
//! [`tmdopt_algorithms::EvalError`].
#![warn(missing_docs)]

pub mod bbob;
pub mod bridge;
pub mod build;
pub mod building;
pub mod catalogue;
pub mod error;
pub mod footbridge;
pub mod front;
pub mod multi;
pub mod oscillator;
pub mod range;
pub mod rw;
pub mod structure;
pub mod structures;
pub mod tables;
#[cfg(test)]
mod test_support;
pub mod testfns;
pub mod text;

/// The version of the tmdopt workspace (every crate shares it), recorded in outputs.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The process's memory limit and the models' estimates (from the physics crate).
pub use tmdopt_structures::memory;

pub use error::ConfigError;
