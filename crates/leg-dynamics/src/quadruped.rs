//! The quadruped (`docs/model.md` §16): four identical legs at the corners of a square
//! platform, the frames that relate them (body B, hips H, world W), the body pose, and the
//! inverse kinematics of a stance.
//!
//! Frames, all right-handed with z toward the ground:
//!
//! - **B**, the body: origin at the platform's centre, `x` forward, `y` to the right.
//!   Hip i sits at `h_i = (±L_B/2, ±L_B/2, 0)` ([`Quadruped::hip_position`]).
//! - **Hᵢ**, leg i's hip frame (`docs/model.md` §3): B translated to `h_i` and turned about
//!   `z_B` by the mounting yaw `ψᵢ`, so `p_B = h_i + Rz(ψᵢ) p_H`.
//! - **W**, the world: the level ground is `z_W = 0`, gravity `(0, 0, +9.81)` m/s². The body
//!   pose ([`BodyPose`]) is B's origin `p_B` in W and its roll, pitch and yaw,
//!   `R_WB = Rz(yaw) Ry(pitch) Rx(roll)`: `p_W = p_B + R_WB p_Bframe`.
//!
//! Composed: `p_W = p_B + R_WB (h_i + Rz(ψᵢ) p_H)` and `p_H = Rz(ψᵢ)ᵀ (R_WBᵀ (p_W − p_B) − h_i)`.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::LegError;
use crate::kinematics::KneeBend;
use crate::leg::Leg;
use crate::params::LegParams;
use crate::scalar::{Real, first_non_finite, lit};

/// One of the four legs: front or hind (`F`, `H`), right or left (`R`, `L`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LegId {
    /// Front right: hip at `(+L_B/2, +L_B/2, 0)` in B.
    FR,
    /// Front left: hip at `(+L_B/2, −L_B/2, 0)`.
    FL,
    /// Hind right: hip at `(−L_B/2, +L_B/2, 0)`.
    HR,
    /// Hind left: hip at `(−L_B/2, −L_B/2, 0)`.
    HL,
}

impl LegId {
    /// The four legs in the order of every per-leg array: FR, FL, HR, HL.
    pub const ALL: [Self; 4] = [Self::FR, Self::FL, Self::HR, Self::HL];

    /// `"FR"`, `"FL"`, `"HR"` or `"HL"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::FR => "FR",
            Self::FL => "FL",
            Self::HR => "HR",
            Self::HL => "HL",
        }
    }

    /// Position in [`LegId::ALL`] and in every per-leg array (0 to 3).
    pub const fn index(self) -> usize {
        match self {
            Self::FR => 0,
            Self::FL => 1,
            Self::HR => 2,
            Self::HL => 3,
        }
    }

    /// The signs `(s_x, s_y)` of the hip's corner: `h = (s_x L_B/2, s_y L_B/2, 0)` in B.
    const fn corner(self) -> (f64, f64) {
        match self {
            Self::FR => (1.0, 1.0),
            Self::FL => (1.0, -1.0),
            Self::HR => (-1.0, 1.0),
            Self::HL => (-1.0, -1.0),
        }
    }

    /// This leg's entry of a per-leg array (in [`LegId::ALL`] order).
    pub fn of<E: Copy>(self, per_leg: &[E; 4]) -> E {
        let [fr, fl, hr, hl] = *per_leg;
        match self {
            Self::FR => fr,
            Self::FL => fl,
            Self::HR => hr,
            Self::HL => hl,
        }
    }
}

impl core::fmt::Display for LegId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The pose of the body in the world: B's origin `position` in W (m) and its orientation
/// `rpy = (roll, pitch, yaw)` (rad), `R_WB = Rz(yaw) Ry(pitch) Rx(roll)` (roll about the
/// body's x first, then pitch about y, then yaw about z, each about the fixed axes of W;
/// z down: a positive pitch lifts the nose, a positive roll lowers the right side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose<T> {
    /// B's origin, the platform's centre, in W (m). `z` is toward the ground: a body
    /// 0.11 m above the ground has `position.z = −0.11`.
    pub position: Vector3<T>,
    /// `(roll, pitch, yaw)` (rad).
    pub rpy: Vector3<T>,
}

impl<T: Real> BodyPose<T> {
    /// A pose from its position in W (m) and `(roll, pitch, yaw)` (rad).
    pub fn new(position: Vector3<T>, rpy: Vector3<T>) -> Self {
        Self { position, rpy }
    }

    /// A level body (`rpy = 0`) with its centre at `position` (m, in W).
    pub fn level(position: Vector3<T>) -> Self {
        Self::new(position, Vector3::zeros())
    }

