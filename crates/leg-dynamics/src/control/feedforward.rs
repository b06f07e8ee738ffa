//! PD with inverse-dynamics feed-forward along the reference.

use nalgebra::Vector3;

use crate::control::model_based::{ModelBasedEquation, ModelBasedLaw};
use crate::control::{Guarded, JointReference, JointState, PdGains};
use crate::leg::Leg;
use crate::scalar::Real;

/// Feed-forward control: `u = ID(q_d, q̇_d, q̈_d) + K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)`
/// (N m, 3), with [`PdGains`] in N m/rad and N m s/rad and `ID` the internal model's
/// inverse dynamics ([`crate::Leg::inverse_dynamics`], full or simplified, friction
/// compensated, no foot force). The model term depends on the reference only, so it can be
/// precomputed along a planned trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InverseDynamicsFeedforward;

impl<T: Real> ModelBasedEquation<T> for InverseDynamicsFeedforward {
    type Gains = PdGains<T>;

    #[inline(always)]
    fn torque(
        law: &ModelBasedLaw<T, Self>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T> {
        let r = reference;
        law.leg()
            .inverse_dynamics(&r.q, &r.qd, &r.qdd, None, law.model())
            + law.gains().pd_torque(state, r)
    }

    /// `K_d` (N m s/rad).
    fn fallback_damping(gains: &PdGains<T>, _leg: &Leg<T>) -> Vector3<T> {
        *gains.kd()
    }
}

/// The law of [`Feedforward`].
pub type FeedforwardLaw<T> = ModelBasedLaw<T, InverseDynamicsFeedforward>;

/// Feed-forward control ([`InverseDynamicsFeedforward`], N m) in a [`Guard`](super::Guard) with fallback
/// damping `K_d` (N m s/rad).
pub type Feedforward<T> = Guarded<T, FeedforwardLaw<T>>;
