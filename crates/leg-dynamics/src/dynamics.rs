//! Forward dynamics (Eq. 25) and inverse dynamics of the full and the simplified model
//! (SPEC §3).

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
    /// The bias torque `C(q, q̇) q̇ + G(q)` (N m): what the actuators must supply, beyond
    /// `D q̈`, to move the frictionless, unloaded leg.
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
            tau -= self.bias_torque(qd);
        }
        tau
    }

    /// Joint accelerations `q̈` (rad/s², 3) under the actuator torques `tau` (N m) at
    /// velocities `qd` (rad/s), with an optional force `f_ext` (N, in H) on the foot:
    /// `q̈ = D⁻¹ (u + τ_f + Jᵀ F_e − C q̇ − G)` (full) or without `C q̇ + G` (simplified),
    /// solved with the structured LDLᵀ of [`crate::MassMatrix::solve`].
    #[inline]
    pub fn forward_dynamics(
        &self,
        qd: &Vector3<T>,
        tau: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        let rhs = tau + self.passive_torque(qd, f_ext, model);
        self.mass_matrix_structured().solve(&rhs)
    }

    /// Actuator torques `u` (N m, 3) that produce the accelerations `qdd` (rad/s²) at
    /// velocities `qd` (rad/s) with the foot force `f_ext` (N, in H):
    /// `u = D q̈ + C q̇ + G − τ_f − Jᵀ F_e` (full) or without `C q̇ + G` (simplified).
    #[inline]
    pub fn inverse_dynamics(
        &self,
        qd: &Vector3<T>,
        qdd: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.mass_matrix_structured().mul(qdd) - self.passive_torque(qd, f_ext, model)
    }
}

impl<T: Real> Leg<T> {
    /// Joint accelerations `q̈` (rad/s²) at `(q, q̇)` under torques `tau` (N m) and foot force
    /// `f_ext` (N, in H); see [`Configuration::forward_dynamics`].
    pub fn forward_dynamics(
        &self,
        q: &Vector3<T>,
        qd: &Vector3<T>,
        tau: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.at_pitch(q, f_ext.is_some())
            .forward_dynamics(qd, tau, f_ext, model)
    }

    /// Actuator torques `u` (N m) for accelerations `qdd` (rad/s²) at `(q, q̇)`; see
    /// [`Configuration::inverse_dynamics`].
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<T>,
        qd: &Vector3<T>,
        qdd: &Vector3<T>,
        f_ext: Option<&Vector3<T>>,
        model: Model,
    ) -> Vector3<T> {
        self.at_pitch(q, f_ext.is_some())
            .inverse_dynamics(qd, qdd, f_ext, model)
    }

    /// The bias torque `C q̇ + G` (N m) at `(q, q̇)`; see [`Configuration::bias_torque`].
    pub fn bias_torque(&self, q: &Vector3<T>, qd: &Vector3<T>) -> Vector3<T> {
        self.at_pitch(q, false).bias_torque(qd)
    }
}
