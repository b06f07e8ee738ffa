//! Joint friction (Sect. 2): viscous plus smoothed Coulomb, `τ_f = −b q̇ − f_c tanh(q̇/ω_s)`.

use nalgebra::Vector3;

use crate::leg::{Coefficients, Leg};
use crate::scalar::{Arithmetic, Real};

impl<S: Arithmetic> Coefficients<S, S::Mask> {
    /// `τ_f`; see [`Leg::friction_torque`].
    #[inline(always)]
    pub(crate) fn friction_torque(&self, qd: &Vector3<S>) -> Vector3<S> {
        let (b, f) = (&self.viscous, &self.coulomb);
        let viscous = Vector3::new(-(b.x * qd.x), -(b.y * qd.y), -(b.z * qd.z));
        let coulomb = self.has_coulomb;
        if !S::any_set(coulomb) {
            return viscous;
        }
        let s = self.inv_smoothing;
        let with_coulomb = viscous
            - Vector3::new(
                f.x * (qd.x * s).tanh_of(),
                f.y * (qd.y * s).tanh_of(),
                f.z * (qd.z * s).tanh_of(),
            );
        if S::all_set(coulomb) {
            return with_coulomb;
        }
        // Lanes that mix legs with and without Coulomb friction: a lane without takes the
        // viscous torque its scalar call returns (`v − 0 · tanh` may differ in a zero's
        // sign, and is NaN where `q̇/ω_s` is).
        let pick = |a: S, b: S| S::choose(coulomb, a, b);
        Vector3::new(
            pick(with_coulomb.x, viscous.x),
            pick(with_coulomb.y, viscous.y),
            pick(with_coulomb.z, viscous.z),
        )
    }
}

impl<T: Real> Leg<T> {
    /// The friction torque `τ_f = −b q̇ − f_c tanh(q̇/ω_s)` (N m, 3) acting on the joints at
    /// velocities `qd` (rad/s), per joint, with the parameters' `viscous` (b), `coulomb`
    /// (f_c) and `friction_smoothing` (ω_s) (`docs/model.md` §9). It never adds energy:
    /// `τ_fᵀ q̇ ≤ 0`.
    #[inline]
    pub fn friction_torque(&self, qd: &Vector3<T>) -> Vector3<T> {
        self.k.friction_torque(qd)
    }
}
