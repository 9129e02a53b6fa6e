//! What building a problem from its `[problem]` table takes: the table's type
//! ([`ProblemConfig`], deserialised by [`params_from`]), the run's seed and a reader of
//! the data files the config names ([`BuildContext`]). The library never touches the
//! file system; the application provides [`Files`]. The catalogue and every problem's
//! config module import this; it imports neither.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;
use tmdopt_algorithms::Problem;

use crate::error::ConfigError;

/// Reads the data files a config names (road tables, records). The library never touches
/// the file system: the application provides this.
pub trait Files {
    /// The text of the file at `path`, or why it cannot be read.
    fn read_text(&self, path: &Path) -> Result<String, String>;
}

/// [`Files`] for contexts without a file system (tests, examples): every read fails.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFiles;

impl Files for NoFiles {
    fn read_text(&self, path: &Path) -> Result<String, String> {
        Err(format!("no file access here ({})", path.display()))
    }
}

/// What a problem may need from its caller besides its config.
pub struct BuildContext<'a> {
    /// The run's seed (a random sample without a seed of its own is drawn from it).
    pub seed: u64,
    /// The data files the config names.
    pub files: &'a dyn Files,
}

/// A problem's `[problem]` table as written (linfa's raw params): `build` validates it
/// and builds the problem. `Default` is the documented default of every key.
pub trait ProblemConfig: Default + Serialize + DeserializeOwned {
    /// Validates and builds; errors name fields relative to `[problem]`.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError>;
}

/// Deserialises a `[problem]` table into `T`, naming the offending key (the framework's
/// [`tmdopt_algorithms::solver::params_from`], as a [`ConfigError`]).
pub fn params_from<T: DeserializeOwned>(params: &serde_json::Value) -> Result<T, ConfigError> {
    tmdopt_algorithms::solver::params_from(params).map_err(ConfigError::from)
}
