//! numpy in and out: one state of shape `(3,)` or a batch of shape `(N, 3)`, float64.
//!
//! An array argument may be anything numpy reads as an array of real numbers: floats of any
//! width, integers and booleans are converted to float64 (they are exact or rounded to the
//! nearest float64, as numpy's `astype` does). Complex, datetime/timedelta, string,
//! structured and object arrays are refused with an `ArgumentTypeError`: there is no real
//! number they stand for that the binding could choose without guessing.

use std::ops::Range;

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{ArrayD, ArrayView2, Axis, Ix2, IxDyn};
use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::args::described;
use crate::errors::{argument_error, memory_error, type_error};

/// An array argument, as float64.
pub type Array<'py> = PyReadonlyArrayDyn<'py, f64>;

static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// What a dtype kind that is not a real number holds, for the message refusing it.
fn not_real_kind(kind: u8) -> Option<&'static str> {
    Some(match kind {
        b'b' | b'i' | b'u' | b'f' => return None,
        b'c' => "complex numbers; pass .real if the imaginary part is to be dropped",
        b'M' | b'm' => "dates or time spans",
        b'S' | b'U' => "strings",
        b'V' => "records of a structured dtype",
        b'O' => "Python objects: None, mixed types or integers beyond 64 bits",
        _ => "values that are not real numbers",
    })
}

/// The argument `name` as a float64 array, converting real dtypes; an error naming it for
/// anything numpy cannot read as an array of real numbers (None, a string, ragged lists, a
/// complex or object array …).
pub fn array<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Array<'py>> {
    let py = obj.py();
    let readonly = |a: &Bound<'py, PyArrayDyn<f64>>| {
        a.try_readonly()
            .map_err(|e| argument_error(name, format!("cannot be read: {e}")))
    };
    // float64 arrays, the common case, are used in place.
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return readonly(a);
    }
    if obj.is_none() {
        return Err(type_error(
            name,
            "must be an array of real numbers, of shape (3,) or (N, 3), got None",
        ));
    }
    let untyped = match obj.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => {
            let asarray = ASARRAY.import(py, "numpy", "asarray")?;
            asarray
                .call1((obj,))
                .map_err(|e| conversion_error(py, name, obj, &e))?
                .cast_into::<PyUntypedArray>()?
        }
    };
    let dtype = untyped.dtype();
    if let Some(holds) = not_real_kind(dtype.kind()) {
        return Err(type_error(
            name,
            format!("must hold real numbers (float, int or bool), got dtype {dtype} ({holds})"),
        ));
    }
    let converted = untyped
        .call_method1("astype", (numpy::dtype::<f64>(py),))
        .map_err(|e| conversion_error(py, name, obj, &e))?;
    readonly(converted.cast::<PyArrayDyn<f64>>()?)
}

/// numpy's failure to read `obj` as an array, as the same kind of error naming `name`.
fn conversion_error(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>, e: &PyErr) -> PyErr {
    let why = e.value(py).to_string();
    if e.is_instance_of::<PyMemoryError>(py) {
        memory_error(name, format!("cannot be converted to float64: {why}"))
    } else if e.is_instance_of::<PyTypeError>(py) {
        type_error(
            name,
            format!(
                "must be an array of real numbers, got {}: {why}",
                described(obj)
            ),
        )
    } else if e.is_instance_of::<PyValueError>(py) {
        argument_error(name, format!("is not an array of numbers: {why}"))
    } else {
        e.clone_ref(py)
    }
}

/// One argument's rows, read in place (any strides, no copy).
pub struct Rows<'a> {
    view: ArrayView2<'a, f64>,
    /// Whether the argument was `(N, 3)` rather than `(3,)`.
    pub batch: bool,
}

impl<'a> Rows<'a> {
    /// Checks the shape of the argument `name`; its values are not read.
    pub fn shaped(name: &str, array: &'a Array<'_>) -> PyResult<Self> {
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
        let view = if batch {
            view
        } else {
            view.insert_axis(Axis(0))
        };
        let view = view
            .into_dimensionality::<Ix2>()
            .map_err(|e| argument_error(name, e))?;
        Ok(Self { view, batch })
    }

    /// Checks the shape and finiteness of the argument `name`.
    pub fn from_array(name: &str, array: &'a Array<'_>) -> PyResult<Self> {
        let rows = Self::shaped(name, array)?;
        rows.check_finite(name, 0..rows.len())?;
        Ok(rows)
    }

