//! Cartesian impedance at the foot, and foot-force control in stance (docs/model.md §21).

use nalgebra::Vector3;

use crate::LegError;
use crate::control::model_based::{ModelBasedEquation, ModelBasedLaw};
use crate::control::{ControlOutput, Guarded, JointReference, JointState, validate_gains};
use crate::leg::{Leg, Model};
use crate::scalar::{Real, first_non_finite};

/// The joint-space torque an impedance law adds to its Cartesian force, from the internal
/// model (full or simplified, as the law's [`Model`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImpedanceFeedforward {
    /// `τ_ff = Ĝ(q)`: gravity compensation at the measured angles (zero for the simplified
    /// model, which has no gravity).
    Gravity,
    /// `τ_ff = ID(q_d, q̇_d, q̈_d)`: the internal model's inverse dynamics along the
    /// reference ([`Leg::inverse_dynamics`], friction compensated, no foot force).
    InverseDynamics,
}

/// The gains and commands of a Cartesian impedance law: diagonal foot stiffness `K_c`
/// (N/m, 3, along x_H, y_H, z_H) and damping `B_c` (N s/m, 3), the feed-forward foot force
/// `F_ff` (N, 3, in H: the force the leg applies through its foot, so that in stance the
/// ground pushes back with `−F_ff`), the joint-space feed-forward, and the guard's fallback
/// damping (N m s/rad, 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceGains<T> {
    stiffness: Vector3<T>,
    damping: Vector3<T>,
    foot_force: Vector3<T>,
    feedforward: ImpedanceFeedforward,
    fallback_damping: Vector3<T>,
}

impl<T: Real> ImpedanceGains<T> {
    /// Validated gains: `stiffness` `K_c` (N/m) and `damping` `B_c` (N s/m), diagonal in H;
    /// the feed-forward `feedforward`; the guard's `fallback_damping` (N m s/rad). The foot
    /// force starts at zero ([`ImpedanceGains::with_foot_force`]).
    ///
    /// # Errors
    /// [`LegError::InvalidGain`] naming `"stiffness"`, `"damping"` or `"fallback_damping"`,
    /// the axis or joint and the value, for a negative or non-finite component.
    pub fn new(
        stiffness: Vector3<T>,
        damping: Vector3<T>,
        feedforward: ImpedanceFeedforward,
        fallback_damping: Vector3<T>,
    ) -> Result<Self, LegError> {
        validate_gains(&[
            ("stiffness", &stiffness, false),
            ("damping", &damping, false),
            ("fallback_damping", &fallback_damping, false),
        ])?;
        Ok(Self {
            stiffness,
            damping,
            foot_force: Vector3::zeros(),
            feedforward,
            fallback_damping,
        })
    }

    /// The same gains with the feed-forward foot force `F_ff` = `force` (N, in H). For
    /// stance force control toward a ground force `F_d`, `F_ff = −F_d`.
    ///
    /// # Errors
    /// [`LegError::NonFiniteFootForce`] naming the axis, for a NaN or infinite component.
    pub fn with_foot_force(self, force: Vector3<T>) -> Result<Self, LegError> {
        if let Some((axis, value)) = first_non_finite(&force) {
            return Err(LegError::NonFiniteFootForce { axis, value });
        }
        Ok(Self {
            foot_force: force,
            ..self
        })
    }

    /// `K_c` (N/m, the diagonal in H).
    pub fn stiffness(&self) -> &Vector3<T> {
        &self.stiffness
    }

    /// `B_c` (N s/m, the diagonal in H).
    pub fn damping(&self) -> &Vector3<T> {
        &self.damping
    }

    /// `F_ff` (N, in H).
    pub fn foot_force(&self) -> &Vector3<T> {
        &self.foot_force
    }

    /// The joint-space feed-forward.
    pub fn feedforward(&self) -> ImpedanceFeedforward {
        self.feedforward
    }

    /// The foot force the law asks for at these errors of the foot's position (m) and
    /// velocity (m/s): `F_ff + K_c ⊙ (p_d − p) + B_c ⊙ (v_d − v)` (N, H).
    #[inline(always)]
    fn foot_force_of(
        &self,
        position_error: &Vector3<T>,
        velocity_error: &Vector3<T>,
    ) -> Vector3<T> {
        self.foot_force
            + self.stiffness.component_mul(position_error)
            + self.damping.component_mul(velocity_error)
    }
}

