//! The closed loop of leg-sim from Python.

use leg_dynamics::nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::{ArrayArg, Rows, rows_out, vector};
use crate::errors::{parse, value_error};
use crate::leg::Leg;

/// The closed loop of leg-sim from Python: returns `(t, q, qd, tau, q_des)`, sampled at every
/// control tick including t = 0 (M = round(duration · rate) + 1 rows).
#[pyfunction]
#[pyo3(signature = (leg, q0, q_des, duration, kp, kd, *, qd0=None, model="full", controller="pd",
    internal_model="full", rate=1000.0, substeps=10))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn simulate_raw<'py>(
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
    use leg_dynamics::control::{
        ComputedTorque, ComputedTorqueGains, Feedforward, JointReference, Pd, PdGains, PdGravity,
    };
    use leg_sim::scenario::AnyController;

    let plant_model: leg_dynamics::Model = parse("model", model)?;
    let internal: leg_dynamics::Model = parse("internal_model", internal_model)?;
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "rate must be a positive, finite number of Hz, got {rate}"
        )));
    }
    if !(duration >= 0.0 && duration.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "duration must be a non-negative, finite number of s, got {duration}"
        )));
    }
    let substeps = u32::try_from(substeps)
        .ok()
        .filter(|n| *n >= 1)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "substeps must be an integer from 1 to 2^32 - 1, got {substeps}"
            ))
        })?;
    if duration * rate > leg_sim::MAX_TICKS as f64 {
        return Err(PyValueError::new_err(format!(
            "duration * rate = {} ticks is more than the {} a run may have",
            duration * rate,
            leg_sim::MAX_TICKS
        )));
    }
    let gains = PdGains::new(vector("kp", &kp)?, vector("kd", &kd)?).map_err(value_error)?;
    let start = leg_sim::State {
        q: vector("q0", &q0)?,
        qd: match &qd0 {
            Some(v) => vector("qd0", v)?,
            None => Vector3::zeros(),
        },
    };
    let ticks = (duration * rate).round() as usize;
    let reference = Rows::from_array("q_des", &q_des)?;
    if reference.batch && reference.len() != ticks + 1 {
        return Err(PyValueError::new_err(format!(
            "q_des has {} rows but the run has {} ticks (round(duration * rate) + 1)",
            reference.len(),
            ticks + 1
        )));
    }
    let l = leg.inner;
    let law = match controller {
        "pd" => AnyController::Pd(Pd::new(&l, gains)),
        "pd_gravity" => AnyController::PdGravity(PdGravity::new(&l, internal, gains)),
        "feedforward" => AnyController::Feedforward(Feedforward::new(&l, internal, gains)),
        "computed_torque" => {
            let gains = ComputedTorqueGains::new(*gains.kp(), *gains.kd()).map_err(value_error)?;
            AnyController::ComputedTorque(ComputedTorque::new(&l, internal, gains))
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "controller must be \"pd\", \"pd_gravity\", \"feedforward\" or \"computed_torque\", got {other:?}"
            )));
        }
    };
    let config = leg_sim::LoopConfig {
        rate,
        integrator: leg_sim::Integrator::Rk4 { substeps },
    };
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
    Ok((
        PyArray1::from_vec(py, run.t.clone()).into_any(),
        rows_out(py, &run.q)?,
        rows_out(py, &run.qd)?,
        rows_out(py, &run.tau)?,
        rows_out(py, &run.q_des)?,
    ))
}
