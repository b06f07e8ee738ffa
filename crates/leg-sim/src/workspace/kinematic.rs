//! Kinematic workspaces by inverse analysis (Eqs. 26–27, Fig. 3): a sample is inside when
//! inverse kinematics (the preset's knee branch) finds angles within the joint limits and
//! the leg hits neither the platform nor the ground, adjacent feet keep apart and, for a
//! leg's own workspace, the foot can reach [`REQUIRED_SPEED`] and
//! [`REQUIRED_ACCELERATION`] in every direction. Inside, the margin is Eq. 27's least
//! component of `Δq_max = q_max − q` and `Δq_min = q − q_min` (rad): zero on a frontier
//! bounded by a joint.

use std::sync::atomic::AtomicBool;

use indicatif::ProgressBar;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, KneeBend, LegError, LegId, MIN_FOOT_SEPARATION, Quadruped};
use serde::Serialize;

use super::{Bound, Grid, SamplesError, nominal_pose, sample_count, take_samples};

/// The foot speed a leg must reach in every direction (m/s).
pub const REQUIRED_SPEED: f64 = 0.3;

/// The foot acceleration from rest a leg must reach in every direction (m/s²).
pub const REQUIRED_ACCELERATION: f64 = 3.0;

/// A leg whose foot is at a target: its angles, Eq. 27's least margin (rad) and the joint
/// limit at that margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegStance {
    /// Joint angles (rad).
    pub q: Vector3<f64>,
    /// The least joint-limit margin (rad, ≥ 0).
    pub margin: f64,
    /// The joint limit at that margin.
    pub nearest: Bound,
}

/// Leg `leg` of `quad` with its foot at `foot_h` (m, in H) under `pose`: inverse
/// kinematics within the joint limits, then interference with the platform and the ground.
///
/// # Errors
/// The [`Bound`] violated: a joint limit, the reach, the platform or the ground.
pub fn leg_stance(
    quad: &Quadruped<f64>,
    leg: LegId,
    pose: &BodyPose<f64>,
    foot_h: &Vector3<f64>,
) -> Result<LegStance, Bound> {
    let name = leg.name();
    let q = match quad.leg().inverse_kinematics(foot_h, KneeBend::Positive) {
        Ok(q) => q,
        Err(LegError::BeyondJointLimit {
            joint,
            value,
            upper,
            ..
        }) => {
            return Err(Bound::JointLimit {
                leg: name,
                joint,
                upper: value > upper,
            });
        }
        Err(_) => return Err(Bound::Unreachable { leg: name }),
    };
    let p = quad.leg().params();
    let mut margin = f64::INFINITY;
    let mut nearest = Bound::JointLimit {
        leg: name,
        joint: 0,
        upper: true,
    };
    for joint in 0..3 {
        for (slack, upper) in [
            (p.joint_upper[joint] - q[joint], true),
            (q[joint] - p.joint_lower[joint], false),
        ] {
            if slack < margin {
                margin = slack;
                nearest = Bound::JointLimit {
                    leg: name,
                    joint,
                    upper,
                };
            }
        }
    }
    let interference = quad.interference(leg, pose, &q);
    if interference.platform {
        return Err(Bound::Platform { leg: name });
    }
    // A knee touching the ground is clear; a clearance that is not a number is not.
    if !(interference.knee_clearance >= 0.0) {
        return Err(Bound::Ground { leg: name });
    }
    Ok(LegStance { q, margin, nearest })
}

/// One sample of a workspace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// The sampled point (m): the body's position in W, or the foot's in H.
    pub position: [f64; 3],
    /// The body's yaw (rad; 0 for a leg's workspace).
    pub yaw: f64,
    /// Inside the workspace.
    pub inside: bool,
    /// The violated constraint outside, the nearest joint limit inside.
    pub bound: Bound,
    /// Eq. 27's least joint-limit margin (rad) inside; NaN outside.
    pub margin: f64,
}

/// A workspace over a grid (and, for the robot, a list of yaws).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Workspace {
    /// The grid of positions.
    pub grid: Grid,
    /// The body yaws sampled (rad): `[0]` for a leg's workspace.
    pub yaws: Vec<f64>,
    /// Every sample, yaw by yaw, each yaw's in grid order.
    pub samples: Vec<Sample>,
}

