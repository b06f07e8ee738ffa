//! The paper's PD law (Eq. 30).

use nalgebra::Vector3;

use crate::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits, PdGains};
use crate::leg::Leg;
use crate::scalar::Real;

/// The law of Eq. 30: `u = K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)` (N m, 3), with
/// [`PdGains`] in N m/rad and N m s/rad. Uses no model of the leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdLaw<T> {
    gains: PdGains<T>,
}

impl<T: Real> PdLaw<T> {
    /// The PD law with `gains`.
    pub fn new(gains: PdGains<T>) -> Self {
        Self { gains }
    }

    /// The gains (N m/rad, N m s/rad).
    pub fn gains(&self) -> &PdGains<T> {
        &self.gains
    }
}

impl<T: Real> ControlLaw<T> for PdLaw<T> {
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        self.gains.pd_torque(state, reference)
    }
}

/// PD control, Eq. 30: `u = K_p ⊙ (q_d − q) + K_d ⊙ (q̇_d − q̇)` (N m, 3), saturated at
/// `τ_max`, with the fallback damping `K_d` (N m s/rad): [`PdLaw`] in a [`Guard`].
pub type Pd<T> = Guarded<T, PdLaw<T>>;

impl<T: Real> Pd<T> {
    /// PD control of `leg` (whose torque and joint limits it enforces) with `gains`.
    pub fn new(leg: &Leg<T>, gains: PdGains<T>) -> Self {
        Self::from_parts(
            PdLaw::new(gains),
            Guard::from_validated(Limits::of(leg), *gains.kd()),
        )
    }

    /// The gains (N m/rad, N m s/rad).
    pub fn gains(&self) -> &PdGains<T> {
        self.law().gains()
    }
}
