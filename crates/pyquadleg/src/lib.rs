//! Python bindings of quadleg (SPEC §7): `LegParams` and `Leg` on float64 numpy arrays.
//!
//! Thin by design: convert and check the arrays, call `leg-dynamics`, return arrays. Every
//! function takes one state of shape `(3,)` or a batch of shape `(N, 3)`; a `(3,)` argument
//! beside batches is used for every row. Batches are computed with the GIL released.

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{LegError, Model};
use std::borrow::Cow;

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, PyArray1, PyArrayDyn, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn value_error(e: LegError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

type ArrayArg<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// One argument's rows, read in place from a C-contiguous array (copied otherwise).
struct Rows<'a> {
    flat: Cow<'a, [f64]>,
    batch: bool,
}

impl<'a> Rows<'a> {
    fn from_array(name: &str, array: &'a ArrayArg<'_>) -> PyResult<Self> {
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
                return Err(PyValueError::new_err(format!(
                    "{name} must have shape (3,) or (N, 3), got {shape}"
                )));
            }
        };
        // In place only for standard (C) order: a Fortran-ordered array is contiguous too,
        // but its rows are not consecutive.
        let flat = match view.to_slice() {
            Some(slice) => Cow::Borrowed(slice),
            None => Cow::Owned(view.iter().copied().collect()),
        };
        if !flat.iter().all(|x| x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{name} contains NaN or infinite values"
            )));
        }
        Ok(Self { flat, batch })
    }

    fn len(&self) -> usize {
        self.flat.len() / 3
    }

    fn get(&self, i: usize) -> Vector3<f64> {
        let k = if self.batch { 3 * i } else { 0 };
        Vector3::new(self.flat[k], self.flat[k + 1], self.flat[k + 2])
    }
}

