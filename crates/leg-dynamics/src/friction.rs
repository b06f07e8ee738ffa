//! Joint friction (Sect. 2): viscous plus smoothed Coulomb, `τ_f = −b q̇ − f_c tanh(q̇/ω_s)`.

use nalgebra::Vector3;

use crate::leg::Leg;
use crate::scalar::Real;

impl<T: Real> Leg<T> {
    /// The friction torque `τ_f = −b q̇ − f_c tanh(q̇/ω_s)` (N m, 3) acting on the joints at
    /// velocities `qd` (rad/s), per joint, with the parameters' `viscous` (b), `coulomb`
    /// (f_c) and `friction_smoothing` (ω_s). It never adds energy: `τ_fᵀ q̇ ≤ 0`.
    #[inline]
    pub fn friction_torque(&self, qd: &Vector3<T>) -> Vector3<T> {
        let p = &self.params;
        let viscous = -p.viscous.component_mul(qd);
        if self.k.has_coulomb {
            let s = self.k.inv_smoothing;
            viscous
                - Vector3::new(
                    p.coulomb.x * (qd.x * s).tanh(),
                    p.coulomb.y * (qd.y * s).tanh(),
                    p.coulomb.z * (qd.z * s).tanh(),
                )
        } else {
            viscous
        }
    }
}
