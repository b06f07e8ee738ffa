//! The closed loop of leg-sim from Python: the same constructors a scenario file goes
//! through (loop timing, controller, reference), on numpy arrays.

use leg_dynamics::Model;
use leg_dynamics::nalgebra::Vector3;
use leg_sim::{
    ControllerKind, Ground, GroundParams, Integrator, LoopConfig, LoopError, Plant, Reference,
    State,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{float, instance};
use crate::arrays::{Rows, array, row_count, rows_out, vector};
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
    model="full", controller="pd", internal_model="full", rate=1000.0, substeps=10,
    ground=None))]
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
    #[pyo3(from_py_with = crate::args::model)] model: &str,
    #[pyo3(from_py_with = crate::args::controller)] controller: &str,
    #[pyo3(from_py_with = crate::args::internal_model)] internal_model: &str,
    #[pyo3(from_py_with = crate::args::rate)] rate: f64,
    #[pyo3(from_py_with = crate::args::substeps)] substeps: u32,
    ground: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ground = ground.map(self::ground).transpose()?;
    let leg = &instance::<Leg>("leg", "Leg", leg)?.get().inner;
    let duration = float("duration", duration)?;
    let plant_model: Model = parse("model", model)?;
    let kind: ControllerKind = parse("controller", controller)?;
    let internal: Model = parse("internal_model", internal_model)?;
    let config = LoopConfig::new(rate, Integrator::Rk4 { substeps }).map_err(loop_error)?;
    let ticks = config.ticks(duration).map_err(loop_error)?;
    let gains = leg_sim::control::Gains {
        kp: vector("kp", kp)?.into(),
        kd: vector("kd", kd)?.into(),
    };
    let law = kind
        .build(leg, internal, &gains)
        .map_err(|e| leg_error(&e, "kp"))?; // names kp[j] or kd[j]
    let start = State {
        q: vector("q0", q0)?,
        qd: qd0.map_or(Ok(Vector3::zeros()), |v| vector("qd0", v))?,
    };
    let reference = reference(q_des, qd_des, qdd_des, ticks, rate)?;
    // On a worker thread, so that Ctrl-C (polled here every 20 ms) stops it at a tick.
    let run = crate::interrupt::run_interruptibly(py, |cancel| {
        let plant = Plant {
            ground,
            ..Plant::unloaded(leg, plant_model)
        };
        leg_sim::simulate_until(
            &plant,
            &law,
            |_, t| reference.at(t),
            start,
            ticks,
            config,
            cancel,
        )
    })?;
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
