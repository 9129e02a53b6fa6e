//! The physics crate's error: a parameter out of range, or a model that fails while it
//! runs.

use thiserror::Error;

/// What can go wrong in a model.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter is out of range or inconsistent; `field` is its path relative to the
    /// part being built (empty: the part itself). The caller puts its own section in
    /// front with [`ModelError::under`].
    #[error("{}{message}", if field.is_empty() { String::new() } else { format!("{field}: ") })]
    InvalidParameter {
        /// Path of the parameter (e.g. `tmd[1].mass`).
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// A valid model failed while it ran (a tyre contact that does not settle in a
    /// step, a time integration that diverges).
    #[error("{0}")]
    Failed(String),
}

impl ModelError {
    /// Shorthand for [`ModelError::InvalidParameter`].
    pub fn param(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Shorthand for [`ModelError::Failed`].
    pub fn failed(message: impl Into<String>) -> Self {
        Self::Failed(message.into())
    }

    /// The same error with `section` in front of its path (`mass` under `tmd[1]` is
    /// `tmd[1].mass`); a [`ModelError::Failed`] is unchanged.
    ///
    /// ```
    /// use tmdopt_structures::ModelError;
    /// let e = ModelError::param("mass", "must be > 0 (kg), got -5").under("tmd[1]");
    /// assert_eq!(e.to_string(), "tmd[1].mass: must be > 0 (kg), got -5");
    /// assert_eq!(ModelError::param("", "bad").under("bridge").field(), "bridge");
    /// ```
    pub fn under(self, section: &str) -> Self {
        match self {
            Self::InvalidParameter { field, message } => Self::InvalidParameter {
                field: join_path(section, &field),
                message,
            },
            failed => failed,
        }
    }

    /// The path of the offending field (empty for a [`ModelError::Failed`]).
    pub fn field(&self) -> &str {
        match self {
            Self::InvalidParameter { field, .. } => field,
            Self::Failed(_) => "",
        }
    }
}

/// `section.field`, `section[1]` for an index, either alone when the other is empty.
/// (The framework has the same rule for its own errors; this crate cannot depend on it.)
fn join_path(section: &str, field: &str) -> String {
    match (section.is_empty(), field.is_empty()) {
        (true, _) => field.to_string(),
        (_, true) => section.to_string(),
        _ if field.starts_with('[') => format!("{section}{field}"),
        _ => format!("{section}.{field}"),
    }
}
