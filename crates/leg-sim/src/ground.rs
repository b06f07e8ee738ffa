//! Ground contact for simulation: a plane under the foot with a compliant normal force and
//! regularised Coulomb friction (`docs/model.md` §22).
//!
//! With `n` the plane's unit normal pointing **into** the ground (`+z_H` for level ground
//! under a level hip), `d` the depth of its surface along `n` below the hip, and the foot at
//! `p` moving at `v = J(q) q̇` (m, m/s, in H), the penetration is `δ = n·p − d` and its rate
//! `δ̇ = n·v`. In contact (`δ > 0`) the ground pushes the foot with
//!
//! ```text
//!     f_n = max(0, k δ + c δ̇)
//!     F   = −f_n n − μ f_n v_t / √(|v_t|² + v_s²),    v_t = v − (n·v) n
//! ```
//!
//! (N, in H): a spring-damper along the normal that never pulls, and Coulomb friction
//! against the sliding velocity, smoothed below the slip speed `v_s` so that the dynamics
//! stay continuous (the friction is then a damper of slope `μ f_n / v_s` at rest). Out of
//! contact `F = 0`. The force enters the leg's dynamics as the foot force `F_e`.

use core::fmt;

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Configuration, Leg};
use serde::{Deserialize, Serialize};

/// The ground's parameters as written (scenario `[ground]` sections, Python dicts): the depth
/// is required, every other field defaults to the value of its `DEFAULT_` constant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundParams {
    /// Depth `d` of the surface below the hip along the normal (m).
    pub depth: f64,
    /// The normal into the ground, in H (any length but zero; normalised).
    #[serde(
        default = "default_normal",
        deserialize_with = "leg_dynamics::serde_support::exactly_three"
    )]
    pub normal: [f64; 3],
    /// Normal stiffness `k` (N/m), positive.
    #[serde(default = "default_stiffness")]
    pub stiffness: f64,
    /// Normal damping `c` (N s/m), non-negative.
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// Friction coefficient `μ`, non-negative.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Slip speed `v_s` (m/s) below which friction is smoothed, positive.
    #[serde(default = "default_slip_speed")]
    pub slip_speed: f64,
}

fn default_normal() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}
fn default_stiffness() -> f64 {
    Ground::DEFAULT_STIFFNESS
}
fn default_damping() -> f64 {
    Ground::DEFAULT_DAMPING
}
fn default_friction() -> f64 {
    Ground::DEFAULT_FRICTION
}
fn default_slip_speed() -> f64 {
    Ground::DEFAULT_SLIP_SPEED
}

impl GroundParams {
    /// Level ground (`n = +z_H`) at `depth` (m) below the hip, every other field at its
    /// default.
    pub fn level(depth: f64) -> Self {
        Self {
            depth,
            normal: default_normal(),
            stiffness: Ground::DEFAULT_STIFFNESS,
            damping: Ground::DEFAULT_DAMPING,
            friction: Ground::DEFAULT_FRICTION,
            slip_speed: Ground::DEFAULT_SLIP_SPEED,
        }
    }
}

/// Why ground parameters are rejected: the field and the value given.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum GroundError {
    /// A number outside its range: `field` (`"depth"`, `"stiffness"`, …), its value and
    /// what it must be.
    Invalid {
        /// The field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        must_be: &'static str,
    },
    /// A normal that is zero or not finite.
    Normal {
        /// The normal given.
        normal: [f64; 3],
    },
}

impl fmt::Display for GroundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Invalid {
                field,
                value,
                must_be,
            } => write!(f, "{field} must be {must_be}, got {value}"),
            Self::Normal { normal } => write!(
                f,
                "normal must be a finite, non-zero vector, got {normal:?}"
            ),
        }
    }
}

impl std::error::Error for GroundError {}

impl GroundError {
    /// The field at fault (`"normal"` for [`GroundError::Normal`]).
    pub fn field(&self) -> &'static str {
        match *self {
            Self::Invalid { field, .. } => field,
            Self::Normal { .. } => "normal",
        }
    }
}

/// A validated ground plane with its contact law (the module documentation); made by
/// [`Ground::new`] or [`Ground::level`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    params: GroundParams,
    /// The unit normal into the ground.
    normal: Vector3<f64>,
}

