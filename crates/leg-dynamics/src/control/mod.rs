//! Joint controllers (docs/model.md §12): PD (Eq. 30) and the model-based laws beyond the paper.
//!
//! A controller is a *control law* ([`ControlLaw`]: the bare equation, which may return
//! anything, NaN included) inside a [`Guard`], paired by [`Guarded`]. The pair implements
//! [`Controller`], whose step is allocation-free and cannot panic. The crate's five
//! controllers are such pairs:
//!
//! | controller          | law                        | equation (N m)                                      |
//! |---------------------|----------------------------|-----------------------------------------------------|
//! | [`Pd`]              | [`PdLaw`]                  | `K_p e + K_d ė` (Eq. 30)                            |
//! | [`PdGravity`]       | [`GravityCompensationLaw`] | `K_p e + K_d ė + Ĝ(q)`                              |
//! | [`Feedforward`]     | [`FeedforwardLaw`]         | `ID(q_d, q̇_d, q̈_d) + K_p e + K_d ė`                 |
//! | [`ComputedTorque`]  | [`ComputedTorqueLaw`]      | `ID(q, q̇, q̈_d + K_p e + K_d ė)`                     |
//! | [`Impedance`]       | [`ImpedanceLaw`]           | `Jᵀ [F_ff + K_c (p_d − p) + B_c (v_d − v)] + τ_ff`   |
//!
//! with `e = q_d − q` (rad) and `ė = q̇_d − q̇` (rad/s), all vectors of the three joints in
//! joint order 1–3. The first three take [`PdGains`] (`K_p` in N m/rad, `K_d` in
//! N m s/rad); computed torque acts on accelerations and takes [`ComputedTorqueGains`]
//! (`K_p` in 1/s², `K_d` in 1/s).
//!
//! # Ownership
//!
//! Every controller and law constructor takes the leg as `&Leg<T>` and copies what it needs
//! ([`crate::Leg`] is `Copy`): the limits it enforces and, for the model-based laws, the
//! whole leg as the internal model. The crate's controllers borrow nothing, so they are
//! `Copy` and may outlive the leg.
//!
//! # The guard
//!
//! Every step, for any law, runs the same guard around it:
//!
//! 1. A measured state (`q`, `q̇`) with a NaN or infinite component: fault
//!    [`Fault::NonFiniteState`]; the output is pure damping `−b ⊙ q̇` (with the guard's
//!    [`Guard::damping`] `b`, N m s/rad: `K_d` for the PD-gain laws,
//!    [`ComputedTorqueGains::fallback_damping`] for computed torque) if `q̇` is finite,
//!    else zero torque.
//! 2. A reference (`q_d`, `q̇_d`, `q̈_d`) with a NaN or infinite component: fault
//!    [`Fault::NonFiniteReference`]; the output is pure damping `−b ⊙ q̇`.
//! 3. A reference angle beyond the joint limits is clamped into them before the law sees it
//!    ([`ControlOutput::reference_clamped`]).
//! 4. A law that yields a non-finite torque (an internal model overflowing, a user law's
//!    division by zero): fault [`Fault::NonFiniteTorque`]; the output is pure damping.
//! 5. Each finite torque is saturated to `[−τ_max, τ_max]` ([`ControlOutput::saturated`]).
//!
//! So the output torque is always finite and within `±τ_max`, whatever the law returns:
//! the guard tests every input and the law's torque itself, and assumes nothing of the law's
//! form. (A damping fallback that itself overflows, `|b q̇|` beyond the float range, gives
//! zero torque.)
//!
//! The inputs are tested before the law runs, so a law only ever sees finite inputs, and a
//! NaN or infinite input is answered without evaluating it (no trigonometry, no solve): the
//! faulted step costs less than a nominal one. The nominal path is the law and two tests,
//! each one branch: before the law, a probe of every input (finite exactly when they are,
//! bar an overflow, which an exact test sorts out) and `lower ≤ q_d ≤ upper`; after it,
//! `|τ| ≤ τ_max` per joint.
//!
//! # A law of your own
//!
//! ```
//! use leg_dynamics::control::{
//!     ControlLaw, Controller, Fault, Guard, Guarded, JointReference, JointState, Limits,
//! };
//! use leg_dynamics::nalgebra::Vector3;
//! use leg_dynamics::Leg;
//!
//! /// Velocity tracking only: `u = k (q̇_d − q̇)` (N m), with `k` in N m s/rad.
//! struct VelocityLaw {
//!     k: f64,
//! }
//!
//! impl ControlLaw<f64> for VelocityLaw {
//!     fn torque(&self, state: &JointState<f64>, reference: &JointReference<f64>) -> Vector3<f64> {
//!         (reference.qd - state.qd) * self.k
//!     }
//! }
//!
//! let leg = Leg::<f64>::paper_default();
//! let guard = Guard::new(Limits::of(&leg), Vector3::repeat(0.5))?;
//! let controller = Guarded::from_parts(VelocityLaw { k: 0.5 }, guard);
//! // The law never reads q, yet a NaN angle is still a fault of the state:
//! let state = JointState { q: Vector3::new(f64::NAN, 0.0, 0.0), qd: Vector3::zeros() };
//! let out = controller.torque(&state, &JointReference::hold(Vector3::zeros()));
//! assert_eq!(out.fault, Some(Fault::NonFiniteState));
//! # Ok::<(), leg_dynamics::LegError>(())
//! ```

