//! `Leg`: the model of docs/model.md §5–§11 on numpy arrays, one state `(3,)` or a batch
//! `(N, 3)`, batches computed with the GIL released.

use leg_dynamics::Model;
use leg_dynamics::nalgebra::Vector3;
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PySlice;

use crate::args::instance;
use crate::arrays::{self, Batch, Rows, array, array_out, arrays, matrix_row, reserve, vector_row};
use crate::errors::{params_error, parse};
use crate::params::LegParams;

/// A leg: the closed-form model of `LegParams` (docs/model.md §5–§11).
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq)]
#[derive(Debug, PartialEq)]
pub struct Leg {
    pub inner: leg_dynamics::Leg<f64>,
}

/// Rows per chunk of a batch: the work between two polls for signals (Ctrl-C), a few
/// milliseconds of the dearest function, so that an interrupt stops a batch in well under
/// 0.2 s.
const CHUNK_ROWS: usize = 1 << 14;

/// Below this many rows, threads cost more than they save.
const PARALLEL_ROWS: usize = 4096;

impl Leg {
    /// Checks the named arguments' types and shapes, reserves the result (a `MemoryError`
    /// if it cannot be had, before any work), then, chunk by chunk, checks the rows are
    /// finite and evaluates `f` on each with the GIL released, writing its `W` outputs per
    /// row into the result, and polls for signals between chunks (a `KeyboardInterrupt`
    /// from Ctrl-C stops the batch there). Returns the result and whether it is a batch.
    fn rows<const W: usize>(
        &self,
        py: Python<'_>,
        args: &[(&str, &Bound<'_, PyAny>)],
        f: impl Fn(&leg_dynamics::Leg<f64>, &[Vector3<f64>]) -> [f64; W] + Send + Sync,
    ) -> PyResult<(Vec<f64>, bool)> {
        let inputs = arrays(args)?;
        let Batch {
            rows: parsed,
            n,
            batch,
            batch_argument,
        } = arrays::batch(&inputs)?;
        for (name, r) in parsed.iter().filter(|(_, r)| !r.batch) {
            r.check_finite(name, 0..1)?;
        }
        let mut out = reserve(batch_argument, n, W)?;
        let leg = &self.inner;
        let eval = |i: usize, out: &mut [f64]| {
            let mut row = [Vector3::zeros(); 4];
            for (slot, (_, r)) in row.iter_mut().zip(&parsed) {
                *slot = r.get(i);
            }
            out.copy_from_slice(&f(leg, &row[..parsed.len()]));
        };
        for start in (0..n).step_by(CHUNK_ROWS) {
            let rows = start..n.min(start + CHUNK_ROWS);
            out.resize(rows.end * W, 0.0);
            let chunk = &mut out[start * W..];
            py.detach(|| {
                // The first argument with a NaN or infinite value in these rows.
                let bad = parsed
                    .iter()
                    .find(|(_, r)| r.first_non_finite(rows.clone()).is_some());
                if bad.is_some() {
                    return bad;
                }
                if n >= PARALLEL_ROWS {
                    use rayon::prelude::*;
                    chunk
                        .par_chunks_mut(W)
                        .enumerate()
                        .for_each(|(i, o)| eval(start + i, o));
                } else {
                    chunk
                        .chunks_mut(W)
                        .enumerate()
                        .for_each(|(i, o)| eval(start + i, o));
                }
                None
            })
            .map_or(Ok(()), |(name, r)| r.check_finite(name, rows.clone()))?;
            py.check_signals()?;
        }
        Ok((out, batch))
    }
}

/// The signature shared by forward and inverse dynamics: `(q, q̇, τ or q̈, F_e, model)`.
type DynamicsFn = fn(
    &leg_dynamics::Leg<f64>,
    &Vector3<f64>,
    &Vector3<f64>,
    &Vector3<f64>,
    Option<&Vector3<f64>>,
    Model,
) -> Vector3<f64>;

impl Leg {
    /// Forward or inverse dynamics over rows of `(q, qd, third[, f_ext])`.
    #[allow(clippy::too_many_arguments)]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        third: (&str, &Bound<'py, PyAny>),
        f_ext: Option<&Bound<'py, PyAny>>,
        model: &str,
        call: DynamicsFn,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model: Model = parse("model", model)?;
        let mut args = vec![("q", q), ("qd", qd), third];
        args.extend(f_ext.map(|f| ("f_ext", f)));
        let (v, batch) = self.rows(py, &args, |leg, r| {
            vector_row(call(leg, &r[0], &r[1], &r[2], r.get(3), model))
        })?;
        array_out(py, v, 3, batch)
    }
}

#[pymethods]
impl Leg {
    #[new]
    fn new(params: &Bound<'_, PyAny>) -> PyResult<Self> {
        let params = instance::<LegParams>("params", "LegParams", params)?.get();
        Ok(Self {
            inner: leg_dynamics::Leg::new(params.inner).map_err(|e| params_error(&e, "params"))?,
        })
    }

