//! Forward kinematics (Eq. 19), the foot Jacobian (Eq. 20, corrected) and the centre-of-mass
//! Jacobians (Eq. 21, corrected).
//!
//! Every point of links 2 and 3 lies in the leg's vertical plane at horizontal distance
//! `ρ = l2 c2 + l3 c23` from the yaw axis and depth `ζ = l2 s2 + l3 s23` below joint 2, so
//! one function gives the position `(c1 ρ, s1 ρ, d1 + ζ)` and Jacobian of any of them.

use nalgebra::{Matrix3, Vector3};

use crate::atan2::atan2;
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
///
/// Its text form, in [`core::str::FromStr`] and [`core::fmt::Display`], is `"positive"` or
/// `"negative"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum KneeBend {
    /// `q3 ≥ 0`: the knee bends with positive `q3`, as at the paper's `q = (0, 0, 90°)` and
    /// within the quadruped preset's knee limits `[0°, 150°]`.
    #[default]
    Positive,
    /// `q3 ≤ 0`.
    Negative,
}

impl KneeBend {
    /// Both branches, positive first.
    pub const ALL: [Self; 2] = [Self::Positive, Self::Negative];

    /// `"positive"` or `"negative"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Positive => "positive",
            Self::Negative => "negative",
        }
    }
}