mod computed_torque;
mod feedforward;
mod guard;
mod impedance;
mod model_based;
mod pd;
mod pd_gravity;

pub use computed_torque::{
    ComputedTorque, ComputedTorqueEquation, ComputedTorqueGains, ComputedTorqueLaw,
};
pub use feedforward::{Feedforward, FeedforwardLaw, InverseDynamicsFeedforward};
pub use guard::{Guard, Guarded};
pub use impedance::{
    CartesianImpedance, FootReference, Impedance, ImpedanceFeedforward, ImpedanceGains,
    ImpedanceLaw,
};
pub use model_based::{ModelBasedEquation, ModelBasedLaw};
pub use pd::{Pd, PdLaw};
pub use pd_gravity::{GravityCompensation, GravityCompensationLaw, PdGravity};

use nalgebra::Vector3;

use crate::error::LegError;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

/// Measured joint state: angles `q` (rad) and velocities `qd` (rad/s), 3-vectors in joint
/// order 1–3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState<T> {
    /// Joint angles (rad).
    pub q: Vector3<T>,
    /// Joint velocities (rad/s).
    pub qd: Vector3<T>,
}

/// Desired joint trajectory at one instant: `q_d` (rad), `q̇_d` (rad/s), `q̈_d` (rad/s²),
/// 3-vectors in joint order 1–3.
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
    /// Hold the angles `q` (rad, 3) still (zero desired velocity and acceleration): the
    /// paper's steps.
    pub fn hold(q: Vector3<T>) -> Self {
        Self {
            q,
            qd: Vector3::zeros(),
            qdd: Vector3::zeros(),
        }
    }
}

/// Checks that each component of each named 3-vector of gains is finite and positive
/// (`positive`) or non-negative.
pub(crate) fn validate_gains<T: Real>(
    gains: &[(&'static str, &Vector3<T>, bool)],
) -> Result<(), LegError> {
    for &(name, gains, positive) in gains {
        for (joint, g) in gains.iter().enumerate() {
            let value = g.as_f64();
            let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(LegError::InvalidGain { name, joint, value });
            }
        }
    }
    Ok(())
}

/// Diagonal PD gains (docs/model.md §12) of the torque laws [`Pd`], [`PdGravity`] and
/// [`Feedforward`]: `K_p` (N m/rad, positive) and `K_d` (N m s/rad, non-negative), one per
/// joint (3-vectors).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains<T> {
    kp: Vector3<T>,
    kd: Vector3<T>,
}

