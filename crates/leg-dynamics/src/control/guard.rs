//! The guard every controller runs around its law: NaN and infinity faults, reference
//! clamping, torque saturation.

use nalgebra::Vector3;

use crate::control::{
    ControlLaw, ControlOutput, Controller, Fault, JointReference, JointState, Limits,
    validate_gains,
};
use crate::error::LegError;
use crate::params::check_limits;
use crate::scalar::{Real, lit};

/// What the guard of the module documentation enforces and falls back to: the [`Limits`]
/// (torque limit `τ_max` in N m, joint limits in rad) and the damping `b` (N m s/rad,
/// non-negative, one per joint) of the pure-damping fallback `u = −b ⊙ q̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guard<T> {
    limits: Limits<T>,
    damping: Vector3<T>,
    /// `τ_max`, with the largest finite value where it is `+inf`: `|τ| ≤ bound` then holds
    /// exactly when `τ` is finite and within `±τ_max`.
    torque_bound: Vector3<T>,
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
        let torque_bound = limits.torque.map(|t| {
            if t > T::largest_finite() {
                T::largest_finite()
            } else {
                t
            }
        });
        Self {
            limits,
            damping,
            torque_bound,
        }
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
    /// The nominal path is two tests, one before the law and one after, each of
    /// comparisons that are false for a NaN, chained without a branch between them:
    ///
    /// - before: [`finiteness_probe`] of the inputs is finite, which holds when each input
    ///   (`q`, `q̇`, `q_d`, `q̇_d`, `q̈_d`) is, and `lower ≤ q_d ≤ upper` per joint. Otherwise
    ///   [`Guarded::run_exact`] tests the inputs one by one, answers a non-finite one with
    ///   the fallback before the law runs (no trigonometry for a NaN), and clamps the
    ///   reference.
    /// - after: `|τ| ≤ τ_max` per joint, with the largest finite value for an infinite
    ///   `τ_max`, which also proves `τ` finite. Otherwise [`Guard::finish`] falls back for a
    ///   non-finite torque or saturates.
    ///
    /// The first test is conservative (a probe that overflows is a false alarm, sorted out
    /// on the exact path). Probing every input, rather than relying on the torque to carry
    /// a non-finite input through, is what makes the guard sound for any law: one that
    /// ignores `q` must still fault on a NaN `q`.
    #[inline(always)]
    fn run<L: ControlLaw<T>>(
        guarded: &Guarded<T, L>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> ControlOutput<T> {
        let guard = &guarded.guard;
        let (lower, upper) = (&guard.limits.lower, &guard.limits.upper);
        let probe = finiteness_probe(state, reference);
        let clear = is_finite(probe) && within(&reference.q, lower, upper);
        if !clear {
            return guarded.run_exact(state, reference, probe);
        }
        guard.conclude(guarded.law.torque(state, reference), state, false)
    }

    /// The output for the law's `torque`, after the test after the law: the torque as it
    /// is if each `|τ| ≤ τ_max` (it is finite and needs no saturation), else
    /// [`Guard::finish`]'s.
    #[inline(always)]
    fn conclude(
        &self,
        torque: Vector3<T>,
        state: &JointState<T>,
        reference_clamped: bool,
    ) -> ControlOutput<T> {
        if !within_bound(&torque, &self.torque_bound) {
            // The torque in registers: the nominal path then needs no stack frame.
            return self.finish(torque.x, torque.y, torque.z, &state.qd, reference_clamped);
        }
        ControlOutput {
            torque,
            fault: None,
            saturated: false,
            reference_clamped,
        }
    }

    /// The exact test of the inputs, when the test before the law was not clear: the
    /// fallback if one is not finite, else the reference with its angles clamped into the
    /// joint limits and whether that changed them. A finite [`finiteness_probe`]
    /// (`probe_finite`) already proves each input finite.
    #[inline(always)]
    fn admit(
        &self,
        state: &JointState<T>,
        reference: &JointReference<T>,
        probe_finite: bool,
    ) -> Result<(JointReference<T>, bool), ControlOutput<T>> {
        let limits = &self.limits;
        let fault = if probe_finite {
            None
        } else if !finite(&[state.q, state.qd]) {
            Some(Fault::NonFiniteState)
        } else if !finite(&[reference.q, reference.qd, reference.qdd]) {
            Some(Fault::NonFiniteReference)
        } else {
            None
        };
        if let Some(fault) = fault {
            return Err(fallback(self, &state.qd, fault));
        }
        if within(&reference.q, &limits.lower, &limits.upper) {
            // A false alarm of the probe: nothing to clamp.
            return Ok((*reference, false));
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

    /// The exact test of the law's torque `(x, y, z)`: the fallback (damping the
    /// velocities `qd`) if it is not finite, else the torque saturated to `±τ_max`.
    #[cold]
    #[inline(never)]
    fn finish(
        &self,
        x: T,
        y: T,
        z: T,
        qd: &Vector3<T>,
        reference_clamped: bool,
    ) -> ControlOutput<T> {
        let limits = &self.limits;
        let torque = Vector3::new(x, y, z);
        if !finite(&[torque]) {
            return fallback(self, qd, Fault::NonFiniteTorque);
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

impl<T: Real, L: ControlLaw<T>> Guarded<T, L> {
    /// The step when the test before the law was not clear: [`Guard::admit`], then the
    /// law on the clamped reference and [`Guard::conclude`]. Out of line, with its own copy
    /// of the law, so that the nominal path keeps nothing alive across a call; it takes
    /// what [`Controller::torque`] takes, in the same registers, and the probe.
    #[cold]
    #[inline(never)]
    fn run_exact(
        &self,
        state: &JointState<T>,
        reference: &JointReference<T>,
        probe: T,
    ) -> ControlOutput<T> {
        match self.guard.admit(state, reference, is_finite(probe)) {
            Ok((clamped, reference_clamped)) => {
                let torque = self.law.torque(state, &clamped);
                self.guard.conclude(torque, state, reference_clamped)
            }
            Err(fallback) => fallback,
        }
    }
}

impl<T: Real, L> Guarded<T, L> {
    /// The guard around a step whose reference is not a [`JointReference`] but the
    /// vectors `reference` (a foot's position and velocity, say), and whose torque is
    /// `torque()`: the fallback with [`Fault::NonFiniteState`] or
    /// [`Fault::NonFiniteReference`] if an input is not finite (before `torque` runs),
    /// else the torque through the test after the law ([`Guard::conclude`]). There are no
    /// joint angles in the reference to clamp.
    #[inline(always)]
    pub(crate) fn run_toward(
        &self,
        state: &JointState<T>,
        reference: &[Vector3<T>; 2],
        torque: impl FnOnce() -> Vector3<T>,
    ) -> ControlOutput<T> {
        let [a, b] = reference;
        if !finite(&[state.q, state.qd, *a, *b]) {
            let fault = if finite(&[state.q, state.qd]) {
                Fault::NonFiniteReference
            } else {
                Fault::NonFiniteState
            };
            return fallback(&self.guard, &state.qd, fault);
        }
        self.guard.conclude(torque(), state, false)
    }
}

impl<T: Real, L: ControlLaw<T>> Controller<T> for Guarded<T, L> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        Guard::run(self, state, reference)
    }
}

/// Whether every component of `vectors` is finite, exactly: the sum of the components,
/// each scaled by 1/16 (exactly, a power of two), is finite then, since fifteen terms of at
/// most `MAX/16` cannot overflow, and non-finite when one of them is. One multiply-add per
/// component and one comparison.
#[inline(always)]
fn finite<T: Real, const N: usize>(vectors: &[Vector3<T>; N]) -> bool {
    const { assert!(N <= 5, "at most fifteen components") };
    let sixteenth = lit::<T>(0.0625);
    let mut sum = T::zero();
    for v in vectors {
        sum = sum + v.x * sixteenth + v.y * sixteenth + v.z * sixteenth;
    }
    is_finite(sum)
}

/// Whether `x` is finite, as one subtraction and one comparison: `x − x` is 0 exactly when
/// `x` is finite, NaN otherwise.
#[inline(always)]
#[allow(clippy::eq_op)] // x − x is the point
fn is_finite<T: Real>(x: T) -> bool {
    x - x == T::zero()
}

/// Whether `lower ≤ v ≤ upper` in every component (false for a NaN).
#[inline(always)]
fn within<T: Real>(v: &Vector3<T>, lower: &Vector3<T>, upper: &Vector3<T>) -> bool {
    (lower.x <= v.x && v.x <= upper.x)
        && (lower.y <= v.y && v.y <= upper.y)
        && (lower.z <= v.z && v.z <= upper.z)
}

/// Whether `|v| ≤ bound` in every component (false for a NaN): one absolute value and one
/// comparison each.
#[inline(always)]
fn within_bound<T: Real>(v: &Vector3<T>, bound: &Vector3<T>) -> bool {
    v.x.abs() <= bound.x && v.y.abs() <= bound.y && v.z.abs() <= bound.z
}

/// A value that is finite when every input is (bar an overflow, a false alarm) and
/// non-finite when one is not: `Σ ėᵢ q̈_d,i + ¼ Σ eᵢ` with `e = q_d − q`, `ė = q̇_d − q̇`.
///
/// A difference is non-finite when either operand is, and a non-finite factor makes its
/// product non-finite (`0 · ∞` is NaN), as it does a sum: so nine numbers probe all
/// fifteen inputs, in six multiply-adds. `e` and `ė` are what the feedback laws compute
/// anyway, so the compiler shares them with the law. The angle errors are scaled rather
/// than multiplied, so that a huge but finite angle alone is no false alarm.
#[inline(always)]
fn finiteness_probe<T: Real>(state: &JointState<T>, reference: &JointReference<T>) -> T {
    let e = reference.q - state.q;
    let ed = reference.qd - state.qd;
    let qdd = &reference.qdd;
    let quarter = lit::<T>(0.25);
    ed.x * qdd.x + ed.y * qdd.y + ed.z * qdd.z + e.x * quarter + e.y * quarter + e.z * quarter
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

/// The safe output of a step with `fault`: pure damping `−b ⊙ q̇` of `guard` within
/// `±τ_max` for a finite `q̇`, else zero torque.
#[cold]
#[inline(never)]
fn fallback<T: Real>(guard: &Guard<T>, qd: &Vector3<T>, fault: Fault) -> ControlOutput<T> {
    let damped = -guard.damping.component_mul(qd);
    let torque = if within_bound(&damped, &guard.torque_bound) {
        damped
    } else if finite(&[damped]) {
        let limit = &guard.limits.torque;
        clamp(&damped, &(-limit), limit)
    } else {
        // Pure damping can itself overflow (|b q̇| beyond the float range with no limit).
        Vector3::zeros()
    };
    ControlOutput {
        torque,
        fault: Some(fault),
        saturated: false,
        reference_clamped: false,
    }
}
