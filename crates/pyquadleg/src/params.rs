//! `LegParams` from Python: keywords, attributes, `repr`, equality and pickling all go
//! through the core's serde schema, so the field list exists once, in leg-dynamics.

use leg_dynamics::LegError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping, PyTuple};
use pythonize::{Depythonizer, PythonizeError, pythonize};
use serde_path_to_error::Segment;

use crate::args::{described, not_real};
use crate::errors::{argument_error, argument_error_text, leg_error, value_error};

/// `fields` with its numpy values (arrays and scalars) as the Python lists and numbers of
/// their `tolist()`, which the field reader takes; anything else as it is.
fn plain_values<'py>(fields: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let Ok(dict) = fields.cast::<PyDict>() else {
        return Ok(fields.clone());
    };
    let py = fields.py();
    let Ok(numpy) = py.import("numpy") else {
        return Ok(fields.clone());
    };
    let (array, scalar) = (numpy.getattr("ndarray")?, numpy.getattr("generic")?);
    let plain = PyDict::new(py);
    for (key, value) in dict.iter() {
        let value = if value.is_instance(&array)? || value.is_instance(&scalar)? {
            value.call_method0("tolist")?
        } else {
            value
        };
        plain.set_item(key, value)?;
    }
    Ok(plain.into_any())
}

/// An `ArgumentError` naming the field if a value of `fields` (or an entry of one) is a
/// complex number or a numpy scalar that is not real, which reading it as a float would
/// convert with a loss or a meaning it does not have (a complex's imaginary part dropped
/// with only a warning).
fn refuse_non_real(fields: &Bound<'_, PyAny>) -> PyResult<()> {
    let Ok(fields) = fields.cast::<PyMapping>() else {
        return Ok(()); // the reader names what is wrong with it
    };
    for item in fields.items()?.iter() {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let field = key.str()?.to_string();
        let entries: Vec<(String, Bound<'_, PyAny>)> =
            if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
                value
                    .try_iter()?
                    .enumerate()
                    .map(|(i, v)| Ok((format!("{field}[{i}]"), v?)))
                    .collect::<PyResult<_>>()?
            } else {
                vec![(field.clone(), value)]
            };
        if let Some((path, v)) = entries.iter().find(|(_, v)| not_real(v)) {
            return Err(argument_error_text(
                &field,
                format!("{path}: must be a real number, got {}", described(v)),
            ));
        }
    }
    Ok(())
}

/// For an error about two fields together, an `ArgumentError` blaming the one the caller
/// set if only one of them was (`LegParams(a2=0.03)` names a2, not the paper's r2 that no
/// longer fits; `joint_upper=[-4, …]` names joint_upper); `None` to name the core's field.
fn between_fields(e: &LegError, given: &Bound<'_, PyAny>) -> Option<PyErr> {
    let set = |f: &str| given.contains(f).unwrap_or(false);
    let (field, index) = match *e {
        LegError::ComBeyondLink { name, .. } => {
            let link = if name == "r2" { "a2" } else { "a3" };
            (set(link) && !set(name)).then_some((link, None))?
        }
        LegError::InvalidJointLimits {
            joint,
            lower,
            upper,
        } if !lower.is_nan() && !upper.is_nan() => match (set("joint_lower"), set("joint_upper")) {
            (true, false) => ("joint_lower", Some(joint)),
            (false, true) => ("joint_upper", Some(joint)),
            _ => return None,
        },
        _ => return None,
    };
    let path = index.map_or_else(|| field.to_owned(), |i| format!("{field}[{i}]"));
    Some(argument_error_text(field, format!("{path}: {e}")))
}