/// The common row count of the arguments (1 if none is a batch).
fn row_count(args: &[(&str, &Rows<'_>)]) -> PyResult<(usize, bool)> {
    let mut n: Option<(usize, &str)> = None;
    for (name, rows) in args.iter().filter(|(_, r)| r.batch) {
        match n {
            None => n = Some((rows.len(), name)),
            Some((m, first)) if m != rows.len() => {
                return Err(PyValueError::new_err(format!(
                    "{name} has {} rows but {first} has {m}",
                    rows.len()
                )));
            }
            Some(_) => {}
        }
    }
    Ok(n.map_or((1, false), |(m, _)| (m, true)))
}

fn model_from(name: &str) -> PyResult<Model> {
    parse_model("model", name)
}

/// `values` (`W` per row) as an array of shape `(3,)`/`(3, 3)` for one state or
/// `(N, 3)`/`(N, 3, 3)` for a batch; the buffer becomes the array's, without a copy.
fn array_out<'py>(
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
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(PyArrayDyn::from_owned_array(py, array).into_any())
}

/// A vector as a row.
fn vector_row(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A matrix as a row-major row (nalgebra stores columns).
fn matrix_row(m: Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// Physical parameters of one leg (SPEC §2, §5), SI units; every keyword is optional and
/// defaults to the paper's leg. Invalid values raise ValueError naming the parameter.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, from_py_object)]
#[derive(Clone)]
struct LegParams {
    inner: leg_dynamics::LegParams<f64>,
}

fn tuple3(v: &Vector3<f64>) -> (f64, f64, f64) {
    (v.x, v.y, v.z)
}

#[pymethods]
impl LegParams {
    #[new]
    #[pyo3(signature = (*, d1=None, a2=None, a3=None, r2=None, r3=None, m1=None, m2=None, m3=None,
        inertia1=None, inertia2=None, inertia3=None, gravity=None, armature=None, viscous=None,
        coulomb=None, friction_smoothing=None, torque_limit=None, joint_lower=None, joint_upper=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        d1: Option<f64>,
        a2: Option<f64>,
        a3: Option<f64>,
        r2: Option<f64>,
        r3: Option<f64>,
        m1: Option<f64>,
        m2: Option<f64>,
        m3: Option<f64>,
        inertia1: Option<[f64; 3]>,
        inertia2: Option<[f64; 3]>,
        inertia3: Option<[f64; 3]>,
        gravity: Option<[f64; 3]>,
        armature: Option<[f64; 3]>,
        viscous: Option<[f64; 3]>,
        coulomb: Option<[f64; 3]>,
        friction_smoothing: Option<f64>,
        torque_limit: Option<[f64; 3]>,
        joint_lower: Option<[f64; 3]>,
        joint_upper: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let base = leg_dynamics::LegParams::paper_default();
        let v = |x: Option<[f64; 3]>, default: Vector3<f64>| x.map_or(default, Vector3::from);
        let inner = leg_dynamics::LegParams {
            d1: d1.unwrap_or(base.d1),
            a2: a2.unwrap_or(base.a2),
            a3: a3.unwrap_or(base.a3),
            r2: r2.unwrap_or(base.r2),
            r3: r3.unwrap_or(base.r3),
            m1: m1.unwrap_or(base.m1),
            m2: m2.unwrap_or(base.m2),
            m3: m3.unwrap_or(base.m3),
            inertia1: v(inertia1, base.inertia1),
            inertia2: v(inertia2, base.inertia2),
            inertia3: v(inertia3, base.inertia3),
            gravity: v(gravity, base.gravity),
            armature: v(armature, base.armature),
            viscous: v(viscous, base.viscous),
            coulomb: v(coulomb, base.coulomb),
            friction_smoothing: friction_smoothing.unwrap_or(base.friction_smoothing),
            torque_limit: v(torque_limit, base.torque_limit),
            joint_lower: v(joint_lower, base.joint_lower),
            joint_upper: v(joint_upper, base.joint_upper),
        };
        inner.validate().map_err(value_error)?;
        Ok(Self { inner })
    }

    /// The paper's leg (SPEC §5).
    #[staticmethod]
    fn paper_default() -> Self {
        Self {
            inner: leg_dynamics::LegParams::paper_default(),
        }
    }

    #[getter]
    fn d1(&self) -> f64 {
        self.inner.d1
    }
    #[getter]
    fn a2(&self) -> f64 {
        self.inner.a2
    }
    #[getter]
    fn a3(&self) -> f64 {
        self.inner.a3
    }
    #[getter]
    fn r2(&self) -> f64 {
        self.inner.r2
    }
    #[getter]
    fn r3(&self) -> f64 {
        self.inner.r3
    }
    #[getter]
    fn m1(&self) -> f64 {
        self.inner.m1
    }
    #[getter]
    fn m2(&self) -> f64 {
        self.inner.m2
    }
    #[getter]
    fn m3(&self) -> f64 {
        self.inner.m3
    }
    #[getter]
    fn inertia1(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.inertia1)
    }
    #[getter]
    fn inertia2(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.inertia2)
    }
    #[getter]
    fn inertia3(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.inertia3)
    }
    #[getter]
    fn gravity(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.gravity)
    }
    #[getter]
    fn armature(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.armature)
    }
    #[getter]
    fn viscous(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.viscous)
    }
    #[getter]
    fn coulomb(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.coulomb)
    }
    #[getter]
    fn friction_smoothing(&self) -> f64 {
        self.inner.friction_smoothing
    }
    #[getter]
    fn torque_limit(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.torque_limit)
    }
    #[getter]
    fn joint_lower(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.joint_lower)
    }
    #[getter]
    fn joint_upper(&self) -> (f64, f64, f64) {
        tuple3(&self.inner.joint_upper)
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "LegParams(d1={}, a2={}, a3={}, r2={}, r3={}, m1={}, m2={}, m3={}, gravity={:?})",
            p.d1,
            p.a2,
            p.a3,
            p.r2,
            p.r3,
            p.m1,
            p.m2,
            p.m3,
            tuple3(&p.gravity)
        )
    }
}

/// A leg: the closed-form model of `LegParams` (SPEC §3, §7).
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
struct Leg {
    inner: leg_dynamics::Leg<f64>,
}