impl core::fmt::Display for KneeBend {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not `"positive"` or `"negative"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownKneeBend;

impl core::fmt::Display for UnknownKneeBend {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("a knee bend is \"positive\" or \"negative\"")
    }
}

impl core::error::Error for UnknownKneeBend {}

impl core::str::FromStr for KneeBend {
    type Err = UnknownKneeBend;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or(UnknownKneeBend)
    }
}

/// How far (rad) beyond the joint limit `limit` (rad) an angle from inverse kinematics may
/// fall and still be taken as on the limit: the rounding of forward kinematics, `atan2` and
/// the whole turns added to reach the limit, so that `IK(FK(q)) = q` for a `q` on a limit.
/// `64 ε · max(1, |limit|)`: 1.4·10⁻¹⁴ rad in `f64`, 7.6·10⁻⁶ in `f32`, for a limit within
/// a radian of zero, and in proportion beyond (a limit whole turns away is rounded as much).
pub(crate) fn limit_slack<T: Real>(limit: T) -> T {
    least_limit_slack::<T>() * limit.abs().max(T::one())
}

/// The least [`limit_slack`], `64 ε`, that of a limit within a radian of zero.
fn least_limit_slack<T: Real>() -> T {
    lit::<T>(64.0) * T::default_epsilon()
}

/// `angle` (rad) as the representative, among `angle + 2πk`, that lies within
/// `[lower, upper]`: the one in `(−π, π]` if it does, else the one nearest it (the lowest
/// one above the limits' lower end when they lie above it, the highest below their upper
/// end when they lie below); one within [`limit_slack`] of a limit is put on it. `Err` with
/// the `(−π, π]` representative if none is within the limits.
fn within_limits<T: Real>(angle: T, lower: T, upper: T) -> Result<T, T> {
    let pi = T::pi();
    let two_pi = T::two_pi();
    // The reduction leaves an angle in (−π, π) as it is (the floor is 0), and puts π, or a
    // quotient that rounds up to a whole turn, at −π, which the next line moves to π.
    let mut principal = angle - two_pi * ((angle + pi) / two_pi).floor();
    if principal <= -pi {
        principal += two_pi;
    }
    let (low, high) = (lower - limit_slack(lower), upper + limit_slack(upper));
    let within = |x: T| x >= low && x <= high;
    let candidate = if within(principal) {
        principal
    } else if principal < low {
        // Limits above it: the lowest representative at or above their lower end.
        principal + two_pi * ((low - principal) / two_pi).ceil()
    } else {
        principal + two_pi * ((high - principal) / two_pi).floor()
    };
    if within(candidate) {
        Ok(candidate.max(lower).min(upper))
    } else {
        Err(principal)
    }
}

/// Whether [`within_limits`] would take `angle` (rad, at most π: an arc tangent or `q1`) as
/// it is, up to putting it on a limit: it is above `−π` (so in `(−π, π]`) and within
/// [`least_limit_slack`] of the limits, a constant within every limit's own slack (an angle
/// beyond it but within a far limit's slack takes the other path). Only picks the path: the
/// other one gives the same answer.
#[inline(always)]
fn within_as_it_is<T: Real>(angle: T, lower: T, upper: T) -> bool {
    let slack = least_limit_slack::<T>();
    angle > -T::pi() && angle >= lower - slack && angle <= upper + slack
}

/// `angle` (rad, from an arc tangent, at most π) as [`within_limits`] puts it within joint
/// `joint`'s limits, or the error naming that joint. The common case, an angle within the
/// limits as it is, is inline; the others (`−π`, a representative whole turns away, the
/// error) are out of line.
#[inline(always)]
fn joint_within_limits<T: Real>(
    joint: usize,
    angle: T,
    lower: T,
    upper: T,
) -> Result<T, crate::LegError> {
    if within_as_it_is(angle, lower, upper) {
        // Comparisons rather than `max` and `min`: nothing here is NaN, and they are one
        // instruction each.
        Ok(if angle < lower {
            lower
        } else if angle > upper {
            upper
        } else {
            angle
        })
    } else {
        joint_within_limits_cold(joint, angle, lower, upper)
    }
}

/// [`joint_within_limits`]'s rare cases.
#[cold]
#[inline(never)]
fn joint_within_limits_cold<T: Real>(
    joint: usize,
    angle: T,
    lower: T,
    upper: T,
) -> Result<T, crate::LegError> {
    within_limits(angle, lower, upper).map_err(|value| crate::LegError::BeyondJointLimit {
        joint,
        value: value.as_f64(),
        lower: lower.as_f64(),
        upper: upper.as_f64(),
    })
}

/// The knee's part of an inverse-kinematics solution, common to both yaw solutions: `ζ`, the
/// knee's terms `a2 + a3 c3` and `a3 s3` of `q2`, and `q3`.
#[derive(Clone, Copy)]
struct KneeSolution<T> {
    zeta: T,
    knee_x: T,
    knee_y: T,
    q3: T,
}

impl<T: Real> Leg<T> {
    /// Joint angles `q` (rad, 3) that put the foot at `foot` (m, in H), Eq. 19 inverted in
    /// closed form (`docs/model.md` §5), within the joint limits `joint_lower ≤ q ≤
    /// joint_upper` of [`crate::LegParams`].
    ///
    /// In the leg's plane, with the signed horizontal reach `ρ = ±√(x² + y²)` and
    /// `ζ = z − d1`: `c3 = (ρ² + ζ² − a2² − a3²) / (2 a2 a3)`, `s3 = ±√(1 − c3²)` (the sign
    /// of `knee`), `q3 = atan2(s3, c3)` and `q2 = atan2(ζ, ρ) − atan2(a3 s3, a2 + a3 c3)`.
    ///
    /// Yaw: the foot's direction `φ = atan2(y, x)` gives two solutions, `q1 = φ` with
    /// `ρ ≥ 0` (the leg reaches toward the foot) and `q1 = φ ∓ π` with `ρ ≤ 0` (the leg
    /// faces away and reaches back over itself). The one whose `q1` is nearest the mounting
    /// direction `q1 = 0` (`+x_H`) is taken (`q1 = φ` on a tie, `|φ| = π/2`): for a foot behind
    /// the hip (`x < 0`) that is the reaching-over one. If it is beyond a joint limit and the
    /// other is not, the other is taken. On the yaw axis (`ρ = 0`) every `q1` reaches the
    /// foot: `q1` is 0, or the joint-1 limit nearest 0.
    ///
    /// Every angle is returned as its representative in `(−π, π]`, or, if that is beyond
    /// the limits, as the representative (`+ 2πk`) within them nearest it. Within rounding
    /// (a few `ε`) of full extension or full fold the knee is put there (`s3 = 0`), and an
    /// angle within `64 ε · max(1, |limit|)` of a limit is put on it, so that `IK(FK(q)) = q`
    /// for `q` on a limit or at full extension. For a foot away from the yaw axis and from
    /// the knee's singularities, `FK(IK(p)) = p` and `IK(FK(q)) = q` for every `q` within
    /// the limits with `|q1| < π/2` and `q3` of the knee's sign.
    ///
    /// # Errors
    /// [`crate::LegError::Unreachable`] if the point is out of reach (its distance from
    /// joint 2 outside `[|a2 − a3|, a2 + a3]`) or not finite;
    /// [`crate::LegError::BeyondJointLimit`] naming the first joint beyond its limits of
    /// the preferred yaw solution if neither is within them.
    pub fn inverse_kinematics(
        &self,
        foot: &Vector3<T>,
        knee: KneeBend,
    ) -> Result<Vector3<T>, crate::LegError> {
        let p = &self.params;
        // The knee's chain first (c3, s3), without waiting for the square root of ρ, and a
        // product by 1/(2 a2 a3), which is independent of the foot, in place of a division.
        let rho_sq = foot.x * foot.x + foot.y * foot.y;
        let zeta = foot.z - p.d1;
        let distance_sq = rho_sq + zeta * zeta;
        let rho = rho_sq.sqrt();
        let (a2_sq, a3_sq) = (p.a2 * p.a2, p.a3 * p.a3);
        let per_two_a2a3 = T::one() / (lit::<T>(2.0) * p.a2 * p.a3);
        let c3 = (distance_sq - a2_sq - a3_sq) * per_two_a2a3;
        // The rounding of c3: a few ε of the sum of squares it is made of.
        let rounding =
            lit::<T>(8.0) * T::default_epsilon() * (distance_sq + a2_sq + a3_sq) * per_two_a2a3;
        if !(c3 >= -T::one() - rounding && c3 <= T::one() + rounding) {
            return Err(crate::LegError::Unreachable {
                distance: distance_sq.sqrt().as_f64(),
                min: (p.a2 - p.a3).abs().as_f64(),
                max: (p.a2 + p.a3).as_f64(),
            });
        }
        let (c3, s3_abs) = if c3 >= T::one() - rounding {
            (T::one(), T::zero())
        } else if c3 <= -T::one() + rounding {
            (-T::one(), T::zero())
        } else {
            (c3, (T::one() - c3 * c3).sqrt())
        };
        let s3 = match knee {
            KneeBend::Positive => s3_abs,
            KneeBend::Negative => -s3_abs,
        };
        let plane = KneeSolution {
            zeta,
            knee_x: p.a2 + p.a3 * c3,
            knee_y: p.a3 * s3,
            q3: atan2(s3, c3),
        };
        if rho == T::zero() {
            let q1 = T::zero().max(p.joint_lower.x).min(p.joint_upper.x);
            return self.yaw_solution_cold(&plane, q1, T::zero());
        }
        let direct = atan2(foot.y, foot.x);
        let over = if direct > T::zero() {
            direct - T::pi()
        } else {
            direct + T::pi()
        };
        let (first, second) = if over.abs() < direct.abs() {
            ((over, -rho), (direct, rho))
        } else {
            ((direct, rho), (over, -rho))
        };
        // The other solution out of line: a foot whose preferred solution is beyond a
        // limit is rare, and a second inlined copy would double the function.
        self.yaw_solution(&plane, first.0, first.1).or_else(|e| {
            self.yaw_solution_cold(&plane, second.0, second.1)
                .map_err(|_| e)
        })
    }

