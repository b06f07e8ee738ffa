//! Forward kinematics (Eq. 19), the foot Jacobian (Eq. 20, corrected) and the centre-of-mass
//! Jacobians (Eq. 21, corrected).
//!
//! Every point of links 2 and 3 lies in the leg's vertical plane at horizontal distance
//! `ρ = l2 c2 + l3 c23` from the yaw axis and depth `ζ = l2 s2 + l3 s23` below joint 2, so
//! one function gives the position `(c1 ρ, s1 ρ, d1 + ζ)` and Jacobian of any of them.

use nalgebra::{Matrix3, Vector3};

use crate::configuration::Configuration;
use crate::leg::Leg;
use crate::scalar::{Real, lit};

impl<T: Real> Configuration<'_, T> {
    /// Position in H (m) and linear Jacobian (m/rad, 3×3, column i = ∂p/∂qᵢ) of the point at
    /// distance `l2` along link 2 from joint 2, then `l3` along link 3 (with `l3 > 0`
    /// requiring `l2 = a2`).
    #[inline(always)]
    fn point_on_leg(&self, l2: T, l3: T) -> (Vector3<T>, Matrix3<T>) {
        let t = &self.trig;
        let (s1, c1) = t.yaw();
        let rho = l2 * t.c2 + l3 * t.c23;
        let zeta = l2 * t.s2 + l3 * t.s23;
        let position = Vector3::new(c1 * rho, s1 * rho, self.leg.params.d1 + zeta);
        #[rustfmt::skip]
        let jacobian = Matrix3::new(
            -s1 * rho, -c1 * zeta, -c1 * l3 * t.s23,
             c1 * rho, -s1 * zeta, -s1 * l3 * t.s23,
             T::zero(), rho,        l3 * t.c23,
        );
        (position, jacobian)
    }

    /// Foot position in H (m, 3), Eq. 19 (`docs/model.md` §5):
    /// `(c1(a2 c2 + a3 c23), s1(a2 c2 + a3 c23), d1 + a2 s2 + a3 s23)`.
    #[inline]
    pub fn forward_kinematics(&self) -> Vector3<T> {
        let p = &self.leg.params;
        self.point_on_leg(p.a2, p.a3).0
    }

    /// Foot Jacobian `J = ∂foot/∂q` (m/rad, 3×3, rows x y z of H, columns joints 1–3), Eq. 20
    /// corrected (`docs/model.md` §5): with `ρ = a2 c2 + a3 c23`, `ζ = a2 s2 + a3 s23`,
    /// columns `(−s1 ρ, c1 ρ, 0)`, `(−c1 ζ, −s1 ζ, ρ)`, `(−c1 a3 s23, −s1 a3 s23, a3 c23)`.
    #[inline]
    pub fn jacobian(&self) -> Matrix3<T> {
        let p = &self.leg.params;
        self.point_on_leg(p.a2, p.a3).1
    }

    /// Joint torques `Jᵀ F` (N m, 3) of a force `F` (N, 3, in H) applied to the foot
    /// (`docs/model.md` §5), without forming J.
    #[inline]
    pub fn foot_force_torque(&self, force: &Vector3<T>) -> Vector3<T> {
        let p = &self.leg.params;
        let t = &self.trig;
        let (s1, c1) = t.yaw();
        let rho = p.a2 * t.c2 + p.a3 * t.c23;
        let zeta = p.a2 * t.s2 + p.a3 * t.s23;
        // Components of F along the leg's plane (radial) and across it (tangential).
        let radial = c1 * force.x + s1 * force.y;
        let tangential = c1 * force.y - s1 * force.x;
        Vector3::new(
            rho * tangential,
            rho * force.z - zeta * radial,
            p.a3 * (t.c23 * force.z - t.s23 * radial),
        )
    }

    /// Centre-of-mass positions `p1, p2, p3` of links 1–3 in H (m, 3 each): `(0, 0, d1/2)`,
    /// `(c1 r2 c2, s1 r2 c2, d1 + r2 s2)` and `(c1 ρ3, s1 ρ3, d1 + ζ3)` with
    /// `ρ3 = a2 c2 + r3 c23`, `ζ3 = a2 s2 + r3 s23` (`docs/model.md` §3).
    pub fn com_positions(&self) -> [Vector3<T>; 3] {
        let p = &self.leg.params;
        [
            Vector3::new(T::zero(), T::zero(), p.d1 * lit(0.5)),
            self.point_on_leg(p.r2, T::zero()).0,
            self.point_on_leg(p.a2, p.r3).0,
        ]
    }

    /// Linear Jacobians `J_{L,i} = ∂pᵢ/∂q` of the centres of mass (m/rad, 3×3 each, rows x y
    /// z of H, columns joints 1–3), Eq. 21 corrected (`docs/model.md` §5). Link 1's centre
    /// of mass is on the yaw axis: `J_{L,1} = 0`.
    pub fn com_jacobians(&self) -> [Matrix3<T>; 3] {
        let p = &self.leg.params;
        [
            Matrix3::zeros(),
            self.point_on_leg(p.r2, T::zero()).1,
            self.point_on_leg(p.a2, p.r3).1,
        ]
    }
}

