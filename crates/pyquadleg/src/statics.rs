//! `force_polytope` and `ForcePolytope`: the core's force polytope of a torque box
//! (docs/model.md §5a) on numpy arrays.

use leg_dynamics::nalgebra::Vector3;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::args::instance;
use crate::arrays::{Rows, array, array_out, reserve, vector, vector_row};
use crate::errors::{argument_error, argument_error_text, leg_error};
use crate::leg::Leg;
use leg_dynamics::LegError;

/// The foot forces (N, in H) a leg holds at rest at one configuration, hip held, with every
/// joint torque within its limit: `{F : -tau_max <= G(q) - J(q)^T F <= tau_max}`, a
/// parallelepiped. Made by `force_polytope(leg, q, torque_limit)`.
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct ForcePolytope {
    inner: leg_dynamics::ForcePolytope<f64>,
}

impl ForcePolytope {
    /// `f` over one force `(3,)` (a Python scalar) or a batch `(N, 3)` (an `(N,)` array).
    fn per_force<'py, R>(
        &self,
        force: &Bound<'py, PyAny>,
        f: impl Fn(&leg_dynamics::ForcePolytope<f64>, &Vector3<f64>) -> R,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        R: numpy::Element + IntoPyObject<'py>,
    {
        use pyo3::IntoPyObjectExt;
        let py = force.py();
        let a = array("force", force)?;
        let rows = Rows::from_array("force", &a)?;
        if !rows.batch {
            return f(&self.inner, &rows.get(0)).into_bound_py_any(py);
        }
        let mut out = Vec::new();
        out.try_reserve_exact(rows.len())
            .map_err(|_| crate::errors::memory_error("force", "has too many rows"))?;
        out.extend((0..rows.len()).map(|i| f(&self.inner, &rows.get(i))));
        Ok(out.into_pyarray(py).into_any())
    }
}

#[pymethods]
impl ForcePolytope {
    /// The 8 vertices (N, in H), shape (8, 3): vertex k holds the torque-box corner whose
    /// joint j is at +tau_max[j] if bit j of k is set, else at -tau_max[j].
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut flat = reserve("vertices", 8, 3)?;
        flat.extend(self.inner.vertices().iter().flat_map(|v| vector_row(*v)));
        array_out(py, flat, 3, true)
    }

    /// The half-spaces' normals of `A @ F <= b`, shape (6, 3): rows 0-2 are -J^T (joint j's
    /// upper limit), rows 3-5 +J^T (its lower limit).
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let a = self.inner.a();
        let mut flat = reserve("A", 6, 3)?;
        flat.extend(a.row_iter().flat_map(|r| [r[0], r[1], r[2]]));
        array_out(py, flat, 3, true)
    }

    /// The half-spaces' offsets of `A @ F <= b` (N m), shape (6,): tau_max - G, then
    /// tau_max + G.
    #[getter]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.inner
            .b()
            .iter()
            .copied()
            .collect::<Vec<f64>>()
            .into_pyarray(py)
            .into_any()
    }

    /// The torque box's half-widths tau_max (N m), shape (3,).
    #[getter]
    fn torque_limit<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array_out(
            py,
            vector_row(*self.inner.torque_limit()).to_vec(),
            3,
            false,
        )
    }

    /// Whether the polytope holds the foot force `force` (N, in H): a bool for (3,), a
    /// bool array (N,) for (N, 3).
    fn contains<'py>(&self, force: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.per_force(force, |p, f| p.contains(f))
    }

    /// The margin of the foot force `force`: min_j (1 - |u_j| / tau_max[j]) with
    /// u = G - J^T F; >= 0 exactly inside. A float for (3,), an (N,) array for (N, 3).
    fn margin<'py>(&self, force: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.per_force(force, |p, f| p.margin(f))
    }
}

/// The force polytope of `leg` at the joint angles `q` (rad, (3,)) for the torque limits
/// `torque_limit` (N m, (3,), each positive and at most 1e8), the leg's own
/// (`LegParams.torque_limit`) if not given.
#[pyfunction]
#[pyo3(signature = (leg, q, torque_limit=None))]
pub fn force_polytope(
    leg: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    torque_limit: Option<&Bound<'_, PyAny>>,
) -> PyResult<ForcePolytope> {
    let leg = instance::<Leg>("leg", "Leg", leg)?.get();
    let q = vector("q", q)?;
    let limit = match torque_limit {
        // Shape only: the core names the joint of a limit out of its range.
        Some(torque_limit) => {
            let limit = array("torque_limit", torque_limit)?;
            let rows = Rows::shaped("torque_limit", &limit)?;
            if rows.batch {
                return Err(argument_error("torque_limit", "must have shape (3,)"));
            }
            rows.get(0)
        }
        None => leg.inner.params().torque_limit,
    };
    let inner = leg.inner.force_polytope(&q, &limit).map_err(|e| {
        let own = torque_limit.is_none() && matches!(e, LegError::InvalidTorqueBox { .. });
        if own {
            // The default is the leg's: say so, since the caller gave no limit.
            argument_error_text(
                "torque_limit",
                format!("torque_limit not given, and the leg's own cannot make a polytope: {e}"),
            )
        } else {
            leg_error(&e, "q")
        }
    })?;
    Ok(ForcePolytope { inner })
}
