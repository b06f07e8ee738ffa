//! The controllers as Python objects: a law of leg-sim's selection (PD, PD + gravity,
//! feed-forward, computed torque) or leg-dynamics' Cartesian impedance, in its guard, stepped
//! on one state `(3,)` or a batch `(N, 3)`; each output with the guard's flags.

use leg_dynamics::Model;
use leg_dynamics::control::{
    ControlOutput, Controller as _, Fault, FootReference, Impedance, ImpedanceFeedforward,
    ImpedanceGains, JointReference, JointState,
};
use leg_dynamics::nalgebra::Vector3;
use leg_sim::control::Gains;
use leg_sim::{AnyController, ControllerKind};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::args::{instance, text};
use crate::arrays::{self, Batch, Rows, array_out, arrays, reserve, vector};
use crate::errors::{argument_error, leg_error, parse};
use crate::leg::Leg;

/// Rows beyond which a batch runs with the GIL released.
const DETACHED_ROWS: usize = 1024;

/// The law inside a [`Controller`].
#[derive(Debug, Clone)]
enum Law {
    Joint(AnyController),
    Impedance(Impedance<f64>),
}

impl Law {
    fn step(&self, state: &JointState<f64>, reference: &JointReference<f64>) -> ControlOutput<f64> {
        match self {
            Self::Joint(c) => c.torque(state, reference),
            Self::Impedance(c) => c.torque(state, reference),
        }
    }
}

/// A fault's name in Python: `"non_finite_state"`, `"non_finite_reference"`,
/// `"non_finite_torque"`.
fn fault_name(fault: Fault) -> &'static str {
    match fault {
        Fault::NonFiniteState => "non_finite_state",
        Fault::NonFiniteReference => "non_finite_reference",
        Fault::NonFiniteTorque => "non_finite_torque",
        _ => "fault",
    }
}

/// `feedforward`'s text.
fn feedforward_text<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("feedforward", obj)
}

/// `feedforward`: "gravity" or "inverse_dynamics".
fn feedforward_kind(name: &str) -> PyResult<ImpedanceFeedforward> {
    match name {
        "gravity" => Ok(ImpedanceFeedforward::Gravity),
        "inverse_dynamics" => Ok(ImpedanceFeedforward::InverseDynamics),
        other => Err(argument_error(
            "feedforward",
            format!("is not valid (\"gravity\" or \"inverse_dynamics\"), got {other:?}"),
        )),
    }
}

/// One control step's outputs (a batch's, row by row): `torque` (3,) or (N, 3) in N m,
/// finite and within the torque limits; `fault` None or the fault's name
/// ("non_finite_state", "non_finite_reference", "non_finite_torque"), a list for a batch;
/// `saturated` and `reference_clamped`, booleans or boolean arrays (N,).
#[pyclass(name = "ControlOutput", module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct StepOutput {
    /// The actuator torque (N m): (3,), or (N, 3) for a batch; finite and within the
    /// torque limits.
    #[pyo3(get)]
    torque: Py<PyAny>,
    /// None, or the guard's fault ("non_finite_state", "non_finite_reference",
    /// "non_finite_torque"); a list, one per row, for a batch.
    #[pyo3(get)]
    fault: Py<PyAny>,
    /// Whether any joint's torque was limited to its ±τ_max (a boolean array (N,) for a
    /// batch).
    #[pyo3(get)]
    saturated: Py<PyAny>,
    /// Whether any reference angle was clamped into the joint limits (a boolean array (N,)
    /// for a batch).
    #[pyo3(get)]
    reference_clamped: Py<PyAny>,
}

#[pymethods]
impl StepOutput {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "ControlOutput(torque={}, fault={}, saturated={}, reference_clamped={})",
            self.torque.bind(py).repr()?,
            self.fault.bind(py).repr()?,
            self.saturated.bind(py).repr()?,
            self.reference_clamped.bind(py).repr()?
        ))
    }
}

