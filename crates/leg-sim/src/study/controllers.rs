//! The question the paper leaves open: how much tracking does a model-based controller lose
//! when its internal model is the simplified one? Every controller of leg-dynamics, with each
//! internal model, tracks the paper's manoeuvres (as smooth moves) and a gait-like foot path
//! on the full plant.

use std::hint::black_box;
use std::sync::atomic::{AtomicBool, Ordering};

use leg_dynamics::control::{Controller, JointReference, JointState};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{KneeBend, Leg, LegError, Model};
use serde::{Serialize, Serializer};

use crate::control::{AnyController, ControllerKind, Gains};
use crate::integrate::Plant;
use crate::reference::{Reference, minimum_jerk};
use crate::settle::settle_until;
use crate::simulate::{LoopConfig, Trajectory, simulate_until};
use crate::study::paper::PAPER_MANOEUVRES;
use crate::timing::median_ns_per_call;

/// Table 1's swing: the foot lifts and lands over 0.10 m and strides 0.08 m.
pub const LIFT: f64 = 0.10;
/// Table 1's longitudinal displacement (m).
pub const STRIDE: f64 = 0.08;

/// The share of the gait cycle in stance; the swing is the rest.
pub const STANCE_SHARE: f64 = 0.6;

/// A gait-like foot path in H: stance ([`STANCE_SHARE`], 60 % of the cycle) pushes the foot back by
/// [`STRIDE`] on the ground, swing lifts it by [`LIFT`] and brings it forward, each phase
/// with a minimum-jerk profile so that the foot is at rest at touch-down and lift-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitPath {
    /// Mid-stride foot position on the ground (m, in H).
    pub centre: Vector3<f64>,
    /// Cycle period (s).
    pub period: f64,
}

impl GaitPath {
    /// The path used by the study: centred 0.08 m ahead of and 0.02 m beside the hip,
    /// 0.14 m below hip pitch, 1 s cycle.
    pub fn table1(leg: &Leg<f64>) -> Self {
        Self {
            centre: Vector3::new(0.08, 0.02, leg.params().d1 + 0.14),
            period: 1.0,
        }
    }

    /// Where `t` (s) falls in its cycle, from 0 (touch-down, the foot ahead) to 1: below
    /// [`STANCE_SHARE`] the foot is in stance, from it on in swing.
    pub fn phase(&self, t: f64) -> f64 {
        (t / self.period).rem_euclid(1.0)
    }

    /// Foot position (m, in H) at time `t` (s).
    pub fn foot(&self, t: f64) -> Vector3<f64> {
        let phase = self.phase(t);
        let mj = |s: f64| minimum_jerk(s).0;
        let (dx, dz) = if phase < STANCE_SHARE {
            (STRIDE / 2.0 - STRIDE * mj(phase / STANCE_SHARE), 0.0)
        } else {
            let s = (phase - STANCE_SHARE) / (1.0 - STANCE_SHARE);
            (
                -STRIDE / 2.0 + STRIDE * mj(s),
                -LIFT * 16.0 * s * s * (1.0 - s) * (1.0 - s),
            )
        };
        self.centre + Vector3::new(dx, 0.0, dz)
    }

    /// The control ticks of one cycle at `rate` (Hz): `round(period · rate)`.
    pub fn cycle_ticks(&self, rate: f64) -> usize {
        (self.period * rate).round() as usize
    }

    /// The joint reference at `t` by inverse kinematics, with velocity and acceleration by
    /// central differences of it (1e-4 s).
    ///
    /// # Errors
    /// [`LegError::Unreachable`] if the path leaves the leg's reach.
    pub fn joint_reference(&self, leg: &Leg<f64>, t: f64) -> Result<JointReference<f64>, LegError> {
        let h = 1e-4;
        let q = |t: f64| leg.inverse_kinematics(&self.foot(t), KneeBend::Positive);
        let (qm, q0, qp) = (q(t - h)?, q(t)?, q(t + h)?);
        Ok(JointReference {
            q: q0,
            qd: (qp - qm) / (2.0 * h),
            qdd: (qp - q0 * 2.0 + qm) / (h * h),
        })
    }
}

/// `"none"` for no internal model, else the model's name.
fn model_or_none<S: Serializer>(model: &Option<Model>, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(model.map_or("none", Model::name))
}

/// One controller on one task: how well it tracked. Deterministic (no times).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackingResult {
    /// The task: `"manoeuvre 1"`… or `"gait"`.
    pub task: String,
    /// The controller.
    pub controller: ControllerKind,
    /// Its internal model (`None`, written `"none"`, for PD, which has none).
    #[serde(serialize_with = "model_or_none")]
    pub internal_model: Option<Model>,
    /// RMS over the run of `‖q − q_d‖` (deg).
    pub rms_error_deg: f64,
    /// Largest `|qᵢ − q_d,i|` over the run and the joints (deg).
    pub peak_error_deg: f64,
    /// The simulated time the errors are taken over (s): the task's whole length (1 s for a
    /// manoeuvre, two cycles for the gait), or less if the run left the state envelope and
    /// stopped early ([`crate::Trajectory::stopped`]).
    pub duration_s: f64,
}

