//! PD with inverse-dynamics feed-forward along the reference.

use nalgebra::Vector3;

use crate::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits, PdGains};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// Feed-forward control: `u = ID(q_d, q̇_d, q̈_d) + K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)`
/// (N m, 3), with [`PdGains`] in N m/rad and N m s/rad and `ID` the internal model's
/// inverse dynamics ([`crate::Leg::inverse_dynamics`], full or simplified, friction
/// compensated, no foot force). The model term depends on the reference only, so it can be
/// precomputed along a planned trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedforwardLaw<T> {
    leg: Leg<T>,
    model: Model,
    gains: PdGains<T>,
}

impl<T: Real> FeedforwardLaw<T> {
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

impl<T: Real> ControlLaw<T> for FeedforwardLaw<T> {
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        let r = reference;
        self.leg
            .inverse_dynamics(&r.q, &r.qd, &r.qdd, None, self.model)
            + self.gains.pd_torque(state, r)
    }
}

/// Feed-forward control ([`FeedforwardLaw`], N m) in a [`Guard`] with fallback damping
/// `K_d` (N m s/rad).
pub type Feedforward<T> = Guarded<T, FeedforwardLaw<T>>;

impl<T: Real> Feedforward<T> {
    /// The law with internal model `leg` (copied; its torque and joint limits are enforced)
    /// and `model`, and `gains`.
    pub fn new(leg: &Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self::from_parts(
            FeedforwardLaw::new(leg, model, gains),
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
