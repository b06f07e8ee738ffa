//! Table 1 as requirements (`docs/model.md` §19): the foot's displacement box around the
//! nominal stance and the 0.10 m lift in the leg's kinematic workspace, Table 1's foot loads
//! over the box within the torque limits and the friction cone, the torque each joint needs
//! (actuator sizing), and the share of legs within Table 1's ± 10 % that pass.
//!
//! The box and the loads are along the leg's own axes (its hip frame H): longitudinal `x_H`,
//! lateral `y_H`, vertical `z_H` (toward the ground). The box is sampled on a 9 × 7 × 7 grid,
//! corners included; each load is applied with either sign of its horizontal components.

use indicatif::{ParallelProgressIterator, ProgressBar};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{LegError, LegId, LegParams, Quadruped, QuadrupedParams};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::kinematic::{REQUIRED_ACCELERATION, REQUIRED_SPEED, leg_stance};
use super::{Grid, nominal_pose};
use crate::study::montecarlo::{Spread, TABLE1_TOLERANCE, sample_around};

/// Half the displacement box (m): Table 1's 0.08 m longitudinal, 0.05 m lateral and 0.06 m
/// vertical travel.
pub const BOX_HALF: [f64; 3] = [0.04, 0.025, 0.03];

/// Table 1's lift of the foot (m).
pub const LIFT: f64 = 0.10;

/// Table 1's foot loads as masses (kg): longitudinal, lateral, supporting.
pub const LOAD_MASSES: [f64; 3] = [1.0, 0.5, 4.5];

/// Points per axis of the box's grid.
const BOX_POINTS: [usize; 3] = [9, 7, 7];

/// One requirement's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirement {
    /// What is required.
    pub name: &'static str,
    /// Met.
    pub pass: bool,
    /// The least slack over the points checked (in `unit`; negative: how far it fails).
    pub margin: f64,
    /// The margin's unit.
    pub unit: &'static str,
    /// Where the margin is least, or what fails.
    pub detail: String,
}

/// The Table 1 report of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table1Report {
    /// The requirements, in the order of the module docs.
    pub requirements: Vec<Requirement>,
    /// The largest torque each joint needs over the box under Table 1's loads (N m):
    /// actuator sizing.
    pub sizing: [f64; 3],
    /// The torque limits it is checked against (N m).
    pub torque_limit: [f64; 3],
    /// The foot positions checked (box grid points and lift points).
    pub points: usize,
}

impl Table1Report {
    /// Every requirement is met.
    pub fn pass(&self) -> bool {
        self.requirements.iter().all(|r| r.pass)
    }
}

/// The largest factor [`check`] may scale a Table 1 load by: 10⁶ makes a load of tonnes,
/// beyond any leg, and keeps the sizing torques finite (10³⁰⁸ overflows them to ∞).
pub const MAX_LOAD_SCALE: f64 = 1e6;

/// A `load_scale` component that is not a factor from 0 to [`MAX_LOAD_SCALE`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadScaleError {
    /// The component: 0 (x), 1 (y) or 2 (z).
    pub axis: usize,
    /// The offending value.
    pub value: f64,
}

impl std::fmt::Display for LoadScaleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // `{:?}`: a float's shortest form (1e308, not 309 digits).
        write!(
            f,
            "load_scale[{}] must be a factor from 0 to {MAX_LOAD_SCALE:e}, got {:?}",
            self.axis, self.value
        )
    }
}

impl std::error::Error for LoadScaleError {}

/// Whether `scale` is a valid `load_scale` of [`check`]: each component from 0 to
/// [`MAX_LOAD_SCALE`].
///
/// # Errors
/// [`LoadScaleError`] naming the first component out of range (or NaN).
pub fn check_load_scale(scale: [f64; 3]) -> Result<(), LoadScaleError> {
    match scale
        .iter()
        .position(|s| !(0.0..=MAX_LOAD_SCALE).contains(s))
    {
        Some(axis) => Err(LoadScaleError {
            axis,
            value: scale[axis],
        }),
        None => Ok(()),
    }
}

