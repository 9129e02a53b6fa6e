//! # tmdopt-problems
//!
//! Problems for the tmdopt framework:
//! - [`testfns`]: the 23 classical benchmark functions F1–F23 of the WOA paper, and
//!   shifted F1–F13.
#![warn(missing_docs)]

pub mod bridge;
pub mod error;
pub mod testfns;

pub use error::ProblemsError;
