//! Scalar arguments from Python, each converted under its name, so that a wrong type or an
//! out-of-range integer is an error whose message says which argument it is (PyO3's own
//! extraction names it only in a note).
//!
//! What converts: a float argument takes any real number (`float`, `int`, `bool`, numpy's
//! real scalars, anything with `__float__` that is not complex); an integer argument takes
//! `int`, `bool` and numpy's integer scalars (anything with `__index__`), not floats.
//! Complex numbers are refused rather than losing their imaginary part.

use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyComplex, PyFloat, PyInt, PyString};

use crate::errors::{argument_error, type_error};

/// What was given, for a message: its `repr` (shortened) and its type.
pub fn described(obj: &Bound<'_, PyAny>) -> String {
    if obj.is_none() {
        return "None".to_owned();
    }
    let repr = obj
        .repr()
        .map_or_else(|_| "?".to_owned(), |r| r.to_string());
    let repr = match repr.char_indices().nth(60) {
        Some((cut, _)) => format!("{}…", &repr[..cut]),
        None => repr,
    };
    let type_name = obj
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    format!("{repr} ({type_name})")
}

/// Whether `obj` is a number with an imaginary part or a numpy scalar that is not real
/// (complex, datetime, string …), which `__float__` would convert with a loss or a
/// meaning it does not have.
pub fn not_real(obj: &Bound<'_, PyAny>) -> bool {
    if obj.is_instance_of::<PyComplex>() {
        return true;
    }
    match obj.getattr("dtype").and_then(|d| d.getattr("kind")) {
        Ok(kind) => kind
            .extract::<String>()
            .map_or(true, |k| !matches!(k.as_str(), "b" | "i" | "u" | "f")),
        Err(_) => false,
    }
}

/// A real number argument.
pub fn float(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    let plain = obj.is_instance_of::<PyFloat>()
        || obj.is_instance_of::<PyInt>()
        || obj.is_instance_of::<PyBool>();
    if !plain && (obj.is_instance_of::<PyString>() || not_real(obj)) {
        return Err(type_error(
            name,
            format!("must be a real number, got {}", described(obj)),
        ));
    }
    obj.extract::<f64>().map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(obj.py()) {
            argument_error(
                name,
                format!(
                    "must be a real number within float64's range, got {}",
                    described(obj)
                ),
            )
        } else {
            type_error(
                name,
                format!("must be a real number, got {}", described(obj)),
            )
        }
    })
}

/// An integer argument from `low` to `high`.
pub fn integer<'py, T>(name: &str, obj: &Bound<'py, PyAny>, low: T, high: T) -> PyResult<T>
where
    T: for<'a> FromPyObject<'a, 'py, Error = PyErr> + PartialOrd + std::fmt::Display,
{
    let out_of_range = || {
        argument_error(
            name,
            format!(
                "must be an integer from {low} to {high}, got {}",
                described(obj)
            ),
        )
    };
    match obj.extract::<T>() {
        Ok(n) if low <= n && n <= high => Ok(n),
        Ok(_) => Err(out_of_range()),
        Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => Err(out_of_range()),
        Err(_) => Err(type_error(
            name,
            format!("must be an integer, got {}", described(obj)),
        )),
    }
}

/// A string argument.
pub fn text<'a>(name: &str, obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    obj.cast::<PyString>()
        .map_err(|_| type_error(name, format!("must be a string, got {}", described(obj))))?
        .to_str()
        .map_err(|e| argument_error(name, format!("is not valid text: {e}")))
}

/// A boolean argument: `True`, `False` or numpy's booleans.
pub fn flag(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    obj.extract::<bool>().map_err(|_| {
        type_error(
            name,
            format!("must be True or False, got {}", described(obj)),
        )
    })
}

/// An instance of the class `T` (`"Leg"`, `"LegParams"` in messages).
pub fn instance<'a, 'py, T: pyo3::PyClass>(
    name: &str,
    class: &str,
    obj: &'a Bound<'py, PyAny>,
) -> PyResult<&'a Bound<'py, T>> {
    obj.cast::<T>().map_err(|_| {
        type_error(
            name,
            format!("must be a pyquadleg.{class}, got {}", described(obj)),
        )
    })
}

// The arguments with a default other than None: PyO3 converts them (`from_py_with`), so
// that their defaults stay in the signature Python sees.

/// `model`: "full" or "simplified".
pub fn model<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("model", obj)
}

/// `plant`: the simulated leg's model, "full" or "simplified".
pub fn plant<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("plant", obj)
}

/// `controller`: a controller kind's name.
pub fn controller<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("controller", obj)
}

/// `integrator`: "rk4", "semi_implicit_euler" or "dormand_prince".
pub fn integrator<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("integrator", obj)
}

/// `internal_model`: "full" or "simplified".
pub fn internal_model<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("internal_model", obj)
}

/// `rate` (Hz); its range is the core's to check.
pub fn rate(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    float("rate", obj)
}

/// `substeps`: from 1 to 2³² − 1, the core's integer type.
pub fn substeps(obj: &Bound<'_, PyAny>) -> PyResult<u32> {
    integer("substeps", obj, 1, u32::MAX)
}

/// `normal`: whether Monte Carlo draws from a normal spread.
pub fn normal(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    flag("normal", obj)
}

/// `measure`: whether the paper's study also measures the cost of forward dynamics.
pub fn measure(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    flag("measure", obj)
}

/// `return_samples`: whether Monte Carlo also returns every sample.
pub fn return_samples(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    flag("return_samples", obj)
}

/// What a long call reports as it runs: `progress=True` (leg-sim's bar on stderr), a
/// callable `progress(done, total)`, or nothing (None or False).
#[derive(Clone, Copy)]
pub enum Progress<'a, 'py> {
    /// No report.
    Silent,
    /// leg-sim's own bar.
    Bar,
    /// The caller's callable.
    Call(&'a Bound<'py, PyAny>),
}

/// The `progress` argument.
pub fn progress<'a, 'py>(obj: Option<&'a Bound<'py, PyAny>>) -> PyResult<Progress<'a, 'py>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Progress::Silent);
    };
    if obj.is_instance_of::<PyBool>() {
        return Ok(if obj.is_truthy()? {
            Progress::Bar
        } else {
            Progress::Silent
        });
    }
    if obj.is_callable() {
        return Ok(Progress::Call(obj));
    }
    Err(type_error(
        "progress",
        format!(
            "must be True, False, None or callable as progress(done, total), got {}",
            described(obj)
        ),
    ))
}
