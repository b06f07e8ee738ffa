//! `FrictionCone`: the core's foot contact (docs/model.md §5a), the Coulomb cone with bounds
//! on the normal force, on numpy arrays of forces.

use leg_dynamics::LegError;
use leg_dynamics::nalgebra::Vector3;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::float;
use crate::arrays::{Rows, array, array_out, reserve, vector, vector_row};
use crate::errors::argument_error_text;

/// A foot's contact with the ground: friction coefficient `mu` and the normal-force bounds
/// `normal_min <= f_n <= normal_max` (N), with 0 <= normal_min < normal_max < inf. The
/// contact's unit `normal` points into the ground ((0, 0, 1) on level ground under a level
/// body); `force` is the ground's force on the foot (N), whose normal force is
/// f_n = -normal · force.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq)]
#[derive(Debug, PartialEq)]
pub struct FrictionCone {
    inner: leg_dynamics::FrictionCone<f64>,
}

/// The contact normal: `(3,)`, finite, (0, 0, 1) if not given.
fn normal(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vector3<f64>> {
    obj.map_or(Ok(Vector3::z()), |n| vector("normal", n))
}

impl FrictionCone {
    /// `f` over one force `(3,)` (`W` values: a scalar for 1) or a batch `(N, 3)`.
    fn per_force<'py, const W: usize>(
        &self,
        force: &Bound<'py, PyAny>,
        f: impl Fn(&leg_dynamics::FrictionCone<f64>, &Vector3<f64>) -> [f64; W],
    ) -> PyResult<(Vec<f64>, bool)> {
        let a = array("force", force)?;
        let rows = Rows::from_array("force", &a)?;
        let mut out = reserve("force", rows.len(), W)?;
        for i in 0..rows.len() {
            out.extend(f(&self.inner, &rows.get(i)));
        }
        Ok((out, rows.batch))
    }
}

/// One value per force: a float, or an `(N,)` array for a batch.
fn scalars<'py>(py: Python<'py>, (v, batch): (Vec<f64>, bool)) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    if batch {
        Ok(v.into_pyarray(py).into_any())
    } else {
        v.first().copied().unwrap_or(f64::NAN).into_bound_py_any(py)
    }
}

#[pymethods]
impl FrictionCone {
    #[new]
    fn new(
        mu: &Bound<'_, PyAny>,
        normal_min: &Bound<'_, PyAny>,
        normal_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (mu, lo, hi) = (
            float("mu", mu)?,
            float("normal_min", normal_min)?,
            float("normal_max", normal_max)?,
        );
        let inner = leg_dynamics::FrictionCone::new(mu, lo, hi).map_err(|e| {
            let name = match e {
                LegError::InvalidNormalForceBounds { name, .. } => name,
                _ => "mu",
            };
            argument_error_text(name, format!("{name}: {e}"))
        })?;
        Ok(Self { inner })
    }

    fn __getnewargs__(&self) -> (f64, f64, f64) {
        (
            self.inner.mu(),
            self.inner.normal_min(),
            self.inner.normal_max(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "FrictionCone(mu={:?}, normal_min={:?}, normal_max={:?})",
            self.inner.mu(),
            self.inner.normal_min(),
            self.inner.normal_max()
        )
    }

    /// The friction coefficient μ.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// The least normal force f_min (N).
    #[getter]
    fn normal_min(&self) -> f64 {
        self.inner.normal_min()
    }

    /// The largest normal force f_max (N).
    #[getter]
    fn normal_max(&self) -> f64 {
        self.inner.normal_max()
    }

    /// The normal force f_n = -normal · force (N) of the foot force `force` (N, (3,) or
    /// (N, 3)): positive when the ground pushes the foot away. A float, or an (N,) array.
    #[pyo3(signature = (force, normal=None), text_signature = "(self, force, normal=(0.0, 0.0, 1.0))")]
    fn normal_force<'py>(
        &self,
        py: Python<'py>,
        force: &Bound<'py, PyAny>,
        normal: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self::normal(normal)?;
        scalars(py, self.per_force(force, |c, f| [c.normal_force(f, &n)])?)
    }

    /// The tangential force f_t = force - (normal · force) normal (N): (3,) or (N, 3).
    #[pyo3(signature = (force, normal=None), text_signature = "(self, force, normal=(0.0, 0.0, 1.0))")]
    fn tangential_force<'py>(
        &self,
        py: Python<'py>,
        force: &Bound<'py, PyAny>,
        normal: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self::normal(normal)?;
        let (v, batch) = self.per_force(force, |c, f| vector_row(c.tangential_force(f, &n)))?;
        array_out(py, v, 3, batch)
    }

    /// How far the foot force is inside each constraint (N; positive inside): a dict of
    /// `friction` (μ f_n - |f_t|), `normal_min` (f_n - f_min), `normal_max` (f_max - f_n)
    /// and `least` (the least of them), floats or (N,) arrays.
    #[pyo3(signature = (force, normal=None), text_signature = "(self, force, normal=(0.0, 0.0, 1.0))")]
    fn margin<'py>(
        &self,
        py: Python<'py>,
        force: &Bound<'py, PyAny>,
        normal: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self::normal(normal)?;
        let (v, batch) = self.per_force(force, |c, f| {
            let m = c.margin(f, &n);
            [m.friction, m.normal_min, m.normal_max, m.least()]
        })?;
        let out = PyDict::new(py);
        for (k, name) in ["friction", "normal_min", "normal_max", "least"]
            .iter()
            .enumerate()
        {
            let column: Vec<f64> = v.iter().skip(k).step_by(4).copied().collect();
            out.set_item(*name, scalars(py, (column, batch))?)?;
        }
        Ok(out)
    }

    /// Whether the contact holds the foot force: the exact cone |f_t| <= μ f_n and
    /// f_min <= f_n <= f_max (boundaries included). A bool, or an (N,) bool array.
    #[pyo3(signature = (force, normal=None), text_signature = "(self, force, normal=(0.0, 0.0, 1.0))")]
    fn contains<'py>(
        &self,
        py: Python<'py>,
        force: &Bound<'py, PyAny>,
        normal: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        use pyo3::IntoPyObjectExt;
        let n = self::normal(normal)?;
        let (v, batch) = self.per_force(force, |c, f| [f64::from(u8::from(c.contains(f, &n)))])?;
        if batch {
            let held: Vec<bool> = v.iter().map(|x| *x != 0.0).collect();
            Ok(held.into_pyarray(py).into_any())
        } else {
            v.first().is_some_and(|x| *x != 0.0).into_bound_py_any(py)
        }
    }

    /// The normals a_k (rows, (faces, 3)) of the friction pyramid of `faces` faces (at least
    /// 3) inscribed in this cone at `normal`: its half-spaces a_k · F <= 0, face k toward
    /// the tangent direction at θ_k = 2π k / faces; with the bounds f_min <= f_n <= f_max
    /// they make the pyramid, the cone's linearised variant.
    #[pyo3(signature = (normal=None, faces=4), text_signature = "(self, normal=(0.0, 0.0, 1.0), faces=4)")]
    fn pyramid_faces<'py>(
        &self,
        py: Python<'py>,
        normal: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::forces::faces)] faces: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self::normal(normal)?;
        if faces < 3 {
            return Err(crate::errors::argument_error(
                "faces",
                format_args!("must be at least 3 (a pyramid), got {faces}"),
            ));
        }
        let mut rows = reserve("faces", faces, 3)?;
        rows.extend((0..faces).flat_map(|k| vector_row(self.inner.pyramid_face(&n, k, faces))));
        array_out(py, rows, 3, true)
    }
}