/// A controller of `leg` in its guard (docs/model.md §12, §21): `Controller(leg, kind,
/// model=…, kp=…, kd=…)` for "pd", "pd_gravity", "feedforward" or "computed_torque" (gains
/// default to the kind's: the paper's PD gains, N m/rad and N m s/rad, or for computed
/// torque 1/s² and 1/s), or `Controller.impedance(leg, stiffness, damping, …)`. `model` is
/// the internal model, "full" or "simplified".
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct Controller {
    law: Law,
    description: String,
    /// `functools.partial` of the constructor and its arguments, for pickling and copying.
    recipe: Py<PyAny>,
}

/// `functools.partial(constructor, *args, **kwargs)`.
fn recipe<'py>(
    py: Python<'py>,
    constructor: Bound<'py, PyAny>,
    args: Vec<Bound<'py, PyAny>>,
    kwargs: &[(&str, Bound<'py, PyAny>)],
) -> PyResult<Py<PyAny>> {
    let partial = py.import("functools")?.getattr("partial")?;
    let mut all = vec![constructor];
    all.extend(args);
    let named = pyo3::types::PyDict::new(py);
    for (k, v) in kwargs {
        named.set_item(k, v)?;
    }
    Ok(partial
        .call(pyo3::types::PyTuple::new(py, all)?, Some(&named))?
        .unbind())
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (leg, kind="pd", *, model="full", kp=None, kd=None))]
    fn new(
        leg: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = kind_text)] kind: &str,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
        kp: Option<&Bound<'_, PyAny>>,
        kd: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = leg.py();
        let leg_object = leg.clone();
        let leg = &instance::<Leg>("leg", "Leg", leg)?.get().inner;
        let kind: ControllerKind = parse("kind", kind)?;
        let model: Model = parse("model", model)?;
        let defaults = kind.default_gains();
        let gains = Gains {
            kp: kp.map_or(Ok(defaults.kp), |v| vector("kp", v).map(Into::into))?,
            kd: kd.map_or(Ok(defaults.kd), |v| vector("kd", v).map(Into::into))?,
        };
        let law = kind
            .build(leg, model, &gains)
            .map_err(|e| leg_error(&e, "kp"))?;
        let recipe = recipe(
            py,
            py.get_type::<Self>().into_any(),
            vec![leg_object, kind.name().into_pyobject(py)?.into_any()],
            &[
                ("model", model.name().into_pyobject(py)?.into_any()),
                ("kp", gains.kp.into_pyobject(py)?.into_any()),
                ("kd", gains.kd.into_pyobject(py)?.into_any()),
            ],
        )?;
        Ok(Self {
            law: Law::Joint(law),
            recipe,
            description: format!(
                "Controller(kind={:?}, model={:?}, kp={:?}, kd={:?})",
                kind.to_string(),
                model.name(),
                gains.kp,
                gains.kd
            ),
        })
    }

    /// Cartesian impedance at the foot (docs/model.md §21): `u = Jᵀ [F_ff + K_c (p_d − p) +
    /// B_c (v_d − v)] + τ_ff`, with `stiffness` `K_c` (N/m) and `damping` `B_c` (N s/m), each
    /// (3,) along x_H, y_H, z_H; `foot_force` `F_ff` (N, in H, the force the leg applies: for
    /// a ground force `F_d`, pass `−F_d`); `feedforward` "gravity" (`Ĝ(q)`, zero for the
    /// simplified model) or "inverse_dynamics" (along the reference); `fallback_damping`
    /// (N m s/rad, (3,)) for the guard, the paper's `K_d` by default.
    #[staticmethod]
    #[pyo3(signature = (leg, stiffness, damping, *, model="full", feedforward="gravity",
        foot_force=None, fallback_damping=None))]
    fn impedance(
        leg: &Bound<'_, PyAny>,
        stiffness: &Bound<'_, PyAny>,
        damping: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::args::model)] model: &str,
        #[pyo3(from_py_with = feedforward_text)] feedforward: &str,
        foot_force: Option<&Bound<'_, PyAny>>,
        fallback_damping: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = leg.py();
        let leg_object = leg.clone();
        let leg = &instance::<Leg>("leg", "Leg", leg)?.get().inner;
        let model: Model = parse("model", model)?;
        let feedforward = feedforward_kind(feedforward)?;
        let stiffness = vector("stiffness", stiffness)?;
        let damping = vector("damping", damping)?;
        let foot_force = foot_force.map_or(Ok(Vector3::zeros()), |f| vector("foot_force", f))?;
        let fallback = fallback_damping.map_or(Ok(Vector3::new(0.7, 0.7, 0.12)), |d| {
            vector("fallback_damping", d)
        })?;
        let gains = ImpedanceGains::new(stiffness, damping, feedforward, fallback)
            .and_then(|g| g.with_foot_force(foot_force))
            .map_err(|e| leg_error(&e, "stiffness"))?;
        let name = match feedforward {
            ImpedanceFeedforward::Gravity => "gravity",
            ImpedanceFeedforward::InverseDynamics => "inverse_dynamics",
        };
        let recipe = recipe(
            py,
            py.get_type::<Self>().getattr("impedance")?,
            vec![
                leg_object,
                <[f64; 3]>::from(stiffness).into_pyobject(py)?.into_any(),
                <[f64; 3]>::from(damping).into_pyobject(py)?.into_any(),
            ],
            &[
                ("model", model.name().into_pyobject(py)?.into_any()),
                ("feedforward", name.into_pyobject(py)?.into_any()),
                (
                    "foot_force",
                    <[f64; 3]>::from(foot_force).into_pyobject(py)?.into_any(),
                ),
                (
                    "fallback_damping",
                    <[f64; 3]>::from(fallback).into_pyobject(py)?.into_any(),
                ),
            ],
        )?;
        Ok(Self {
            law: Law::Impedance(Impedance::new(leg, model, gains)),
            recipe,
            description: format!(
                "Controller.impedance(stiffness={:?}, damping={:?}, model={:?}, feedforward={name:?}, foot_force={:?})",
                <[f64; 3]>::from(stiffness),
                <[f64; 3]>::from(damping),
                model.name(),
                <[f64; 3]>::from(foot_force)
            ),
        })
    }

    fn __repr__(&self) -> String {
        self.description.clone()
    }

    /// Pickling and copying: the constructor call that rebuilds this controller.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>) {
        (
            self.recipe.bind(py).clone(),
            pyo3::types::PyTuple::empty(py),
        )
    }

    /// One guarded step per row: the torques (N m) for the measured `q` (rad), `qd` (rad/s)
    /// and the reference `q_des`, `qd_des` (zero if not given), `qdd_des` (zero if not
    /// given), each (3,) or (N, 3) (a (3,) or (1, 3) one stands for every row). NaN and
    /// infinite values are the guard's to answer (the fault and the damping fallback), not
    /// errors.
    #[pyo3(signature = (q, qd, q_des, qd_des=None, qdd_des=None))]
    fn torque<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        q_des: &Bound<'py, PyAny>,
        qd_des: Option<&Bound<'py, PyAny>>,
        qdd_des: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<StepOutput> {
        let given = [
            ("q", Some(q)),
            ("qd", Some(qd)),
            ("q_des", Some(q_des)),
            ("qd_des", qd_des),
            ("qdd_des", qdd_des),
        ];
        steps(py, &given, |v| {
            let state = JointState { q: v[0], qd: v[1] };
            let reference = JointReference {
                q: v[2],
                qd: v[3],
                qdd: v[4],
            };
            self.law.step(&state, &reference)
        })
    }

    /// For an impedance controller, one guarded step per row toward a foot reference given
    /// in the hip frame H: the foot position `foot_position` (m) and velocity
    /// `foot_velocity` (m/s, zero if not given), each (3,) or (N, 3), with `q`, `qd` as for
    /// `torque`. The law of `torque` without evaluating the leg at `q_des` (so about a third
    /// cheaper); its feed-forward is the internal model's gravity compensation. Raises an
    /// ArgumentError naming `foot_position` for a controller that is not an impedance.
    #[pyo3(signature = (q, qd, foot_position, foot_velocity=None))]
    fn torque_toward_foot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        foot_position: &Bound<'py, PyAny>,
        foot_velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<StepOutput> {
        let Law::Impedance(impedance) = &self.law else {
            return Err(argument_error(
                "foot_position",
                format_args!(
                    "is for an impedance controller (Controller.impedance), not {}",
                    self.description
                ),
            ));
        };
        let given = [
            ("q", Some(q)),
            ("qd", Some(qd)),
            ("foot_position", Some(foot_position)),
            ("foot_velocity", foot_velocity),
        ];
        steps(py, &given, |v| {
            let state = JointState { q: v[0], qd: v[1] };
            let foot = FootReference {
                position: v[2],
                velocity: v[3],
            };
            impedance.torque_toward_foot(&state, &foot)
        })
    }
}

