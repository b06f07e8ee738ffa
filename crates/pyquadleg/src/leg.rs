//! `Leg`: the model of docs/model.md §5–§11 on numpy arrays, one state `(3,)` or a batch
//! `(N, 3)`, batches computed with the GIL released.

use leg_dynamics::lanes::{from_lanes, to_lanes};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{LegLanes, Model};
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PySlice;

use crate::args::instance;
use crate::arrays::{self, Batch, Rows, array, array_out, arrays, matrix_row, reserve, vector_row};
use crate::errors::{argument_error, params_error, parse};
use crate::params::LegParams;

/// A leg: the closed-form model of `LegParams` (docs/model.md §5–§11).
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq)]
#[derive(Debug, PartialEq)]
pub struct Leg {
    pub inner: leg_dynamics::Leg<f64>,
}

/// Rows per chunk of a batch: the work between two polls for signals (Ctrl-C), a few
/// milliseconds of the dearest function, so that an interrupt stops a batch in well under
/// 0.2 s. Each chunk wakes the thread pool once: at 2¹⁴ rows that was a tenth of 10⁶
/// forward dynamics.
const CHUNK_ROWS: usize = 1 << 16;

/// Below this many rows, threads cost more than they save.
const PARALLEL_ROWS: usize = 4096;

/// From this many rows on, a batch runs with the GIL released (other Python threads run
/// meanwhile); below, the work is shorter than the release.
const DETACHED_ROWS: usize = 64;

/// Rows a parallel task evaluates at once: a multiple of [`LANES`], small enough to
/// balance two threads, large enough that scheduling is negligible.
const BLOCK_ROWS: usize = 256;

/// States evaluated together in the lockstep lanes of leg-dynamics (`LegLanes`).
pub const LANES: usize = 4;

/// The rows of one argument for [`LANES`] consecutive states.
pub type LaneRows = [Vector3<f64>; LANES];