/// The serde schema `T` read from the mapping passed as the argument `argument` (a dict of
/// floats, lists and numpy values): a field that is unknown, missing, of the wrong type or
/// not real is an `ArgumentError` naming `argument`, its message leading with the field's
/// path (`ground.stiffness: …`).
pub fn read_mapping<T: serde::de::DeserializeOwned>(
    argument: &str,
    value: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let fields = &plain_values(value)?;
    refuse_non_real(fields).map_err(|e| {
        argument_error_text(argument, format!("{argument}.{}", e.value(value.py())))
    })?;
    serde_path_to_error::deserialize(&mut Depythonizer::from_object(fields)).map_err(|e| {
        let path = e.path().to_string();
        let why = PyErr::from(e.into_inner()).value(value.py()).to_string();
        let at = if path == "." {
            argument.to_string()
        } else {
            format!("{argument}.{path}")
        };
        argument_error_text(argument, format!("{at}: {why}"))
    })
}

/// A field that cannot be read (unknown, of the wrong type or length) as an
/// `ArgumentError` naming it: `argument` is the field, the message leads with its path
/// (`inertia1[1]`) and gives Python's reason.
fn field_error(py: Python<'_>, e: serde_path_to_error::Error<PythonizeError>) -> PyErr {
    let path = e.path().to_string();
    let field = match e.path().iter().next() {
        Some(Segment::Map { key }) => Some(key.clone()),
        _ => None,
    };
    let why = PyErr::from(e.into_inner()).value(py).to_string();
    match field {
        Some(field) => argument_error_text(&field, format!("{path}: {why}")),
        None if path == "." => argument_error(
            "fields",
            format!("must be a mapping of field names to values: {why}"),
        ),
        None => argument_error_text("fields", format!("fields: {why}")),
    }
}

/// Physical parameters of one leg (docs/model.md §4), SI units; every keyword is optional
/// and defaults to the paper's leg. Invalid values, and values of the wrong type, raise
/// `pyquadleg.ArgumentError` (a ValueError) whose `argument` is the field and whose message
/// begins with it. Integers and booleans convert to floats; complex numbers do not.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq, from_py_object)]
#[derive(Debug, Clone, PartialEq)]
pub struct LegParams {
    pub inner: leg_dynamics::LegParams<f64>,
}

impl LegParams {
    /// The leg a mapping of field names to values describes (missing fields are the paper's),
    /// validated; `given` holds the fields the caller set (all of `fields`, or a
    /// `replace`'s changes), which an error between two fields is blamed on.
    pub fn from_mapping(fields: &Bound<'_, PyAny>, given: &Bound<'_, PyAny>) -> PyResult<Self> {
        let fields = &plain_values(fields)?;
        refuse_non_real(fields)?;
        let inner: leg_dynamics::LegParams<f64> =
            serde_path_to_error::deserialize(&mut Depythonizer::from_object(fields))
                .map_err(|e| field_error(fields.py(), e))?;
        inner
            .validate()
            .map_err(|e| between_fields(&e, given).unwrap_or_else(|| leg_error(&e, "fields")))?;
        Ok(Self { inner })
    }

    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        Ok(pythonize(py, &self.inner)
            .map_err(value_error)?
            .cast_into()?)
    }
}

