//! Joint controllers (SPEC §4): PD (Eq. 30) and the model-based laws beyond the paper.
//!
//! Every controller is a small `Copy` type whose [`Controller::torque`] step is
//! allocation-free and cannot panic. Each step runs the same guard around its control law:
//!
//! 1. A measured state with a NaN or infinite component: fault [`Fault::NonFiniteState`];
//!    the output is pure damping `−K_d q̇` if `q̇` is finite, else zero torque.
//! 2. A reference with a NaN or infinite component: fault [`Fault::NonFiniteReference`];
//!    the output is pure damping `−K_d q̇`.
//! 3. A reference angle beyond the joint limits is clamped into them
//!    ([`ControlOutput::reference_clamped`]).
//! 4. A control law that yields a non-finite torque (an internal model overflowing): fault
//!    [`Fault::NonFiniteTorque`]; the output is pure damping.
//! 5. Each finite torque is saturated to `[−τ_max, τ_max]` ([`ControlOutput::saturated`]).
//!
//! So the output torque is always finite and within `±τ_max`.

mod computed_torque;
mod feedforward;
mod model_based;
mod pd;
mod pd_gravity;

pub use computed_torque::{ComputedTorque, ComputedTorqueLaw};
pub use feedforward::{Feedforward, InverseDynamicsFeedforward};
pub use model_based::ModelBased;
pub use pd::Pd;
pub use pd_gravity::{GravityCompensation, PdGravity};

use nalgebra::Vector3;

use crate::error::LegError;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

/// Measured joint state: angles `q` (rad) and velocities `qd` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState<T> {
    /// Joint angles (rad).
    pub q: Vector3<T>,
    /// Joint velocities (rad/s).
    pub qd: Vector3<T>,
}

/// Desired joint trajectory at one instant: `q_d` (rad), `q̇_d` (rad/s), `q̈_d` (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference<T> {
    /// Desired angles (rad).
    pub q: Vector3<T>,
    /// Desired velocities (rad/s).
    pub qd: Vector3<T>,
    /// Desired accelerations (rad/s²); used by the feed-forward and computed-torque laws.
    pub qdd: Vector3<T>,
}

impl<T: Real> JointReference<T> {
    /// Hold the angles `q` still (zero desired velocity and acceleration): the paper's steps.
    pub fn hold(q: Vector3<T>) -> Self {
        Self {
            q,
            qd: Vector3::zeros(),
            qdd: Vector3::zeros(),
        }
    }
}

/// Diagonal PD gains (SPEC §4): `K_p` (N m/rad, positive) and `K_d` (N m s/rad,
/// non-negative) per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains<T> {
    kp: Vector3<T>,
    kd: Vector3<T>,
}

impl<T: Real> PdGains<T> {
    /// Validated gains.
    ///
    /// # Errors
    /// [`LegError::InvalidGain`] for a non-finite gain, a `kp` that is not positive or a
    /// negative `kd`.
    pub fn new(kp: Vector3<T>, kd: Vector3<T>) -> Result<Self, LegError> {
        for (name, gains, positive) in [("kp", &kp, true), ("kd", &kd, false)] {
            for (joint, g) in gains.iter().enumerate() {
                let value = g.as_f64();
                let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
                if !ok {
                    return Err(LegError::InvalidGain { name, joint, value });
                }
            }
        }
        Ok(Self { kp, kd })
    }

    /// The paper's gains (SPEC §5): `K_p = diag(30, 30, 10)` N m/rad,
    /// `K_d = diag(0.7, 0.7, 0.12)` N m s/rad.
    pub fn paper_default() -> Self {
        Self {
            kp: Vector3::new(lit(30.0), lit(30.0), lit(10.0)),
            kd: Vector3::new(lit(0.7), lit(0.7), lit(0.12)),
        }
    }

    /// `K_p` (diagonal).
    pub fn kp(&self) -> &Vector3<T> {
        &self.kp
    }

    /// `K_d` (diagonal).
    pub fn kd(&self) -> &Vector3<T> {
        &self.kd
    }

    /// `K_p (q_d − q) + K_d (q̇_d − q̇)` (N m).
    #[inline(always)]
    pub fn pd_torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        self.kp.component_mul(&(reference.q - state.q))
            + self.kd.component_mul(&(reference.qd - state.qd))
    }
}

/// The actuator and joint limits a controller enforces, copied from [`crate::LegParams`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits<T> {
    /// `τ_max` per joint (N m).
    pub torque: Vector3<T>,
    /// Lower joint limits (rad).
    pub lower: Vector3<T>,
    /// Upper joint limits (rad).
    pub upper: Vector3<T>,
}

impl<T: Real> Limits<T> {
    /// The torque and joint limits of `leg`.
    pub fn of(leg: &Leg<T>) -> Self {
        let p = leg.params();
        Self {
            torque: p.torque_limit,
            lower: p.joint_lower,
            upper: p.joint_upper,
        }
    }
}

/// What went wrong in a control step; the output torque is then the safe fallback of the
/// module documentation.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fault {
    /// A measured angle or velocity is NaN or infinite.
    NonFiniteState,
    /// A reference angle, velocity or acceleration is NaN or infinite.
    NonFiniteReference,
    /// The control law produced a NaN or infinite torque.
    NonFiniteTorque,
}

/// One control step's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput<T> {
    /// Actuator torques (N m), finite and within `±τ_max`.
    pub torque: Vector3<T>,
    /// Why the safe fallback was used, if it was.
    pub fault: Option<Fault>,
    /// Whether any joint's torque was limited to `τ_max`.
    pub saturated: bool,
    /// Whether any reference angle was clamped into the joint limits.
    pub reference_clamped: bool,
}