/// The Table 1 loads on the foot (N, in H: the ground's force on it) for the gravity
/// magnitude `g`, scaled by `scale` per component: [`LOAD_MASSES`] times `g` along x, y and
/// up, each horizontal one either way (x and y signs `++`, `+−`, `−+`, `−−`).
pub fn foot_loads(g: f64, scale: [f64; 3]) -> [Vector3<f64>; 4] {
    let [x, y, z] = [0, 1, 2].map(|k| LOAD_MASSES[k] * scale[k] * g);
    [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .map(|(sx, sy)| Vector3::new(sx * x, sy * y, -z))
}

/// Checks Table 1's requirements on `quad`'s leg (FR; the four are identical), with loads
/// scaled per component by `load_scale` (1 for Table 1's own; see [`check_load_scale`]).
pub fn check(quad: &Quadruped<f64>, load_scale: [f64; 3]) -> Table1Report {
    let leg = LegId::FR;
    let pose = nominal_pose(quad);
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let grid = Grid::around(nominal, BOX_HALF, BOX_POINTS).expect("a fixed, finite box");
    let box_points: Vec<Vector3<f64>> = (0..grid.len()).map(|i| grid.point(i)).collect();
    let lift_points: Vec<Vector3<f64>> = (0..=10)
        .map(|k| nominal - Vector3::new(0.0, 0.0, LIFT * f64::from(k) / 10.0))
        .collect();
    let under = quad
        .leg_under(leg, &pose)
        .expect("the nominal pose is finite");
    let speed_limit = quad.params().joint_speed_limit;
    let tau = quad.leg().params().torque_limit;
    let g = quad.params().gravity.norm();
    let loads = foot_loads(g, load_scale);

    let mut reach = Least::new(
        "the displacement box within the joint limits, clear of body and ground",
        "rad",
    );
    let mut speed = Least::new(
        "foot speed >= 0.3 m/s in every direction over the box",
        "m/s",
    );
    let mut accel = Least::new(
        "foot acceleration >= 3 m/s^2 in every direction over the box",
        "m/s^2",
    );
    let mut lift = Least::new(
        "the 0.10 m lift within the joint limits, clear of body and ground",
        "rad",
    );
    let mut sizing = [0.0f64; 3];
    let mut sizing_at = [String::new(), String::new(), String::new()];
    let at_point = |p: &Vector3<f64>| format!("foot ({:.3}, {:.3}, {:.3}) m", p.x, p.y, p.z);
    for p in &box_points {
        match leg_stance(quad, leg, &pose, p) {
            Err(bound) => reach.fail(format!("{} at {}", bound, at_point(p))),
            Ok(stance) => {
                reach.offer(stance.margin, || {
                    format!("{} at {}", stance.nearest, at_point(p))
                });
                let at = under.at(&stance.q);
                let s_v = at.velocity_capability(&speed_limit);
                speed.offer(s_v - REQUIRED_SPEED, || {
                    format!("{s_v:.3} m/s at {}", at_point(p))
                });
                let s_a = at.acceleration_capability(&tau);
                accel.offer(s_a - REQUIRED_ACCELERATION, || {
                    format!("{s_a:.2} m/s^2 at {}", at_point(p))
                });
                for f in &loads {
                    let u = at.static_torque(f);
                    for j in 0..3 {
                        if u[j].abs() > sizing[j] {
                            sizing[j] = u[j].abs();
                            sizing_at[j] = format!(
                                "{} with load ({:.1}, {:.1}, {:.1}) N",
                                at_point(p),
                                f.x,
                                f.y,
                                f.z
                            );
                        }
                    }
                }
            }
        }
    }
    for p in &lift_points {
        match leg_stance(quad, leg, &pose, p) {
            Err(bound) => lift.fail(format!("{} at {}", bound, at_point(p))),
            Ok(stance) => lift.offer(stance.margin, || {
                format!("{} at {}", stance.nearest, at_point(p))
            }),
        }
    }
    let mut torque = Least::new(
        "Table 1's loads over the box within the torque limits",
        "N m",
    );
    if reach.failed.is_none() {
        for j in 0..3 {
            torque.offer(tau[j] - sizing[j], || {
                format!("q{} needs {:.2} N m at {}", j + 1, sizing[j], sizing_at[j])
            });
        }
    } else {
        torque.fail("part of the box is out of the workspace".into());
    }
    let mut friction = Least::new("Table 1's loads inside the friction cone", "N");
    let mu = quad.params().mu;
    for f in &loads {
        let (normal, tangential) = (-f.z, f.xy().norm());
        friction.offer(mu * normal - tangential, || {
            format!(
                "|f_t| = {tangential:.2} N against mu f_n = {:.2} N",
                mu * normal
            )
        });
    }
    Table1Report {
        requirements: [reach, speed, accel, lift, torque, friction]
            .into_iter()
            .map(Least::verdict)
            .collect(),
        sizing,
        torque_limit: [tau.x, tau.y, tau.z],
        points: box_points.len() + lift_points.len(),
    }
}

/// The least slack of one requirement over its points, and where.
struct Least {
    name: &'static str,
    unit: &'static str,
    margin: f64,
    detail: String,
    failed: Option<String>,
}

impl Least {
    fn new(name: &'static str, unit: &'static str) -> Self {
        Self {
            name,
            unit,
            margin: f64::INFINITY,
            detail: String::new(),
            failed: None,
        }
    }

    fn offer(&mut self, margin: f64, detail: impl FnOnce() -> String) {
        if margin < self.margin {
            self.margin = margin;
            self.detail = detail();
        }
    }

    /// A point where the requirement cannot be evaluated (out of the workspace): a failure
    /// with no margin.
    fn fail(&mut self, detail: String) {
        self.failed.get_or_insert(detail);
    }

    fn verdict(self) -> Requirement {
        match self.failed {
            Some(detail) => Requirement {
                name: self.name,
                pass: false,
                margin: f64::NAN,
                unit: self.unit,
                detail,
            },
            None => Requirement {
                name: self.name,
                pass: self.margin >= 0.0,
                margin: self.margin,
                unit: self.unit,
                detail: self.detail,
            },
        }
    }
}

/// The Table 1 Monte Carlo: the share of designs within Table 1's ± 10 % of a quadruped's
/// leg (its lengths, thickness and masses as in [`sample_around`], and each foot load) that pass every
/// requirement, and the number passing each.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementsMonteCarlo {
    /// Designs drawn.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// The share passing every requirement (0 to 1).
    pub pass_share: f64,
    /// Per requirement (in [`Table1Report::requirements`] order), its name and the share
    /// passing it.
    pub per_requirement: Vec<(&'static str, f64)>,
    /// The 95th percentile of each joint's sizing torque over the designs (N m).
    pub sizing_p95: [f64; 3],
}

/// Design number `index` of the Monte Carlo drawn with `seed` around `params`: the leg
/// drawn within Table 1's tolerances of `params.leg` ([`sample_around`], uniform) with `params`' torque and
/// joint limits and gravity, on `params`' platform; and the loads' scale, each component
/// drawn uniformly within ±[`TABLE1_TOLERANCE`] of 1 from a stream of its own.
///
/// # Errors
/// The drawn design's [`LegError`] if it is invalid.
pub fn design(
    params: &QuadrupedParams<f64>,
    seed: u64,
    index: u64,
) -> Result<(Quadruped<f64>, [f64; 3]), LegError> {
    let drawn = sample_around(&params.leg, seed, index, Spread::Uniform)?;
    let leg = LegParams {
        torque_limit: params.leg.torque_limit,
        joint_lower: params.leg.joint_lower,
        joint_upper: params.leg.joint_upper,
        gravity: params.leg.gravity,
        ..drawn
    };
    let quad = Quadruped::new(QuadrupedParams { leg, ..*params })?;
    // The loads' own stream, apart from the leg's.
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7ab1e1);
    rng.set_stream(index);
    let scale = [0; 3].map(|_| 1.0 + rng.random_range(-TABLE1_TOLERANCE..=TABLE1_TOLERANCE));
    Ok((quad, scale))
}

