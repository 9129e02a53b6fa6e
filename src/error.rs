//! Errors of the application: bad input (exit code 2) versus failures at run time.

use thiserror::Error;

/// Bad input from the user: a config, a flag, a file. Reported on one line; exit code 2.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct InputError(pub String);

impl InputError {
    /// A new input error.
    pub fn new(message: impl Into<String>) -> Self {
        Self(message.into())
    }
}

impl From<tmdopt_algorithms::AlgoError> for InputError {
    fn from(e: tmdopt_algorithms::AlgoError) -> Self {
        Self(e.to_string())
    }
}

impl From<tmdopt_problems::ProblemsError> for InputError {
    fn from(e: tmdopt_problems::ProblemsError) -> Self {
        Self(e.to_string())
    }
}
