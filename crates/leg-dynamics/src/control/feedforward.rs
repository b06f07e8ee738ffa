//! PD with inverse-dynamics feed-forward along the reference.

use crate::control::{
    ControlOutput, Controller, JointReference, JointState, Limits, PdGains, guarded,
};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// Feed-forward control: `u = ID(q_d, q̇_d, q̈_d) + K_p (q_d − q) + K_d (q̇_d − q̇)` (N m),
/// with `ID` the internal model's inverse dynamics ([`Leg::inverse_dynamics`], full or
/// simplified, friction compensated, no foot force). The model term depends on the
/// reference only, so it can be precomputed along a planned trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedforward<T> {
    /// The internal model of the leg.
    pub leg: Leg<T>,
    /// Which of its models the law uses.
    pub model: Model,
    /// The gains.
    pub gains: PdGains<T>,
    /// The enforced limits (of `leg`).
    pub limits: Limits<T>,
}

impl<T: Real> Feedforward<T> {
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

impl<T: Real> Controller<T> for Feedforward<T> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        guarded(&self.gains, &self.limits, state, reference, |r| {
            self.leg
                .inverse_dynamics(&r.q, &r.qd, &r.qdd, None, self.model)
                + self.gains.pd_torque(state, r)
        })
    }
}
