//! The problem crate's error: an invalid problem configuration, named by field.
//!
//! Field paths are relative to the problem's own section (`tmd[1].mass`, `bridge.span`);
//! the application puts its section in front (`problem.tmd[1].mass`) with
//! [`ConfigError::under`]. A failure while evaluating a design is not a `ConfigError`
//! but the framework's [`tmdopt_algorithms::EvalError`].

use thiserror::Error;
use tmdopt_algorithms::core::error::join_path;
use tmdopt_structures::ModelError;

/// An invalid problem configuration.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A parameter is out of range or inconsistent; `field` is its path relative to the
    /// problem's section (empty: the section itself).
    #[error("{}{message}", if field.is_empty() { String::new() } else { format!("{field}: ") })]
    InvalidParameter {
        /// Path of the parameter (e.g. `tmd[1].mass`).
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
}

impl ConfigError {
    /// Shorthand for [`ConfigError::InvalidParameter`].
    pub fn param(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error with `section` in front of its path (`mass` under `tmd[1]` is
    /// `tmd[1].mass`).
    ///
    /// ```
    /// use tmdopt_problems::ConfigError;
    /// let e = ConfigError::param("mass", "must be > 0 (kg), got -5").under("tmd[1]").under("problem");
    /// assert_eq!(e.to_string(), "problem.tmd[1].mass: must be > 0 (kg), got -5");
    /// ```
    pub fn under(self, section: &str) -> Self {
        match self {
            Self::InvalidParameter { field, message } => Self::InvalidParameter {
                field: join_path(section, &field),
                message,
            },
        }
    }

    /// The same error naming `field` instead (a physics parameter as the config writes
    /// it: a one-span beam's `spans[0]` is its `span`).
    pub fn renamed(self, field: &str) -> Self {
        match self {
            Self::InvalidParameter { message, .. } => Self::InvalidParameter {
                field: field.into(),
                message,
            },
        }
    }

    /// The path of the offending field.
    pub fn field(&self) -> &str {
        match self {
            Self::InvalidParameter { field, .. } => field,
        }
    }
}

/// A configuration that fails while a design is evaluated (its TMDs out of range, a node
/// that cannot carry one) fails that evaluation, with the same message.
impl From<ConfigError> for tmdopt_algorithms::EvalError {
    fn from(e: ConfigError) -> Self {
        Self::new(e.to_string())
    }
}

/// A model's parameter out of range is a configuration error on the same field; a model
/// that fails while it runs (only while a design is evaluated) keeps its message.
impl From<ModelError> for ConfigError {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::InvalidParameter { field, message } => {
                Self::InvalidParameter { field, message }
            }
            other => Self::param("", other.to_string()),
        }
    }
}

/// The one place a model's error becomes an evaluation's: the message is kept, so a
/// run that ends with `problem-error` says what the model said.
pub fn eval_error(e: ModelError) -> tmdopt_algorithms::EvalError {
    tmdopt_algorithms::EvalError::new(e.to_string())
}

impl From<tmdopt_algorithms::AlgoError> for ConfigError {
    fn from(e: tmdopt_algorithms::AlgoError) -> Self {
        match e {
            tmdopt_algorithms::AlgoError::InvalidParameter { field, message } => {
                Self::InvalidParameter { field, message }
            }
            other => Self::param("", other.to_string()),
        }
    }
}
