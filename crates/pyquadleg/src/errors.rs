//! Every error of the binding names the argument it is about, in its message and in its
//! `argument` attribute: `pyquadleg.ArgumentError` (a `ValueError`) for a wrong value,
//! `pyquadleg.ArgumentTypeError` (a `TypeError`) for a wrong type, `MemoryError` for a
//! batch too large to hold.

use leg_dynamics::LegError;
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

static ARGUMENT_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static ARGUMENT_TYPE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// An instance of the package's exception `class` (defined in Python, so that it has a
/// docstring, pickles and type-checks like any other), `fallback` if the package cannot be
/// imported (the native module loaded alone).
fn named(
    class: (&PyOnceLock<Py<PyType>>, &str),
    fallback: fn(String) -> PyErr,
    argument: &str,
    text: String,
) -> PyErr {
    let text = short_numbers(&text);
    Python::attach(
        |py| match class.0.import(py, "pyquadleg._errors", class.1) {
            Ok(ty) => PyErr::from_type(ty.clone(), (argument.to_owned(), text)),
            Err(_) => fallback(text),
        },
    )
}

/// `ArgumentError("{argument} {message}")`: the value of `argument` is wrong.
pub fn argument_error(argument: &str, message: impl std::fmt::Display) -> PyErr {
    named(
        (&ARGUMENT_ERROR, "ArgumentError"),
        PyValueError::new_err,
        argument,
        format!("{argument} {message}"),
    )
}

/// `ArgumentError(text)` about `argument`, `text` naming it as it will.
pub fn argument_error_text(argument: &str, text: String) -> PyErr {
    named(
        (&ARGUMENT_ERROR, "ArgumentError"),
        PyValueError::new_err,
        argument,
        text,
    )
}

/// `ArgumentTypeError("{argument} {message}")`: `argument` is of the wrong type.
pub fn type_error(argument: &str, message: impl std::fmt::Display) -> PyErr {
    named(
        (&ARGUMENT_TYPE_ERROR, "ArgumentTypeError"),
        PyTypeError::new_err,
        argument,
        format!("{argument} {message}"),
    )
}

/// `MemoryError("{argument} {message}")`: what `argument` asks for cannot be allocated.
pub fn memory_error(argument: &str, message: impl std::fmt::Display) -> PyErr {
    PyMemoryError::new_err(short_numbers(&format!("{argument} {message}")))
}

/// `ValueError` with the core's message, for a failure no argument is to blame for.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(short_numbers(&e.to_string()))
}

/// Numbers longer than this (characters) are rewritten by [`short_numbers`].
const LONGEST_NUMBER: usize = 20;

/// `text` with every number that is a float written out in full (Rust's `{}` prints 1e308
/// as 309 digits and 1e-300 as 302 characters) in its shortest exponent form, `1e308`:
/// the one place every message of the binding, the core's included, passes through. A
/// number that is not a float's full printing (a large integer given by the caller) stays.
#[must_use]
pub fn short_numbers(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if !starts_number {
            let next = text[i..].chars().next().map_or(1, char::len_utf8);
            out.push_str(&text[i..i + next]);
            i += next;
            continue;
        }
        let mut end = i;
        while end < bytes.len() && bytes[end].is_ascii_digit() {
            end += 1;
        }
        if end + 1 < bytes.len() && bytes[end] == b'.' && bytes[end + 1].is_ascii_digit() {
            end += 1;
            while end < bytes.len() && bytes[end].is_ascii_digit() {
                end += 1;
            }
        }
        let number = &text[i..end];
        match number.parse::<f64>() {
            Ok(x) if number.len() > LONGEST_NUMBER && x.to_string() == number => {
                out.push_str(&format!("{x:e}"));
            }
            _ => out.push_str(number),
        }
        i = end;
    }
    out
}

