//! Kinetic and potential energy (SPEC §3).

use nalgebra::Vector3;

use crate::configuration::Configuration;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

impl<T: Real> Configuration<'_, T> {
    /// Kinetic energy `K = ½ q̇ᵀ D(q) q̇` (J) at joint velocities `qd` (rad/s), armature
    /// included.
    #[inline]
    pub fn kinetic_energy(&self, qd: &Vector3<T>) -> T {
        qd.dot(&self.mass_matrix_structured().mul(qd)) * lit(0.5)
    }

    /// Potential energy `V = −Σᵢ mᵢ gᵀ pᵢ` (J) of the centres of mass `pᵢ` in H, zero at the
    /// hip origin.
    #[inline]
    pub fn potential_energy(&self) -> T {
        let kernel = self.kernel();
        let (p_c, p_s) = kernel.first_moments();
        let (g_r, _) = kernel.gravity_in_leg_plane();
        self.leg.k.potential_0 - p_c * g_r - p_s * self.leg.params.gravity.z
    }
}

impl<T: Real> Leg<T> {
    /// `(K, V)` (J): kinetic and potential energy at `(q, q̇)` (rad, rad/s); see
    /// [`Configuration::kinetic_energy`] and [`Configuration::potential_energy`].
    pub fn energy(&self, q: &Vector3<T>, qd: &Vector3<T>) -> (T, T) {
        let at = self.at_pitch(q, false);
        (at.kinetic_energy(qd), at.potential_energy())
    }
}