/// One controller's cost per tick on one task, measured on the run's states: a time, so
/// reported apart from the results (`controllers_timing.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerCost {
    /// The task, as in [`TrackingResult::task`].
    pub task: String,
    /// The controller.
    pub controller: ControllerKind,
    /// Its internal model (`"none"` for PD).
    #[serde(serialize_with = "model_or_none")]
    pub internal_model: Option<Model>,
    /// Median cost of one controller step (ns).
    pub cost_ns: f64,
}

/// The comparison's results: the `controllers.json` document. Deterministic: two runs give
/// the same results, bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The plant every controller drives.
    pub plant: Model,
    /// The computed-torque gains (1/s², 1/s).
    pub computed_torque_gains: Gains,
    /// The gains of PD, PD + gravity and feed-forward (N m/rad, N m s/rad).
    pub pd_gains: Gains,
    /// How each controller tracked each task.
    pub results: Vec<TrackingResult>,
}

/// What each controller step cost, one entry per result of [`Comparison::results`], in
/// its order: the `controllers_timing.json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonTiming {
    /// Per controller and task.
    pub results: Vec<ControllerCost>,
}

/// The gains of the comparison: one set for the PD family (PD, PD + gravity,
/// feed-forward; N m/rad, N m s/rad), one for computed torque (1/s², 1/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ComparisonGains {
    /// PD, PD + gravity and feed-forward.
    pub pd: Gains,
    /// Computed torque.
    pub computed_torque: Gains,
}

impl Default for ComparisonGains {
    /// Each kind's [`ControllerKind::default_gains`]: the paper's PD gains, and computed
    /// torque's comparison default.
    fn default() -> Self {
        Self {
            pd: ControllerKind::Pd.default_gains(),
            computed_torque: ControllerKind::ComputedTorque.default_gains(),
        }
    }
}

/// The seven controllers compared, each with the default gains of its kind: PD, then PD +
/// gravity, feed-forward and computed torque each with the full and the simplified
/// internal model.
pub fn all_controllers(leg: &Leg<f64>) -> Vec<(ControllerKind, Option<Model>, AnyController)> {
    // Every kind's default gains are valid for it.
    controllers_with(leg, &ComparisonGains::default())
        .unwrap_or_else(|e| unreachable!("default gains: {e}"))
}

/// [`all_controllers`] with `gains`.
///
/// # Errors
/// [`LegError::InvalidGain`] for a gain the law's gains type rejects.
pub fn controllers_with(
    leg: &Leg<f64>,
    gains: &ComparisonGains,
) -> Result<Vec<(ControllerKind, Option<Model>, AnyController)>, LegError> {
    let law = |kind: ControllerKind, model| {
        let gains = match kind {
            ControllerKind::ComputedTorque => &gains.computed_torque,
            _ => &gains.pd,
        };
        kind.build(leg, model, gains)
    };
    let pd = ControllerKind::Pd;
    let mut all = vec![(pd, None, law(pd, Model::Full)?)];
    for model in Model::ALL {
        for kind in ControllerKind::ALL
            .into_iter()
            .filter(|k| k.has_internal_model())
        {
            all.push((kind, Some(model), law(kind, model)?));
        }
    }
    Ok(all)
}

/// The RMS of `‖q − q_d‖` over `run`'s samples and the largest `|qᵢ − q_d,i|` (deg), the
/// reference of sample `k` being `reference[k]`.
fn errors(run: &Trajectory, reference: &[JointReference<f64>]) -> (f64, f64) {
    let (mut sum_sq, mut peak) = (0.0f64, 0.0f64);
    for (q, r) in run.q.iter().zip(reference) {
        let e = (q - r.q).map(f64::to_degrees);
        sum_sq += e.norm_squared();
        peak = peak.max(e.amax());
    }
    ((sum_sq / run.q.len().max(1) as f64).sqrt(), peak)
}

fn cost_per_tick<C: Controller<f64>>(
    controller: &C,
    run: &Trajectory,
    reference: &[JointReference<f64>],
) -> f64 {
    let states: Vec<JointState<f64>> = run
        .q
        .iter()
        .zip(&run.qd)
        .map(|(q, qd)| JointState { q: *q, qd: *qd })
        .collect();
    median_ns_per_call(9, states.len(), || {
        for (s, r) in states.iter().zip(reference) {
            black_box(controller.torque(black_box(s), black_box(r)));
        }
    })
}

/// Runs every controller on every task against the full plant of `leg`: how each tracked,
/// and apart from it what each step cost. The tasks: the paper's three manoeuvres as 0.5 s
/// minimum-jerk moves held to 1 s, and two cycles of [`GaitPath::table1`], each from rest
/// at its start (settled under the controller).
///
/// # Errors
/// [`LegError::Unreachable`] if the gait path leaves this leg's reach.
pub fn compare_controllers(
    leg: &Leg<f64>,
    config: LoopConfig,
) -> Result<(Comparison, ComparisonTiming), LegError> {
    let never = AtomicBool::new(false);
    let run = compare_controllers_until(leg, &ComparisonGains::default(), config, &never)?;
    // Never cancelled, so always a result.
    Ok(run.unwrap_or_else(|| unreachable!("the comparison was cancelled")))
}