impl Workspace {
    /// The samples of yaw number `yaw`.
    pub fn at_yaw(&self, yaw: usize) -> &[Sample] {
        let n = self.grid.len();
        self.samples.get(yaw * n..(yaw + 1) * n).unwrap_or(&[])
    }

    /// The volume of the workspace at yaw number `yaw` (m³): inside samples times the cell
    /// volume.
    pub fn volume(&self, yaw: usize) -> f64 {
        let inside = self.at_yaw(yaw).iter().filter(|s| s.inside).count();
        inside as f64 * self.grid.cell_volume()
    }

    /// The frontier at yaw number `yaw`: the indices of inside samples with an outside
    /// neighbour.
    pub fn frontier(&self, yaw: usize) -> Vec<usize> {
        let samples = self.at_yaw(yaw);
        (0..samples.len())
            .filter(|&i| samples[i].inside && self.grid.neighbours(i).any(|j| !samples[j].inside))
            .collect()
    }

    /// Whether an inside sample lies on the grid's boundary at yaw number `yaw`: the grid
    /// does not enclose the workspace and its volume is a lower bound.
    pub fn touches_boundary(&self, yaw: usize) -> bool {
        let samples = self.at_yaw(yaw);
        (0..samples.len()).any(|i| samples[i].inside && self.grid.on_boundary(i))
    }
}

/// The robot's kinematic workspace (Fig. 3): the body positions of `grid` (m, in W), at each
/// yaw of `yaws` (rad, level body), for which all four legs reach `feet` (m, in W, fixed on
/// the ground) within their joint limits without interference, the platform above the
/// ground. Progress goes to `progress`, its length set to the samples' count (positions
/// times yaws).
///
/// # Errors
/// [`SamplesError::TooMany`] for more than [`super::MAX_GRID_POINTS`] samples,
/// [`SamplesError::Memory`] if their memory cannot be reserved; both before any work.
pub fn robot_workspace(
    quad: &Quadruped<f64>,
    feet: &[Vector3<f64>; 4],
    grid: &Grid,
    yaws: &[f64],
    progress: &ProgressBar,
) -> Result<Workspace, SamplesError> {
    let never = AtomicBool::new(false);
    robot_workspace_until(quad, feet, grid, yaws, progress, &never)
        .map(|done| done.unwrap_or_else(|| unreachable!("never cancelled")))
}

/// [`robot_workspace`], giving `Ok(None)` if `cancel` is set (by another thread) before it
/// returns: the samples not yet started are skipped.
pub fn robot_workspace_until(
    quad: &Quadruped<f64>,
    feet: &[Vector3<f64>; 4],
    grid: &Grid,
    yaws: &[f64],
    progress: &ProgressBar,
    cancel: &AtomicBool,
) -> Result<Option<Workspace>, SamplesError> {
    let (separation, (a, b)) = quad.adjacent_feet_distance(feet);
    let feet_clear = separation >= MIN_FOOT_SEPARATION;
    let n = grid.len();
    let total = sample_count(grid, yaws.len())?;
    let samples = take_samples(total, KINEMATIC_CHUNK, progress, cancel, |index| {
        let (yaw, point) = (yaws[index / n], grid.point(index % n));
        let pose = BodyPose::new(point, Vector3::new(0.0, 0.0, yaw));
        let outcome = if feet_clear {
            robot_stance(quad, &pose, feet)
        } else {
            Err(Bound::Feet {
                leg: a.name(),
                other: b.name(),
            })
        };
        sample(point, yaw, outcome)
    })?;
    Ok(samples.map(|samples| Workspace {
        grid: *grid,
        yaws: yaws.to_vec(),
        samples,
    }))
}

/// Kinematic samples between two looks at the cancel flag: about a microsecond each.
const KINEMATIC_CHUNK: usize = 1024;