impl Leg {
    /// Checks the named arguments, then evaluates `f` row by row with the GIL released,
    /// writing its `W` outputs per row into one buffer; returns it and whether it is a batch.
    fn rows<const W: usize>(
        &self,
        py: Python<'_>,
        args: &[(&str, &ArrayArg<'_>)],
        f: impl Fn(&leg_dynamics::Leg<f64>, &[Vector3<f64>]) -> [f64; W] + Send + Sync,
    ) -> PyResult<(Vec<f64>, bool)> {
        let parsed: Vec<(&str, Rows<'_>)> = args
            .iter()
            .map(|(name, a)| Ok((*name, Rows::from_array(name, a)?)))
            .collect::<PyResult<_>>()?;
        let refs: Vec<(&str, &Rows<'_>)> = parsed.iter().map(|(n, r)| (*n, r)).collect();
        let (n, batch) = row_count(&refs)?;
        let leg = &self.inner;
        let inputs: Vec<&Rows<'_>> = parsed.iter().map(|(_, r)| r).collect();
        let eval = |i: usize, out: &mut [f64]| {
            let mut row = [Vector3::zeros(); 4];
            for (slot, r) in row.iter_mut().zip(&inputs) {
                *slot = r.get(i);
            }
            out.copy_from_slice(&f(leg, &row[..inputs.len()]));
        };
        let mut out = vec![0.0; n * W];
        // Below this many rows, threads cost more than they save.
        const PARALLEL_ROWS: usize = 4096;
        py.detach(|| {
            if n >= PARALLEL_ROWS {
                use rayon::prelude::*;
                out.par_chunks_mut(W)
                    .enumerate()
                    .for_each(|(i, chunk)| eval(i, chunk));
            } else {
                out.chunks_mut(W)
                    .enumerate()
                    .for_each(|(i, chunk)| eval(i, chunk));
            }
        });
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
        q: &ArrayArg<'py>,
        qd: &ArrayArg<'py>,
        third: (&str, &ArrayArg<'py>),
        f_ext: Option<&ArrayArg<'py>>,
        model: &str,
        call: DynamicsFn,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = model_from(model)?;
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
    fn new(params: LegParams) -> PyResult<Self> {
        Ok(Self {
            inner: leg_dynamics::Leg::new(params.inner).map_err(value_error)?,
        })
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
        q: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", &q)], |leg, r| {
            vector_row(leg.forward_kinematics(&r[0]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Foot Jacobian ∂foot/∂q (m/rad): (3, 3) or (N, 3, 3).
    fn jacobian<'py>(&self, py: Python<'py>, q: ArrayArg<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", &q)], |leg, r| matrix_row(leg.jacobian(&r[0])))?;
        array_out(py, m, 9, batch)
    }

    /// Mass matrix D (kg m²): (3, 3) or (N, 3, 3).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: ArrayArg<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", &q)], |leg, r| {
            matrix_row(leg.mass_matrix(&r[0]))
        })?;
        array_out(py, m, 9, batch)
    }

    /// Coriolis matrix C in Christoffel form (N m s/rad): (3, 3) or (N, 3, 3).
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (m, batch) = self.rows(py, &[("q", &q), ("qd", &qd)], |leg, r| {
            matrix_row(leg.coriolis_matrix(&r[0], &r[1]))
        })?;
        array_out(py, m, 9, batch)
    }

    /// Gravity torque G (N m): (3,) or (N, 3).
    fn gravity_torque<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, batch) = self.rows(py, &[("q", &q)], |leg, r| {
            vector_row(leg.gravity_torque(&r[0]))
        })?;
        array_out(py, v, 3, batch)
    }

    /// Joint accelerations q̈ (rad/s²) under torques `tau` (N m) and foot force `f_ext` (N,
    /// in H): (3,) or (N, 3). `model` is "full" or "simplified".
    #[pyo3(signature = (q, qd, tau, f_ext=None, model="full"))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
        tau: ArrayArg<'py>,
        f_ext: Option<ArrayArg<'py>>,
        model: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let third = ("tau", &tau);
        self.dynamics(
            py,
            &q,
            &qd,
            third,
            f_ext.as_ref(),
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
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
        qdd: ArrayArg<'py>,
        f_ext: Option<ArrayArg<'py>>,
        model: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let third = ("qdd", &qdd);
        self.dynamics(
            py,
            &q,
            &qd,
            third,
            f_ext.as_ref(),
            model,
            leg_dynamics::Leg::inverse_dynamics,
        )
    }

    /// (kinetic, potential) energy (J): two floats, or two (N,) arrays.
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (e, batch) = self.rows(py, &[("q", &q), ("qd", &qd)], |leg, r| {
            let (kinetic, potential) = leg.energy(&r[0], &r[1]);
            [kinetic, potential]
        })?;
        if batch {
            let kinetic = PyArray1::from_vec(py, e.iter().step_by(2).copied().collect());
            let potential = PyArray1::from_vec(py, e.iter().skip(1).step_by(2).copied().collect());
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

/// The paper's study (leg-sim's `reproduce`) as `(summary_json, summary_markdown, runs)`:
/// the JSON text of `summary.json`, the table of `summary.md`, and per step
/// `(manoeuvre, step, t, q_full, q_simplified, q_des, tau_full, tau_simplified)` with
/// (M,) and (M, 3) arrays in seconds, radians and N m.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn paper_study_raw<'py>(
    py: Python<'py>,
) -> PyResult<(
    String,
    String,
    Vec<(u32, u32, Bound<'py, PyAny>, Vec<Bound<'py, PyAny>>)>,
)> {
    let study = py.detach(|| {
        leg_sim::paper_study(
            &leg_dynamics::Leg::paper_default(),
            &leg_dynamics::control::PdGains::paper_default(),
            leg_sim::LoopConfig::default(),
        )
    });
    let timing = py.detach(|| {
        leg_sim::study::paper::measure_forward_dynamics(&leg_dynamics::Leg::paper_default())
    });
    let summary = study.summary();
    // The Python API keeps the measured times inside the summary dict, under "timing".
    let json = serde_json::to_value(&summary)
        .and_then(|mut v| {
            v["timing"] = serde_json::to_value(timing)?;
            serde_json::to_string(&v)
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let markdown = leg_sim::output::markdown::summary(&summary, Some(&timing));
    let mut runs = Vec::new();
    for s in &study.steps {
        let t = PyArray1::from_vec(py, s.full.t.clone()).into_any();
        let arrays = [
            &s.full.q,
            &s.simplified.q,
            &s.full.q_des,
            &s.full.tau,
            &s.simplified.tau,
        ]
        .iter()
        .map(|rows| {
            array_out(
                py,
                rows.iter().flat_map(|v| vector_row(*v)).collect(),
                3,
                true,
            )
        })
        .collect::<PyResult<Vec<_>>>()?;
        runs.push((s.metrics.manoeuvre, s.metrics.step, t, arrays));
    }
    Ok((json, markdown, runs))
}

fn parse_model(argument: &str, name: &str) -> PyResult<Model> {
    name.parse()
        .map_err(|e| PyValueError::new_err(format!("{argument}: {e}, got {name:?}")))
}

fn finite_vector(name: &str, array: &ArrayArg<'_>) -> PyResult<Vector3<f64>> {
    let rows = Rows::from_array(name, array)?;
    if rows.batch {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (3,)"
        )));
    }
    Ok(rows.get(0))
}

/// The closed loop of leg-sim from Python: returns `(t, q, qd, tau, q_des)`, sampled at every
/// control tick including t = 0 (M = round(duration · rate) + 1 rows).
#[pyfunction]
#[pyo3(signature = (leg, q0, q_des, duration, kp, kd, *, qd0=None, model="full", controller="pd",
    internal_model="full", rate=1000.0, substeps=10))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn simulate_raw<'py>(
    py: Python<'py>,
    leg: &Leg,
    q0: ArrayArg<'py>,
    q_des: ArrayArg<'py>,
    duration: f64,
    kp: ArrayArg<'py>,
    kd: ArrayArg<'py>,
    qd0: Option<ArrayArg<'py>>,
    model: &str,
    controller: &str,
    internal_model: &str,
    rate: f64,
    substeps: i64,
) -> PyResult<(
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
)> {
    use leg_dynamics::control::{JointReference, PdGains};

    let plant_model = parse_model("model", model)?;
    let internal = parse_model("internal_model", internal_model)?;
    let kind: leg_sim::ControllerKind = controller
        .parse()
        .map_err(|e| PyValueError::new_err(format!("controller: {e}")))?;
    let substeps = u32::try_from(substeps)
        .ok()
        .filter(|n| *n >= 1)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "substeps must be an integer from 1 to 2^32 - 1, got {substeps}"
            ))
        })?;
    let loop_error = |e: leg_sim::LoopError| PyValueError::new_err(e.to_string());
    let config = leg_sim::LoopConfig::new(rate, leg_sim::Integrator::Rk4 { substeps })
        .map_err(loop_error)?;
    let ticks = config.ticks(duration).map_err(loop_error)?;
    let gains =
        PdGains::new(finite_vector("kp", &kp)?, finite_vector("kd", &kd)?).map_err(value_error)?;
    let start = leg_sim::State {
        q: finite_vector("q0", &q0)?,
        qd: match &qd0 {
            Some(v) => finite_vector("qd0", v)?,
            None => Vector3::zeros(),
        },
    };
    let reference = Rows::from_array("q_des", &q_des)?;
    if reference.batch && reference.len() != ticks + 1 {
        return Err(PyValueError::new_err(format!(
            "q_des has {} rows but the run has {} ticks (round(duration * rate) + 1)",
            reference.len(),
            ticks + 1
        )));
    }
    let l = leg.inner;
    let law = kind.build(&l, internal, gains);
    let run = py.detach(|| {
        let plant = leg_sim::Plant::unloaded(&l, plant_model);
        leg_sim::simulate(
            &plant,
            &law,
            |k, _| JointReference::hold(reference.get(k)),
            start,
            ticks,
            config,
        )
    });
    let rows = |v: &[Vector3<f64>]| {
        array_out(py, v.iter().flat_map(|x| vector_row(*x)).collect(), 3, true)
    };
    Ok((
        PyArray1::from_vec(py, run.t.clone()).into_any(),
        rows(&run.q)?,
        rows(&run.qd)?,
        rows(&run.tau)?,
        rows(&run.q_des)?,
    ))
}

