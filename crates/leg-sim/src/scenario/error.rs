//! [`ScenarioError`]: what is wrong with a scenario, and the key path where.

use core::fmt;
use std::path::PathBuf;

use leg_dynamics::LegError;

use super::waypoints::WaypointsError;
use crate::Shown;
use crate::ground::GroundError;
use crate::simulate::LoopError;

/// Why a scenario is rejected. Every variant but [`ScenarioError::Read`] names the key path
/// of what is wrong ([`ScenarioError::key`]): `loop.rate_hz`, `reference.q_deg[2]`,
/// `foot_force[1].t`, `leg.a2`…; its [`fmt::Display`] is one line starting with that path.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    Read {
        /// The operating system's reason.
        reason: String,
    },
    /// Not TOML, or not the schema: an unknown key, a wrong type, a missing key, an
    /// unknown name.
    Syntax {
        /// Where (empty at the top level).
        key: String,
        /// The parser's message.
        reason: String,
        /// Line (from 1) and column (from 1) in the text, where known.
        position: Option<(usize, usize)>,
    },
    /// A key the rest of the scenario needs is missing.
    Missing {
        /// The key.
        key: String,
        /// Who needs it.
        needed_by: &'static str,
    },
    /// Two keys that exclude each other are both given.
    Conflict {
        /// The key.
        key: String,
        /// The key it excludes.
        other: &'static str,
    },
    /// A key that does not apply to the rest of the scenario (`loop.rtol` with RK4,
    /// `initial.qd` when settled, `reference.from_deg` with a step…).
    NotApplicable {
        /// The key.
        key: String,
        /// What it does not apply to.
        context: &'static str,
    },
    /// A number beyond the range it must lie in.
    OutOfRange {
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
    },
    /// A number that must be finite is not.
    NotFinite {
        /// The key.
        key: String,
        /// The value.
        value: f64,
    },
    /// A number that must be positive and finite is not.
    NotPositive {
        /// The key.
        key: String,
        /// The value.
        value: f64,
    },
    /// A time that must increase does not.
    NotIncreasing {
        /// The key.
        key: String,
        /// The time (s).
        value: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// `leg.preset` names no preset (there is `"paper"`).
    UnknownPreset {
        /// The value, as written in TOML.
        value: String,
    },
    /// The `[leg]` parameters make no leg.
    Leg {
        /// The key, e.g. `leg.m2`, `leg.inertia3[0]`; for a bound that several fields make
        /// up (the mass matrix's conditioning), each of them: `leg.inertia1, leg.inertia2, …`.
        key: String,
        /// leg-dynamics' reason.
        error: LegError,
    },
    /// The controller's gains are invalid.
    Gains {
        /// The key, e.g. `controller.kp[1]`.
        key: String,
        /// leg-dynamics' reason.
        error: LegError,
    },
    /// The loop's timing or the run's length is invalid.
    Loop {
        /// The key: `loop.rate_hz`, `loop.substeps`, `loop.rtol`, `loop.atol` or `duration`.
        key: String,
        /// The reason.
        error: LoopError,
    },
    /// A `[ground]` value that no ground has.
    Ground {
        /// The key: `ground.depth`, `ground.stiffness`, `ground.normal`, …
        key: String,
        /// The reason.
        error: GroundError,
    },
    /// The waypoint file of `reference.file` is unreadable or invalid.
    Waypoints {
        /// The file, as found.
        file: PathBuf,
        /// What is wrong with it.
        error: WaypointsError,
    },
}

impl ScenarioError {
    /// The key path of what is wrong (empty for [`ScenarioError::Read`] and for a syntax
    /// error at the top level).
    pub fn key(&self) -> &str {
        match self {
            Self::Read { .. } => "",
            Self::UnknownPreset { .. } => "leg.preset",
            Self::Waypoints { .. } => "reference.file",
            Self::Syntax { key, .. }
            | Self::Missing { key, .. }
            | Self::Conflict { key, .. }
            | Self::NotApplicable { key, .. }
            | Self::OutOfRange { key, .. }
            | Self::NotFinite { key, .. }
            | Self::NotPositive { key, .. }
            | Self::NotIncreasing { key, .. }
            | Self::Leg { key, .. }
            | Self::Gains { key, .. }
            | Self::Loop { key, .. }
            | Self::Ground { key, .. } => key,
        }
    }