    /// `R_WB = Rz(yaw) Ry(pitch) Rx(roll)` (3×3, W ← B): the columns are B's axes in W.
    pub fn rotation(&self) -> Rotation3<T> {
        let (sr, cr) = self.rpy.x.sin_cos_of();
        let (sp, cp) = self.rpy.y.sin_cos_of();
        let (sy, cy) = self.rpy.z.sin_cos_of();
        #[rustfmt::skip]
        let m = Matrix3::new(
            cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp,     cp * sr,                cp * cr,
        );
        Rotation3::from_matrix_unchecked(m)
    }

    /// `Ok` if every component is finite.
    ///
    /// # Errors
    /// [`LegError::NonFinitePose`] naming the first NaN or infinite component.
    pub fn check_finite(&self) -> Result<(), LegError> {
        for (name, v) in [("position", &self.position), ("rpy", &self.rpy)] {
            if let Some((axis, value)) = first_non_finite(v) {
                return Err(LegError::NonFinitePose { name, axis, value });
            }
        }
        Ok(())
    }
}

/// The quadruped's parameters (`docs/model.md` §16), SI units: the leg (the same for all
/// four), the platform, the mounting, the limits the workspaces use and the nominal stance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadrupedParams<T> {
    /// The leg, with its joint and torque limits. Its `gravity` is not used: each leg's
    /// gravity follows from [`QuadrupedParams::gravity`] and the body pose
    /// ([`Quadruped::leg_under`]).
    pub leg: LegParams<T>,
    /// Side `L_B` of the square platform (m); the hips are at its corners.
    pub side: T,
    /// Thickness `t_B` of the platform (m): it occupies `−t_B ≤ z_B ≤ 0`, above the hips'
    /// plane (z is down).
    pub thickness: T,
    /// Body mass `m_B` (kg), centre of mass at the platform's centre.
    pub body_mass: T,
    /// Mounting yaw `ψᵢ` of each leg (rad), in [`LegId::ALL`] order: H's x axis is at `ψᵢ`
    /// from `x_B` toward `y_B`.
    pub mounting_yaw: [T; 4],
    /// Joint speed limit per joint (rad/s).
    pub joint_speed_limit: Vector3<T>,
    /// Foot–ground friction coefficient μ.
    pub mu: T,
    /// Least normal force of a stance foot (N).
    pub normal_min: T,
    /// Largest normal force of a stance foot (N), finite: a foot's [`crate::FrictionCone`]
    /// bounds it, and the force distribution needs the bound.
    pub normal_max: T,
    /// Joint angles of the nominal stance, every leg (rad).
    pub nominal_stance: Vector3<T>,
    /// Gravity in W (m/s²).
    pub gravity: Vector3<T>,
}

impl<T: Real> QuadrupedParams<T> {
    /// The preset of `docs/model.md` §16: the paper's leg with joint limits
    /// `q1 ∈ [−60°, 60°]`, `q2 ∈ [−90°, 90°]`, `q3 ∈ [0°, 150°]` and torque limits
    /// `(3, 9, 4)` N m; a 0.30 m × 0.05 m platform of 5.0 kg; legs mounted outward along the
    /// diagonals, `ψ = (+45°, −45°, +135°, −135°)` for FR, FL, HR, HL; joint speeds up to
    /// 2π rad/s; μ = 0.5, normal force in `[1, 100]` N; nominal stance `q = (0, 0, 90°)`;
    /// gravity `(0, 0, 9.81)` m/s² in W.
    pub fn preset() -> Self {
        let deg = |d: f64| lit::<T>(d.to_radians());
        let leg = LegParams {
            torque_limit: Vector3::new(lit(3.0), lit(9.0), lit(4.0)),
            joint_lower: Vector3::new(deg(-60.0), deg(-90.0), T::zero()),
            joint_upper: Vector3::new(deg(60.0), deg(90.0), deg(150.0)),
            ..LegParams::paper_default()
        };
        Self {
            leg,
            side: lit(0.30),
            thickness: lit(0.05),
            body_mass: lit(5.0),
            mounting_yaw: [deg(45.0), deg(-45.0), deg(135.0), deg(-135.0)],
            joint_speed_limit: Vector3::repeat(T::two_pi()),
            mu: lit(0.5),
            normal_min: lit(1.0),
            normal_max: lit(100.0),
            nominal_stance: Vector3::new(T::zero(), T::zero(), T::frac_pi_2()),
            gravity: Vector3::new(T::zero(), T::zero(), lit(9.81)),
        }
    }

