//! Errors of the problem crate: invalid problem parameters, named by field.

use thiserror::Error;

/// An invalid problem definition.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ProblemsError {
    /// A parameter is out of range; `field` is its config name (e.g. `problem.dim`).
    #[error("{field}: {message}")]
    InvalidParameter {
        /// Config name of the parameter.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
}

impl ProblemsError {
    /// Shorthand for [`ProblemsError::InvalidParameter`].
    pub fn param(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            message: message.into(),
        }
    }
}