    fn __getnewargs__(&self) -> (LegParams,) {
        (self.params(),)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("Leg({})", self.params().into_pyobject(py)?.repr()?))
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> LegParams {
        LegParams {
            inner: *self.inner.params(),
        }
    }

    /// Foot position in H (m): (3,) or (N, 3).
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            vector_row(leg.forward_kinematics(&r[0]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Foot Jacobian ∂foot/∂q (m/rad): (3, 3) or (N, 3, 3).
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", q)], |leg, r| matrix_row(leg.jacobian(&r[0])))?;
        array_out(py, m, 9, batch)
    }

    /// Mass matrix D (kg m²): (3, 3) or (N, 3, 3).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", q)], |leg, r| matrix_row(leg.mass_matrix(&r[0])))?;
        array_out(py, m, 9, batch)
    }

    /// Coriolis matrix C in Christoffel form (N m s/rad): (3, 3) or (N, 3, 3).
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", q), ("qd", qd)], |leg, r| {
            matrix_row(leg.coriolis_matrix(&r[0], &r[1]))
        })?;
        array_out(py, m, 9, batch)
    }

    /// Gravity torque G (N m): (3,) or (N, 3).
    fn gravity_torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            vector_row(leg.gravity_torque(&r[0]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Joint torques u = G − Jᵀ F_e (N m) that hold the leg still, hip held, under the foot
    /// force `f_ext` (N, in H; a supporting ground has F_e,z < 0): (3,) or (N, 3).
    fn static_torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        f_ext: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q), ("f_ext", f_ext)], |leg, r| {
            vector_row(leg.static_torque(&r[0], &r[1]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Joint accelerations q̈ (rad/s²) under torques `tau` (N m) and foot force `f_ext` (N,
    /// in H): (3,) or (N, 3). `model` is "full" or "simplified".
    #[pyo3(signature = (q, qd, tau, f_ext=None, model="full"))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let third = ("tau", tau);
        self.dynamics(
            py,
            q,
            qd,
            third,
            f_ext,
            model,
            leg_dynamics::Leg::forward_dynamics,
        )
    }

    /// Actuator torques u (N m) for accelerations `qdd` (rad/s²) with foot force `f_ext`:
    /// (3,) or (N, 3). `model` is "full" or "simplified".
    #[pyo3(signature = (q, qd, qdd, f_ext=None, model="full"))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let third = ("qdd", qdd);
        self.dynamics(
            py,
            q,
            qd,
            third,
            f_ext,
            model,
            leg_dynamics::Leg::inverse_dynamics,
        )
    }

    /// Joint angles (rad) that put the foot at `p` (m, in H), within the joint limits:
    /// (3,) or (N, 3). `knee`: "preset" or "positive" (q3 ≥ 0), "negative" (q3 ≤ 0). A point
    /// out of reach or beyond a joint limit raises an ArgumentError naming `p` (and the row)
    /// and the joint.
    #[pyo3(signature = (p, knee="preset"))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        p: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::quadruped::knee)] knee: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let knee = crate::quadruped::knee_bend(knee)?;
        let (v, batch) = self.rows(py, &[("p", p)], |leg, r| {
            leg.inverse_kinematics(&r[0], knee)
                .map_or([f64::NAN; 3], vector_row)
        })?;
        // The rows are finite, so a NaN marks a row without a solution: solve it again for
        // the core's error.
        if let Some(i) = v.chunks(3).position(|row| row.iter().any(|x| x.is_nan())) {
            let a = array("p", p)?;
            let foot = Rows::shaped("p", &a)?.get(i);
            if let Err(e) = self.inner.inverse_kinematics(&foot, knee) {
                let at = if batch {
                    format!(" row {i}")
                } else {
                    String::new()
                };
                return Err(crate::errors::argument_error_text(
                    "p",
                    format!("p{at} has no joint angles: {e}"),
                ));
            }
        }
        array_out(py, v, 3, batch)
    }

    /// (kinetic, potential) energy (J): two floats, or two (N,) arrays (the columns of one
    /// (N, 2) array).
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (e, batch) = self.rows(py, &[("q", q), ("qd", qd)], |leg, r| {
            let (kinetic, potential) = leg.energy(&r[0], &r[1]);
            [kinetic, potential]
        })?;
        if batch {
            // Both columns of one (N, 2) result, so that nothing is allocated after the work.
            let n = e.len() / 2;
            let both = Array2::from_shape_vec((n, 2), e)
                .map_err(|e| PyValueError::new_err(e.to_string()))?
                .into_pyarray(py);
            let all = PySlice::full(py);
            let kinetic = both.get_item((&all, 0))?;
            let potential = both.get_item((&all, 1))?;
            Ok((kinetic, potential).into_pyobject(py)?.into_any())
        } else {
            let (k, v) = (
                e.first().copied().unwrap_or(0.0),
                e.get(1).copied().unwrap_or(0.0),
            );
            Ok((k, v).into_pyobject(py)?.into_any())
        }
    }
}
