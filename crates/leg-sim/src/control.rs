//! Control selection: which law ([`ControllerKind`], read from text), the one place a law is
//! built from its kind, internal model and gains ([`ControllerKind::build`]), and the law as
//! one type ([`AnyController`]). Scenarios, the controllers study and the Python bindings all
//! choose their controller here.

use core::fmt;
use core::str::FromStr;

use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, ControlOutput, Controller, Feedforward, JointReference,
    JointState, Pd, PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegError, Model};
use serde::{Deserialize, Serialize};

/// A joint control law of leg-dynamics. Its text form, in [`FromStr`], [`fmt::Display`] and
/// serde, is `"pd"`, `"pd_gravity"`, `"feedforward"` or `"computed_torque"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// PD on the joint errors ([`Pd`], the paper's Eq. 30); no internal model.
    #[default]
    Pd,
    /// PD plus the internal model's gravity torque ([`PdGravity`]).
    PdGravity,
    /// PD plus the internal model's inverse dynamics of the reference ([`Feedforward`]).
    Feedforward,
    /// Computed torque: the internal model's inverse dynamics of the reference acceleration
    /// corrected by PD, gains in s⁻² and s⁻¹ ([`ComputedTorque`]).
    ComputedTorque,
}

/// A law's gains as files and reports write them, per joint: `kp` (N m/rad, or s⁻² for
/// computed torque) and `kd` (N m s/rad, or s⁻¹). [`ControllerKind::build`] checks them
/// into the law's own gains type.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// Proportional gains per joint.
    pub kp: [f64; 3],
    /// Derivative gains per joint.
    pub kd: [f64; 3],
}

impl From<&PdGains<f64>> for Gains {
    fn from(g: &PdGains<f64>) -> Self {
        Self {
            kp: (*g.kp()).into(),
            kd: (*g.kd()).into(),
        }
    }
}

impl From<&ComputedTorqueGains<f64>> for Gains {
    fn from(g: &ComputedTorqueGains<f64>) -> Self {
        Self {
            kp: (*g.kp()).into(),
            kd: (*g.kd()).into(),
        }
    }
}

impl ControllerKind {
    /// Every kind, in the order above.
    pub const ALL: [Self; 4] = [
        Self::Pd,
        Self::PdGravity,
        Self::Feedforward,
        Self::ComputedTorque,
    ];

    /// The text form: `"pd"`, `"pd_gravity"`, `"feedforward"` or `"computed_torque"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pd => "pd",
            Self::PdGravity => "pd_gravity",
            Self::Feedforward => "feedforward",
            Self::ComputedTorque => "computed_torque",
        }
    }

    /// Whether the law uses an internal model (every kind but PD).
    pub const fn has_internal_model(self) -> bool {
        !matches!(self, Self::Pd)
    }

    /// The gains a law of this kind gets when none are given: the paper's PD gains
    /// ([`PdGains::paper_default`]), and for computed torque, whose gains are accelerations
    /// per error, [`ComputedTorqueGains::comparison_default`] (900 s⁻², 60 s⁻¹).
    pub fn default_gains(self) -> Gains {
        match self {
            Self::ComputedTorque => Gains::from(&ComputedTorqueGains::comparison_default()),
            Self::Pd | Self::PdGravity | Self::Feedforward => {
                Gains::from(&PdGains::paper_default())
            }
        }
    }

    /// The law of this kind for `leg`, with `internal_model` (ignored by PD) and `gains`.
    ///
    /// # Errors
    /// [`LegError::InvalidGain`] naming the gain, joint and value the law's gains type
    /// rejects.
    pub fn build(
        self,
        leg: &Leg<f64>,
        internal_model: Model,
        gains: &Gains,
    ) -> Result<AnyController, LegError> {
        let (kp, kd) = (Vector3::from(gains.kp), Vector3::from(gains.kd));
        Ok(match self {
            Self::Pd => AnyController::Pd(Pd::new(leg, PdGains::new(kp, kd)?)),
            Self::PdGravity => {
                AnyController::PdGravity(PdGravity::new(leg, internal_model, PdGains::new(kp, kd)?))
            }
            Self::Feedforward => AnyController::Feedforward(Feedforward::new(
                leg,
                internal_model,
                PdGains::new(kp, kd)?,
            )),
            Self::ComputedTorque => AnyController::ComputedTorque(ComputedTorque::new(
                leg,
                internal_model,
                ComputedTorqueGains::new(kp, kd)?,
            )),
        })
    }
}

impl fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no [`ControllerKind`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownController(pub String);

impl fmt::Display for UnknownController {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown controller {:?}: the controllers are ", self.0)?;
        for (i, kind) in ControllerKind::ALL.iter().enumerate() {
            let separator = if i == 0 { "" } else { ", " };
            write!(f, "{separator}\"{kind}\"")?;
        }
        Ok(())
    }
}

impl std::error::Error for UnknownController {}

impl FromStr for ControllerKind {
    type Err = UnknownController;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownController(s.to_string()))
    }
}

/// Any control law of leg-dynamics, as one type: what [`ControllerKind::build`] returns.
#[derive(Debug, Clone, Copy)]
pub enum AnyController {
    /// [`Pd`].
    Pd(Pd<f64>),
    /// [`PdGravity`].
    PdGravity(PdGravity<f64>),
    /// [`Feedforward`].
    Feedforward(Feedforward<f64>),
    /// [`ComputedTorque`].
    ComputedTorque(ComputedTorque<f64>),
}

impl AnyController {
    /// The law's kind.
    pub const fn kind(&self) -> ControllerKind {
        match self {
            Self::Pd(_) => ControllerKind::Pd,
            Self::PdGravity(_) => ControllerKind::PdGravity,
            Self::Feedforward(_) => ControllerKind::Feedforward,
            Self::ComputedTorque(_) => ControllerKind::ComputedTorque,
        }
    }

    /// Its gains (`kp`, `kd` as [`ControllerKind::build`] takes them), so that the same law
    /// can be built again on another leg or internal model.
    pub fn gains(&self) -> Gains {
        match self {
            Self::Pd(c) => Gains::from(c.gains()),
            Self::PdGravity(c) => Gains::from(c.gains()),
            Self::Feedforward(c) => Gains::from(c.gains()),
            Self::ComputedTorque(c) => Gains::from(c.gains()),
        }
    }

    /// Its internal model (`None` for PD, which has none).
    pub fn internal_model(&self) -> Option<Model> {
        match self {
            Self::Pd(_) => None,
            Self::PdGravity(c) => Some(c.model()),
            Self::Feedforward(c) => Some(c.model()),
            Self::ComputedTorque(c) => Some(c.model()),
        }
    }
}

impl Controller<f64> for AnyController {
    fn torque(
        &self,
        state: &JointState<f64>,
        reference: &JointReference<f64>,
    ) -> ControlOutput<f64> {
        match self {
            Self::Pd(c) => c.torque(state, reference),
            Self::PdGravity(c) => c.torque(state, reference),
            Self::Feedforward(c) => c.torque(state, reference),
            Self::ComputedTorque(c) => c.torque(state, reference),
        }
    }
}