/// A joint-torque controller, stepped once per control tick.
pub trait Controller<T: Real> {
    /// The torques (N m) to apply for the measured `state` and the `reference`, guarded as in
    /// the module documentation. Never panics, never allocates.
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T>;
}

#[inline(always)]
fn finite<T: Real>(v: &Vector3<T>) -> bool {
    v.x.is_finite() & v.y.is_finite() & v.z.is_finite()
}

/// Whether the sum of the components of `v` is finite, by `x − x`: zero for a finite `x`,
/// NaN otherwise. A sum with a NaN or an infinity in it is not finite (nor is one that
/// overflows), so one comparison covers every component.
#[inline(always)]
#[allow(clippy::eq_op)] // x − x is the point: 0 or NaN
fn sum_is_finite<T: Real>(v: &Vector3<T>) -> bool {
    let sum = v.x + v.y + v.z;
    sum - sum == T::zero()
}

/// Clamps each component of `v` to `[lower, upper]`; a NaN stays NaN.
///
/// Two independent selects rather than an if-else chain: each is one `maxsd`/`minsd` on
/// x86 (whose NaN rule this order matches), with no branch.
#[inline(always)]
fn clamp<T: Real>(v: &Vector3<T>, lower: &Vector3<T>, upper: &Vector3<T>) -> Vector3<T> {
    let one = |x: T, lo: T, hi: T| {
        let above_lower = if x < lo { lo } else { x };
        if above_lower > hi { hi } else { above_lower }
    };
    Vector3::new(
        one(v.x, lower.x, upper.x),
        one(v.y, lower.y, upper.y),
        one(v.z, lower.z, upper.z),
    )
}

/// The guard of the module documentation around a control `law`.
///
/// The nominal path is branch-free but for one test: the law runs on the clamped reference,
/// and a single probe, [`sum_is_finite`] of the torque plus the reference's angles and
/// accelerations, holds when every one of them is finite. Only when it does not are the
/// inputs tested one by one, and the fault classified and the fallback computed if one was
/// not finite.
///
/// The measured `q`, `q̇` and the reference `q̇_d` need no probe of their own: every `law`
/// here contains the PD term `K_p (q_d − q) + K_d (q̇_d − q̇)` (with `K_p > 0`, `K_d ≥ 0`),
/// added to the torque or multiplied by D(q) (positive diagonal), so a NaN or an infinity in
/// any of them makes the torque non-finite (`0 · ∞` is NaN). The reference angle does need
/// one, since an infinity clamps to a finite limit, and so does `q̈_d`, which PD does not read.
#[inline(always)]
pub(crate) fn guarded<T: Real>(
    gains: &PdGains<T>,
    limits: &Limits<T>,
    state: &JointState<T>,
    reference: &JointReference<T>,
    law: impl FnOnce(&JointReference<T>) -> Vector3<T>,
) -> ControlOutput<T> {
    let clamped_q = clamp(&reference.q, &limits.lower, &limits.upper);
    let torque = law(&JointReference {
        q: clamped_q,
        ..*reference
    });
    // A sum that overflows fails the probe too; the exact test behind it tells it apart.
    let probe_clear = sum_is_finite(&(torque + reference.q + reference.qdd));
    if !probe_clear && !all_finite(state, reference, &torque) {
        return fallback(gains, limits, state, reference);
    }
    let limit = &limits.torque;
    let saturated_torque = clamp(&torque, &(-limit), limit);
    ControlOutput {
        saturated: changed(&torque, &saturated_torque),
        reference_clamped: changed(&reference.q, &clamped_q),
        torque: saturated_torque,
        fault: None,
    }
}

/// Whether clamping changed the finite `before` into `after`: one comparison of the summed
/// magnitudes of the changes, where comparing the vectors costs a NaN-aware test per
/// component.
#[inline(always)]
fn changed<T: Real>(before: &Vector3<T>, after: &Vector3<T>) -> bool {
    let d = before - after;
    d.x.abs() + d.y.abs() + d.z.abs() > T::zero()
}

/// Whether every measured and reference component and the torque are finite: the exact
/// test, run only when the probe was not clear (inline: a call would make the nominal path
/// save registers for it).
#[inline(always)]
fn all_finite<T: Real>(
    state: &JointState<T>,
    reference: &JointReference<T>,
    torque: &Vector3<T>,
) -> bool {
    finite(&state.q)
        & finite(&state.qd)
        & finite(&reference.q)
        & finite(&reference.qd)
        & finite(&reference.qdd)
        & finite(torque)
}

/// The safe output for a step whose inputs or torque were not all finite.
#[cold]
#[inline(never)]
fn fallback<T: Real>(
    gains: &PdGains<T>,
    limits: &Limits<T>,
    state: &JointState<T>,
    reference: &JointReference<T>,
) -> ControlOutput<T> {
    let fault = if !(finite(&state.q) & finite(&state.qd)) {
        Fault::NonFiniteState
    } else if !(finite(&reference.q) & finite(&reference.qd) & finite(&reference.qdd)) {
        Fault::NonFiniteReference
    } else {
        Fault::NonFiniteTorque
    };
    let torque = if finite(&state.qd) {
        let limit = &limits.torque;
        clamp(&(-gains.kd.component_mul(&state.qd)), &(-limit), limit)
    } else {
        Vector3::zeros()
    };
    // Pure damping can itself overflow (|Kd q̇| beyond the float range with no torque limit).
    let torque = if finite(&torque) {
        torque
    } else {
        Vector3::zeros()
    };
    ControlOutput {
        torque,
        fault: Some(fault),
        saturated: false,
        reference_clamped: false,
    }
}
