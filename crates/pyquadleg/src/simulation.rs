//! The closed loop of leg-sim from Python: the same constructors a scenario file goes
//! through (loop timing, controller, reference), on numpy arrays.

use leg_dynamics::Model;
use leg_dynamics::nalgebra::Vector3;
use leg_sim::{
    ControllerKind, Ground, GroundParams, Integrator, LoopConfig, LoopError, Plant, Reference,
    State,
};
use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use leg_dynamics::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::args::{float, instance};
use crate::arrays::{Rows, any_vector, array, row_count, rows_out, vector, vector_row};
use crate::errors::{argument_error, argument_error_text, leg_error, memory_error, parse};
use crate::leg::Leg;

/// The Python argument a loop error is about.
fn loop_error(e: LoopError) -> PyErr {
    let argument = match e {
        LoopError::Rate { .. } => "rate",
        LoopError::Substeps { .. } => "substeps",
        LoopError::Tolerance { name, .. } => name,
        LoopError::Duration { .. } | LoopError::TooLong { .. } | LoopError::TooMuchWork { .. } => {
            "duration"
        }
    };
    argument_error(argument, format!("is not valid: {e}"))
}

/// The reference: held `q_des` (3,), or per-tick samples of `q_des`, `qd_des`, `qdd_des`
/// ((3,) or (M, 3) each, M = ticks + 1), with what is not given derived by leg-sim.
fn reference(
    q_des: &Bound<'_, PyAny>,
    qd_des: Option<&Bound<'_, PyAny>>,
    qdd_des: Option<&Bound<'_, PyAny>>,
    ticks: usize,
    rate: f64,
) -> PyResult<Reference> {
    if let Ok(object) = q_des.cast::<crate::reference::Reference>() {
        if let Some(name) = [("qd_des", qd_des), ("qdd_des", qdd_des)]
            .iter()
            .find_map(|(n, v)| v.map(|_| *n))
        {
            return Err(argument_error(
                name,
                "cannot be given with a Reference, which has its own rates",
            ));
        }
        return Ok(object.get().inner.clone());
    }
    let q_array = array("q_des", q_des)?;
    let qd_array = qd_des.map(|a| array("qd_des", a)).transpose()?;
    let qdd_array = qdd_des.map(|a| array("qdd_des", a)).transpose()?;
    let q = Rows::from_array("q_des", &q_array)?;
    let qd = qd_array
        .as_ref()
        .map(|a| Rows::from_array("qd_des", a))
        .transpose()?;
    let qdd = qdd_array
        .as_ref()
        .map(|a| Rows::from_array("qdd_des", a))
        .transpose()?;
    if !q.batch && qd.is_none() && qdd.is_none() {
        return Ok(Reference::Step { q: q.get(0) });
    }
    let mut args = vec![("q_des", &q)];
    args.extend(qd.as_ref().map(|r| ("qd_des", r)));
    args.extend(qdd.as_ref().map(|r| ("qdd_des", r)));
    let (rows, batch) = row_count(&args)?;
    if batch && rows != ticks + 1 {
        let name = args
            .iter()
            .find(|(_, r)| r.batch)
            .map_or("q_des", |(n, _)| n);
        return Err(argument_error(
            name,
            format!(
                "has {rows} rows but the run has {} ticks (round(duration * rate) + 1)",
                ticks + 1
            ),
        ));
    }
    // Reserved fallibly: a `MemoryError` rather than an abort.
    let samples = |name: &str, r: &Rows<'_>| {
        let mut out = Vec::new();
        out.try_reserve_exact(ticks + 1).map_err(|_| {
            memory_error(
                name,
                format!("has {} rows, more than can be copied", ticks + 1),
            )
        })?;
        out.extend((0..=ticks).map(|k| r.get(k)));
        Ok::<_, PyErr>(out)
    };
    Reference::sampled(
        rate,
        samples("q_des", &q)?,
        qd.as_ref().map(|r| samples("qd_des", r)).transpose()?,
        qdd.as_ref().map(|r| samples("qdd_des", r)).transpose()?,
    )
    .map_err(|e| argument_error("q_des", format!("is not a valid reference: {e}")))
}

/// The `integrator` argument: one of leg-sim's [`Integrator::NAMES`], with `substeps` per
/// period for the fixed-step ones.
fn integrator(name: &str, substeps: u32) -> PyResult<Integrator> {
    Integrator::named(name, substeps).ok_or_else(|| {
        let [a, b, c] = Integrator::NAMES;
        argument_error(
            "integrator",
            format!("is not valid ({a:?}, {b:?} or {c:?}), got {name:?}"),
        )
    })
}

