//! numpy in and out: one state of shape `(3,)` or a batch of shape `(N, 3)`, float64.

use std::borrow::Cow;

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;

use crate::errors::argument_error;

/// An array argument, converted to float64 if it is not.
pub type ArrayArg<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// One argument's rows, read in place from a C-contiguous array (copied otherwise).
pub struct Rows<'a> {
    flat: Cow<'a, [f64]>,
    /// Whether the argument was `(N, 3)` rather than `(3,)`.
    pub batch: bool,
}

impl<'a> Rows<'a> {
    /// Checks the shape and finiteness of the argument `name`.
    pub fn from_array(name: &str, array: &'a ArrayArg<'_>) -> PyResult<Self> {
        let view = array.as_array();
        let shape = view.shape().to_vec();
        let batch = match shape.as_slice() {
            [3] => false,
            [_, 3] => true,
            _ => {
                let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
                let shape = if dims.len() == 1 {
                    format!("({},)", dims[0])
                } else {
                    format!("({})", dims.join(", "))
                };
                return Err(argument_error(
                    name,
                    format!("must have shape (3,) or (N, 3), got {shape}"),
                ));
            }
        };
        // In place only for standard (C) order: a Fortran-ordered array is contiguous too,
        // but its rows are not consecutive.
        let flat = match view.to_slice() {
            Some(slice) => Cow::Borrowed(slice),
            None => Cow::Owned(view.iter().copied().collect()),
        };
        if !flat.iter().all(|x| x.is_finite()) {
            return Err(argument_error(name, "contains NaN or infinite values"));
        }
        Ok(Self { flat, batch })
    }

    /// The number of rows (1 for a single state).
    pub fn len(&self) -> usize {
        self.flat.len() / 3
    }

    /// Row `i`, or the single state for every `i`.
    pub fn get(&self, i: usize) -> Vector3<f64> {
        let k = if self.batch { 3 * i } else { 0 };
        Vector3::new(self.flat[k], self.flat[k + 1], self.flat[k + 2])
    }
}

/// The common row count of the arguments (1 if none is a batch), and whether any is.
pub fn row_count(args: &[(&str, &Rows<'_>)]) -> PyResult<(usize, bool)> {
    let mut n: Option<(usize, &str)> = None;
    for (name, rows) in args.iter().filter(|(_, r)| r.batch) {
        match n {
            None => n = Some((rows.len(), name)),
            Some((m, first)) if m != rows.len() => {
                return Err(argument_error(
                    name,
                    format!("has {} rows but {first} has {m}", rows.len()),
                ));
            }
            Some(_) => {}
        }
    }
    Ok(n.map_or((1, false), |(m, _)| (m, true)))
}

/// A `(3,)` argument: one finite vector.
pub fn vector(name: &str, array: &ArrayArg<'_>) -> PyResult<Vector3<f64>> {
    let rows = Rows::from_array(name, array)?;
    if rows.batch {
        return Err(argument_error(name, "must have shape (3,)"));
    }
    Ok(rows.get(0))
}

/// `values` (`per_row` of them per row: 3 or 9) as an array of shape `(3,)`/`(3, 3)` for one
/// state or `(N, 3)`/`(N, 3, 3)` for a batch; the buffer becomes the array's, without a copy.
pub fn array_out<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    per_row: usize,
    batch: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let n = values.len() / per_row;
    let shape: Vec<usize> = match (batch, per_row) {
        (true, 3) => vec![n, 3],
        (true, _) => vec![n, 3, 3],
        (false, 3) => vec![3],
        (false, _) => vec![3, 3],
    };
    let array = ArrayD::from_shape_vec(IxDyn(&shape), values)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(PyArrayDyn::from_owned_array(py, array).into_any())
}

/// Vectors as an `(M, 3)` array.
pub fn rows_out<'py>(py: Python<'py>, rows: &[Vector3<f64>]) -> PyResult<Bound<'py, PyAny>> {
    array_out(
        py,
        rows.iter().flat_map(|v| vector_row(*v)).collect(),
        3,
        true,
    )
}

/// A vector as a row.
pub fn vector_row(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A matrix as a row-major row (nalgebra stores columns).
pub fn matrix_row(m: Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}