/// [`compare_controllers`] with `gains`, giving `Ok(None)` if `cancel` is set (by another
/// thread) before it is done: the run in progress stops at its next tick.
///
/// # Errors
/// [`LegError::Unreachable`] as [`compare_controllers`]; [`LegError::InvalidGain`] for a
/// gain the law's gains type rejects.
pub fn compare_controllers_until(
    leg: &Leg<f64>,
    gains: &ComparisonGains,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Result<Option<(Comparison, ComparisonTiming)>, LegError> {
    let controllers = controllers_with(leg, gains)?;
    let plant = Plant::unloaded(leg, Model::Full);
    let time = |k: usize| k as f64 / config.rate;
    let gait = GaitPath::table1(leg);
    let gait_reference: Vec<JointReference<f64>> = (0..=2 * gait.cycle_ticks(config.rate))
        .map(|k| gait.joint_reference(leg, time(k)))
        .collect::<Result<_, _>>()?;
    // A manoeuvre's 0.5 s move and 0.5 s hold.
    let ticks = config.rate.round() as usize;
    // The paper's manoeuvres as 0.5 s minimum-jerk moves: a step has no finite acceleration
    // for the model-based laws to feed forward.
    let mut tasks: Vec<(String, Vec<JointReference<f64>>)> = PAPER_MANOEUVRES
        .iter()
        .map(|m| {
            let path = Reference::MinimumJerk {
                from: Vector3::from(m.from_deg.map(f64::to_radians)),
                to: Vector3::from(m.to_deg.map(f64::to_radians)),
                start: 0.0,
                duration: 0.5,
            };
            (
                format!("manoeuvre {}", m.number),
                (0..=ticks).map(|k| path.at(time(k))).collect(),
            )
        })
        .collect();
    tasks.push(("gait".to_string(), gait_reference));
    let (mut results, mut costs) = (Vec::new(), Vec::new());
    for (task, reference) in &tasks {
        for (kind, internal_model, controller) in &controllers {
            let (kind, internal_model) = (*kind, *internal_model);
            let start_q = reference.first().map_or(Vector3::zeros(), |r| r.q);
            let Some(start) = settle_until(&plant, controller, &start_q, &start_q, config, cancel)
            else {
                return Ok(None);
            };
            // Tick k of the run (0 to the last) follows sample k of the task.
            let run = simulate_until(
                &plant,
                controller,
                |k, _| reference[k],
                start,
                reference.len() - 1,
                config,
                cancel,
            );
            if cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let (rms, peak) = errors(&run, reference);
            results.push(TrackingResult {
                task: task.clone(),
                controller: kind,
                internal_model,
                rms_error_deg: rms,
                peak_error_deg: peak,
                // A run's samples start at t = 0.
                duration_s: run.t.last().copied().unwrap_or(0.0),
            });
            costs.push(ControllerCost {
                task: task.clone(),
                controller: kind,
                internal_model,
                cost_ns: cost_per_tick(controller, &run, reference),
            });
        }
    }
    let comparison = Comparison {
        plant: plant.model,
        computed_torque_gains: gains.computed_torque,
        pd_gains: gains.pd,
        results,
    };
    Ok(Some((comparison, ComparisonTiming { results: costs })))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Errors of `k` degrees on joint 1 and `−2k` on joint 3 at sample `k` of `n`: the RMS of
    /// their norm is `√(5 Σk² / n)`, `√(5 (n − 1)(2n − 1) / 6)`, and the peak `2 (n − 1)`.
    #[test]
    fn errors_are_the_rms_of_the_norm_and_the_largest_joint_error_in_degrees() {
        for n in [1_usize, 2, 7, 100] {
            let reference: Vec<JointReference<f64>> = (0..n)
                .map(|k| JointReference::hold(Vector3::new(0.3, -0.2, 1.0 + 0.01 * k as f64)))
                .collect();
            let q = reference
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    let k = k as f64;
                    r.q + Vector3::new(k, 0.0, -2.0 * k).map(f64::to_radians)
                })
                .collect();
            let run = Trajectory {
                t: (0..n).map(|k| k as f64 * 1e-3).collect(),
                q,
                ..Trajectory::default()
            };
            let (rms, peak) = errors(&run, &reference);
            let n = n as f64;
            let want = (5.0 * (n - 1.0) * (2.0 * n - 1.0) / 6.0).sqrt();
            assert!(
                (rms - want).abs() <= 1e-9 * (1.0 + want),
                "{n}: {rms} against {want}"
            );
            assert!((peak - 2.0 * (n - 1.0)).abs() <= 1e-9 * n, "{n}: {peak}");
        }
    }
}
