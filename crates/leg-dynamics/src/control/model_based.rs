//! What every model-based controller holds: an internal model of the leg, which of its
//! models the law uses, the gains and the enforced limits.

use core::marker::PhantomData;

use crate::control::{Limits, PdGains};
use crate::leg::{Leg, Model};
use crate::scalar::Real;

/// A controller whose law `L` uses an internal model of the leg; see [`super::PdGravity`],
/// [`super::Feedforward`] and [`super::ComputedTorque`] for the laws.
#[derive(Debug, PartialEq)]
pub struct ModelBased<T, L> {
    /// The internal model of the leg (it may differ from the plant).
    pub leg: Leg<T>,
    /// Which of its models the law uses.
    pub model: Model,
    /// The gains.
    pub gains: PdGains<T>,
    /// The enforced limits (of `leg`).
    pub limits: Limits<T>,
    law: PhantomData<L>,
}

impl<T: Real, L> ModelBased<T, L> {
    /// The law with internal model `leg` (whose torque and joint limits it enforces) and
    /// `model`.
    pub fn new(leg: Leg<T>, model: Model, gains: PdGains<T>) -> Self {
        Self {
            limits: Limits::of(&leg),
            leg,
            model,
            gains,
            law: PhantomData,
        }
    }
}

// Derived Clone/Copy would require L: Copy; the law is a marker only.
impl<T: Copy, L> Clone for ModelBased<T, L> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: Copy, L> Copy for ModelBased<T, L> {}
