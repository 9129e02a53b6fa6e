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

    /// An algorithm configuration error under `section` (`budget`, `optimizer`).
    pub fn algo(section: &str, e: tmdopt_algorithms::AlgoError) -> Self {
        Self(e.under(section).to_string())
    }

    /// A problem configuration error under `section` (`problem`, or `""` for a
    /// simulation file whose root is the crossing).
    pub fn problem(section: &str, e: tmdopt_problems::ConfigError) -> Self {
        Self(e.under(section).to_string())
    }
}

impl From<tmdopt_algorithms::AlgoError> for InputError {
    fn from(e: tmdopt_algorithms::AlgoError) -> Self {
        Self(e.to_string())
    }
}

impl From<tmdopt_problems::ConfigError> for InputError {
    fn from(e: tmdopt_problems::ConfigError) -> Self {
        Self(e.to_string())
    }
}

/// An I/O error's message for a person: the OS text in lower case without its
/// `(os error N)` suffix (`read-only file system`, `permission denied`).
pub fn io_message(e: &std::io::Error) -> String {
    let s = e.to_string();
    let s = match s.rfind(" (os error ") {
        Some(i) if s.ends_with(')') => s[..i].to_string(),
        _ => s,
    };
    let mut c = s.chars();
    match c.next() {
        // Only a capital followed by lower case ("Permission"), not an acronym.
        Some(f) if f.is_uppercase() && c.clone().next().is_some_and(char::is_lowercase) => {
            f.to_lowercase().chain(c).collect()
        }
        _ => s,
    }
}
