//! Errors of the framework.

use thiserror::Error;

/// Why one evaluation of a problem failed at run time (for example a simulation that
/// diverged). Not a configuration error: those are [`AlgoError`] here and the problem
/// crate's own configuration error type.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{message}")]
pub struct EvalError {
    /// Human-readable reason.
    pub message: String,
}

impl EvalError {
    /// A new error with a message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }

    /// The refusal of a multi-objective problem asked for one cost.
    pub fn not_scalar(problem: &str, objectives: usize) -> Self {
        Self::new(format!(
            "{problem} has {objectives} objectives and no single cost"
        ))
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
        error: EvalError,
    },
    /// The optimiser itself failed (an argmin solver's error); a bug or an unusable
    /// parameter combination, reported rather than panicking.
    #[error("optimiser failed: {0}")]
    Optimizer(String),
}

/// Errors in parameters and set-up, detected before a run starts.
///
/// Field paths are relative to the section that was checked (`population`, not
/// `optimizer.population`); the caller puts its section in front with
/// [`AlgoError::under`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AlgoError {
    /// A parameter is out of its valid range. `field` is the parameter's path relative to
    /// its section (empty: the section itself).
    #[error("{}{message}", field_prefix(field))]
    InvalidParameter {
        /// Parameter path as it appears in a config file (e.g. `population`).
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The problem is unusable (no dimension, inverted bounds, ...).
    #[error("problem: {0}")]
    InvalidProblem(String),
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

/// `section.field`, `section[0]`, or either alone when the other is empty.
pub fn join_path(section: &str, field: &str) -> String {
    match (section.is_empty(), field.is_empty()) {
        (true, _) => field.to_string(),
        (_, true) => section.to_string(),
        _ if field.starts_with('[') => format!("{section}{field}"),
        _ => format!("{section}.{field}"),
    }
}

impl AlgoError {
    /// The same error with `section` put in front of its field path
    /// (`population` under `optimizer` is `optimizer.population`). Errors that are not
    /// about a field are unchanged.
    pub fn under(self, section: &str) -> Self {
        match self {
            AlgoError::InvalidParameter { field, message } => AlgoError::InvalidParameter {
                field: join_path(section, &field),
                message,
            },
            other => other,
        }
    }

    /// Shorthand for [`AlgoError::InvalidParameter`].
    pub fn param(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// The former name of [`EvalError`].
#[deprecated(note = "renamed to EvalError (an evaluation failure)")]
pub type ProblemError = EvalError;
