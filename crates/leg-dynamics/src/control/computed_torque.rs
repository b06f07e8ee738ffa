//! Computed-torque (inverse-dynamics) control.

use crate::control::model_based::ModelBased;
use crate::control::{ControlOutput, Controller, JointReference, JointState, guarded};
use crate::scalar::Real;

/// Marker of the law of [`ComputedTorque`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ComputedTorqueLaw;

/// Computed torque: `u = ID(q, q̇, q̈_d + K_p (q_d − q) + K_d (q̇_d − q̇))` (N m), i.e.
/// `D(q) v + C(q, q̇) q̇ + G(q) − τ_f(q̇)` with `v` the PD-corrected acceleration, from the
/// internal model (full, or simplified without `C q̇ + G`). With an exact full model the
/// error obeys `ë + K_d ė + K_p e = 0`, so here the gains are in 1/s² and 1/s.
pub type ComputedTorque<T> = ModelBased<T, ComputedTorqueLaw>;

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