/// A Python callable as the control law: `controller(t, q, qd, q_des, qd_des, qdd_des)`
/// (s, rad, rad/s, …; (3,) arrays) returns the torque (N m, (3,)). Called with the GIL held;
/// the first exception it raises (or a return that is not three real numbers) stops the run
/// at that tick and is raised by `simulate`, as Ctrl-C is.
struct PythonLaw<'py> {
    function: Bound<'py, PyAny>,
    /// The time of the tick being computed (s), which the law's signature has no place for.
    t: Cell<f64>,
    error: RefCell<Option<PyErr>>,
    cancel: &'py AtomicBool,
}

impl PythonLaw<'_> {
    fn call(
        &self,
        state: &JointState<f64>,
        reference: &JointReference<f64>,
    ) -> PyResult<Vector3<f64>> {
        let py = self.function.py();
        py.check_signals()?;
        let v = |x: Vector3<f64>| PyArray1::from_slice(py, &vector_row(x));
        let out = self.function.call1((
            self.t.get(),
            v(state.q),
            v(state.qd),
            v(reference.q),
            v(reference.qd),
            v(reference.qdd),
        ))?;
        // Shape checked, values not: a non-finite torque is the guard's to answer.
        any_vector("controller's return", &out)
    }
}

impl ControlLaw<f64> for PythonLaw<'_> {
    fn torque(&self, state: &JointState<f64>, reference: &JointReference<f64>) -> Vector3<f64> {
        if self.cancel.load(Ordering::Relaxed) {
            return Vector3::zeros();
        }
        self.call(state, reference).unwrap_or_else(|e| {
            *self.error.borrow_mut() = Some(e);
            self.cancel.store(true, Ordering::Relaxed);
            Vector3::zeros()
        })
    }
}

/// The `foot_force` argument: `(times, forces)`, times (K,) in s and forces (K, 3) in N
/// (in H), each force acting from its time on; checked by leg-sim.
fn foot_force(value: &Bound<'_, PyAny>) -> PyResult<Vec<(f64, Vector3<f64>)>> {
    let (times, forces): (Bound<'_, PyAny>, Bound<'_, PyAny>) = value.extract().map_err(|_| {
        crate::errors::type_error(
            "foot_force",
            format!(
                "must be a pair (times (K,), forces (K, 3)), got {}",
                crate::args::described(value)
            ),
        )
    })?;
    let times = array("foot_force", &times)?;
    let times = times.as_array();
    let forces = array("foot_force", &forces)?;
    let view = forces.as_array();
    let k = times.len();
    if times.ndim() != 1 || view.shape() != [k, 3] {
        return Err(argument_error(
            "foot_force",
            format!(
                "must be times of shape (K,) and forces of shape (K, 3), got {:?} and {:?}",
                times.shape(),
                view.shape()
            ),
        ));
    }
    let schedule: Vec<(f64, Vector3<f64>)> = (0..k)
        .map(|i| {
            (
                times[i],
                Vector3::new(view[[i, 0]], view[[i, 1]], view[[i, 2]]),
            )
        })
        .collect();
    leg_sim::check_foot_force(&schedule)
        .map_err(|e| argument_error("foot_force", format!("is not valid: {e}")))?;
    Ok(schedule)
}

/// The `ground` argument: a mapping of the ground's fields (`depth` required), validated.
fn ground(value: &Bound<'_, PyAny>) -> PyResult<Ground> {
    let params: GroundParams = crate::params::read_mapping("ground", value)?;
    Ground::new(params).map_err(|e| argument_error_text("ground", format!("ground.{e}")))
}

