//! Joint references as objects (`ql.Reference`): leg-sim's step, minimum-jerk move and
//! waypoints, built by its checked constructors and evaluated by it.

use leg_dynamics::nalgebra::Vector3;
use leg_sim::{Reference as Core, ReferenceError};
use pyo3::prelude::*;

use crate::args::float;
use crate::arrays::{Rows, array, array_out, vector, vector_row};
use crate::errors::argument_error;

/// The Python argument a reference error is about, and the error.
fn reference_error(e: &ReferenceError) -> PyErr {
    let argument = match e {
        ReferenceError::NotFiniteAngle { what: "from", .. } => "q_from",
        ReferenceError::NotFiniteAngle { what: "to", .. } => "q_to",
        ReferenceError::NotFiniteAngle { .. } | ReferenceError::WaypointCounts { .. } => "q",
        ReferenceError::NotFiniteTime { what: "start", .. } => "start",
        ReferenceError::Duration { .. } => "duration",
        _ => "t",
    };
    argument_error(argument, format!("is not valid: {e}"))
}

/// A desired joint trajectory `q_d(t)` with its rates `q̇_d(t)`, `q̈_d(t)` (rad, rad/s,
/// rad/s²), for `simulate(leg, q0, reference, ...)` in place of an array of angles; build it
/// with `Reference.step`, `Reference.minimum_jerk` or `Reference.waypoints` (docs/model.md
/// §13). Immutable; safe to share between threads.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    pub inner: Core,
}

#[pymethods]
impl Reference {
    /// Hold `q` (rad, (3,)) from t = 0: the paper's steps.
    #[staticmethod]
    fn step(q: &Bound<'_, PyAny>) -> PyResult<Self> {
        let inner = Core::step(vector("q", q)?).map_err(|e| reference_error(&e))?;
        Ok(Self { inner })
    }

    /// The minimum-jerk (quintic) move from `q_from` to `q_to` (rad, (3,) each) starting at
    /// `start` (s) and lasting `duration` (s), at rest at both ends; `q_from` is held
    /// before it and `q_to` after.
    #[staticmethod]
    #[pyo3(signature = (q_from, q_to, duration, start=0.0))]
    fn minimum_jerk(
        q_from: &Bound<'_, PyAny>,
        q_to: &Bound<'_, PyAny>,
        duration: &Bound<'_, PyAny>,
        start: f64,
    ) -> PyResult<Self> {
        let inner = Core::minimum_jerk_move(
            vector("q_from", q_from)?,
            vector("q_to", q_to)?,
            start,
            float("duration", duration)?,
        )
        .map_err(|e| reference_error(&e))?;
        Ok(Self { inner })
    }

    /// Minimum-jerk moves through the waypoints: times `t` (s, (M,), strictly increasing)
    /// and angles `q` (rad, (M, 3)), at rest at each; the first held before, the last after.
    #[staticmethod]
    fn waypoints(t: &Bound<'_, PyAny>, q: &Bound<'_, PyAny>) -> PyResult<Self> {
        let times = array("t", t)?;
        let times = times.as_array();
        if times.ndim() != 1 {
            return Err(argument_error(
                "t",
                format!("must have shape (M,), got {:?}", times.shape()),
            ));
        }
        let q_array = array("q", q)?;
        let rows = Rows::from_array("q", &q_array)?;
        if !rows.batch {
            return Err(argument_error("q", "must have shape (M, 3), got (3,)"));
        }
        let angles: Vec<Vector3<f64>> = (0..rows.len()).map(|k| rows.get(k)).collect();
        let inner = Core::waypoints(times.iter().copied().collect(), angles)
            .map_err(|e| reference_error(&e))?;
        Ok(Self { inner })
    }

    /// `(q_d, q̇_d, q̈_d)` at time `t` (s): (3,) arrays each for a number, (N, 3) for a
    /// (N,) array of times.
    fn at<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let times = array("t", t)?;
        let times = times.as_array();
        let batch = match times.ndim() {
            0 => false,
            1 => true,
            _ => {
                return Err(argument_error(
                    "t",
                    format!("must be a number or of shape (N,), got {:?}", times.shape()),
                ));
            }
        };
        // A reference is a function of finite time: NaN in would be NaN out, unnoticed.
        if let Some((i, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            let at = if batch {
                format!("[{i}]")
            } else {
                String::new()
            };
            return Err(argument_error(
                "t",
                format!("must be finite (s), got {t} at t{at}"),
            ));
        }
        let n = times.len();
        let (mut q, mut qd, mut qdd) = (
            crate::arrays::reserve("t", n, 3)?,
            crate::arrays::reserve("t", n, 3)?,
            crate::arrays::reserve("t", n, 3)?,
        );
        for &time in &times {
            let r = self.inner.at(time);
            q.extend(vector_row(r.q));
            qd.extend(vector_row(r.qd));
            qdd.extend(vector_row(r.qdd));
        }
        Ok((
            array_out(py, q, 3, batch)?,
            array_out(py, qd, 3, batch)?,
            array_out(py, qdd, 3, batch)?,
        ))
    }

    /// Pickling and copying: the constructor that rebuilds this reference, and its
    /// arguments.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let class = py.get_type::<Self>();
        let v = |q: &Vector3<f64>| vector_row(*q).to_vec();
        Ok(match &self.inner {
            Core::Step { q } => (
                class.getattr("step")?,
                (v(q),).into_pyobject(py)?.into_any(),
            ),
            Core::MinimumJerk {
                from,
                to,
                start,
                duration,
            } => (
                class.getattr("minimum_jerk")?,
                (v(from), v(to), *duration, *start)
                    .into_pyobject(py)?
                    .into_any(),
            ),
            Core::Waypoints { t, q } => (
                class.getattr("waypoints")?,
                (t.clone(), q.iter().map(v).collect::<Vec<_>>())
                    .into_pyobject(py)?
                    .into_any(),
            ),
            Core::Sampled { .. } => {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "a sampled reference (made by simulate from arrays) cannot be pickled; pickle its arrays",
                ));
            }
        })
    }

    /// The kind: "step", "minimum_jerk", "waypoints" or "sampled".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            Core::Step { .. } => "step",
            Core::MinimumJerk { .. } => "minimum_jerk",
            Core::Waypoints { .. } => "waypoints",
            Core::Sampled { .. } => "sampled",
        }
    }

    fn __repr__(&self) -> String {
        let v = |q: &Vector3<f64>| format!("[{}, {}, {}]", q.x, q.y, q.z);
        match &self.inner {
            Core::Step { q } => format!("Reference.step({})", v(q)),
            Core::MinimumJerk {
                from,
                to,
                start,
                duration,
            } => format!(
                "Reference.minimum_jerk({}, {}, duration={duration}, start={start})",
                v(from),
                v(to)
            ),
            Core::Waypoints { t, q } => format!(
                "Reference.waypoints({t:?}, [{}])",
                q.iter().map(v).collect::<Vec<_>>().join(", ")
            ),
            Core::Sampled { rate, q, .. } => {
                format!("<Reference: {} samples at {rate} Hz>", q.len())
            }
        }
    }
}