    /// An error naming `name` (and the row, for a batch) if a value in `range` of rows (all
    /// of a single state) is NaN or infinite.
    pub fn check_finite(&self, name: &str, range: Range<usize>) -> PyResult<()> {
        match self.first_non_finite(range) {
            None => Ok(()),
            Some(i) if self.batch => Err(argument_error(
                name,
                format!("contains NaN or infinite values (row {i})"),
            )),
            Some(_) => Err(argument_error(name, "contains NaN or infinite values")),
        }
    }

    /// The first row in `range` (the only row, for a single state) with a NaN or infinite
    /// value.
    pub fn first_non_finite(&self, range: Range<usize>) -> Option<usize> {
        let range = if self.broadcast() { 0..1 } else { range };
        // The common case, every value finite, in one pass without a branch per value, over
        // the rows' memory if it is contiguous: `0 x` is 0 for a finite x and NaN for NaN
        // and ±∞, so sums of them in four independent lanes (SIMD) stay 0 exactly when every
        // value is finite.
        let all_finite = |values: &[f64]| {
            let mut sums = [0.0_f64; 4];
            let mut quads = values.chunks_exact(4);
            for quad in &mut quads {
                for (sum, x) in sums.iter_mut().zip(quad) {
                    *sum += x * 0.0;
                }
            }
            let rest: f64 = quads.remainder().iter().map(|x| x * 0.0).sum();
            sums.iter().sum::<f64>() + rest == 0.0
        };
        if let Some(values) = self.view.as_slice()
            && all_finite(&values[range.start * 3..range.end * 3])
        {
            return None;
        }
        range
            .into_iter()
            .find(|&i| self.view.row(i).iter().any(|x| !x.is_finite()))
    }

    /// The number of rows (1 for a single state).
    pub fn len(&self) -> usize {
        self.view.nrows()
    }

    /// Whether the one row stands for every row of a batch: a `(3,)` state, or a `(1, 3)`
    /// batch beside longer ones (numpy's broadcasting).
    fn broadcast(&self) -> bool {
        self.view.nrows() == 1
    }

    /// Row `i`, or the one row for every `i` ([`Rows::broadcast`]).
    pub fn get(&self, i: usize) -> Vector3<f64> {
        let i = if self.broadcast() { 0 } else { i };
        Vector3::new(self.view[(i, 0)], self.view[(i, 1)], self.view[(i, 2)])
    }
}

