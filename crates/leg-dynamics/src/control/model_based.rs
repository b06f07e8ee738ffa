//! What the model-based laws share: an internal model of the leg, which of its models the
//! law uses, and the law's gains; one constructor and one set of accessors for all of them.

use core::fmt::Debug;
use core::marker::PhantomData;

use nalgebra::Vector3;

use crate::control::{ControlLaw, Guard, Guarded, JointReference, JointState, Limits};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// The equation of a model-based law ([`ModelBasedLaw`]): a marker type naming it, with the
/// gains it takes and the damping its guard falls back to. Implemented by
/// [`super::GravityCompensation`], [`super::InverseDynamicsFeedforward`] and
/// [`super::ComputedTorqueEquation`].
pub trait ModelBasedEquation<T: Real>: Copy + Debug + PartialEq {
    /// The gains (their type says their units).
    type Gains: Copy + Debug + PartialEq;

    /// The law's torque (N m, 3) for the measured `state` toward the `reference`.
    fn torque(
        law: &ModelBasedLaw<T, Self>,
        state: &JointState<T>,
        reference: &JointReference<T>,
    ) -> Vector3<T>;

    /// The damping `b` (N m s/rad, 3, non-negative and finite) of the guard's pure-damping
    /// fallback for these gains on `leg`.
    fn fallback_damping(gains: &Self::Gains, leg: &Leg<T>) -> Vector3<T>;
}

/// A model-based control law: the equation `E` with an internal model of the leg (which may
/// differ from the plant), the model it uses of it (full or simplified) and the gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelBasedLaw<T: Real, E: ModelBasedEquation<T>> {
    leg: Leg<T>,
    model: Model,
    gains: E::Gains,
    equation: PhantomData<E>,
}

impl<T: Real, E: ModelBasedEquation<T>> ModelBasedLaw<T, E> {
    /// The law with internal model `leg` (copied) and `model`, and `gains`.
    pub fn new(leg: &Leg<T>, model: Model, gains: E::Gains) -> Self {
        Self {
            leg: *leg,
            model,
            gains,
            equation: PhantomData,
        }
    }

    /// The internal model of the leg (it may differ from the plant).
    pub fn leg(&self) -> &Leg<T> {
        &self.leg
    }

    /// Which of the internal leg's models the law uses.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The gains.
    pub fn gains(&self) -> &E::Gains {
        &self.gains
    }
}

impl<T: Real, E: ModelBasedEquation<T>> ControlLaw<T> for ModelBasedLaw<T, E> {
    #[inline(always)]
    fn torque(&self, state: &JointState<T>, reference: &JointReference<T>) -> Vector3<T> {
        E::torque(self, state, reference)
    }
}

impl<T: Real, E: ModelBasedEquation<T>> Guarded<T, ModelBasedLaw<T, E>> {
    /// The law with internal model `leg` (copied; its torque and joint limits are enforced)
    /// and `model`, and `gains`; the guard falls back to the equation's
    /// [`ModelBasedEquation::fallback_damping`].
    pub fn new(leg: &Leg<T>, model: Model, gains: E::Gains) -> Self {
        Self::from_parts(
            ModelBasedLaw::new(leg, model, gains),
            Guard::from_validated(Limits::of(leg), E::fallback_damping(&gains, leg)),
        )
    }

    /// The internal model of the leg.
    pub fn leg(&self) -> &Leg<T> {
        self.law().leg()
    }

    /// Which of the internal leg's models the law uses.
    pub fn model(&self) -> Model {
        self.law().model()
    }

    /// The gains.
    pub fn gains(&self) -> &E::Gains {
        self.law().gains()
    }
}
