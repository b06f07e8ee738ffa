//! The guard every controller runs around its law: NaN and infinity faults, reference
//! clamping, torque saturation.

use nalgebra::Vector3;

use crate::control::{
    ControlLaw, ControlOutput, Controller, Fault, JointReference, JointState, Limits,
    validate_gains,
};
use crate::error::LegError;
use crate::params::check_limits;
use crate::scalar::Real;

/// What the guard of the module documentation enforces and falls back to: the [`Limits`]
/// (torque limit `τ_max` in N m, joint limits in rad) and the damping `b` (N m s/rad,
/// non-negative, one per joint) of the pure-damping fallback `u = −b ⊙ q̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guard<T> {
    limits: Limits<T>,
    damping: Vector3<T>,
}

impl<T: Real> Guard<T> {
    /// A guard enforcing `limits` with fallback damping `damping` (N m s/rad, 3).
    ///
    /// # Errors
    /// [`LegError::NonPositiveTorqueLimit`] for a torque limit that is NaN or not positive,
    /// [`LegError::InvalidJointLimits`] for joint limits not ordered `lower < upper`,
    /// [`LegError::InvalidGain`] naming `"damping"` for a damping that is negative or not
    /// finite.
    pub fn new(limits: Limits<T>, damping: Vector3<T>) -> Result<Self, LegError> {
        check_limits(&limits.torque, &limits.lower, &limits.upper)?;
        validate_gains(&[("damping", &damping, false)])?;
        Ok(Self::from_validated(limits, damping))
    }

    /// A guard from limits and damping already validated (those of a leg, non-negative,
    /// finite gains).
    pub(crate) fn from_validated(limits: Limits<T>, damping: Vector3<T>) -> Self {
        Self { limits, damping }
    }

    /// The enforced limits.
    pub fn limits(&self) -> &Limits<T> {
        &self.limits
    }

    /// The damping `b` (N m s/rad, 3) of the fallback `u = −b ⊙ q̇`.
    pub fn damping(&self) -> &Vector3<T> {
        &self.damping
    }

    /// The guard of the module documentation around `law`.
    ///
    /// The nominal path is branch-free but for one test: the law runs on the clamped
    /// reference, and a single probe, [`sum_is_finite`] of the torque plus every input
    /// (`q`, `q̇`, `q_d` as given, `q̇_d`, `q̈_d`), holds when every one of them is finite.
    /// Only when it does not are they tested one by one, and the fault classified and the
    /// fallback computed if one was not finite. Probing every input, rather than relying
    /// on the torque to carry a non-finite input through, is what makes the guard sound
    /// for any law: one that ignores `q` must still fault on a NaN `q`, and an infinite
    /// `q_d` clamps to a finite limit.
    #[inline(always)]
    fn run<L: ControlLaw<T>>(
        &self,
        law: &L,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> ControlOutput<T> {
        let limits = &self.limits;
        let clamped_q = clamp(&reference.q, &limits.lower, &limits.upper);
        let torque = law.torque(
            state,
            &JointReference {
                q: clamped_q,
                ..*reference
            },
        );
        // A sum that overflows fails the probe too; the exact test behind it tells it
        // apart. The inputs' sum does not wait for the law, only its last addition does.
        let inputs = (state.q + state.qd) + (reference.q + reference.qd) + reference.qdd;
        let probe_clear = sum_is_finite(&(inputs + torque));
        if !probe_clear && !all_finite(state, reference, &torque) {
            return fallback(&self.damping, limits, state, reference);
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
}

/// A control law `L` inside a [`Guard`]: the [`Controller`] that steps the law and enforces
/// the guard of the module documentation, whatever the law returns.
///
/// The crate's controllers are instances: [`super::Pd`], [`super::PdGravity`],
/// [`super::Feedforward`], [`super::ComputedTorque`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guarded<T, L> {
    law: L,
    guard: Guard<T>,
}

impl<T: Real, L> Guarded<T, L> {
    /// The controller running `law` inside `guard`.
    pub fn from_parts(law: L, guard: Guard<T>) -> Self {
        Self { law, guard }
    }

    /// The bare law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The guard.
    pub fn guard(&self) -> &Guard<T> {
        &self.guard
    }

    /// The law and the guard.
    pub fn into_parts(self) -> (L, Guard<T>) {
        (self.law, self.guard)
    }
}

impl<T: Real, L: ControlLaw<T>> Controller<T> for Guarded<T, L> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        self.guard.run(&self.law, state, reference)
    }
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
    damping: &Vector3<T>,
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
        clamp(&(-damping.component_mul(&state.qd)), &(-limit), limit)
    } else {
        Vector3::zeros()
    };
    // Pure damping can itself overflow (|b q̇| beyond the float range with no torque limit).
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
