//! Forward dynamics (Eq. 25) and inverse dynamics of the full and the simplified model
//! (`docs/model.md` §11).

use nalgebra::Vector3;

use crate::configuration::{Configuration, Kernel};
use crate::leg::{Leg, Model};
use crate::scalar::{Arithmetic, Real};

impl<S: Arithmetic> Kernel<'_, S> {
    /// `C q̇ + G`; see [`Configuration::bias_torque`].
    #[inline(always)]
    pub(crate) fn bias_torque(&self, qd: &Vector3<S>) -> Vector3<S> {
        self.coriolis_torque(qd) + self.gravity_torque()
    }
}

impl<T: Real> Configuration<'_, T> {
    /// The bias torque `C(q, q̇) q̇ + G(q)` (N m, 3) at the joint velocities `qd` (rad/s):
    /// what the actuators must supply, beyond `D q̈`, to move the frictionless, unloaded leg
    /// (`docs/model.md` §7, §8).
    #[inline]
    pub fn bias_torque(&self, qd: &Vector3<T>) -> Vector3<T> {
        self.kernel().bias_torque(qd)
    }

    /// Every torque but the inertial one, with the sign it has on the right of
    /// `D q̈ = …`: `τ_f + Jᵀ F_e − (C q̇ + G)` for the full model, `τ_f + Jᵀ F_e` for the
    /// simplified one.
    #[inline(always)]
    fn passive_torque(
        &self,
        qd: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        let mut tau = self.leg.k.friction_torque(qd);
        if let Some(force) = f_ext {
            tau += self.foot_force_torque(force);
        }
        if model == Model::Full {
            tau -= self.kernel().bias_torque(qd);
        }
        tau
    }

    /// Joint accelerations `q̈` (rad/s², 3) under the actuator torques `tau` (N m, 3) at
    /// velocities `qd` (rad/s, 3), with an optional force `f_ext` (N, in H) on the foot:
    /// `q̈ = D⁻¹ (u + τ_f + Jᵀ F_e − C q̇ − G)` (full) or `D⁻¹ (u + τ_f + Jᵀ F_e)`
    /// (simplified), Eq. 25 (`docs/model.md` §11), solved by D's structure
    /// ([`crate::MassMatrix::solve`]).
    #[inline]
    pub fn forward_dynamics(
        &self,
        qd: &Vector3<T>,
        tau: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        let rhs = tau + self.passive_torque(qd, f_ext, model);
        self.mass_matrix_structured().solved(&rhs)
    }

    /// Actuator torques `u` (N m, 3) that produce the accelerations `qdd` (rad/s², 3) at
    /// velocities `qd` (rad/s, 3) with the foot force `f_ext` (N, in H):
    /// `u = D q̈ + C q̇ + G − τ_f − Jᵀ F_e` (full) or `D q̈ − τ_f − Jᵀ F_e` (simplified),
    /// `docs/model.md` §11.
    #[inline]
    pub fn inverse_dynamics(
        &self,
        qd: &Vector3<T>,
        qdd: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.mass_matrix_structured().times(qdd) - self.passive_torque(qd, f_ext, model)
    }
}

impl<T: Real> Leg<T> {
    /// Joint accelerations `q̈` (rad/s², 3) at `(q, q̇)` (rad, rad/s) under the torques `tau`
    /// (N m) and the foot force `f_ext` (N, in H), `q̈ = D⁻¹ (u + τ_f + Jᵀ F_e − C q̇ − G)`
    /// for [`Model::Full`], without `C q̇ + G` for [`Model::Simplified`]:
    /// `self.at(q).forward_dynamics(qd, tau, f_ext, model)`; see
    /// [`Configuration::forward_dynamics`].
    pub fn forward_dynamics(
        &self,
        q: &Vector3<T>,
        qd: &Vector3<T>,
        tau: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.at(q).forward_dynamics(qd, tau, f_ext, model)
    }

    /// Actuator torques `u` (N m, 3) for the accelerations `qdd` (rad/s²) at `(q, q̇)` (rad,
    /// rad/s) with the foot force `f_ext` (N, in H), `u = D q̈ + C q̇ + G − τ_f − Jᵀ F_e`
    /// for [`Model::Full`], without `C q̇ + G` for [`Model::Simplified`]:
    /// `self.at(q).inverse_dynamics(qd, qdd, f_ext, model)`; see
    /// [`Configuration::inverse_dynamics`].
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<T>,
        qd: &Vector3<T>,
        qdd: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.at(q).inverse_dynamics(qd, qdd, f_ext, model)
    }

    /// The bias torque `C(q, q̇) q̇ + G(q)` (N m, 3) at `(q, q̇)` (rad, rad/s):
    /// `self.at(q).bias_torque(qd)`; see [`Configuration::bias_torque`].
    pub fn bias_torque(&self, q: &Vector3<T>, qd: &Vector3<T>) -> Vector3<T> {
        self.at(q).bias_torque(qd)
    }
}