/// Which of the two knee solutions of inverse kinematics ([`Leg::inverse_kinematics`]) to
/// take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KneeBend {
    /// `q3 ≥ 0`: the knee bends with positive `q3`, as at the paper's `q = (0, 0, 90°)`.
    #[default]
    Positive,
    /// `q3 ≤ 0`.
    Negative,
}

impl<T: Real> Leg<T> {
    /// Joint angles `q` (rad, 3) that put the foot at `foot` (m, in H), Eq. 19 inverted in
    /// closed form (`docs/model.md` §5): `q1 = atan2(y, x)`; in the leg's plane, with `ρ = √(x² + y²)`, `ζ = z − d1`,
    /// `c3 = (ρ² + ζ² − a2² − a3²) / (2 a2 a3)` and `q2 = atan2(ζ, ρ) − atan2(a3 s3, a2 + a3 c3)`.
    /// On the yaw axis (`ρ = 0`) `q1 = 0`.
    ///
    /// # Errors
    /// [`crate::LegError::Unreachable`] if the point is out of reach or not finite.
    pub fn inverse_kinematics(
        &self,
        foot: &Vector3<T>,
        knee: KneeBend,
    ) -> Result<Vector3<T>, crate::LegError> {
        let p = &self.params;
        let rho = (foot.x * foot.x + foot.y * foot.y).sqrt();
        let zeta = foot.z - p.d1;
        let distance_sq = rho * rho + zeta * zeta;
        let (min, max) = ((p.a2 - p.a3).abs(), p.a2 + p.a3);
        let distance = distance_sq.sqrt();
        if !(distance >= min && distance <= max) {
            return Err(crate::LegError::Unreachable {
                distance: distance.as_f64(),
                min: min.as_f64(),
                max: max.as_f64(),
            });
        }
        let two: T = lit(2.0);
        let c3 = ((distance_sq - p.a2 * p.a2 - p.a3 * p.a3) / (two * p.a2 * p.a3))
            .clamp(-T::one(), T::one());
        let s3_abs = (T::one() - c3 * c3).max(T::zero()).sqrt();
        let s3 = match knee {
            KneeBend::Positive => s3_abs,
            KneeBend::Negative => -s3_abs,
        };
        let q3 = s3.atan2(c3);
        let q2 = zeta.atan2(rho) - (p.a3 * s3).atan2(p.a2 + p.a3 * c3);
        let q1 = if rho > T::zero() {
            foot.y.atan2(foot.x)
        } else {
            T::zero()
        };
        Ok(Vector3::new(q1, q2, q3))
    }

    /// Foot position in H (m, 3) at `q` (rad), Eq. 19: `self.at(q).forward_kinematics()`;
    /// see [`Configuration::forward_kinematics`].
    pub fn forward_kinematics(&self, q: &Vector3<T>) -> Vector3<T> {
        self.at(q).forward_kinematics()
    }

    /// Foot Jacobian `∂foot/∂q` (m/rad, 3×3) at `q` (rad), Eq. 20 corrected:
    /// `self.at(q).jacobian()`; see [`Configuration::jacobian`].
    pub fn jacobian(&self, q: &Vector3<T>) -> Matrix3<T> {
        self.at(q).jacobian()
    }

    /// Joint torques `Jᵀ(q) F` (N m, 3) of a foot force `F` (N, in H) at `q` (rad):
    /// `self.at(q).foot_force_torque(force)`; see [`Configuration::foot_force_torque`].
    pub fn foot_force_torque(&self, q: &Vector3<T>, force: &Vector3<T>) -> Vector3<T> {
        self.at(q).foot_force_torque(force)
    }
}
