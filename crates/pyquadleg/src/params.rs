//! `LegParams` from Python: keywords, attributes, `repr`, equality and pickling all go
//! through the core's serde schema, so the field list exists once, in leg-dynamics.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use pythonize::{Depythonizer, pythonize};

use crate::errors::value_error;

/// Physical parameters of one leg (docs/model.md §4), SI units; every keyword is optional
/// and defaults to the paper's leg. Invalid values raise ValueError naming the parameter.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq, from_py_object)]
#[derive(Debug, Clone, PartialEq)]
pub struct LegParams {
    pub inner: leg_dynamics::LegParams<f64>,
}

impl LegParams {
    /// The leg a mapping of field names to values describes (missing fields are the paper's),
    /// validated.
    pub fn from_mapping(fields: &Bound<'_, PyAny>) -> PyResult<Self> {
        let inner: leg_dynamics::LegParams<f64> =
            serde_path_to_error::deserialize(&mut Depythonizer::from_object(fields))
                .map_err(value_error)?;
        inner.validate().map_err(value_error)?;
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
            Some(fields) => Self::from_mapping(fields.as_any()),
            None => Self::from_mapping(PyDict::new(py).as_any()),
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
        Self::from_mapping(fields)
    }

    /// Every field by name: floats and 3-tuples of floats (SI units).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.fields(py)
    }

    /// A copy with the given fields changed, validated.
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let fields = self.fields(py)?;
        if let Some(changes) = changes {
            fields.update(changes.as_mapping())?;
        }
        Self::from_mapping(fields.as_any())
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