/// Runs the Table 1 Monte Carlo on `samples` designs drawn with `seed` around `params`
/// (its joint and torque limits, platform and contact kept).
///
/// # Errors
/// The first drawn design that is invalid.
pub fn monte_carlo(
    params: &QuadrupedParams<f64>,
    samples: usize,
    seed: u64,
    progress: &ProgressBar,
) -> Result<RequirementsMonteCarlo, LegError> {
    let never = std::sync::atomic::AtomicBool::new(false);
    let run = monte_carlo_until(params, samples, seed, progress, &never)?;
    Ok(run.unwrap_or_else(|| unreachable!("never cancelled")))
}

/// [`monte_carlo`], giving `Ok(None)` if `cancel` is set (by another thread) before the
/// last design: the designs not yet started are skipped.
///
/// # Errors
/// As [`monte_carlo`].
pub fn monte_carlo_until(
    params: &QuadrupedParams<f64>,
    samples: usize,
    seed: u64,
    progress: &ProgressBar,
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Option<RequirementsMonteCarlo>, LegError> {
    progress.set_length(samples as u64);
    let reports = (0..samples as u64)
        .into_par_iter()
        .progress_with(progress.clone())
        .map(|index| {
            if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                return Ok(None);
            }
            let (quad, scale) = design(params, seed, index)?;
            Ok(Some(check(&quad, scale)))
        })
        .collect::<Result<Vec<_>, LegError>>()?;
    let Some(reports) = reports.into_iter().collect::<Option<Vec<_>>>() else {
        return Ok(None);
    };
    let n = reports.len().max(1) as f64;
    let pass_share = reports.iter().filter(|r| r.pass()).count() as f64 / n;
    let names: Vec<&'static str> = reports
        .first()
        .map(|r| r.requirements.iter().map(|q| q.name).collect())
        .unwrap_or_default();
    let per_requirement = names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let passing = reports.iter().filter(|r| r.requirements[k].pass).count();
            (*name, passing as f64 / n)
        })
        .collect();
    let sizing_p95 = [0, 1, 2].map(|j| {
        let mut values: Vec<f64> = reports.iter().map(|r| r.sizing[j]).collect();
        values.sort_by(f64::total_cmp);
        values
            .get(((values.len() as f64 - 1.0) * 0.95).round() as usize)
            .copied()
            .unwrap_or(f64::NAN)
    });
    Ok(Some(RequirementsMonteCarlo {
        samples: reports.len(),
        seed,
        pass_share,
        per_requirement,
        sizing_p95,
    }))
}
