//! The one error type of the crate.

use core::fmt;

/// Why a set of leg or quadruped parameters or controller gains was rejected, why
/// inverse kinematics has no solution, or why a statics query (a singular foot Jacobian, a
/// torque box or a foot contact) could not be answered.
///
/// Every variant carries the name of the offending field (as in [`crate::LegParams`] and the
/// Python keywords: `"m2"`, `"inertia3"`, …), the joint or component index where it applies,
/// and the offending value, widened to `f64`.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegError {
    /// A link length or distance that must be positive and finite (m) is not.
    NonPositiveLength {
        /// Field name, e.g. `"a2"`.
        name: &'static str,
        /// The offending value (m).
        value: f64,
    },
    /// A link mass (kg) is not positive and finite.
    NonPositiveMass {
        /// Field name, e.g. `"m3"`.
        name: &'static str,
        /// The offending value (kg).
        value: f64,
    },
    /// A centre-of-mass distance lies outside `[0, link length]`.
    ComBeyondLink {
        /// Field name, `"r2"` or `"r3"`.
        name: &'static str,
        /// The offending distance (m).
        value: f64,
        /// The link length it must not exceed (m).
        link_length: f64,
    },
    /// A principal moment of inertia (kg m²) is negative or not finite.
    NegativeInertia {
        /// Field name, e.g. `"inertia2"`.
        name: &'static str,
        /// Axis index: 0 = x (along the link), 1 = y (pitch axis), 2 = z.
        axis: usize,
        /// The offending value (kg m²).
        value: f64,
    },
    /// Principal moments that no rigid body has: one exceeds the sum of the other two.
    InertiaTriangle {
        /// Field name, e.g. `"inertia2"`.
        name: &'static str,
        /// The axis whose moment is too large.
        axis: usize,
        /// Its moment (kg m²).
        value: f64,
        /// The sum of the other two moments (kg m²).
        sum_of_others: f64,
    },
    /// A gravity component (m/s²) is not finite.
    NonFiniteGravity {
        /// Component index in the hip frame H (0 = x, 1 = y, 2 = z).
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// A per-joint actuator or friction coefficient is negative or not finite
    /// (`armature`, `viscous`, `coulomb`).
    NegativeCoefficient {
        /// Field name.
        name: &'static str,
        /// Joint index, 0 to 2.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// The Coulomb smoothing speed (rad/s) is not positive and finite.
    NonPositiveSmoothing {
        /// The offending value (rad/s).
        value: f64,
    },
    /// A torque limit (N m) is not positive (it may be `+inf`) or is NaN.
    NonPositiveTorqueLimit {
        /// Joint index, 0 to 2.
        joint: usize,
        /// The offending value (N m).
        value: f64,
    },
    /// A joint's limits are NaN or not ordered `lower < upper`.
    InvalidJointLimits {
        /// Joint index, 0 to 2.
        joint: usize,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// A foot position the leg cannot reach: its distance from joint 2 lies outside
    /// `[|a2 − a3|, a2 + a3]`, or it is not finite.
    Unreachable {
        /// Distance from joint 2 to the point (m).
        distance: f64,
        /// Shortest reachable distance `|a2 − a3|` (m).
        min: f64,
        /// Longest reachable distance `a2 + a3` (m).
        max: f64,
    },
    /// Inverse kinematics reaches the foot only with a joint beyond its limits
    /// (`joint_lower ≤ q ≤ joint_upper` of [`crate::LegParams`]).
    BeyondJointLimit {
        /// Joint index, 0 to 2 (`q1` to `q3`).
        joint: usize,
        /// The angle the joint would need (rad), in `(−π, π]`.
        value: f64,
        /// Its lower limit (rad).
        lower: f64,
        /// Its upper limit (rad).
        upper: f64,
    },
    /// Inverse kinematics of a quadruped's stance failed for one leg
    /// ([`crate::Quadruped::stance_ik`]): that leg's [`LegError::BeyondJointLimit`] or
    /// [`LegError::Unreachable`], with the leg's name.
    StanceIk {
        /// The leg: `"FR"`, `"FL"`, `"HR"` or `"HL"` ([`crate::LegId::name`]).
        leg: &'static str,
        /// `Some(joint index, 0 to 2)` for a joint beyond its limits, `None` for a foot out
        /// of reach (or not finite).
        joint: Option<usize>,
        /// The angle that joint would need (rad), or the foot's distance from the hip
        /// pitch joint (m).
        value: f64,
        /// The joint's lower limit (rad), or the shortest reach `|a2 − a3|` (m).
        lower: f64,
        /// The joint's upper limit (rad), or the longest reach `a2 + a3` (m).
        upper: f64,
    },
    /// A field of [`crate::QuadrupedParams`] outside its range.
    InvalidQuadrupedParameter {
        /// Field name, e.g. `"mu"`, `"mounting_yaw"`, `"nominal_stance"`.
        name: &'static str,
        /// Leg (in [`crate::LegId::ALL`] order), joint or component index, for a field that
        /// has several.
        index: Option<usize>,
        /// The offending value.
        value: f64,
        /// What the value must be.
        must_be: &'static str,
        /// The least value allowed (`-inf`: none).
        lower: f64,
        /// The largest value allowed (`inf`: none).
        upper: f64,
    },
    /// A commanded foot force (N, in H) with a NaN or infinite component.
    NonFiniteFootForce {
        /// Component index, 0 to 2.
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// A body pose ([`crate::BodyPose`]) with a NaN or infinite component.
    NonFinitePose {
        /// `"position"` (m, in W) or `"rpy"` (rad).
        name: &'static str,
        /// Component index, 0 to 2.
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// A controller gain is negative or not finite (`kp` must be positive).
    InvalidGain {
        /// `"kp"`, `"kd"`, `"damping"` (a guard's fallback damping), or an impedance law's
        /// `"stiffness"`, `"damping"` (Cartesian) or `"fallback_damping"`.
        name: &'static str,
        /// Joint index, 0 to 2 (for the Cartesian gains, the axis of H).
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// A bandwidth ω (rad/s) for critically damped gains is not positive and finite, or its
    /// square `K_p = ω²` is not.
    InvalidBandwidth {
        /// The offending ω (rad/s).
        value: f64,
    },
    /// The mass matrix is not safely invertible at every configuration: a lower bound of
    /// one block's least eigenvalue is not positive, or the bound on the condition number
    /// exceeds [`crate::bounds::max_condition`] (see [`crate::bounds`]).
    IllConditionedMassMatrix {
        /// `"yaw"` (D11) or `"pitch"` (the block of D22, D23, D33).
        block: &'static str,
        /// The lower bound of that block's least eigenvalue over all q (kg m²).
        lambda_min: f64,
        /// The upper bound of D's largest eigenvalue over all q (kg m²).
        lambda_max: f64,
        /// The largest accepted condition number.
        limit: f64,
        /// The parameters that make up that block.
        fields: &'static str,
    },
    /// A bound of the dynamics over all configurations exceeds the documented magnitude
    /// (see [`crate::bounds`]).
    DynamicsOutOfRange {
        /// What is bounded, with its unit.
        quantity: &'static str,
        /// The bound (NaN or ∞ if it overflows).
        bound: f64,
        /// The largest accepted bound.
        limit: f64,
        /// The field behind the bound's largest term.
        name: &'static str,
    },
    /// A foot Jacobian too near singular for the foot force a torque holds to be determined:
    /// `|det J| ≤ √ε · a2 a3 (a2 + a3)`, with `det J = −a2 a3 ρ s3`, i.e. the foot on (or
    /// near) the yaw axis (`ρ ≈ 0`) or the knee stretched or folded (`s3 ≈ 0`), or `q` not
    /// finite (`docs/model.md` §5a).
    SingularJacobian {
        /// `det J` at the configuration (m³; NaN for a non-finite `q`).
        determinant: f64,
        /// The threshold `√ε · a2 a3 (a2 + a3)` it must exceed in magnitude (m³).
        limit: f64,
        /// `ρ = a2 c2 + a3 c23`, the foot's horizontal distance from the yaw axis (m).
        reach: f64,
        /// `s3 = sin q3`, zero for a stretched or folded knee.
        knee_sine: f64,
    },
    /// A torque limit (N m) given for a force polytope is not positive and at most
    /// [`MAX_TORQUE_BOX`](crate::bounds::MAX_TORQUE_BOX): the polytope of an unbounded torque
    /// box is not a parallelepiped (`docs/model.md` §5a).
    InvalidTorqueBox {
        /// Joint index, 0 to 2.
        joint: usize,
        /// The offending value (N m).
        value: f64,
    },
    /// A friction coefficient `mu` is negative or not finite.
    InvalidFrictionCoefficient {
        /// The offending value.
        value: f64,
    },
    /// A contact's normal-force bounds (N) are not `0 ≤ normal_min < normal_max < ∞`.
    InvalidNormalForceBounds {
        /// The field to blame: `"normal_min"` (negative, NaN or infinite) or `"normal_max"`
        /// (NaN, infinite, or not above `normal_min`).
        name: &'static str,
        /// The lower bound (N).
        normal_min: f64,
        /// The upper bound (N).
        normal_max: f64,
    },
}

impl fmt::Display for LegError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonPositiveLength { name, value } => {
                write!(
                    f,
                    "{name} must be a positive, finite length in m, got {value}"
                )
            }
            Self::NonPositiveMass { name, value } => {
                write!(
                    f,
                    "{name} must be a positive, finite mass in kg, got {value}"
                )
            }
            Self::ComBeyondLink {
                name,
                value,
                link_length,
            } => write!(
                f,
                "{name} = {value} m puts the centre of mass beyond its link, which is {link_length} m long"
            ),
            Self::NegativeInertia { name, axis, value } => write!(
                f,
                "{name}[{axis}] must be a non-negative, finite moment of inertia in kg m^2, got {value}"
            ),
            Self::InertiaTriangle {
                name,
                axis,
                value,
                sum_of_others,
            } => write!(
                f,
                "{name}[{axis}] = {value} kg m^2 exceeds the sum of the other two moments ({sum_of_others}): no rigid body has this inertia"
            ),
            Self::NonFiniteGravity { axis, value } => {
                write!(f, "gravity[{axis}] must be finite, got {value}")
            }
            Self::NegativeCoefficient { name, joint, value } => {
                write!(
                    f,
                    "{name}[{joint}] must be non-negative and finite, got {value}"
                )
            }
            Self::NonPositiveSmoothing { value } => write!(
                f,
                "friction_smoothing must be a positive, finite speed in rad/s, got {value}"
            ),
            Self::NonPositiveTorqueLimit { joint, value } => {
                write!(
                    f,
                    "torque_limit[{joint}] must be positive (inf allowed), got {value}"
                )
            }
            Self::InvalidJointLimits {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint {joint} limits must satisfy lower < upper, got [{lower}, {upper}]"
            ),
            Self::Unreachable { distance, min, max } => write!(
                f,
                "foot position unreachable: {distance} m from the hip pitch joint, outside [{min}, {max}] m"
            ),
            Self::InvalidGain { name, joint, value } => write!(
                f,
                "{name}[{joint}] must be finite and non-negative (kp positive), got {value}"
            ),
            Self::IllConditionedMassMatrix {
                block,
                lambda_min,
                lambda_max,
                limit,
                fields,
            } => write!(
                f,
                "the mass matrix's {block} block is singular or ill-conditioned at some configuration: least eigenvalue bound {lambda_min} kg m^2 against a largest of {lambda_max} (condition limit {limit}); check {fields}"
            ),
            Self::DynamicsOutOfRange {
                quantity,
                bound,
                limit,
                name,
            } => write!(
                f,
                "{name} makes the {quantity} reach {bound} at some configuration, beyond the limit {limit}"
            ),
            Self::BeyondJointLimit {
                joint,
                value,
                lower,
                upper,
            } => write!(
                f,
                "q{} (joint {joint}) would be {value} rad, beyond its limits [{lower}, {upper}] rad",
                joint + 1
            ),
            Self::StanceIk {
                leg,
                joint: Some(joint),
                value,
                lower,
                upper,
            } => write!(
                f,
                "leg {leg}: q{} (joint {joint}) would be {value} rad, beyond its limits [{lower}, {upper}] rad",
                joint + 1
            ),
            Self::StanceIk {
                leg,
                joint: None,
                value,
                lower,
                upper,
            } => write!(
                f,
                "leg {leg}: foot unreachable, {value} m from the hip pitch joint, outside [{lower}, {upper}] m"
            ),
            Self::InvalidQuadrupedParameter {
                name,
                index,
                value,
                must_be,
                lower,
                upper,
            } => {
                f.write_str(name)?;
                if let Some(i) = index {
                    write!(f, "[{i}]")?;
                }
                write!(
                    f,
                    " must be {must_be} (from {lower} to {upper}), got {value}"
                )
            }
            Self::NonFiniteFootForce { axis, value } => {
                write!(f, "foot force[{axis}] must be finite, got {value}")
            }
            Self::NonFinitePose { name, axis, value } => {
                write!(f, "body {name}[{axis}] must be finite, got {value}")
            }
            Self::SingularJacobian {
                determinant,
                limit,
                reach,
                knee_sine,
            } => write!(
                f,
                "the foot Jacobian is singular here: det J = {determinant} m^3, not beyond {limit} m^3 in magnitude (foot {reach} m from the yaw axis, sin q3 = {knee_sine}), so the joint torques do not determine a foot force"
            ),
            // `{value:?}`: the shortest form of a huge limit (1e308, not 309 digits).
            Self::InvalidTorqueBox { joint, value } => write!(
                f,
                "torque_limit[{joint}] must be positive and at most {:e} N m for a force polytope, got {value:?}",
                crate::bounds::MAX_TORQUE_BOX
            ),
            Self::InvalidFrictionCoefficient { value } => write!(
                f,
                "mu must be a non-negative, finite friction coefficient, got {value}"
            ),
            Self::InvalidNormalForceBounds {
                name,
                normal_min,
                normal_max,
            } => write!(
                f,
                "{name}: the normal-force bounds must satisfy 0 <= normal_min < normal_max < inf (N), got [{normal_min}, {normal_max}]"
            ),
            Self::InvalidBandwidth { value } => write!(
                f,
                "omega must be a positive angular frequency in rad/s whose square is finite and positive, got {value}"
            ),
        }
    }
}

impl core::error::Error for LegError {}
