//! Computed-torque (inverse-dynamics) control.

use crate::control::{
    ControlOutput, Controller, JointReference, JointState, Limits, PdGains, guarded,
};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// Computed torque: `u = ID(q, q̇, q̈_d + K_p (q_d − q) + K_d (q̇_d − q̇))` (N m), i.e.
/// `D(q) v + C(q, q̇) q̇ + G(q) − τ_f(q̇)` with `v` the PD-corrected acceleration, from the
/// internal model (full, or simplified without `C q̇ + G`). With an exact full model the
/// error obeys `ë + K_d ė + K_p e = 0`, so here the gains are in 1/s² and 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorque<T> {
    /// The internal model of the leg.
    pub leg: Leg<T>,
    /// Which of its models the law uses.
    pub model: Model,
    /// The gains (1/s² and 1/s).
    pub gains: PdGains<T>,
    /// The enforced limits (of `leg`).
    pub limits: Limits<T>,
}

impl<T: Real> ComputedTorque<T> {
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

impl<T: Real> Controller<T> for ComputedTorque<T> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        guarded(&self.gains, &self.limits, state, reference, |r| {
            let v = r.qdd + self.gains.pd_torque(state, r);
            self.leg
                .inverse_dynamics(&state.q, &state.qd, &v, None, self.model)
        })
    }
}
