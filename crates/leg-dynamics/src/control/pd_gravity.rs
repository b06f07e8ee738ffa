//! PD with gravity compensation.

use nalgebra::Vector3;

use crate::control::model_based::{ModelBasedEquation, ModelBasedLaw};
use crate::control::{Guarded, JointReference, JointState, PdGains};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// PD plus gravity compensation: `u = K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇) + Ĝ(q)` (N m, 3),
/// with [`PdGains`] in N m/rad and N m s/rad and `Ĝ` the internal model's gravity torque
/// (zero for [`Model::Simplified`], which then is plain PD). Removes the full model's
/// steady-state sag `K_p (q_d − q) = G(q)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GravityCompensation;

impl<T: Real> ModelBasedEquation<T> for GravityCompensation {
    type Gains = PdGains<T>;

    #[inline(always)]
    fn torque(
        law: &ModelBasedLaw<T, Self>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T> {
        let pd = law.gains().pd_torque(state, reference);
        match law.model() {
            Model::Full => pd + law.leg().gravity_torque(&state.q),
            Model::Simplified => pd,
        }
    }

    /// `K_d` (N m s/rad).
    fn fallback_damping(gains: &PdGains<T>, _leg: &Leg<T>) -> Vector3<T> {
        *gains.kd()
    }
}

/// The law of [`PdGravity`].
pub type GravityCompensationLaw<T> = ModelBasedLaw<T, GravityCompensation>;

/// PD plus gravity compensation ([`GravityCompensation`], N m) in a [`Guard`](super::Guard) with
/// fallback damping `K_d` (N m s/rad).
pub type PdGravity<T> = Guarded<T, GravityCompensationLaw<T>>;
