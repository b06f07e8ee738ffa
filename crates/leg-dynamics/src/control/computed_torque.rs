//! Computed-torque (inverse-dynamics) control.

use nalgebra::Vector3;

use crate::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits, PdGains};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// Computed torque: `u = ID(q, q̇, v)` with `v = q̈_d + K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)`
/// (rad/s², 3) the PD-corrected acceleration, i.e. `u = D(q) v + C(q, q̇) q̇ + G(q) − τ_f(q̇)`
/// (N m, 3) from the internal model (full, or simplified without `C q̇ + G`). With an exact
/// full model the error obeys `ë + K_d ė + K_p e = 0`, so here the gains are in 1/s² and 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorqueLaw<T> {
    leg: Leg<T>,
    model: Model,
    gains: PdGains<T>,
}

impl<T: Real> ComputedTorqueLaw<T> {
    /// The law with internal model `leg` (copied) and `model`, and `gains`.
    pub fn new(leg: &Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self {
            leg: *leg,
            model,
            gains,
        }
    }

    /// The internal model of the leg (it may differ from the plant).
    pub fn leg(&self) -> &Leg<T> {
        &self.leg
    }

    /// Which of the internal leg's models the law uses.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The gains.
    pub fn gains(&self) -> &PdGains<T> {
        &self.gains
    }
}

impl<T: Real> ControlLaw<T> for ComputedTorqueLaw<T> {
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        let v = reference.qdd + self.gains.pd_torque(state, reference);
        self.leg
            .inverse_dynamics(&state.q, &state.qd, &v, None, self.model)
    }
}

/// Computed-torque control ([`ComputedTorqueLaw`], N m) in a [`Guard`].
pub type ComputedTorque<T> = Guarded<T, ComputedTorqueLaw<T>>;

impl<T: Real> ComputedTorque<T> {
    /// The law with internal model `leg` (copied; its torque and joint limits are enforced)
    /// and `model`, and `gains`.
    pub fn new(leg: &Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self::from_parts(
            ComputedTorqueLaw::new(leg, model, gains),
            Guard::from_validated(Limits::of(leg), *gains.kd()),
        )
    }

    /// The internal model of the leg.
    pub fn leg(&self) -> &Leg<T> {
        self.law().leg()
    }

    /// Which of the internal leg's models the law uses.
    pub fn model(&self) -> Model {
        self.law().model()
    }

    /// The gains.
    pub fn gains(&self) -> &PdGains<T> {
        self.law().gains()
    }
}
