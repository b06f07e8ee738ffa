//! The static workspace (Eqs. 28–29, Fig. 4): the body positions of the kinematic workspace
//! at which the stance feet can hold the robot, for all four feet and for each three, with
//! the interval of factors on the weight that the feet can hold: with a least normal force
//! `f_min > 0` it can start above 1 (a weight too light to press every foot down), so a pose
//! is inside where the actual weight, the factor 1, is in the interval.

use std::sync::atomic::AtomicBool;

use indicatif::ProgressBar;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, LegId, Quadruped};
use serde::Serialize;

use super::kinematic::leg_stance;
use super::{Grid, SamplesError, sample_count, take_samples};
use crate::forces::{ConeModel, Load, load_interval, stance_problem};

/// The stance sets of the static workspace: all four feet, then each tripod (the named leg
/// lifted).
pub const STANCES: [(&str, [bool; 4]); 5] = [
    ("all", [true; 4]),
    ("no FR", [false, true, true, true]),
    ("no FL", [true, false, true, true]),
    ("no HR", [true, true, false, true]),
    ("no HL", [true, true, true, false]),
];

/// One body position of the static workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticSample {
    /// The body's position in W (m).
    pub position: [f64; 3],
    /// Inside the kinematic workspace.
    pub reachable: bool,
    /// Per stance set of [`STANCES`], whether its feet hold the robot's actual weight (the
    /// factor 1 is in `[least_loads, margins]`): inside the static workspace.
    pub held: Vec<bool>,
    /// Per stance set, the least factor on the robot's weight that its feet can hold;
    /// `None` where no load can be held or the pose is unreachable.
    pub least_loads: Vec<Option<f64>>,
    /// Per stance set of [`STANCES`], the load margin: the largest factor on the robot's
    /// weight that its feet can hold; `None` where no load can be held or the pose is
    /// unreachable.
    pub margins: Vec<Option<f64>>,
    /// Per stance set, the constraints binding at the least factor.
    pub least_binding: Vec<Vec<String>>,
    /// Per stance set, the constraints binding at that margin (`"FR torque q2 +"`, `"HL friction"`, …).
    pub binding: Vec<Vec<String>>,
}

/// One stance set's answer: held, least factor, margin, and the bindings at each.
type StanceAnswer = (bool, Option<f64>, Option<f64>, Vec<String>, Vec<String>);

/// Static samples between two looks at the cancel flag: each solves up to ten conic
/// programs, about half a millisecond.
const STATIC_CHUNK: usize = 16;

/// The static workspace over `grid` (body positions, level, in W), feet fixed at `feet` (W).
///
/// # Errors
/// [`SamplesError::TooMany`] for a grid of more than [`super::MAX_GRID_POINTS`] points,
/// [`SamplesError::Memory`] if the samples' memory cannot be reserved; both before any
/// work. (Each sample's margins and binding constraints are allocated as it is taken.)
pub fn static_workspace(
    quad: &Quadruped<f64>,
    feet: &[Vector3<f64>; 4],
    grid: &Grid,
    cone: ConeModel,
    progress: &ProgressBar,
) -> Result<Vec<StaticSample>, SamplesError> {
    let never = AtomicBool::new(false);
    static_workspace_until(quad, feet, grid, cone, progress, &never)
        .map(|done| done.unwrap_or_else(|| unreachable!("never cancelled")))
}

/// [`static_workspace`], giving `Ok(None)` if `cancel` is set (by another thread) before it
/// returns: the points not yet started are skipped.
///
/// # Errors
/// As [`static_workspace`].
pub fn static_workspace_until(
    quad: &Quadruped<f64>,
    feet: &[Vector3<f64>; 4],
    grid: &Grid,
    cone: ConeModel,
    progress: &ProgressBar,
    cancel: &AtomicBool,
) -> Result<Option<Vec<StaticSample>>, SamplesError> {
    let total = sample_count(grid, 1)?;
    take_samples(total, STATIC_CHUNK, progress, cancel, |index| {
        let point = grid.point(index);
        let pose = BodyPose::level(point);
        let position = [point.x, point.y, point.z];
        let unreachable = || StaticSample {
            position,
            reachable: false,
            held: vec![false; STANCES.len()],
            least_loads: vec![None; STANCES.len()],
            margins: vec![None; STANCES.len()],
            least_binding: vec![Vec::new(); STANCES.len()],
            binding: vec![Vec::new(); STANCES.len()],
        };
        let mut q = [Vector3::zeros(); 4];
        for ((leg, foot_w), out) in LegId::ALL.iter().zip(feet).zip(q.iter_mut()) {
            let foot_h = quad.foot_in_hip(*leg, &pose, foot_w);
            match leg_stance(quad, *leg, &pose, &foot_h) {
                Ok(stance) => *out = stance.q,
                Err(_) => return unreachable(),
            }
        }
        let names = |b: &[crate::forces::Binding]| b.iter().map(ToString::to_string).collect();
        let answers: Vec<StanceAnswer> = STANCES
            .iter()
            .map(|(_, stance)| {
                stance_problem(quad, &pose, &q, *stance, Load::NONE)
                    .ok()
                    .and_then(|problem| load_interval(&problem, cone).ok())
                    .map_or((false, None, None, Vec::new(), Vec::new()), |i| {
                        (
                            i.holds(1.0),
                            i.least,
                            i.greatest,
                            names(&i.least_binding),
                            names(&i.greatest_binding),
                        )
                    })
            })
            .collect();
        let mut sample = StaticSample {
            position,
            reachable: true,
            held: Vec::with_capacity(STANCES.len()),
            least_loads: Vec::with_capacity(STANCES.len()),
            margins: Vec::with_capacity(STANCES.len()),
            least_binding: Vec::with_capacity(STANCES.len()),
            binding: Vec::with_capacity(STANCES.len()),
        };
        for (held, least, margin, least_binding, binding) in answers {
            sample.held.push(held);
            sample.least_loads.push(least);
            sample.margins.push(margin);
            sample.least_binding.push(least_binding);
            sample.binding.push(binding);
        }
        sample
    })
}