    /// The joint angles of one yaw solution, `q1` with the signed reach `rho`, each within
    /// its limits (`Err` naming the first that is not): `q2 = atan2(ζ, ρ) − atan2(a3 s3,
    /// a2 + a3 c3)` as one arc tangent of the angle difference (so mod 2π: the limit check
    /// takes the representative).
    #[inline(always)]
    fn yaw_solution(
        &self,
        plane: &KneeSolution<T>,
        q1: T,
        rho: T,
    ) -> Result<Vector3<T>, crate::LegError> {
        let KneeSolution {
            zeta,
            knee_x,
            knee_y,
            q3,
        } = *plane;
        let q2 = atan2(zeta * knee_x - rho * knee_y, rho * knee_x + zeta * knee_y);
        let (lower, upper) = (&self.params.joint_lower, &self.params.joint_upper);
        Ok(Vector3::new(
            joint_within_limits(0, q1, lower.x, upper.x)?,
            joint_within_limits(1, q2, lower.y, upper.y)?,
            joint_within_limits(2, q3, lower.z, upper.z)?,
        ))
    }

    /// [`Self::yaw_solution`] out of line, for the rare cases.
    #[cold]
    #[inline(never)]
    fn yaw_solution_cold(
        &self,
        plane: &KneeSolution<T>,
        q1: T,
        rho: T,
    ) -> Result<Vector3<T>, crate::LegError> {
        self.yaw_solution(plane, q1, rho)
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

#[cfg(test)]
#[allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)] // a test may panic
mod tests {
    use core::f64::consts::{PI, TAU};

    use super::{limit_slack, within_limits};

    /// The representative of `angle` in `(−π, π]`, by the Euclidean remainder.
    fn principal(angle: f64) -> f64 {
        let r = (angle + PI).rem_euclid(TAU) - PI;
        if r <= -PI { r + TAU } else { r }
    }

    /// `within_limits` for any angle, not only the arc tangents inverse kinematics gives it:
    /// the representative in `(−π, π]` if it is within the limits, else the one within them
    /// nearest it, however many turns away, else an error carrying the one in `(−π, π]`.
    #[test]
    fn an_angle_is_taken_as_its_representative_within_the_limits() {
        let tolerance = |x: f64| 1e-13 * (1.0 + x.abs());
        let close = |got: f64, want: f64, angle: f64| (got - want).abs() <= tolerance(angle);
        for i in -120..=120 {
            let angle = f64::from(i) * 0.337;
            let p = principal(angle);
            for k in -4_i32..=4 {
                let centre = p + f64::from(k) * TAU;
                let got = within_limits(angle, centre - 0.25, centre + 0.25)
                    .unwrap_or_else(|e| panic!("{angle} in {centre} ± 0.25: {e}"));
                assert!(close(got, centre, angle), "{angle}: {got} for {centre}");
                // Limits between two representatives hold none.
                let between = centre + PI;
                let e = within_limits(angle, between - 0.25, between + 0.25)
                    .expect_err("between two turns");
                assert!(close(e, p, angle), "{angle}: {e} for {p}");
                // Limits over more than a turn, wholly above or below the representative:
                // the one nearest it, at their near end.
                if k != 0 {
                    let (near, far) = (
                        centre - 0.25 * f64::from(k.signum()),
                        centre + 1.2 * TAU * f64::from(k.signum()),
                    );
                    let got = within_limits(angle, near.min(far), near.max(far)).unwrap();
                    assert!(
                        close(got, centre, angle),
                        "{angle}: {got} for {centre} (wide)"
                    );
                }
            }
            // Limits that hold the representative and the one a turn above it: the first.
            let got = within_limits(angle, p - 0.25, p + TAU + 0.25).unwrap();
            assert!(close(got, p, angle), "{angle}: {got} for {p}");
        }
        // −π is taken as π where the limits hold both.
        assert_eq!(within_limits(-PI, -4.0, 4.0), Ok(PI));
        // A representative within the slack of a limit is put on it; one beyond is not.
        for angle in [-2.0, 0.5, 3.0] {
            let (up, down) = (angle + TAU, angle - TAU);
            let slack = limit_slack(up);
            assert_eq!(slack, 64.0 * f64::EPSILON * up.abs());
            let lower = up + 0.5 * slack;
            assert_eq!(within_limits(angle, lower, up + 1.0), Ok(lower), "{angle}");
            assert!(
                within_limits(angle, up + 2.0 * slack, up + 1.0).is_err(),
                "{angle}"
            );
            let slack = limit_slack(down);
            let upper = down - 0.5 * slack;
            assert_eq!(
                within_limits(angle, down - 1.0, upper),
                Ok(upper),
                "{angle}"
            );
            assert!(
                within_limits(angle, down - 1.0, down - 2.0 * slack).is_err(),
                "{angle}"
            );
        }
    }

    /// Limits whole turns from zero are rounded as much as the turns added to reach them: a
    /// representative on such a limit, computed as the angle plus whole turns, is within the
    /// slack of `64 ε · max(1, |limit|)` and taken, in f64 and f32.
    #[test]
    fn limits_whole_turns_away_are_met_on_the_limit() {
        for turns in [1_i32, 7, 40, 79, 400, -3, -79, -400] {
            for angle in [-3.0, -2.2213463982486714, -0.4, 0.0, 1.1, PI] {
                let on = angle + TAU * f64::from(turns);
                for width in [0.1, 7.0] {
                    let (lower, upper) = if turns > 0 {
                        (on, on + width)
                    } else {
                        (on - width, on)
                    };
                    let got = within_limits(angle, lower, upper).unwrap();
                    assert!(
                        (lower..=upper).contains(&got)
                            && (got - on).abs() <= 4.0 * f64::EPSILON * on.abs(),
                        "{angle} {turns} {width}: {got}"
                    );
                    let (angle, on) = (angle as f32, on as f32);
                    let (lower, upper) = if turns > 0 {
                        (on, on + width as f32)
                    } else {
                        (on - width as f32, on)
                    };
                    let got = within_limits(angle, lower, upper).unwrap();
                    assert!(
                        (lower..=upper).contains(&got)
                            && (got - on).abs() <= 4.0 * f32::EPSILON * on.abs(),
                        "f32 {angle} {turns} {width}: {got}"
                    );
                }
            }
        }
        // A limit 83 turns above −2.2213…, to the bit: had the slack not grown with the limit,
        // the quotient of turns to it would round up to 84 and miss it.
        let (angle, lower) = (-2.2213463982486714, 519.283034097657);
        let got = within_limits(angle, lower, lower + 0.1).unwrap();
        assert!((got - (angle + 83.0 * TAU)).abs() < 1e-12, "{got}");
    }
}
