//! PD with inverse-dynamics feed-forward along the reference.

use crate::control::model_based::ModelBased;
use crate::control::{ControlOutput, Controller, JointReference, JointState, guarded};
use crate::scalar::Real;

/// Marker of the law of [`Feedforward`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InverseDynamicsFeedforward;

/// Feed-forward control: `u = ID(q_d, q̇_d, q̈_d) + K_p (q_d − q) + K_d (q̇_d − q̇)` (N m),
/// with `ID` the internal model's inverse dynamics ([`crate::Leg::inverse_dynamics`], full or
/// simplified, friction compensated, no foot force). The model term depends on the
/// reference only, so it can be precomputed along a planned trajectory.
pub type Feedforward<T> = ModelBased<T, InverseDynamicsFeedforward>;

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
