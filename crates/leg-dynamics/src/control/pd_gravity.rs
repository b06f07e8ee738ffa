//! PD with gravity compensation.

use crate::control::{
    ControlOutput, Controller, JointReference, JointState, Limits, PdGains, guarded,
};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// PD plus gravity compensation: `u = K_p (q_d − q) + K_d (q̇_d − q̇) + Ĝ(q)` (N m), with
/// `Ĝ` the internal model's gravity torque (zero for [`Model::Simplified`], which then is
/// plain PD). Removes the full model's steady-state sag `K_p (q_d − q) = G(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGravity<T> {
    /// The internal model of the leg.
    pub leg: Leg<T>,
    /// Which of its models the law uses.
    pub model: Model,
    /// The gains.
    pub gains: PdGains<T>,
    /// The enforced limits (of `leg`).
    pub limits: Limits<T>,
}

impl<T: Real> PdGravity<T> {
    /// The law with internal model `leg` (whose limits it enforces) and `model`.
    pub fn new(leg: Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self {
            limits: Limits::of(&leg),
            leg,
            model,
            gains,
        }
    }
}

impl<T: Real> Controller<T> for PdGravity<T> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        guarded(&self.gains, &self.limits, state, reference, |r| {
            let pd = self.gains.pd_torque(state, r);
            match self.model {
                Model::Full => pd + self.leg.gravity_torque(&state.q),
                Model::Simplified => pd,
            }
        })
    }
}
