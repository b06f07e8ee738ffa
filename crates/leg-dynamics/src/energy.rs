//! Kinetic and potential energy (`docs/model.md` §10).

use nalgebra::Vector3;

use crate::configuration::Configuration;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

impl<T: Real> Configuration<'_, T> {
    /// Kinetic energy `K = ½ q̇ᵀ D(q) q̇` (J) at joint velocities `qd` (rad/s), armature
    /// included (`docs/model.md` §10).
    #[inline]
    pub fn kinetic_energy(&self, qd: &Vector3<T>) -> T {
        qd.dot(&self.mass_matrix_structured().times(qd)) * lit(0.5)
    }

    /// Potential energy `V = −Σᵢ mᵢ gᵀ pᵢ` (J) of the centres of mass `pᵢ` (m, in H) in the
    /// gravity `g` (m/s², in H) of the parameters, zero at the hip origin
    /// (`docs/model.md` §10); `G = ∂V/∂q`.
    #[inline]
    pub fn potential_energy(&self) -> T {
        let kernel = self.kernel();
        let (p_c, p_s) = kernel.first_moments();
        let (g_r, _) = kernel.gravity_in_leg_plane();
        self.leg.k.potential_0 - p_c * g_r - p_s * self.leg.params.gravity.z
    }
}

impl<T: Real> Leg<T> {
    /// `(K, V)` (J): kinetic energy `½ q̇ᵀ D q̇` and potential energy `−Σᵢ mᵢ gᵀ pᵢ` at
    /// `(q, q̇)` (rad, rad/s), from one [`Leg::at`]; see [`Configuration::kinetic_energy`]
    /// and [`Configuration::potential_energy`].
    pub fn energy(&self, q: &Vector3<T>, qd: &Vector3<T>) -> (T, T) {
        let at = self.at(q);
        (at.kinetic_energy(qd), at.potential_energy())
    }
}