    /// Checks every field, the leg's by [`LegParams::validate`]; the first violation is
    /// returned.
    ///
    /// # Errors
    /// The leg's [`LegError`]; [`LegError::NonPositiveLength`] for `side` or `thickness`,
    /// [`LegError::NonPositiveMass`] for `body_mass`, and
    /// [`LegError::InvalidQuadrupedParameter`] naming any other field.
    pub fn validate(&self) -> Result<(), LegError> {
        self.leg.validate()?;
        let zero = T::zero();
        let inf = f64::INFINITY;
        for (name, v) in [("side", self.side), ("thickness", self.thickness)] {
            if !(v > zero && v.is_finite()) {
                return Err(LegError::NonPositiveLength {
                    name,
                    value: v.as_f64(),
                });
            }
        }
        if !(self.body_mass > zero && self.body_mass.is_finite()) {
            return Err(LegError::NonPositiveMass {
                name: "body_mass",
                value: self.body_mass.as_f64(),
            });
        }
        let invalid = |name, index, value: T, must_be, lower, upper| {
            Err(LegError::InvalidQuadrupedParameter {
                name,
                index,
                value: value.as_f64(),
                must_be,
                lower,
                upper,
            })
        };
        for (i, &yaw) in self.mounting_yaw.iter().enumerate() {
            if !yaw.is_finite() {
                return invalid("mounting_yaw", Some(i), yaw, "finite", -inf, inf);
            }
        }
        for (axis, &value) in self.gravity.iter().enumerate() {
            if !value.is_finite() {
                return invalid(
                    "gravity",
                    Some(axis),
                    value,
                    "finite (m/s^2, in W)",
                    -inf,
                    inf,
                );
            }
        }
        for (j, &speed) in self.joint_speed_limit.iter().enumerate() {
            if !(speed > zero) {
                return invalid(
                    "joint_speed_limit",
                    Some(j),
                    speed,
                    "positive (inf: no limit)",
                    0.0,
                    inf,
                );
            }
        }
        if !(self.mu >= zero && self.mu.is_finite()) {
            return invalid("mu", None, self.mu, "non-negative and finite", 0.0, inf);
        }
        if !(self.normal_min >= zero && self.normal_min.is_finite()) {
            return invalid(
                "normal_min",
                None,
                self.normal_min,
                "non-negative and finite",
                0.0,
                inf,
            );
        }
        // Finite: the friction cone of every stance foot ([`crate::FrictionCone::new`])
        // refuses an unbounded normal force, so a quadruped must not accept one.
        if !(self.normal_max > self.normal_min && self.normal_max.is_finite()) {
            return invalid(
                "normal_max",
                None,
                self.normal_max,
                "greater than normal_min and finite",
                self.normal_min.as_f64(),
                inf,
            );
        }
        let limits = self.leg.joint_lower.iter().zip(self.leg.joint_upper.iter());
        for (j, (&q, (&lo, &hi))) in self.nominal_stance.iter().zip(limits).enumerate() {
            if !(q >= lo && q <= hi) {
                return invalid(
                    "nominal_stance",
                    Some(j),
                    q,
                    "within the leg's joint limits",
                    lo.as_f64(),
                    hi.as_f64(),
                );
            }
        }
        Ok(())
    }
}

impl<T: Real> Default for QuadrupedParams<T> {
    /// [`QuadrupedParams::preset`].
    fn default() -> Self {
        Self::preset()
    }
}

/// A quadruped: validated [`QuadrupedParams`], its [`Leg`] and the rotations `Rz(ψᵢ)` of its
/// mountings, computed once. Two quadrupeds are equal if their parameters are.
#[derive(Debug, Clone, Copy)]
pub struct Quadruped<T> {
    params: QuadrupedParams<T>,
    leg: Leg<T>,
    /// `R_BH` of each leg, `Rz(ψᵢ)`, in [`LegId::ALL`] order.
    mounting: [Rotation3<T>; 4],
}

impl<T: Real> PartialEq for Quadruped<T> {
    fn eq(&self, other: &Self) -> bool {
        // The leg and the rotations are functions of the parameters.
        self.params == other.params
    }
}