/// Cartesian impedance (the Mini Cheetah leg controller's form):
/// `u = J(q)ᵀ [F_ff + K_c ⊙ (p_d − p) + B_c ⊙ (v_d − v)] + τ_ff` (N m, 3), with the foot's
/// position `p = FK(q)` and velocity `v = J(q) q̇` (m, m/s, in H), the reference foot
/// `p_d = FK(q_d)`, `v_d = J(q_d) q̇_d`, [`ImpedanceGains`] and `τ_ff` its
/// [`ImpedanceFeedforward`] from the internal model. At rest on the reference
/// (`q = q_d`, `q̇ = 0`) with `τ_ff = G(q)`, the full model holds a ground force exactly
/// `−F_ff`; the simplified one (no G) errs by `J⁻ᵀ G(q)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CartesianImpedance;

impl<T: Real> ModelBasedEquation<T> for CartesianImpedance {
    type Gains = ImpedanceGains<T>;

    #[inline(always)]
    fn torque(
        law: &ModelBasedLaw<T, Self>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T> {
        let (leg, gains) = (law.leg(), law.gains());
        let at = leg.at(&state.q);
        let (jacobian, foot) = (at.jacobian(), at.forward_kinematics());
        let wanted = leg.at(&reference.q);
        let position_error = wanted.forward_kinematics() - foot;
        let velocity_error = wanted.jacobian() * reference.qd - jacobian * state.qd;
        let force = gains.foot_force_of(&position_error, &velocity_error);
        let feedforward = match (gains.feedforward, law.model()) {
            (ImpedanceFeedforward::Gravity, Model::Full) => at.gravity_torque(),
            (ImpedanceFeedforward::Gravity, Model::Simplified) => Vector3::zeros(),
            (ImpedanceFeedforward::InverseDynamics, model) => {
                let r = reference;
                leg.inverse_dynamics(&r.q, &r.qd, &r.qdd, None, model)
            }
        };
        jacobian.transpose() * force + feedforward
    }

    /// The gains' fallback damping (N m s/rad).
    fn fallback_damping(gains: &ImpedanceGains<T>, _leg: &Leg<T>) -> Vector3<T> {
        gains.fallback_damping
    }
}

/// A foot reference for [`Impedance::torque_toward_foot`]: the foot's desired position `p_d`
/// (m) and velocity `v_d` (m/s), both in H.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootReference<T> {
    /// `p_d` (m, H).
    pub position: Vector3<T>,
    /// `v_d` (m/s, H).
    pub velocity: Vector3<T>,
}

impl<T: Real> Impedance<T> {
    /// One step toward a foot reference given in H (`p_d`, `v_d`) rather than as joint
    /// angles: the law of [`CartesianImpedance`] without `FK(q_d)` and `J(q_d) q̇_d`, which
    /// the joint-reference step ([`Controller::torque`](super::Controller::torque))
    /// evaluates every tick (half the law's cost: a second set of sines and cosines). The
    /// feed-forward is the gravity compensation of the internal model whatever
    /// [`ImpedanceFeedforward`] the gains hold (a foot reference has no joint
    /// accelerations to take the inverse dynamics along).
    ///
    /// Guarded like every step: a non-finite state or foot reference gives the damping
    /// fallback with [`super::Fault::NonFiniteState`] or
    /// [`super::Fault::NonFiniteReference`], a non-finite torque
    /// [`super::Fault::NonFiniteTorque`], and the torque is saturated at `±τ_max`.
    #[inline]
    pub fn torque_toward_foot(
        &self,
        state: &JointState<T>,
        foot: &FootReference<T>,
    ) -> ControlOutput<T> {
        let law = self.law();
        self.run_toward(state, &[foot.position, foot.velocity], || {
            let at = law.leg().at(&state.q);
            let jacobian = at.jacobian();
            let position_error = foot.position - at.forward_kinematics();
            let velocity_error = foot.velocity - jacobian * state.qd;
            let force = law.gains().foot_force_of(&position_error, &velocity_error);
            let feedforward = match law.model() {
                Model::Full => at.gravity_torque(),
                Model::Simplified => Vector3::zeros(),
            };
            jacobian.transpose() * force + feedforward
        })
    }
}

/// The law of [`Impedance`].
pub type ImpedanceLaw<T> = ModelBasedLaw<T, CartesianImpedance>;

/// Cartesian impedance ([`CartesianImpedance`], N m) in a [`Guard`](super::Guard) with the
/// gains' fallback damping (N m s/rad).
pub type Impedance<T> = Guarded<T, ImpedanceLaw<T>>;
