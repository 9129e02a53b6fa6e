//! # tmdopt
//!
//! The application: CLI, configuration (raw → checked), names → optimisers and problems
//! (over the library crates' catalogues), and output. It re-exports the library crates:
//! - [`algorithms`]: the framework (problem/optimiser traits, executor, solvers);
//! - [`problems`]: test functions and the bridge model.
#![warn(missing_docs)]

// First: its macros (`out!`, `outln!`, `errln!`) are used by the modules below.
#[macro_use]
pub mod stdout;

pub mod assess;
pub mod bench;
pub mod checkpoint;
pub mod cli;
mod cluster;
pub mod coco;
pub mod config;
pub mod design;
pub mod environment;
pub mod error;
pub mod evaluate;
pub mod front;
pub mod html;
pub mod ioh;
pub mod output;
pub mod plots;
pub mod progress;
pub mod registry;
pub mod run_report;
pub mod simulate;
pub mod study;
pub mod text;

pub use tmdopt_algorithms as algorithms;
pub use tmdopt_problems as problems;

/// The crate version, recorded in every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
