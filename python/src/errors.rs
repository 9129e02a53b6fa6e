//! The package's exceptions: the CLI's messages as Python exceptions.
//!
//! Bad input (what exits with code 2 on the command line) is a `ValueError` with the
//! CLI's one-line message; a failing evaluation is a [`EvaluationError`].

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    tmdopt,
    EvaluationError,
    PyRuntimeError,
    "An evaluation failed (the model diverged, the objective raised). A failed run's \
     partial result, where there is one, is the exception's `result` attribute."
);

/// Adds the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EvaluationError", m.py().get_type::<EvaluationError>())
}

/// Bad input: a `ValueError` with the message.
pub fn input(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}
