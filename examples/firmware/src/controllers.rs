//! The crate's controllers as one type, for a loop that chooses its law at start-up.

use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, ControlOutput, Controller, Feedforward, JointReference,
    JointState, Pd, PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, Model};

/// Which controller, and for the model-based ones which internal model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// [`Pd`], the paper's Eq. 30.
    Pd,
    /// [`PdGravity`] with this internal model.
    PdGravity(Model),
    /// [`Feedforward`] with this internal model.
    Feedforward(Model),
    /// [`ComputedTorque`] with this internal model.
    ComputedTorque(Model),
}

impl Kind {
    /// Every controller: PD, then the model-based laws with the full internal model, then with
    /// the simplified one.
    pub const ALL: [Self; 7] = [
        Self::Pd,
        Self::PdGravity(Model::Full),
        Self::Feedforward(Model::Full),
        Self::ComputedTorque(Model::Full),
        Self::PdGravity(Model::Simplified),
        Self::Feedforward(Model::Simplified),
        Self::ComputedTorque(Model::Simplified),
    ];

    /// `pd`, `pd_gravity_full`, …, `computed_torque_simplified`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pd => "pd",
            Self::PdGravity(Model::Full) => "pd_gravity_full",
            Self::PdGravity(Model::Simplified) => "pd_gravity_simplified",
            Self::Feedforward(Model::Full) => "feedforward_full",
            Self::Feedforward(Model::Simplified) => "feedforward_simplified",
            Self::ComputedTorque(Model::Full) => "computed_torque_full",
            Self::ComputedTorque(Model::Simplified) => "computed_torque_simplified",
        }
    }
}

/// One of the crate's controllers, with the gains leg-sim gives each kind by default:
/// [`PdGains::paper_default`] for the torque laws, [`ComputedTorqueGains::comparison_default`]
/// for computed torque.
#[derive(Debug, Clone, Copy)]
pub enum AnyController {
    /// [`Pd`].
    Pd(Pd<f32>),
    /// [`PdGravity`].
    PdGravity(PdGravity<f32>),
    /// [`Feedforward`].
    Feedforward(Feedforward<f32>),
    /// [`ComputedTorque`].
    ComputedTorque(ComputedTorque<f32>),
}

impl AnyController {
    /// The controller `kind` of `leg` (its limits enforced, and its model for the
    /// model-based laws).
    pub fn new(kind: Kind, leg: &Leg<f32>) -> Self {
        let pd = PdGains::paper_default();
        match kind {
            Kind::Pd => Self::Pd(Pd::new(leg, pd)),
            Kind::PdGravity(model) => Self::PdGravity(PdGravity::new(leg, model, pd)),
            Kind::Feedforward(model) => Self::Feedforward(Feedforward::new(leg, model, pd)),
            Kind::ComputedTorque(model) => Self::ComputedTorque(ComputedTorque::new(
                leg,
                model,
                ComputedTorqueGains::comparison_default(),
            )),
        }
    }

    /// The damping `b` (N m s/rad) of the guard's pure-damping fallback `−b ⊙ q̇`.
    pub fn fallback_damping(&self) -> Vector3<f32> {
        match self {
            Self::Pd(c) => *c.guard().damping(),
            Self::PdGravity(c) => *c.guard().damping(),
            Self::Feedforward(c) => *c.guard().damping(),
            Self::ComputedTorque(c) => *c.guard().damping(),
        }
    }
}

impl Controller<f32> for AnyController {
    #[inline]
    fn torque(
        &self,
        state: &JointState<f32>,
        reference: &JointReference<f32>,
    ) -> ControlOutput<f32> {
        match self {
            Self::Pd(c) => c.torque(state, reference),
            Self::PdGravity(c) => c.torque(state, reference),
            Self::Feedforward(c) => c.torque(state, reference),
            Self::ComputedTorque(c) => c.torque(state, reference),
        }
    }
}