impl<T: Real> Quadruped<T> {
    /// Validates `params` ([`QuadrupedParams::validate`]) and builds the leg
    /// ([`Leg::new`]). It also checks that the leg stays valid under gravity of
    /// [`QuadrupedParams::gravity`]'s norm in any direction (the bound of G grows with
    /// `|g|₁`, up to √3 `|g|` for a tilted `g`), so that [`Quadruped::leg_under`] needs no
    /// check of its own.
    ///
    /// # Errors
    /// The [`LegError`] of the first invalid field, or of the leg's dynamics.
    pub fn new(params: QuadrupedParams<T>) -> Result<Self, LegError> {
        params.validate()?;
        let leg = Leg::new(params.leg)?;
        // |g|₁ of any rotation of g is at most √3 |g|, below the |g|₁ = 2 |g| checked here
        // even after rounding.
        let worst = Vector3::repeat(params.gravity.norm() * lit::<T>(2.0 / 3.0));
        leg.with_gravity(worst)?;
        let mounting = params
            .mounting_yaw
            .map(|psi| Rotation3::from_matrix_unchecked(rz(psi)));
        Ok(Self {
            params,
            leg,
            mounting,
        })
    }

    /// The preset quadruped, [`QuadrupedParams::preset`] (whose validity a test checks).
    ///
    /// # Errors
    /// None for the preset; the signature is [`Quadruped::new`]'s.
    pub fn preset() -> Result<Self, LegError> {
        Self::new(QuadrupedParams::preset())
    }

    /// The parameters.
    pub fn params(&self) -> &QuadrupedParams<T> {
        &self.params
    }

    /// The leg, with the gravity of its parameters ([`Quadruped::leg_under`] for a pose's).
    pub fn leg(&self) -> &Leg<T> {
        &self.leg
    }

    /// Hip `leg`'s position `h = (s_x L_B/2, s_y L_B/2, 0)` in B (m, 3): FR `(+, +)`,
    /// FL `(+, −)`, HR `(−, +)`, HL `(−, −)`.
    pub fn hip_position(&self, leg: LegId) -> Vector3<T> {
        // The corner's signs times half the side, as one vector product: a sign's product
        // alone (±1) would read the same as its quotient.
        let (sx, sy) = leg.corner();
        Vector3::new(lit::<T>(sx), lit(sy), T::zero()) * (self.params.side * lit::<T>(0.5))
    }

    /// The four hips in B (m), in [`LegId::ALL`] order.
    pub fn hip_positions(&self) -> [Vector3<T>; 4] {
        LegId::ALL.map(|leg| self.hip_position(leg))
    }

    /// `R_BH = Rz(ψ)` of `leg` (3×3, B ← H): `p_B = h + R_BH p_H`. Its inverse, H ← B, is
    /// its transpose.
    pub fn mounting_rotation(&self, leg: LegId) -> Rotation3<T> {
        leg.of(&self.mounting)
    }

    /// `R_HB = Rz(ψ)ᵀ` of `leg` (3×3, H ← B): a vector in B expressed in H,
    /// `p_H = R_HB (p_B − h)`; the inverse of [`Quadruped::mounting_rotation`].
    pub fn hip_rotation(&self, leg: LegId) -> Rotation3<T> {
        self.mounting_rotation(leg).inverse()
    }

    /// The foot position `foot_w` (m, in W) in leg `leg`'s hip frame (m, 3):
    /// `p_H = R_BHᵀ (R_WBᵀ (p_W − p_B) − h)` for the body `pose`.
    pub fn foot_in_hip(&self, leg: LegId, pose: &BodyPose<T>, foot_w: &Vector3<T>) -> Vector3<T> {
        self.hip_from_world(leg, &pose.rotation(), &pose.position, foot_w)
    }

    fn hip_from_world(
        &self,
        leg: LegId,
        r_wb: &Rotation3<T>,
        p_b: &Vector3<T>,
        foot_w: &Vector3<T>,
    ) -> Vector3<T> {
        let in_body = r_wb.inverse_transform_vector(&(foot_w - p_b));
        self.mounting_rotation(leg)
            .inverse_transform_vector(&(in_body - self.hip_position(leg)))
    }

    fn world_from_hip(
        &self,
        leg: LegId,
        r_wb: &Rotation3<T>,
        p_b: &Vector3<T>,
        foot_h: &Vector3<T>,
    ) -> Vector3<T> {
        let in_body = self.hip_position(leg) + self.mounting_rotation(leg) * foot_h;
        p_b + r_wb * in_body
    }

    /// Leg `leg`'s foot in W (m, 3) at joint angles `q` (rad) for the body `pose`: forward
    /// kinematics (Eq. 19) composed with the frames, `p_W = p_B + R_WB (h + R_BH FK(q))`.
    pub fn foot_in_world(&self, leg: LegId, pose: &BodyPose<T>, q: &Vector3<T>) -> Vector3<T> {
        let foot_h = self.leg.forward_kinematics(q);
        self.world_from_hip(leg, &pose.rotation(), &pose.position, &foot_h)
    }

