//! Every failure of the core becomes a `ValueError` whose message names what was wrong.

use pyo3::PyErr;
use pyo3::exceptions::PyValueError;

/// `ValueError("{argument} {message}")`.
pub fn argument_error(argument: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{argument} {message}"))
}

/// `ValueError` with the core's message (which names the field or key itself).
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// `text` as a `T` (a model, a controller kind …), or a `ValueError` naming the argument,
/// the valid names and what was given.
pub fn parse<T: std::str::FromStr>(argument: &str, text: &str) -> pyo3::PyResult<T>
where
    T::Err: std::fmt::Display,
{
    text.parse()
        .map_err(|e| argument_error(argument, format!("is not valid ({e}), got {text:?}")))
}
