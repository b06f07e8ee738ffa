//! PD with gravity compensation.

use crate::control::model_based::ModelBased;
use crate::control::{ControlOutput, Controller, JointReference, JointState, guarded};
use crate::leg::Model;
use crate::scalar::Real;

/// Marker of the law of [`PdGravity`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GravityCompensation;

/// PD plus gravity compensation: `u = K_p (q_d − q) + K_d (q̇_d − q̇) + Ĝ(q)` (N m), with
/// `Ĝ` the internal model's gravity torque (zero for [`Model::Simplified`], which then is
/// plain PD). Removes the full model's steady-state sag `K_p (q_d − q) = G(q)`.
pub type PdGravity<T> = ModelBased<T, GravityCompensation>;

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