/// The field (as in `LegParams` and its keywords) a core error is about, or `None` for an
/// error this binding does not know.
pub fn leg_error_field(e: &LegError) -> Option<&'static str> {
    Some(match *e {
        LegError::NonPositiveLength { name, .. }
        | LegError::NonPositiveMass { name, .. }
        | LegError::ComBeyondLink { name, .. }
        | LegError::NegativeInertia { name, .. }
        | LegError::InertiaTriangle { name, .. }
        | LegError::NegativeCoefficient { name, .. }
        | LegError::InvalidGain { name, .. }
        | LegError::DynamicsOutOfRange { name, .. } => name,
        LegError::NonFiniteGravity { .. } => "gravity",
        LegError::NonPositiveSmoothing { .. } => "friction_smoothing",
        LegError::NonPositiveTorqueLimit { .. } | LegError::InvalidTorqueBox { .. } => {
            "torque_limit"
        }
        // A NaN limit is that side's; limits out of order are both sides', named by the lower.
        LegError::InvalidJointLimits { upper, lower, .. } if upper.is_nan() && !lower.is_nan() => {
            "joint_upper"
        }
        LegError::InvalidJointLimits { .. } => "joint_lower",
        _ => return None,
    })
}

/// An `ArgumentError` for a core error about a field: its `argument` is the field
/// (`inertia2`, `joint_lower`, `kp` …), or `otherwise` if the core names none (a mass
/// matrix ill-conditioned by several fields, which its message lists); its message the
/// core's, led by that name when the core's does not already begin with it.
pub fn leg_error(e: &LegError, otherwise: &str) -> PyErr {
    let argument = leg_error_field(e).unwrap_or(otherwise);
    argument_error_text(argument, field_message(e, argument))
}

/// An `ArgumentError` for a core error about the argument `argument`, a whole `LegParams`:
/// `argument` is that argument and the message names the field after it (`params: a2
/// makes the …`).
pub fn params_error(e: &LegError, argument: &str) -> PyErr {
    let field = leg_error_field(e).unwrap_or(argument);
    let message = field_message(e, field);
    if field == argument {
        argument_error_text(argument, message)
    } else {
        argument_error_text(argument, format!("{argument}: {message}"))
    }
}

/// The core's message for `e`, led by `field` when it does not already begin with it.
fn field_message(e: &LegError, field: &str) -> String {
    let text = e.to_string();
    if text.starts_with(field) {
        text
    } else if let LegError::InvalidJointLimits {
        joint,
        lower,
        upper,
    } = *e
    {
        if lower.is_nan() || upper.is_nan() {
            format!("{field}[{joint}]: {text}")
        } else {
            format!("joint_lower[{joint}] and joint_upper[{joint}]: {text}")
        }
    } else {
        format!("{field}: {text}")
    }
}

/// `text` as a `T` (a model, a controller kind …), or an `ArgumentError` naming the
/// argument, the valid names and what was given.
pub fn parse<T: std::str::FromStr>(argument: &str, text: &str) -> PyResult<T>
where
    T::Err: std::fmt::Display,
{
    text.parse()
        .map_err(|e| argument_error(argument, format!("is not valid ({e}), got {text:?}")))
}

#[cfg(test)]
mod tests {
    use super::short_numbers;

    #[test]
    fn floats_printed_in_full_are_shortened_and_nothing_else_is() {
        let huge = format!("torque_limit[0] must be at most 1e8, got {}", 1e308_f64);
        assert!(huge.ends_with(&format!("1{}", "0".repeat(308))));
        assert_eq!(
            short_numbers(&huge),
            "torque_limit[0] must be at most 1e8, got 1e308"
        );
        let tiny = format!("got -{} s", 1e-300_f64);
        assert_eq!(short_numbers(&tiny), "got -1e-300 s");
        assert_eq!(short_numbers(&format!("{}", 1.2345e300_f64)), "1.2345e300");
        // u64::MAX, a float's short printing and an integer that no float prints as stay.
        for kept in [
            "seed must be from 0 to 18446744073709551615",
            "got 0.30000000000000004 at q2",
            "got 123456789012345678901234567 (int)",
            "a2 of 3.5 m, 1e308 ε",
        ] {
            assert_eq!(short_numbers(kept), kept);
        }
    }
}
