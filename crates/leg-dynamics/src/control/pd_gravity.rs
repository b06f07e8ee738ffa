//! PD with gravity compensation.

use nalgebra::Vector3;

use crate::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits, PdGains};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// PD plus gravity compensation: `u = K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇) + Ĝ(q)` (N m, 3),
/// with [`PdGains`] in N m/rad and N m s/rad and `Ĝ` the internal model's gravity torque
/// (zero for [`Model::Simplified`], which then is plain PD). Removes the full model's
/// steady-state sag `K_p (q_d − q) = G(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityCompensationLaw<T> {
    leg: Leg<T>,
    model: Model,
    gains: PdGains<T>,
}

impl<T: Real> GravityCompensationLaw<T> {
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

    /// The gains (N m/rad, N m s/rad).
    pub fn gains(&self) -> &PdGains<T> {
        &self.gains
    }
}

impl<T: Real> ControlLaw<T> for GravityCompensationLaw<T> {
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        let pd = self.gains.pd_torque(state, reference);
        match self.model {
            Model::Full => pd + self.leg.gravity_torque(&state.q),
            Model::Simplified => pd,
        }
    }
}

/// PD plus gravity compensation ([`GravityCompensationLaw`], N m) in a [`Guard`] with
/// fallback damping `K_d` (N m s/rad).
pub type PdGravity<T> = Guarded<T, GravityCompensationLaw<T>>;

impl<T: Real> PdGravity<T> {
    /// The law with internal model `leg` (copied; its torque and joint limits are enforced)
    /// and `model`, and `gains`.
    pub fn new(leg: &Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self::from_parts(
            GravityCompensationLaw::new(leg, model, gains),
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

    /// The gains (N m/rad, N m s/rad).
    pub fn gains(&self) -> &PdGains<T> {
        self.law().gains()
    }
}
