//! Footbridges under pedestrians, the third structure on the plugin path: the config
//! ([`config`]: `[bridge]`, `[footbridge]`, `[pedestrians]`, `[[tmd]]`, `[walker]`,
//! `[stream]`), `simulate` ([`simulate`]: the guidelines' crowd check table, EN 1990,
//! lock-in, walkers and streams), the [`Structure`](crate::structure::Structure)
//! ([`structure`]: simulate, design, assess), the assessment ([`assess`]) and the
//! `footbridge-tmd` problem ([`problem`]). The physics is
//! [`tmdopt_structures::footbridge`].

/// The physics, re-exported for the application's benches and the Python package.
pub use tmdopt_structures::footbridge::{crowd, deck, guidelines, stream, walker};

pub mod assess;
pub mod config;
pub mod limits;
pub mod problem;
pub mod simulate;
pub mod structure;

#[cfg(test)]
mod tests;