impl<T: Real> PdGains<T> {
    /// Validated gains: `kp` (N m/rad, 3) and `kd` (N m s/rad, 3).
    ///
    /// # Errors
    /// [`LegError::InvalidGain`] naming `"kp"` or `"kd"`, the joint and the value, for a
    /// non-finite gain, a `kp` that is not positive or a negative `kd`.
    pub fn new(kp: Vector3<T>, kd: Vector3<T>) -> Result<Self, LegError> {
        validate_gains(&[("kp", &kp, true), ("kd", &kd, false)])?;
        Ok(Self { kp, kd })
    }

    /// The paper's gains (docs/model.md §13): `K_p = diag(30, 30, 10)` N m/rad,
    /// `K_d = diag(0.7, 0.7, 0.12)` N m s/rad.
    pub fn paper_default() -> Self {
        Self {
            kp: Vector3::new(lit(30.0), lit(30.0), lit(10.0)),
            kd: Vector3::new(lit(0.7), lit(0.7), lit(0.12)),
        }
    }

    /// `K_p` (N m/rad, the diagonal).
    pub fn kp(&self) -> &Vector3<T> {
        &self.kp
    }

    /// `K_d` (N m s/rad, the diagonal).
    pub fn kd(&self) -> &Vector3<T> {
        &self.kd
    }

    /// The PD torque `K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)` (N m, 3) of `state` toward
    /// `reference` (its acceleration unread).
    #[inline(always)]
    pub fn pd_torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        self.kp.component_mul(&(reference.q - state.q))
            + self.kd.component_mul(&(reference.qd - state.qd))
    }
}

/// The actuator and joint limits a controller enforces, usually copied from
/// [`crate::LegParams`] by [`Limits::of`]; [`Guard::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits<T> {
    /// `τ_max` per joint (N m, 3; positive, `+inf` for none).
    pub torque: Vector3<T>,
    /// Lower joint limits (rad, 3).
    pub lower: Vector3<T>,
    /// Upper joint limits (rad, 3), each above its lower limit.
    pub upper: Vector3<T>,
}

impl<T: Real> Limits<T> {
    /// The torque and joint limits of `leg` (validated with it).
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
    /// The control law produced a NaN or infinite torque from finite input.
    NonFiniteTorque,
}

/// One control step's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput<T> {
    /// Actuator torques (N m, 3), finite and within `±τ_max`.
    pub torque: Vector3<T>,
    /// Why the safe fallback was used, if it was.
    pub fault: Option<Fault>,
    /// Whether any joint's torque was limited to `±τ_max`.
    pub saturated: bool,
    /// Whether any reference angle was clamped into the joint limits.
    pub reference_clamped: bool,
}

/// A joint-torque controller, stepped once per control tick: a [`Guarded`] law.
pub trait Controller<T: Real> {
    /// The torques (N m, 3) to apply for the measured `state` and the `reference`, guarded
    /// as in the module documentation: finite, within `±τ_max`, with the fault if any.
    /// Never panics, never allocates.
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T>;
}

/// A bare control law: the torque `u(q, q̇, q_d, q̇_d, q̈_d)` (N m, 3) of an equation, with
/// no guard. Wrap it in [`Guarded`] to make a [`Controller`].
///
/// The guard calls it with finite inputs only, the reference's angles within the joint
/// limits of the guard. It may return anything, NaN included: the guard classifies and
/// replaces a non-finite result. It must not panic, though, and should not allocate, for
/// the step to keep those promises.
///
/// Closures `Fn(&JointState<T>, &JointReference<T>) -> Vector3<T>` are laws.
pub trait ControlLaw<T: Real> {
    /// The law's torque (N m, 3) for the measured `state` (rad, rad/s) and the `reference`
    /// (rad, rad/s, rad/s²; angles within the joint limits).
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T>;
}

impl<T: Real, F> ControlLaw<T> for F
where
    F: Fn(&JointState<T>, &JointReference<T>) -> Vector3<T>,
{
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        self(state, reference)
    }
}