    /// A [`GroundError`] of the `[ground]` section, at the key of its field.
    pub(super) fn ground(error: GroundError) -> Self {
        Self::Ground {
            key: format!("ground.{}", error.field()),
            error,
        }
    }

    /// A leg-dynamics error of the `[leg]` parameters, at the key of its field.
    pub(super) fn leg(error: LegError) -> Self {
        let key = match error {
            LegError::NonPositiveLength { name, .. }
            | LegError::NonPositiveMass { name, .. }
            | LegError::ComBeyondLink { name, .. } => format!("leg.{name}"),
            LegError::NegativeInertia { name, axis, .. }
            | LegError::InertiaTriangle { name, axis, .. } => format!("leg.{name}[{axis}]"),
            LegError::NonFiniteGravity { axis, .. } => format!("leg.gravity[{axis}]"),
            LegError::NegativeCoefficient { name, joint, .. } => format!("leg.{name}[{joint}]"),
            LegError::NonPositiveSmoothing { .. } => "leg.friction_smoothing".to_string(),
            LegError::NonPositiveTorqueLimit { joint, .. } => format!("leg.torque_limit[{joint}]"),
            LegError::InvalidJointLimits { joint, .. } => format!("leg.joint_lower[{joint}]"),
            LegError::DynamicsOutOfRange { name, .. } => format!("leg.{name}"),
            // A bound of a block of the mass matrix: every field that makes up the block.
            LegError::IllConditionedMassMatrix { fields, .. } => fields
                .split(", ")
                .map(|field| format!("leg.{field}"))
                .collect::<Vec<_>>()
                .join(", "),
            _ => "leg".to_string(),
        };
        Self::Leg { key, error }
    }

    /// A leg-dynamics error of the controller's gains, at the key of the gain.
    pub(super) fn gains(error: LegError) -> Self {
        let key = match error {
            LegError::InvalidGain { name, joint, .. } => format!("controller.{name}[{joint}]"),
            _ => "controller".to_string(),
        };
        Self::Gains { key, error }
    }

    /// A loop error, at the key of the `[loop]` value or of `duration`.
    pub(super) fn in_loop(error: LoopError) -> Self {
        let key = match error {
            LoopError::Rate { .. } => "loop.rate_hz",
            LoopError::Substeps { .. } => "loop.substeps",
            LoopError::Tolerance { name: "rtol", .. } => "loop.rtol",
            LoopError::Tolerance { .. } => "loop.atol",
            LoopError::Duration { .. }
            | LoopError::TooLong { .. }
            | LoopError::TooMuchWork { .. } => "duration",
        };
        Self::Loop {
            key: key.to_string(),
            error,
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let key = self.key();
        if !key.is_empty() {
            write!(f, "{key}: ")?;
        }
        match self {
            Self::Read { reason } => write!(f, "cannot read the scenario: {reason}"),
            Self::Syntax {
                reason, position, ..
            } => {
                write!(f, "{reason}")?;
                if let Some((line, column)) = position {
                    write!(f, " (line {line}, column {column})")?;
                }
                Ok(())
            }
            Self::Missing { needed_by, .. } => write!(f, "missing, and {needed_by} needs it"),
            Self::Conflict { other, .. } => write!(f, "excludes {other}"),
            Self::NotApplicable { context, .. } => write!(f, "does not apply with {context}"),
            Self::OutOfRange { value, limit, .. } => {
                write!(f, "{} is beyond ±{limit}", Shown(*value))
            }
            Self::NotFinite { value, .. } => write!(f, "must be finite, got {value}"),
            Self::NotPositive { value, .. } => {
                write!(f, "must be a positive, finite number, got {value}")
            }
            Self::NotIncreasing {
                value, previous, ..
            } => write!(f, "{value} does not increase (after {previous})"),
            Self::UnknownPreset { value } => {
                write!(f, "unknown preset {value}: the presets are \"paper\"")
            }
            Self::Leg { error, .. } | Self::Gains { error, .. } => write!(f, "{error}"),
            Self::Loop { error, .. } => write!(f, "{error}"),
            Self::Ground { error, .. } => write!(f, "{error}"),
            Self::Waypoints { file, error } => write!(f, "{}: {error}", file.display()),
        }
    }
}

impl std::error::Error for ScenarioError {}
