//! `to_mjcf` and `to_urdf`: a leg or the quadruped as a model file (docs/model.md §20),
//! written by leg-sim.

use pyo3::prelude::*;

use crate::args::described;
use crate::errors::type_error;
use crate::leg::Leg;
use crate::quadruped::Quadruped;

/// Which model a Python object is.
enum Model<'a> {
    Leg(&'a leg_dynamics::Leg<f64>),
    Quadruped(&'a leg_dynamics::Quadruped<f64>),
}

fn which_model<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<Model<'a>> {
    if let Ok(leg) = obj.cast::<Leg>() {
        return Ok(Model::Leg(&leg.get().inner));
    }
    if let Ok(quad) = obj.cast::<Quadruped>() {
        return Ok(Model::Quadruped(&quad.get().inner));
    }
    Err(type_error(
        "model",
        format!(
            "must be a pyquadleg.Leg or a pyquadleg.Quadruped, got {}",
            described(obj)
        ),
    ))
}

/// The leg (hip fixed at the origin, gravity its `g`) or the quadruped (body on a free
/// joint, the ground, motors and a `stance` keyframe) as an MJCF model for MuJoCo, in the
/// project's frames and joint angles. Raises `ArgumentTypeError` for anything else.
#[pyfunction]
pub fn to_mjcf(model: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(match which_model(model)? {
        Model::Leg(leg) => leg_sim::model_files::leg_mjcf(leg),
        Model::Quadruped(quad) => leg_sim::model_files::quadruped_mjcf(quad),
    })
}

/// The leg (root link `hip`) or the quadruped (root link `body`) as a URDF robot, in the
/// project's frames and joint angles. URDF has no gravity and no rotor inertia: set them in
/// the loading tool (Pinocchio: `model.gravity`, `model.armature`). Raises
/// `ArgumentTypeError` for anything else.
#[pyfunction]
pub fn to_urdf(model: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(match which_model(model)? {
        Model::Leg(leg) => leg_sim::model_files::leg_urdf(leg),
        Model::Quadruped(quad) => leg_sim::model_files::quadruped_urdf(quad),
    })
}
