//! Errors of the framework.

use thiserror::Error;

/// Why one evaluation of a problem failed (for example a simulation that diverged).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{message}")]
pub struct ProblemError {
    /// Human-readable reason.
    pub message: String,
}

impl ProblemError {
    /// A new error with a message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// Why an optimiser's iteration could not complete; the executor turns it into a
/// termination reason and still reports the best point found so far.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Stop {
    /// The evaluation budget is spent.
    #[error("evaluation budget exhausted")]
    Budget,
    /// The problem failed to evaluate a point.
    #[error("evaluation {evaluation} failed: {error}")]
    Problem {
        /// 1-based index of the failed evaluation in the run.
        evaluation: u64,
        /// The problem's error.
        error: ProblemError,
    },
    /// The optimiser itself failed (an argmin solver's error); a bug or an unusable
    /// parameter combination, reported rather than panicking.
    #[error("optimiser failed: {0}")]
    Optimizer(String),
}

/// Errors in parameters and set-up, detected before a run starts.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AlgoError {
    /// A parameter is out of its valid range. `field` is the parameter's name.
    #[error("{field}: {message}")]
    InvalidParameter {
        /// Parameter name as it appears in a config file (e.g. `population`).
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The problem is unusable (no dimension, inverted bounds, ...).
    #[error("problem: {0}")]
    InvalidProblem(String),
}

impl AlgoError {
    /// Shorthand for [`AlgoError::InvalidParameter`].
    pub fn param(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            message: message.into(),
        }
    }
}
