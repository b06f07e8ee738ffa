//! The paper's PD law (Eq. 30).

use crate::control::{
    ControlOutput, Controller, JointReference, JointState, Limits, PdGains, guarded,
};
use crate::leg::Leg;
use crate::scalar::Real;

/// PD control, Eq. 30: `u = K_p (q_d − q) + K_d (q̇_d − q̇)` (N m), saturated at `τ_max`.
/// Uses no model of the leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd<T> {
    /// The gains.
    pub gains: PdGains<T>,
    /// The enforced limits.
    pub limits: Limits<T>,
}

impl<T: Real> Pd<T> {
    /// PD control of `leg` (whose torque and joint limits it enforces) with `gains`.
    pub fn new(leg: &Leg<T>, gains: PdGains<T>) -> Self {
        Self {
            gains,
            limits: Limits::of(leg),
        }
    }
}

impl<T: Real> Controller<T> for Pd<T> {
    #[inline]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> ControlOutput<T> {
        guarded(&self.gains, &self.limits, state, reference, |r| {
            self.gains.pd_torque(state, r)
        })
    }
}