#[pymethods]
impl LegParams {
    #[new]
    #[pyo3(signature = (**fields))]
    fn new(py: Python<'_>, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        match fields {
            Some(fields) => Self::from_mapping(fields.as_any(), fields.as_any()),
            None => {
                let none = PyDict::new(py);
                Self::from_mapping(none.as_any(), none.as_any())
            }
        }
    }

    /// The paper's leg (docs/model.md §13).
    #[staticmethod]
    fn paper_default() -> Self {
        Self {
            inner: leg_dynamics::LegParams::paper_default(),
        }
    }

    /// The parameters from a mapping of field names (a `to_dict()`, a JSON object);
    /// missing fields take the paper's values.
    #[staticmethod]
    fn from_dict(fields: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::from_mapping(fields, fields)
    }

    /// Every field by name: floats and 3-tuples of floats (SI units).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.fields(py)
    }

    /// A copy with the given fields changed, validated. Literal, as a dataclass's replace:
    /// no other field follows, so `replace(a3=0.1)` keeps the old shank's `r3` and
    /// `inertia3`; `with_shank_bar` and `with_thigh_bar` change a link with the values that
    /// follow from its dimensions.
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let fields = self.fields(py)?;
        let changes = changes.cloned().unwrap_or_else(|| PyDict::new(py));
        fields.update(changes.as_mapping())?;
        Self::from_mapping(fields.as_any(), changes.as_any())
    }

    /// A copy whose thigh (link 2) is a uniform bar of length `length` (m), mass `mass` (kg)
    /// and square section `thickness` × `thickness` (m): `a2`, `m2`, `r2 = a2 / 2` and
    /// `inertia2 = bar_inertia(m2, a2, thickness)`; every other field kept; validated.
    fn with_thigh_bar(
        &self,
        length: &Bound<'_, PyAny>,
        mass: &Bound<'_, PyAny>,
        thickness: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (l, m, t) = bar_args(length, mass, thickness)?;
        let inner = self.inner.with_thigh_bar(l, m, t);
        validated(
            inner,
            [("a2", "length"), ("m2", "mass"), ("inertia2", "thickness")],
        )
    }

    /// A copy whose shank (link 3) is a uniform bar of length `length` (m), mass `mass` (kg)
    /// and square section `thickness` × `thickness` (m): `a3`, `m3`, `r3 = a3 / 2` and
    /// `inertia3 = bar_inertia(m3, a3, thickness)`; every other field kept; validated.
    fn with_shank_bar(
        &self,
        length: &Bound<'_, PyAny>,
        mass: &Bound<'_, PyAny>,
        thickness: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (l, m, t) = bar_args(length, mass, thickness)?;
        let inner = self.inner.with_shank_bar(l, m, t);
        validated(
            inner,
            [("a3", "length"), ("m3", "mass"), ("inertia3", "thickness")],
        )
    }

    /// One field's value; the class's attributes are built on it.
    fn _field<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.fields(py)?.as_any().get_item(name)
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.fields(py)?))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let fields: Vec<String> = self
            .fields(py)?
            .iter()
            .map(|(k, v)| Ok(format!("{k}={}", v.repr()?)))
            .collect::<PyResult<_>>()?;
        Ok(format!("LegParams({})", fields.join(", ")))
    }
}

/// The arguments of a bar link: `length`, `mass` and `thickness`, floats.
fn bar_args(
    length: &Bound<'_, PyAny>,
    mass: &Bound<'_, PyAny>,
    thickness: &Bound<'_, PyAny>,
) -> PyResult<(f64, f64, f64)> {
    Ok((
        crate::args::float("length", length)?,
        crate::args::float("mass", mass)?,
        crate::args::float("thickness", thickness)?,
    ))
}

/// `inner` validated, an error about a field of `blame` (field, argument) naming the
/// argument it came from, any other naming the field.
fn validated(inner: leg_dynamics::LegParams<f64>, blame: [(&str, &str); 3]) -> PyResult<LegParams> {
    inner.validate().map_err(|e| {
        let field = crate::errors::leg_error_field(&e);
        match blame.iter().find(|(f, _)| field == Some(*f)) {
            Some((_, argument)) => argument_error_text(argument, format!("{argument}: {e}")),
            None => leg_error(&e, "params"),
        }
    })?;
    Ok(LegParams { inner })
}

/// Principal moments (Ixx, Iyy, Izz) (kg m²) of a uniform bar of mass `m` (kg), length `l`
/// (m) along x and square section `t` × `t` (m), about its centre: a link's inertia.
#[pyfunction]
pub fn bar_inertia(
    m: &Bound<'_, PyAny>,
    l: &Bound<'_, PyAny>,
    t: &Bound<'_, PyAny>,
) -> PyResult<(f64, f64, f64)> {
    let (m, l, t) = (
        crate::args::float("m", m)?,
        crate::args::float("l", l)?,
        crate::args::float("t", t)?,
    );
    let i = leg_dynamics::bar_inertia(m, l, t);
    Ok((i.x, i.y, i.z))
}