impl Leg {
    /// Checks the named arguments' types and shapes, reserves the result (a `MemoryError`
    /// if it cannot be had, before any work), then, chunk by chunk, with the GIL released,
    /// evaluates `f` on each row (or `lanes` on each [`LANES`] rows, where given), writing
    /// its `W` outputs per row into the result, and checks the rows are finite as it reads
    /// them; between chunks it polls for signals (a `KeyboardInterrupt` from Ctrl-C stops
    /// the batch there). A chunk with a NaN or infinite value raises the error naming the
    /// first such argument and row. Returns the result and whether it is a batch.
    fn rows<const W: usize>(
        &self,
        py: Python<'_>,
        args: &[(&str, &Bound<'_, PyAny>)],
        f: impl Fn(&leg_dynamics::Leg<f64>, &[Vector3<f64>]) -> [f64; W] + Send + Sync,
    ) -> PyResult<(Vec<f64>, bool)> {
        let none = None::<fn(&[LaneRows]) -> [[f64; W]; LANES]>;
        let (out, batch) = self.rows_in_lanes(py, args, f, none, None)?;
        Ok((out.unwrap_or_default(), batch))
    }

    /// [`Leg::rows`], with `lanes` (if given) evaluating [`LANES`] consecutive rows at once
    /// (its argument holds, per argument, the rows of those states), and the results written
    /// into the array `out` if given (then `None` is returned for them).
    fn rows_in_lanes<const W: usize, L>(
        &self,
        py: Python<'_>,
        args: &[(&str, &Bound<'_, PyAny>)],
        f: impl Fn(&leg_dynamics::Leg<f64>, &[Vector3<f64>]) -> [f64; W] + Send + Sync,
        lanes: Option<L>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(Option<Vec<f64>>, bool)>
    where
        L: Fn(&[LaneRows]) -> [[f64; W]; LANES] + Send + Sync,
    {
        // One state given as float64 (3,) arrays, finite: read by copy, without the views
        // and borrows a batch needs (most of a single call's cost).
        if out.is_none()
            && let Some(row) = single_state(args)
        {
            return Ok((Some(f(&self.inner, &row[..args.len()]).to_vec()), false));
        }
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
        // The result: the caller's `out`, or a buffer reserved now and filled chunk by
        // chunk (so that its pages are touched between polls for Ctrl-C, not all before).
        let mut borrowed = out.map(|obj| writable_out(obj, n, W, batch)).transpose()?;
        let mut into = borrowed
            .as_mut()
            .map(|b| b.as_slice_mut())
            .transpose()
            .map_err(|e| argument_error("out", format_args!("must be C-contiguous: {e}")))?;
        let mut owned = match out {
            Some(_) => Vec::new(),
            None => reserve(batch_argument, n, W)?,
        };
        let leg = &self.inner;
        let lanes = lanes.filter(|_| n >= LANES);
        let block = |first: usize, out: &mut [f64]| {
            evaluate_block(&parsed, leg, &f, lanes.as_ref(), first, out)
        };
        for start in (0..n).step_by(CHUNK_ROWS) {
            let rows = start..n.min(start + CHUNK_ROWS);
            let chunk = match into.as_deref_mut() {
                Some(into) => &mut into[start * W..rows.end * W],
                None => {
                    owned.resize(rows.end * W, 0.0);
                    &mut owned[start * W..]
                }
            };
            let clean = if n >= PARALLEL_ROWS {
                py.detach(|| {
                    use rayon::prelude::*;
                    chunk
                        .par_chunks_mut(W * BLOCK_ROWS)
                        .enumerate()
                        .map(|(b, o)| block(start + b * BLOCK_ROWS, o))
                        .reduce(|| true, |a, b| a && b)
                })
            } else if n >= DETACHED_ROWS {
                py.detach(|| block(start, chunk))
            } else {
                // A few rows take less than releasing and taking back the GIL would.
                block(start, chunk)
            };
            if !clean {
                // Name the first argument and row that is not finite.
                for (name, r) in &parsed {
                    r.check_finite(name, rows.clone())?;
                }
            }
            py.check_signals()?;
        }
        Ok((out.is_none().then_some(owned), batch))
    }
}

/// Rows `first..` of a batch's block into `out` (`W` values a row): `lanes` on each
/// [`LANES`] rows where given, `f` on the rest; false if a value read was not finite (the
/// block's results are then not used).
///
/// Compiled also for AVX2 and for AVX-512 (its 32 registers spill less) and chosen at run
/// time by the CPU, with the kernels inlined: the lanes then hold four `f64` a register
/// instead of SSE2's two. The same operations in the same order (no fused multiply-add), so
/// bit for bit the baseline's results.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2", "x86_64+avx2"))]
fn evaluate_block<const W: usize, F, L>(
    parsed: &[(&str, Rows<'_>)],
    leg: &leg_dynamics::Leg<f64>,
    f: &F,
    lanes: Option<&L>,
    first: usize,
    out: &mut [f64],
) -> bool
where
    F: Fn(&leg_dynamics::Leg<f64>, &[Vector3<f64>]) -> [f64; W],
    L: Fn(&[LaneRows]) -> [[f64; W]; LANES],
{
    let count = out.len() / W;
    if parsed
        .iter()
        .any(|(_, r)| r.first_non_finite(first..first + count).is_some())
    {
        return false;
    }
    let mut done = 0;
    if let Some(lanes) = lanes {
        let mut rows = [[Vector3::zeros(); LANES]; 4];
        while done + LANES <= count {
            for (slot, (_, r)) in rows.iter_mut().zip(parsed) {
                *slot = core::array::from_fn(|k| r.get(first + done + k));
            }
            let values = lanes(&rows[..parsed.len()]);
            for (k, v) in values.iter().enumerate() {
                out[(done + k) * W..(done + k + 1) * W].copy_from_slice(v);
            }
            done += LANES;
        }
    }
    let mut row = [Vector3::zeros(); 4];
    for i in done..count {
        for (slot, (_, r)) in row.iter_mut().zip(parsed) {
            *slot = r.get(first + i);
        }
        out[i * W..(i + 1) * W].copy_from_slice(&f(leg, &row[..parsed.len()]));
    }
    true
}

/// Forward dynamics of [`LANES`] states in the lockstep lanes (rows `q`, `q̇`, `τ`), inlined
/// into each version of [`evaluate_block`].
#[inline(always)]
fn forward_dynamics_lanes(lanes: &LegLanes<f64, LANES>, r: &[LaneRows]) -> [Vector3<f64>; LANES] {
    from_lanes(&lanes.forward_dynamics(&to_lanes(&r[0]), &to_lanes(&r[1]), &to_lanes(&r[2])))
}

/// The arguments as one state, if each is a float64 numpy array of shape (3,) with finite
/// values (the common single call); `None` sends them through the general reading of
/// [`arrays`], which also gives the errors.
fn single_state(args: &[(&str, &Bound<'_, PyAny>)]) -> Option<[Vector3<f64>; 4]> {
    use numpy::{PyArray1, PyArrayMethods};
    let mut row = [Vector3::zeros(); 4];
    if args.len() > row.len() {
        return None;
    }
    for (slot, (_, obj)) in row.iter_mut().zip(args) {
        let values = obj.cast::<PyArray1<f64>>().ok()?.to_vec().ok()?;
        let [x, y, z] = <[f64; 3]>::try_from(values).ok()?;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return None;
        }
        *slot = Vector3::new(x, y, z);
    }
    Some(row)
}

/// The `out` argument, checked: a writable float64 array of the result's shape, `(N, 3)` or
/// `(N, 3, 3)` for a batch of N (`(3,)`, `(3, 3)` for one state), that the results replace.
fn writable_out<'py>(
    obj: &Bound<'py, PyAny>,
    n: usize,
    per_row: usize,
    batch: bool,
) -> PyResult<numpy::PyReadwriteArrayDyn<'py, f64>> {
    let expected: Vec<usize> = match (batch, per_row) {
        (true, 3) => vec![n, 3],
        (true, _) => vec![n, 3, 3],
        (false, 3) => vec![3],
        (false, _) => vec![3, 3],
    };
    let array = obj.cast::<numpy::PyArrayDyn<f64>>().map_err(|_| {
        crate::errors::type_error(
            "out",
            format_args!(
                "must be a float64 numpy array of shape {expected:?}, got {}",
                crate::args::described(obj)
            ),
        )
    })?;
    use numpy::{PyArrayMethods, PyUntypedArrayMethods};
    let shape = array.shape().to_vec();
    if shape != expected {
        return Err(argument_error(
            "out",
            format_args!("must have shape {expected:?} (the result's), got {shape:?}"),
        ));
    }
    // Rows are written in C order; a Fortran-ordered array is contiguous too, but not so.
    if !array.is_c_contiguous() {
        return Err(argument_error(
            "out",
            "must be C-contiguous (rows one after the other), as numpy.empty makes it",
        ));
    }
    array
        .try_readwrite()
        .map_err(|e| argument_error("out", format_args!("cannot be written: {e}")))
}

/// `values` (`shape`'s product per row) as one result of shape `shape` (a float for `[]`),
/// or a batch's of shape `(N, *shape)`; the buffer becomes the batch's array, without a copy.
fn shaped_out<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
    batch: bool,
) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    let per_row: usize = shape.iter().product();
    if !batch && shape.is_empty() {
        return values
            .first()
            .copied()
            .unwrap_or(f64::NAN)
            .into_bound_py_any(py);
    }
    let mut dims = Vec::with_capacity(shape.len() + 1);
    if batch {
        dims.push(values.len() / per_row.max(1));
    }
    dims.extend_from_slice(shape);
    let array = numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(&dims), values)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(numpy::PyArrayDyn::from_owned_array(py, array).into_any())
}

/// A limit per joint (`speed_limit`, `torque_limit`): shape (3,), each positive, `inf` for
/// none.
fn joint_limits(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let limit = arrays::any_vector(name, obj)?;
    match limit.iter().position(|v| !(*v > 0.0)) {
        Some(j) => Err(crate::errors::argument_error_text(
            name,
            format!(
                "{name}[{j}] must be positive (inf: no limit), got {}",
                limit[j]
            ),
        )),
        None => Ok(limit),
    }
}

impl Leg {
    /// Forward or inverse dynamics over rows of `(q, qd, third[, f_ext])`: `call` per row,
    /// or, with `forward_lanes` and no foot force, the forward dynamics in lanes per
    /// [`LANES`] rows ([`forward_dynamics_lanes`]).
    #[allow(clippy::too_many_arguments)]
    fn dynamics<'py, F>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        third: (&str, &Bound<'py, PyAny>),
        f_ext: Option<&Bound<'py, PyAny>>,
        model: &str,
        call: F,
        forward_lanes: bool,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(
                &leg_dynamics::Leg<f64>,
                &Vector3<f64>,
                &Vector3<f64>,
                &Vector3<f64>,
                Option<&Vector3<f64>>,
                Model,
            ) -> Vector3<f64>
            + Send
            + Sync,
    {
        let model: Model = parse("model", model)?;
        let mut args = vec![("q", q), ("qd", qd), third];
        args.extend(f_ext.map(|f| ("f_ext", f)));
        // The lanes' legs only where they are used (not for inverse dynamics or a foot force).
        let lanes = (forward_lanes && f_ext.is_none()).then(|| {
            let in_lanes = LegLanes::splat(&self.inner, [model; LANES]);
            // Named, not passed in, and always inlined: so the kernel is compiled into each
            // version of `evaluate_block`, the AVX ones included.
            #[inline(always)]
            move |rows: &[LaneRows]| forward_dynamics_lanes(&in_lanes, rows).map(vector_row)
        });
        let (v, batch) = self.rows_in_lanes(
            py,
            &args,
            |leg, r| vector_row(call(leg, &r[0], &r[1], &r[2], r.get(3), model)),
            lanes,
            out,
        )?;
        match (v, out) {
            (Some(v), _) => array_out(py, v, 3, batch),
            (None, Some(out)) => Ok(out.clone()),
            (None, None) => Err(PyValueError::new_err("no result")),
        }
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

    /// Coriolis and centrifugal torque C(q, q̇) q̇ (N m) at joint velocities `qd` (rad/s):
    /// (3,) or (N, 3).
    fn coriolis_torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q), ("qd", qd)], |leg, r| {
            vector_row(leg.coriolis_torque(&r[0], &r[1]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Bias torque C(q, q̇) q̇ + G(q) (N m): what the actuators supply, beyond D q̈, to move
    /// the frictionless, unloaded leg: (3,) or (N, 3).
    fn bias_torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q), ("qd", qd)], |leg, r| {
            vector_row(leg.bias_torque(&r[0], &r[1]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Friction torque τ_f = −b q̇ − f_c tanh(q̇/ω_s) (N m) on the joints at velocities `qd`
    /// (rad/s) (docs/model.md §9): (3,) or (N, 3).
    fn friction_torque<'py>(
        &self,
        py: Python<'py>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("qd", qd)], |leg, r| {
            vector_row(leg.friction_torque(&r[0]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Joint torques Jᵀ F (N m) of the foot force `force` (N, in H): (3,) or (N, 3).
    fn foot_force_torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        force: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q), ("force", force)], |leg, r| {
            vector_row(leg.foot_force_torque(&r[0], &r[1]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// The foot force F_e = J⁻ᵀ (G − u) (N, in H) that the joint torques `torque` (N m) hold
    /// at rest, hip held: the inverse of `static_torque` (docs/model.md §5a); (3,) or (N, 3).
    /// Where J is singular (the foot on the yaw axis, the knee stretched or folded) it raises
    /// an ArgumentError naming `q` (and the row).
    fn static_foot_force<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        torque: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q), ("torque", torque)], |leg, r| {
            leg.static_foot_force(&r[0], &r[1])
                .map_or([f64::NAN; 3], vector_row)
        })?;
        // The rows are finite, so a NaN marks a singular row: solve it again for the error.
        if let Some(i) = v.chunks(3).position(|row| row.iter().any(|x| x.is_nan())) {
            let (qa, ua) = (array("q", q)?, array("torque", torque)?);
            let (qr, ur) = (Rows::shaped("q", &qa)?, Rows::shaped("torque", &ua)?);
            let pick = |r: &Rows<'_>| r.get(if r.batch { i } else { 0 });
            if let Err(e) = self.inner.static_foot_force(&pick(&qr), &pick(&ur)) {
                let at = if batch {
                    format!(" row {i}")
                } else {
                    String::new()
                };
                return Err(crate::errors::argument_error_text(
                    "q",
                    format!("q{at}: {e}"),
                ));
            }
        }
        array_out(py, v, 3, batch)
    }

    /// det J (m³) of the foot Jacobian, in closed form: a float, or an (N,) array.
    fn jacobian_determinant<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            [leg.at(&r[0]).jacobian_determinant()]
        })?;
        shaped_out(py, v, &[], batch)
    }

    /// Centres of mass of links 1–3 in H (m), one row per link: (3, 3) or (N, 3, 3).
    fn com_positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            let [a, b, c] = leg.at(&r[0]).com_positions();
            let mut row = [0.0; 9];
            for (k, p) in [a, b, c].iter().enumerate() {
                row[3 * k..3 * k + 3].copy_from_slice(&vector_row(*p));
            }
            row
        })?;
        array_out(py, v, 9, batch)
    }

    /// Jacobians ∂p_i/∂q (m/rad) of the centres of mass of links 1–3, one per link:
    /// (3, 3, 3) or (N, 3, 3, 3).
    fn com_jacobians<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            let mut row = [0.0; 27];
            for (k, j) in leg.at(&r[0]).com_jacobians().iter().enumerate() {
                row[9 * k..9 * k + 9].copy_from_slice(&matrix_row(*j));
            }
            row
        })?;
        shaped_out(py, v, &[3, 3, 3], batch)
    }

    /// The largest foot speed (m/s) reachable in every direction at `q` within the joint
    /// speed limits `speed_limit` (rad/s, (3,), positive, inf for none) (docs/model.md §17);
    /// zero at a singular configuration. A float, or an (N,) array.
    fn velocity_capability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        speed_limit: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let limit = joint_limits("speed_limit", speed_limit)?;
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            [leg.velocity_capability(&r[0], &limit)]
        })?;
        shaped_out(py, v, &[], batch)
    }

    /// The largest foot acceleration (m/s²) reachable from rest in every direction at `q`
    /// within the torque limits `torque_limit` (N m, (3,), positive, inf for none), gravity
    /// held (docs/model.md §17); zero at a singular configuration, negative where gravity
    /// alone exceeds a joint's limit. A float, or an (N,) array.
    fn acceleration_capability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        torque_limit: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let limit = joint_limits("torque_limit", torque_limit)?;
        let (v, batch) = self.rows(py, &[("q", q)], |leg, r| {
            [leg.acceleration_capability(&r[0], &limit)]
        })?;
        shaped_out(py, v, &[], batch)
    }

    /// The force polytope at the joint angles `q` (rad, (3,)) of the torque limits
    /// `torque_limit` (N m, (3,), each positive and at most 1e8; the leg's own if None); the
    /// same as `force_polytope(leg, q, torque_limit)`.
    #[pyo3(signature = (q, torque_limit=None))]
    fn force_polytope(
        slf: &Bound<'_, Self>,
        q: &Bound<'_, PyAny>,
        torque_limit: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::statics::ForcePolytope> {
        crate::statics::force_polytope(slf.as_any(), q, torque_limit)
    }

    /// The same leg under the gravity `gravity` (m/s², in H, (3,)): a leg of a quadruped
    /// under a tilted body. Only what depends on gravity is checked again.
    fn with_gravity(&self, gravity: &Bound<'_, PyAny>) -> PyResult<Self> {
        let g = arrays::any_vector("gravity", gravity)?;
        Ok(Self {
            inner: self
                .inner
                .with_gravity(g)
                .map_err(|e| params_error(&e, "gravity"))?,
        })
    }

    /// Bounds of the dynamics over every configuration and velocity, which `Leg(params)`
    /// checked: a dict of `lambda_min`, `lambda_max` (bounds of D's eigenvalues, kg m²),
    /// `condition` (their ratio), `coriolis` (K_C, N m s²: |C q̇|_∞ ≤ K_C |q̇|²_∞) and
    /// `gravity` (a bound of |G|_∞, N m).
    fn dynamics_bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let b = self.inner.dynamics_bounds();
        let out = pyo3::types::PyDict::new(py);
        out.set_item("lambda_min", b.lambda_min)?;
        out.set_item("lambda_max", b.lambda_max)?;
        out.set_item("condition", b.condition())?;
        out.set_item("coriolis", b.coriolis)?;
        out.set_item("gravity", b.gravity)?;
        Ok(out)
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
    /// in H): (3,) or (N, 3). `model` is "full" or "simplified". With `out`, a float64
    /// array of the result's shape, the result is written into it (and it is returned): a
    /// loop over batches then allocates nothing. Without a foot force, batches are evaluated
    /// four states at a time in the lockstep lanes of leg-dynamics, bit for bit the single
    /// calls' results.
    #[pyo3(signature = (q, qd, tau, f_ext=None, model="full", out=None))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
        out: Option<&Bound<'py, PyAny>>,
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
            true,
            out,
        )
    }

    /// Actuator torques u (N m) for accelerations `qdd` (rad/s²) with foot force `f_ext`:
    /// (3,) or (N, 3). `model` is "full" or "simplified". `out` as for `forward_dynamics`.
    #[pyo3(signature = (q, qd, qdd, f_ext=None, model="full", out=None))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
        out: Option<&Bound<'py, PyAny>>,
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
            false,
            out,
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
