//! Old names kept for a while: each call warns with a `DeprecationWarning` naming the new
//! one, then does what the new name does.

use pyo3::exceptions::PyDeprecationWarning;
use pyo3::prelude::*;

/// Warns that `old` is deprecated in favour of `new` (a `DeprecationWarning` pointing at
/// the caller's line); an error if warnings are turned into errors.
pub fn warn(py: Python<'_>, old: &str, new: &str) -> PyResult<()> {
    let message = std::ffi::CString::new(format!("{old} is deprecated: use {new}"))
        .map_err(crate::errors::value_error)?;
    PyErr::warn(py, &py.get_type::<PyDeprecationWarning>(), &message, 1)
}