    /// Gravity as leg `leg`'s hip frame sees it for the body `pose` (m/s², 3):
    /// `g_H = R_BHᵀ R_WBᵀ g_W`, the leg's `g` parameter under that pose. Its norm is
    /// `|g_W|`; for a level body it is `g_W` (the mountings turn about z).
    pub fn gravity_in_hip(&self, leg: LegId, pose: &BodyPose<T>) -> Vector3<T> {
        let in_body = pose
            .rotation()
            .inverse_transform_vector(&self.params.gravity);
        self.mounting_rotation(leg)
            .inverse_transform_vector(&in_body)
    }

    /// Leg `leg` under the body `pose`: the quadruped's leg with gravity
    /// [`Quadruped::gravity_in_hip`], for its dynamics (G, energy, forward dynamics) with
    /// the hip held. No allocation, a few dozen operations: the gravity's norm is that of
    /// [`QuadrupedParams::gravity`], for which [`Quadruped::new`] checked the bounds of
    /// every direction.
    ///
    /// # Errors
    /// [`LegError::NonFinitePose`] for a NaN or infinite pose.
    pub fn leg_under(&self, leg: LegId, pose: &BodyPose<T>) -> Result<Leg<T>, LegError> {
        pose.check_finite()?;
        Ok(self
            .leg
            .with_gravity_unchecked(self.gravity_in_hip(leg, pose)))
    }

    /// The four feet of the nominal stance ([`QuadrupedParams::nominal_stance`], the same
    /// `q` on every leg) in W (m), in [`LegId::ALL`] order, for the body `pose`. For the
    /// preset's `q = (0, 0, 90°)` each foot is at `(a2, 0, d1 + a3)` in its H.
    pub fn nominal_feet(&self, pose: &BodyPose<T>) -> [Vector3<T>; 4] {
        let (r_wb, q) = (pose.rotation(), self.params.nominal_stance);
        let foot_h = self.leg.forward_kinematics(&q);
        LegId::ALL.map(|leg| self.world_from_hip(leg, &r_wb, &pose.position, &foot_h))
    }

    /// Joint angles (rad, 3 per leg, [`LegId::ALL`] order) that put the four feet at
    /// `feet_w` (m, in W) for the body `pose`: each foot expressed in its hip frame
    /// ([`Quadruped::foot_in_hip`]), then the leg's [`Leg::inverse_kinematics`] with `knee`,
    /// within the joint limits.
    ///
    /// # Errors
    /// [`LegError::NonFinitePose`] for a NaN or infinite pose; [`LegError::StanceIk`] naming
    /// the first leg (in [`LegId::ALL`] order) whose foot is out of reach or needs a joint
    /// beyond its limits, and that joint.
    pub fn stance_ik(
        &self,
        pose: &BodyPose<T>,
        feet_w: &[Vector3<T>; 4],
        knee: KneeBend,
    ) -> Result<[Vector3<T>; 4], LegError> {
        pose.check_finite()?;
        let r_wb = pose.rotation();
        let mut q = [Vector3::zeros(); 4];
        for ((leg, foot_w), out) in LegId::ALL.into_iter().zip(feet_w).zip(q.iter_mut()) {
            let foot_h = self.hip_from_world(leg, &r_wb, &pose.position, foot_w);
            *out = self
                .leg
                .inverse_kinematics(&foot_h, knee)
                .map_err(|e| in_stance(leg, e))?;
        }
        Ok(q)
    }
}

/// `Rz(ψ)` (3×3): a turn by ψ (rad) about z, from x toward y.
fn rz<T: Real>(psi: T) -> Matrix3<T> {
    let (s, c) = psi.sin_cos_of();
    #[rustfmt::skip]
    let m = Matrix3::new(
        c,         -s,        T::zero(),
        s,          c,        T::zero(),
        T::zero(), T::zero(), T::one(),
    );
    m
}

/// Leg `leg`'s inverse-kinematics error as a [`LegError::StanceIk`].
fn in_stance(leg: LegId, e: LegError) -> LegError {
    let leg = leg.name();
    match e {
        LegError::BeyondJointLimit {
            joint,
            value,
            lower,
            upper,
        } => LegError::StanceIk {
            leg,
            joint: Some(joint),
            value,
            lower,
            upper,
        },
        LegError::Unreachable { distance, min, max } => LegError::StanceIk {
            leg,
            joint: None,
            value: distance,
            lower: min,
            upper: max,
        },
        other => other,
    }
}
