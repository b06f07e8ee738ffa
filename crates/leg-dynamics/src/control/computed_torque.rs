//! Computed-torque (inverse-dynamics) control.

use nalgebra::Vector3;

use crate::control::model_based::{ModelBasedEquation, ModelBasedLaw};
use crate::control::{Guarded, JointReference, JointState, validate_gains};
use crate::error::LegError;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

/// Diagonal gains of [`ComputedTorque`], which act on accelerations: `K_p` (1/s², positive)
/// and `K_d` (1/s, non-negative), one per joint (3-vectors), in the corrected acceleration
/// `v = q̈_d + K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)` (rad/s²). With an exact model each joint's
/// error then obeys `ë + K_d ė + K_p e = 0`: natural frequency `√K_p` (rad/s), damping ratio
/// `K_d / (2 √K_p)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorqueGains<T> {
    kp: Vector3<T>,
    kd: Vector3<T>,
}

impl<T: Real> ComputedTorqueGains<T> {
    /// The bandwidth ω (rad/s) of [`ComputedTorqueGains::comparison_default`]: a critically
    /// damped error response of 30 rad/s, well inside a 1 kHz control loop.
    pub const COMPARISON_OMEGA: f64 = 30.0;

    /// Validated gains: `kp` (1/s², 3) and `kd` (1/s, 3).
    ///
    /// # Errors
    /// [`LegError::InvalidGain`] naming `"kp"` or `"kd"`, the joint and the value, for a
    /// non-finite gain, a `kp` that is not positive or a negative `kd`.
    pub fn new(kp: Vector3<T>, kd: Vector3<T>) -> Result<Self, LegError> {
        validate_gains(&[("kp", &kp, true), ("kd", &kd, false)])?;
        Ok(Self { kp, kd })
    }

    /// A critically damped error response of natural frequency `omega` (rad/s) on every
    /// joint: `K_p = ω²` (1/s²), `K_d = 2ω` (1/s), so that `e(t) = (e₀ + (ė₀ + ω e₀) t) e^{−ωt}`.
    ///
    /// # Errors
    /// [`LegError::InvalidBandwidth`] if `omega` is not positive and finite, or its square
    /// is not (it overflows or underflows the float type).
    pub fn critically_damped(omega: T) -> Result<Self, LegError> {
        // A negative, zero, NaN or infinite ω fails the gains' own checks (2ω < 0,
        // ω² = 0 or non-finite), as does one whose square leaves the float range.
        let two = lit::<T>(2.0);
        Self::new(Vector3::repeat(omega * omega), Vector3::repeat(two * omega)).map_err(|_| {
            LegError::InvalidBandwidth {
                value: omega.as_f64(),
            }
        })
    }

    /// The gains the controller comparison uses: [`ComputedTorqueGains::critically_damped`]
    /// at [`ComputedTorqueGains::COMPARISON_OMEGA`] = 30 rad/s, i.e. `K_p = 900` s⁻²,
    /// `K_d = 60` s⁻¹ on every joint.
    pub fn comparison_default() -> Self {
        let omega = lit::<T>(Self::COMPARISON_OMEGA);
        Self {
            kp: Vector3::repeat(omega * omega),
            kd: Vector3::repeat(lit::<T>(2.0) * omega),
        }
    }

    /// `K_p` (1/s², the diagonal).
    pub fn kp(&self) -> &Vector3<T> {
        &self.kp
    }

    /// `K_d` (1/s, the diagonal).
    pub fn kd(&self) -> &Vector3<T> {
        &self.kd
    }

    /// The PD correction `K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)` (rad/s², 3) of `state` toward
    /// `reference`, to be added to `q̈_d`.
    #[inline(always)]
    pub fn feedback_acceleration(
        &self,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T> {
        self.kp.component_mul(&(reference.q - state.q))
            + self.kd.component_mul(&(reference.qd - state.qd))
    }

    /// The fallback damping `b = K_d ⊙ d_min` (N m s/rad, 3) of [`ComputedTorque::new`]'s
    /// guard, with `d_min` the smallest value each diagonal entry `D_ii(q)` (kg m²) of `leg`'s
    /// mass matrix takes over all configurations (a lower bound of it for legs whose links'
    /// `I_zz < I_xx`):
    ///
    /// - `D11 ≥ D11(c2 = c23 = 0)`, the yaw inertia with both links along the yaw axis,
    /// - `D22 ≥ D22(c3 = −1)`, the knee folded back,
    /// - `D33`, constant.
    ///
    /// The nominal law damps joint `i` by `D(q) K_d`, whose diagonal is `K_d,i D_ii(q)`; the
    /// fallback `−b ⊙ q̇` decays each joint's velocity at the rate `b_i / D_ii(q) ≤ K_d,i`,
    /// never faster than the gains were designed for, at any configuration (so a sampled
    /// loop fast enough for the nominal law is fast enough for the fallback), and damps
    /// stretched-out configurations less than the nominal law would.
    pub fn fallback_damping(&self, leg: &Leg<T>) -> Vector3<T> {
        let k = &leg.k;
        let negative_part = |x: T| if x < T::zero() { x } else { T::zero() };
        let d_min = Vector3::new(
            k.d11_0 + negative_part(k.alpha2) + negative_part(k.alpha3),
            k.d22_0 - lit::<T>(2.0) * k.h0.abs(),
            k.d33,
        );
        // Rounding must not make a bound of a positive quantity negative.
        self.kd
            .component_mul(&d_min)
            .map(|b| if b > T::zero() { b } else { T::zero() })
    }
}

/// Computed torque: `u = ID(q, q̇, v)` with `v = q̈_d + K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)`
/// (rad/s², 3) the PD-corrected acceleration ([`ComputedTorqueGains`], 1/s² and 1/s), i.e.
/// `u = D(q) v + C(q, q̇) q̇ + G(q) − τ_f(q̇)` (N m, 3) from the internal model (full, or
/// simplified without `C q̇ + G`). With an exact full model the error obeys
/// `ë + K_d ė + K_p e = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ComputedTorqueEquation;

impl<T: Real> ModelBasedEquation<T> for ComputedTorqueEquation {
    type Gains = ComputedTorqueGains<T>;

    #[inline(always)]
    fn torque(
        law: &ModelBasedLaw<T, Self>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T> {
        let v = reference.qdd + law.gains().feedback_acceleration(state, reference);
        law.leg()
            .inverse_dynamics(&state.q, &state.qd, &v, None, law.model())
    }

    /// [`ComputedTorqueGains::fallback_damping`] (N m s/rad).
    fn fallback_damping(gains: &ComputedTorqueGains<T>, leg: &Leg<T>) -> Vector3<T> {
        gains.fallback_damping(leg)
    }
}

/// The law of [`ComputedTorque`].
pub type ComputedTorqueLaw<T> = ModelBasedLaw<T, ComputedTorqueEquation>;

/// Computed-torque control ([`ComputedTorqueEquation`], N m) in a [`Guard`](super::Guard) whose fallback
/// damping is [`ComputedTorqueGains::fallback_damping`] (N m s/rad).
pub type ComputedTorque<T> = Guarded<T, ComputedTorqueLaw<T>>;