/// The least margin over the four legs standing on `feet` (W) under `pose`, or the first
/// violated bound.
fn robot_stance(
    quad: &Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
) -> Result<(f64, Bound), Bound> {
    if !(quad.platform_clearance(pose) >= 0.0) {
        return Err(Bound::Body);
    }
    let stance = |leg: LegId| {
        let foot_h = quad.foot_in_hip(leg, pose, &leg.of(feet));
        leg_stance(quad, leg, pose, &foot_h)
    };
    let [first, rest @ ..] = LegId::ALL;
    let mut least = stance(first)?;
    for leg in rest {
        let next = stance(leg)?;
        if next.margin < least.margin {
            least = next;
        }
    }
    Ok((least.margin, least.nearest))
}

fn sample(point: Vector3<f64>, yaw: f64, outcome: Result<(f64, Bound), Bound>) -> Sample {
    let position = [point.x, point.y, point.z];
    match outcome {
        Ok((margin, bound)) => Sample {
            position,
            yaw,
            inside: true,
            bound,
            margin,
        },
        Err(bound) => Sample {
            position,
            yaw,
            inside: false,
            bound,
            margin: f64::NAN,
        },
    }
}

/// Leg `leg`'s kinematic workspace: the foot positions of `grid` (m, in H) that it reaches
/// within its joint limits, with the body in the nominal pose ([`nominal_pose`]) and the
/// other feet at the nominal stance, clear of the platform, the ground and the other feet,
/// and with at least [`REQUIRED_SPEED`] and [`REQUIRED_ACCELERATION`] in every direction
/// (the joint speed and torque limits of `quad`).
///
/// # Errors
/// [`SamplesError::TooMany`] for a grid of more than [`super::MAX_GRID_POINTS`] points,
/// [`SamplesError::Memory`] if the samples' memory cannot be reserved; both before any
/// work.
pub fn leg_workspace(
    quad: &Quadruped<f64>,
    leg: LegId,
    grid: &Grid,
    progress: &ProgressBar,
) -> Result<Workspace, SamplesError> {
    let never = AtomicBool::new(false);
    leg_workspace_until(quad, leg, grid, progress, &never)
        .map(|done| done.unwrap_or_else(|| unreachable!("never cancelled")))
}

/// [`leg_workspace`], giving `Ok(None)` if `cancel` is set (by another thread) before it
/// returns: the points not yet started are skipped.
pub fn leg_workspace_until(
    quad: &Quadruped<f64>,
    leg: LegId,
    grid: &Grid,
    progress: &ProgressBar,
    cancel: &AtomicBool,
) -> Result<Option<Workspace>, SamplesError> {
    let pose = nominal_pose(quad);
    let nominal_feet = quad.nominal_feet(&pose);
    let under = quad.leg_under(leg, &pose);
    let total = sample_count(grid, 1)?;
    let samples = take_samples(total, KINEMATIC_CHUNK, progress, cancel, |index| {
        let foot_h = grid.point(index);
        let outcome = leg_stance(quad, leg, &pose, &foot_h).and_then(|stance| {
            let mut feet = nominal_feet;
            feet[leg.index()] = quad.foot_in_world(leg, &pose, &stance.q);
            let (separation, (a, b)) = quad.adjacent_feet_distance(&feet);
            if !(separation >= MIN_FOOT_SEPARATION) {
                return Err(Bound::Feet {
                    leg: a.name(),
                    other: b.name(),
                });
            }
            let name = leg.name();
            let leg_model = under
                .as_ref()
                .map_err(|_| Bound::Unreachable { leg: name })?;
            let at = leg_model.at(&stance.q);
            // Each requirement is met at its value ("at least").
            if !(at.velocity_capability(&quad.params().joint_speed_limit) >= REQUIRED_SPEED) {
                return Err(Bound::Speed { leg: name });
            }
            if !(at.acceleration_capability(&leg_model.params().torque_limit)
                >= REQUIRED_ACCELERATION)
            {
                return Err(Bound::Acceleration { leg: name });
            }
            Ok((stance.margin, stance.nearest))
        });
        sample(foot_h, 0.0, outcome)
    })?;
    Ok(samples.map(|samples| Workspace {
        grid: *grid,
        yaws: vec![0.0],
        samples,
    }))
}