/// Monte Carlo over Table 1's tolerances (leg-sim's `montecarlo`): the JSON text of
/// `montecarlo.json`.
#[pyfunction]
#[pyo3(signature = (samples, seed, *, normal=false))]
fn monte_carlo_raw(py: Python<'_>, samples: i64, seed: i64, normal: bool) -> PyResult<String> {
    let samples = usize::try_from(samples)
        .ok()
        .filter(|n| *n >= 1)
        .ok_or_else(|| {
            PyValueError::new_err(format!("samples must be a positive integer, got {samples}"))
        })?;
    let seed = u64::try_from(seed).map_err(|_| {
        PyValueError::new_err(format!("seed must be a non-negative integer, got {seed}"))
    })?;
    let spread = if normal {
        leg_sim::study::montecarlo::Spread::Normal
    } else {
        leg_sim::study::montecarlo::Spread::Uniform
    };
    let mc = py
        .detach(|| {
            leg_sim::study::montecarlo::run(
                samples,
                seed,
                spread,
                &leg_dynamics::control::PdGains::paper_default(),
                leg_sim::LoopConfig::default(),
                leg_sim::study::montecarlo::progress_bar(samples),
            )
        })
        .map_err(|(i, e)| PyValueError::new_err(format!("sample {i} drew an invalid leg: {e}")))?;
    serde_json::to_string(&mc.summary()).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// leg-sim's `controllers` comparison on the paper's leg: the JSON text of
/// `controllers.json`.
#[pyfunction]
fn controllers_raw(py: Python<'_>) -> PyResult<String> {
    let (comparison, timing) = py
        .detach(|| {
            leg_sim::study::controllers::compare_controllers(
                &leg_dynamics::Leg::paper_default(),
                leg_sim::LoopConfig::default(),
            )
        })
        .map_err(value_error)?;
    // The Python API keeps each result's measured cost beside it, as `cost_ns`.
    let mut json =
        serde_json::to_value(&comparison).map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(results) = json["results"].as_array_mut() {
        for (result, cost) in results.iter_mut().zip(&timing.results) {
            result["cost_ns"] = cost.cost_ns.into();
        }
    }
    Ok(json.to_string())
}

/// The native module; import `pyquadleg` instead.
#[pymodule]
fn _pyquadleg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<LegParams>()?;
    m.add_class::<Leg>()?;
    m.add_function(wrap_pyfunction!(paper_study_raw, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_raw, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo_raw, m)?)?;
    m.add_function(wrap_pyfunction!(controllers_raw, m)?)?;
    Ok(())
}