/// The common row count of the arguments (1 if none is a batch), and whether any is a
/// batch. As numpy broadcasts, a `(3,)` state and a `(1, 3)` batch stand for every row of
/// the others; batches of more rows must agree.
pub fn row_count(args: &[(&str, &Rows<'_>)]) -> PyResult<(usize, bool)> {
    let batch = args.iter().any(|(_, r)| r.batch);
    let mut n: Option<(usize, &str)> = None;
    for (name, rows) in args.iter().filter(|(_, r)| r.batch && r.len() != 1) {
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
    Ok((n.map_or(1, |(m, _)| m), batch))
}

/// The named arguments read as arrays (their dtype checked, their values not read).
pub fn arrays<'n, 'py>(
    args: &[(&'n str, &Bound<'py, PyAny>)],
) -> PyResult<Vec<(&'n str, Array<'py>)>> {
    args.iter()
        .map(|(name, a)| Ok((*name, array(name, a)?)))
        .collect()
}

/// Arguments of shape `(3,)` or `(N, 3)` taken together, as the batch methods take them.
pub struct Batch<'n, 'a> {
    /// Each argument's rows, in the order given.
    pub rows: Vec<(&'n str, Rows<'a>)>,
    /// The common row count ([`row_count`]).
    pub n: usize,
    /// Whether any argument is a batch.
    pub batch: bool,
    /// The argument a whole batch's errors name: the first batch, else the first argument.
    pub batch_argument: &'n str,
}

/// Checks the shapes of `arrays` (see [`Rows::shaped`]; values unread) and their row
/// counts against each other.
pub fn batch<'n, 'a>(arrays: &'a [(&'n str, Array<'_>)]) -> PyResult<Batch<'n, 'a>> {
    let rows: Vec<(&'n str, Rows<'a>)> = arrays
        .iter()
        .map(|(name, a)| Ok((*name, Rows::shaped(name, a)?)))
        .collect::<PyResult<_>>()?;
    let refs: Vec<(&str, &Rows<'_>)> = rows.iter().map(|(n, r)| (*n, r)).collect();
    let (n, batch) = row_count(&refs)?;
    let batch_argument = rows
        .iter()
        .find(|(_, r)| r.batch)
        .or(rows.first())
        .map_or("", |(name, _)| name);
    Ok(Batch {
        rows,
        n,
        batch,
        batch_argument,
    })
}

/// A `(3,)` argument: one finite vector.
pub fn vector(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    read_vector(name, obj, true)
}

/// A `(3,)` argument whose values may be NaN or infinite (a law's torque, which the guard
/// answers).
pub fn any_vector(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    read_vector(name, obj, false)
}

fn read_vector(name: &str, obj: &Bound<'_, PyAny>, finite: bool) -> PyResult<Vector3<f64>> {
    let array = array(name, obj)?;
    let rows = if finite {
        Rows::from_array(name, &array)?
    } else {
        Rows::shaped(name, &array)?
    };
    if rows.batch {
        return Err(argument_error(name, "must have shape (3,)"));
    }
    Ok(rows.get(0))
}

/// An empty buffer with room for `rows × per_row` values of a result, reserved fallibly: a
/// `MemoryError` naming `argument` (what asked for that many rows) if it cannot be had,
/// instead of an abort. Nothing is written yet, so the memory is touched only as the
/// result is.
///
/// A reservation succeeds beyond the machine's memory where the OS overcommits (Linux), and
/// the process is then killed as the pages are written: so a result larger than the memory
/// the OS reports available (Linux's `MemAvailable`) is refused before any work. Where that
/// is not known, the fallible reservation is the only check.
pub fn reserve(argument: &str, rows: usize, per_row: usize) -> PyResult<Vec<f64>> {
    let fail = |why: String| {
        memory_error(
            argument,
            format!(
                "asks for {rows} rows, whose result of {rows} × {per_row} float64 values {why}"
            ),
        )
    };
    let cannot = || fail("cannot be allocated".to_owned());
    let len = rows.checked_mul(per_row).ok_or_else(cannot)?;
    let bytes = len.saturating_mul(size_of::<f64>()) as u64;
    if bytes > CHECKED_BYTES
        && let Some(available) = available_memory()
        && bytes > available
    {
        return Err(fail(format!(
            "({:.1} GB) is more than the {:.1} GB of memory available",
            bytes as f64 / 1e9,
            available as f64 / 1e9
        )));
    }
    let mut out = Vec::new();
    out.try_reserve_exact(len).map_err(|_| cannot())?;
    Ok(out)
}

/// Results up to this size (bytes) are reserved without asking the OS what is available:
/// reading it costs more than a small call.
const CHECKED_BYTES: u64 = 1 << 28;

/// The memory available to a new allocation without swapping (bytes), as the OS reports
/// it: Linux's `MemAvailable`; `None` elsewhere or if unreadable.
fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line
        .trim_start_matches("MemAvailable:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024)
}

/// `values` (`per_row` of them per row: 3 or 9) as an array of shape `(3,)`/`(3, 3)` for one
/// state or `(N, 3)`/`(N, 3, 3)` for a batch; the buffer becomes the array's, without a copy.
pub fn array_out<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    per_row: usize,
    batch: bool,
) -> PyResult<Bound<'py, PyAny>> {
    if !batch {
        // One state: a small array numpy owns, copied from `values`; cheaper than handing
        // numpy the Rust buffer (which needs an owner object beside the array).
        if per_row == 3 {
            return Ok(numpy::PyArray1::from_slice(py, &values).into_any());
        }
        let view = ArrayView2::from_shape((3, 3), &values)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        return Ok(numpy::PyArray2::from_array(py, &view).into_any());
    }
    let n = values.len() / per_row;
    let shape: Vec<usize> = if per_row == 3 {
        vec![n, 3]
    } else {
        vec![n, 3, 3]
    };
    let array = ArrayD::from_shape_vec(IxDyn(&shape), values)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(PyArrayDyn::from_owned_array(py, array).into_any())
}

/// Vectors as an `(M, 3)` array, copied into a buffer reserved fallibly (a `MemoryError`
/// naming `argument`, what made the run that long); `rows` is freed once copied.
pub fn rows_out<'py>(
    py: Python<'py>,
    argument: &str,
    rows: Vec<Vector3<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut flat = reserve(argument, rows.len(), 3)?;
    flat.extend(rows.iter().flat_map(|v| vector_row(*v)));
    drop(rows);
    array_out(py, flat, 3, true)
}

/// A vector as a row.
pub fn vector_row(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A matrix as a row-major row (nalgebra stores columns).
pub fn matrix_row(m: Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}