impl Ground {
    /// Default normal stiffness (N/m): Table 1's largest load, 4.5 g N = 44 N, sinks
    /// 0.44 mm (within the 1 mm the contact should allow).
    pub const DEFAULT_STIFFNESS: f64 = 1e5;
    /// Default normal damping (N s/m): critical for a 0.4 kg foot on the default spring,
    /// about what the paper's leg reflects at its foot.
    pub const DEFAULT_DAMPING: f64 = 400.0;
    /// Default friction coefficient, the quadruped preset's `μ`.
    pub const DEFAULT_FRICTION: f64 = 0.5;
    /// Default slip speed (m/s): friction reaches 99 % of `μ f_n` at 7 cm/s.
    pub const DEFAULT_SLIP_SPEED: f64 = 0.01;

    /// The ground of `params`.
    ///
    /// # Errors
    /// [`GroundError::Invalid`] for a depth that is not finite, a stiffness or slip speed
    /// that is not positive and finite, a damping or friction coefficient that is negative
    /// or not finite; [`GroundError::Normal`] for a zero or non-finite normal.
    pub fn new(params: GroundParams) -> Result<Self, GroundError> {
        let check = |field, value: f64, ok: bool, must_be| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(GroundError::Invalid {
                    field,
                    value,
                    must_be,
                })
            }
        };
        let p = &params;
        check("depth", p.depth, true, "finite (m)")?;
        check(
            "stiffness",
            p.stiffness,
            p.stiffness > 0.0,
            "positive and finite (N/m)",
        )?;
        check(
            "damping",
            p.damping,
            p.damping >= 0.0,
            "non-negative and finite (N s/m)",
        )?;
        check(
            "friction",
            p.friction,
            p.friction >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "slip_speed",
            p.slip_speed,
            p.slip_speed > 0.0,
            "positive and finite (m/s)",
        )?;
        let n = Vector3::from(p.normal);
        let norm = n.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(GroundError::Normal { normal: p.normal });
        }
        Ok(Self {
            params,
            normal: n / norm,
        })
    }

    /// Level ground at `depth` (m) below the hip with the default contact parameters.
    ///
    /// # Errors
    /// [`GroundError::Invalid`] for a depth that is not finite.
    pub fn level(depth: f64) -> Result<Self, GroundError> {
        Self::new(GroundParams::level(depth))
    }

    /// The parameters as given (the normal not normalised).
    pub fn params(&self) -> &GroundParams {
        &self.params
    }

    /// The unit normal into the ground, in H.
    pub fn normal(&self) -> &Vector3<f64> {
        &self.normal
    }

    /// The penetration `δ = n·p − d` (m) of a foot at `foot` (m, in H): positive in contact.
    pub fn penetration(&self, foot: &Vector3<f64>) -> f64 {
        self.normal.dot(foot) - self.params.depth
    }

    /// The force the ground applies to a foot at `foot` moving at `velocity` (m, m/s, in
    /// H): the module documentation's `F` (N, in H), zero out of contact (and for a
    /// non-finite position).
    pub fn force(&self, foot: &Vector3<f64>, velocity: &Vector3<f64>) -> Vector3<f64> {
        let delta = self.penetration(foot);
        if !(delta > 0.0) {
            return Vector3::zeros();
        }
        let p = &self.params;
        let n = &self.normal;
        let normal_speed = n.dot(velocity);
        let f_n = (p.stiffness * delta + p.damping * normal_speed).max(0.0);
        let v_t = velocity - n * normal_speed;
        let slip = (v_t.norm_squared() + p.slip_speed * p.slip_speed).sqrt();
        -(n + v_t * (p.friction / slip)) * f_n
    }

    /// The force on the foot of `leg` at `(q, q̇)` (rad, rad/s): [`Ground::force`] at the
    /// foot's position `FK(q)` and velocity `J(q) q̇`.
    pub fn force_on(&self, leg: &Leg<f64>, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        self.force_at(&leg.at(q), qd)
    }

    /// [`Ground::force_on`] for a leg already at its configuration `at`, moving at `qd`
    /// (rad/s): for a caller that evaluates more of the model there.
    pub fn force_at(&self, at: &Configuration<'_, f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        self.force(&at.forward_kinematics(), &(at.jacobian() * qd))
    }
}
