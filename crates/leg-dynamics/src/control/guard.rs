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
    /// The nominal path is two tests, one before the law and one after, each a single
    /// branch on bits gathered without comparisons (a comparison on a Cortex-M4F costs
    /// three instructions and a pipeline transfer):
    ///
    /// - before: the sum of every input (`q`, `q̇`, `q_d`, `q̇_d`, `q̈_d`) is finite, which
    ///   holds when each of them is, and every `q_d − lower` and `upper − q_d` has a clear
    ///   sign bit, which holds when each angle is within its limits. Otherwise
    ///   [`Guard::admit`] tests the inputs one by one, answers a non-finite one with the
    ///   fallback before the law runs (no trigonometry for a NaN), and clamps the
    ///   reference.
    /// - after: the torque's sum is finite and every `τ_max − |τ|` has a clear sign bit.
    ///   Otherwise [`Guard::finish`] falls back for a non-finite torque or saturates.
    ///
    /// Both tests are conservative (a false alarm only takes the exact path): a sum that
    /// overflows, or a `−0` margin, is sorted out there. Probing every input, rather than
    /// relying on the torque to carry a non-finite input through, is what makes the guard
    /// sound for any law: one that ignores `q` must still fault on a NaN `q`.
    #[inline(always)]
    fn run<L: ControlLaw<T>>(
        &self,
        law: &L,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> ControlOutput<T> {
        let limits = &self.limits;
        let inputs = (state.q + state.qd) + (reference.q + reference.qd) + reference.qdd;
        let sum_bits = non_finite_bits(inputs.x + inputs.y + inputs.z);
        let margin_bits = sign_bits(&[reference.q - limits.lower, limits.upper - reference.q]);
        if (sum_bits | margin_bits) != 0 {
            return self.run_exact(law, state, reference, sum_bits == 0);
        }
        self.conclude(law.torque(state, reference), state, false)
    }

    /// The output for the law's `torque`, after the probe after the law: the torque as it
    /// is if its sum is finite and each `τ_max − |τ|` has a clear sign bit (it needs no
    /// saturation), else [`Guard::finish`]'s.
    #[inline(always)]
    fn conclude(
        &self,
        torque: Vector3<T>,
        state: &JointState<T>,
        reference_clamped: bool,
    ) -> ControlOutput<T> {
        let margin = self.limits.torque - torque.abs();
        if (non_finite_bits(torque.x + torque.y + torque.z) | sign_bits(&[margin])) != 0 {
            return self.finish(torque, state, reference_clamped);
        }
        ControlOutput {
            torque,
            fault: None,
            saturated: false,
            reference_clamped,
        }
    }

    /// The step when the probe before the law was not clear: [`Guard::admit`], then the
    /// law on the clamped reference and [`Guard::finish`]. Out of line, with its own copy
    /// of the law, so that the nominal path keeps nothing alive across a call.
    #[cold]
    #[inline(never)]
    fn run_exact<L: ControlLaw<T>>(
        &self,
        law: &L,
        state: &JointState<T>,
        reference: &JointReference<T>,
        sum_finite: bool,
    ) -> ControlOutput<T> {
        match self.admit(state, reference, sum_finite) {
            Ok((clamped, reference_clamped)) => {
                self.conclude(law.torque(state, &clamped), state, reference_clamped)
            }
            Err(fallback) => fallback,
        }
    }

    /// The exact test of the inputs, when the probe before the law was not clear: the
    /// fallback if one is not finite, else the reference with its angles clamped into the
    /// joint limits and whether that changed them. A finite sum of the inputs (`sum_finite`)
    /// already proves each of them finite.
    #[inline(always)]
    fn admit(
        &self,
        state: &JointState<T>,
        reference: &JointReference<T>,
        sum_finite: bool,
    ) -> Result<(JointReference<T>, bool), ControlOutput<T>> {
        let limits = &self.limits;
        let fault = if sum_finite {
            None
        } else if !finite(&[state.q, state.qd]) {
            Some(Fault::NonFiniteState)
        } else if !finite(&[reference.q, reference.qd, reference.qdd]) {
            Some(Fault::NonFiniteReference)
        } else {
            None
        };
        if let Some(fault) = fault {
            return Err(fallback(&self.damping, limits, &state.qd, fault));
        }
        let clamped_q = clamp(&reference.q, &limits.lower, &limits.upper);
        Ok((
            JointReference {
                q: clamped_q,
                ..*reference
            },
            changed(&reference.q, &clamped_q),
        ))
    }

    /// The exact test of the law's torque: the fallback if it is not finite, else the
    /// torque saturated to `±τ_max`.
    #[cold]
    #[inline(never)]
    fn finish(
        &self,
        torque: Vector3<T>,
        state: &JointState<T>,
        reference_clamped: bool,
    ) -> ControlOutput<T> {
        let limits = &self.limits;
        if !finite(&[torque]) {
            return fallback(&self.damping, limits, &state.qd, Fault::NonFiniteTorque);
        }
        let limit = &limits.torque;
        let saturated_torque = clamp(&torque, &(-limit), limit);
        ControlOutput {
            saturated: changed(&torque, &saturated_torque),
            reference_clamped,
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

/// Whether every component of `vectors` is finite (exactly): an exponent field of all ones
/// carries into the sign bit when one is added to its lowest bit, so one OR over the
/// components and one test decide, with no float comparison.
#[inline(always)]
fn finite<T: Real, const N: usize>(vectors: &[Vector3<T>; N]) -> bool {
    let mut carries = 0;
    for v in vectors {
        carries |= v.x.exponent_carry() | v.y.exponent_carry() | v.z.exponent_carry();
    }
    carries & T::SIGN_BIT == 0
}

/// Zero if `x` is finite, else non-zero: `x − x` is `+0` for a finite `x` and NaN
/// otherwise. (A sum that overflows is not finite either: a conservative probe.)
#[inline(always)]
#[allow(clippy::eq_op)] // x − x is the point: +0 or NaN
fn non_finite_bits<T: Real>(x: T) -> u64 {
    (x - x).raw_bits()
}

/// The OR of the sign bits of every component of `margins`: zero when each is `+0`, positive
/// or a NaN without its sign (which [`non_finite_bits`] of a sum catches). Gathered by OR,
/// with no float comparison.
#[inline(always)]
fn sign_bits<T: Real, const N: usize>(margins: &[Vector3<T>; N]) -> u64 {
    let mut signs = 0;
    for m in margins {
        signs |= m.x.raw_bits() | m.y.raw_bits() | m.z.raw_bits();
    }
    signs & T::SIGN_BIT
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

/// The safe output of a step with `fault`: pure damping `−b ⊙ q̇` within `±τ_max` for a
/// finite `q̇`, else zero torque.
#[cold]
#[inline(never)]
fn fallback<T: Real>(
    damping: &Vector3<T>,
    limits: &Limits<T>,
    qd: &Vector3<T>,
    fault: Fault,
) -> ControlOutput<T> {
    let damped = -damping.component_mul(qd);
    // Pure damping can itself overflow (|b q̇| beyond the float range with no torque limit).
    let torque = if finite(&[damped]) {
        let limit = &limits.torque;
        clamp(&damped, &(-limit), limit)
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