/// The closed loop of leg-sim: returns a dict of `t` (M,) and `q`, `qd`, `tau`, `q_des`
/// (M, 3), sampled at every control tick including t = 0 (M = round(duration · rate) + 1),
/// and with a `ground` its force on the foot, `contact_force` (M, 3).
#[pyfunction]
#[pyo3(signature = (leg, q0, q_des, duration, kp, kd, *, qd_des=None, qdd_des=None, qd0=None,
    plant="full", controller, internal_model="full", rate=1000.0, substeps=10,
    ground=None, integrator="rk4", progress=None, foot_force=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_raw<'py>(
    py: Python<'py>,
    leg: &Bound<'py, PyAny>,
    q0: &Bound<'py, PyAny>,
    q_des: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    kp: &Bound<'py, PyAny>,
    kd: &Bound<'py, PyAny>,
    qd_des: Option<&Bound<'py, PyAny>>,
    qdd_des: Option<&Bound<'py, PyAny>>,
    qd0: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::args::plant)] plant: &str,
    controller: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = crate::args::internal_model)] internal_model: &str,
    #[pyo3(from_py_with = crate::args::rate)] rate: f64,
    #[pyo3(from_py_with = crate::args::substeps)] substeps: u32,
    ground: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::args::integrator)] integrator: &str,
    progress: Option<&Bound<'py, PyAny>>,
    foot_force: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ground = ground.map(self::ground).transpose()?;
    let schedule = foot_force
        .map(self::foot_force)
        .transpose()?
        .unwrap_or_default();
    let leg = &instance::<Leg>("leg", "Leg", leg)?.get().inner;
    let duration = float("duration", duration)?;
    let plant_model: Model = parse("plant", plant)?;
    let internal: Model = parse("internal_model", internal_model)?;
    let config =
        LoopConfig::new(rate, self::integrator(integrator, substeps)?).map_err(loop_error)?;
    let ticks = config.ticks(duration).map_err(loop_error)?;
    let gains = leg_sim::control::Gains {
        kp: vector("kp", kp)?.into(),
        kd: vector("kd", kd)?.into(),
    };
    let start = State {
        q: vector("q0", q0)?,
        qd: qd0.map_or(Ok(Vector3::zeros()), |v| vector("qd0", v))?,
    };
    // The envelope a run must stay in, which the CLI applies to a scenario's initial state.
    leg_sim::check_initial(&start).map_err(|e| {
        let argument = if e.what == "q" { "q0" } else { "qd0" };
        argument_error_text(
            argument,
            format!("{argument}{}", e.to_string().trim_start_matches(e.what)),
        )
    })?;
    let reference = reference(q_des, qd_des, qdd_des, ticks, rate)?;
    if let Some(p) = progress
        && !p.is_callable()
    {
        return Err(crate::errors::type_error(
            "progress",
            format!(
                "must be callable as progress(done, total), got {}",
                crate::args::described(p)
            ),
        ));
    }
    let plant = Plant {
        ground,
        foot_force: &schedule,
        ..Plant::unloaded(leg, plant_model)
    };
    let python_law =
        Some(controller).filter(|c| !c.is_instance_of::<PyString>() && c.is_callable());
    let run = if let Some(function) = python_law {
        let cancel = AtomicBool::new(false);
        let guard = Guard::new(Limits::of(leg), Vector3::from(gains.kd))
            .map_err(|e| leg_error(&e, "kd"))?;
        let law = PythonLaw {
            function: function.clone(),
            t: Cell::new(0.0),
            error: RefCell::new(None),
            cancel: &cancel,
        };
        let guarded = Guarded::from_parts(law, guard);
        let every = (ticks / 100).max(1);
        let run = leg_sim::simulate_until(
            &plant,
            &guarded,
            |k, t| {
                let law = guarded.law();
                law.t.set(t);
                // The last tick's report is the one after the run, once.
                if let Some(p) = progress
                    && k % every == 0
                    && k < ticks
                    && law.error.borrow().is_none()
                    && let Err(e) = p.call1((k, ticks))
                {
                    *law.error.borrow_mut() = Some(e);
                    law.cancel.store(true, Ordering::Relaxed);
                }
                reference.at(t)
            },
            start,
            ticks,
            config,
            &cancel,
        );
        if let Some(e) = guarded.law().error.take() {
            return Err(e);
        }
        run
    } else {
        let kind: ControllerKind = parse("controller", crate::args::controller(controller)?)?;
        let law = kind
            .build(leg, internal, &gains)
            .map_err(|e| leg_error(&e, "kp"))?; // names kp[j] or kd[j]
        let done = AtomicUsize::new(0);
        // The last tick's report is the one after the run, once.
        let report = || match progress {
            Some(p) if done.load(Ordering::Relaxed) < ticks => {
                p.call1((done.load(Ordering::Relaxed), ticks)).map(drop)
            }
            _ => Ok(()),
        };
        // On a worker thread, so that Ctrl-C (polled here every 20 ms) stops it at a tick.
        crate::interrupt::run_interruptibly_reporting(py, report, |cancel| {
            leg_sim::simulate_until(
                &plant,
                &law,
                |k, t| {
                    done.store(k, Ordering::Relaxed);
                    reference.at(t)
                },
                start,
                ticks,
                config,
                cancel,
            )
        })?
    };
    // The last report is where the run got to: a run that diverged is abandoned there, not
    // shown finished.
    if let Some(p) = progress {
        p.call1((run.t.len().saturating_sub(1), ticks))?;
    }
    match run.stopped {
        Some(stop @ leg_sim::simulate::Stop::Memory { .. }) => {
            return Err(memory_error(
                "duration",
                format!("makes a run too long: {stop}"),
            ));
        }
        Some(stop) => return Err(pyo3::exceptions::PyRuntimeError::new_err(stop.to_string())),
        None => {}
    }
    let out = PyDict::new(py);
    out.set_item("t", PyArray1::from_vec(py, run.t))?;
    out.set_item("q", rows_out(py, "duration", run.q)?)?;
    out.set_item("qd", rows_out(py, "duration", run.qd)?)?;
    out.set_item("tau", rows_out(py, "duration", run.tau)?)?;
    out.set_item("q_des", rows_out(py, "duration", run.q_des)?)?;
    if ground.is_some() {
        out.set_item(
            "contact_force",
            rows_out(py, "duration", run.contact_force)?,
        )?;
    }
    Ok(out)
}