/// The rows of the named arguments `given` ((3,) or (N, 3) each, `None` for one not given,
/// which is zero in every row; not checked for finite values: a NaN is the guard's to
/// answer), stepped by `step(values)` (row `i` of each argument, in the order given) with
/// the GIL released from [`DETACHED_ROWS`] rows on, as a [`StepOutput`].
fn steps<'py>(
    py: Python<'py>,
    given: &[(&str, Option<&Bound<'py, PyAny>>)],
    step: impl Fn(&[Vector3<f64>]) -> ControlOutput<f64> + Sync,
) -> PyResult<StepOutput> {
    let present: Vec<(&str, &Bound<'py, PyAny>)> = given
        .iter()
        .filter_map(|(name, v)| v.map(|v| (*name, v)))
        .collect();
    let inputs = arrays(&present)?;
    let Batch {
        rows,
        n,
        batch,
        batch_argument,
    } = arrays::batch(&inputs)?;
    // Each argument's rows found once, in the order given (None: not given).
    let slots: Vec<Option<&Rows<'_>>> = given
        .iter()
        .map(|(name, _)| rows.iter().find(|(n, _)| n == name).map(|(_, r)| r))
        .collect();
    let mut torque = reserve(batch_argument, n, 3)?;
    let mut flags: Vec<(Option<Fault>, bool, bool)> = Vec::new();
    flags
        .try_reserve_exact(n)
        .map_err(|_| crate::errors::memory_error(batch_argument, "is too large a batch"))?;
    let run = |torque: &mut Vec<f64>, flags: &mut Vec<(Option<Fault>, bool, bool)>| {
        let mut values = [Vector3::zeros(); 5];
        for i in 0..n {
            for (v, slot) in values.iter_mut().zip(&slots) {
                if let Some(r) = slot {
                    *v = r.get(i);
                }
            }
            let out = step(&values[..slots.len()]);
            torque.extend(out.torque.iter());
            flags.push((out.fault, out.saturated, out.reference_clamped));
        }
    };
    if n >= DETACHED_ROWS {
        py.detach(|| run(&mut torque, &mut flags));
    } else {
        run(&mut torque, &mut flags);
    }
    let torque = array_out(py, torque, 3, batch)?.unbind();
    let fault = |(f, _, _): &(Option<Fault>, bool, bool)| f.map(fault_name);
    Ok(if batch {
        StepOutput {
            torque,
            fault: PyList::new(py, flags.iter().map(fault))?
                .into_any()
                .unbind(),
            saturated: flags
                .iter()
                .map(|f| f.1)
                .collect::<Vec<bool>>()
                .into_pyarray(py)
                .into_any()
                .unbind(),
            reference_clamped: PyArray1::from_iter(py, flags.iter().map(|f| f.2))
                .into_any()
                .unbind(),
        }
    } else {
        let (f, saturated, clamped) = flags[0];
        StepOutput {
            torque,
            fault: f.map(fault_name).into_pyobject(py)?.into_any().unbind(),
            saturated: saturated.into_pyobject(py)?.to_owned().into_any().unbind(),
            reference_clamped: clamped.into_pyobject(py)?.to_owned().into_any().unbind(),
        }
    })
}

/// `kind`: a controller kind's name.
fn kind_text<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("kind", obj)
}
