//! Statics of one leg with its hip held (`docs/model.md` §5a): the torque that holds a foot
//! force, the foot force a torque holds, and the force polytope of a torque box.
//!
//! At rest (`q̇ = q̈ = 0`, no friction) Eq. 18 leaves `G(q) = u + Jᵀ(q) F_e`, so the joints
//! must produce `u = G − Jᵀ F_e` to hold still under the foot force `F_e` (the force the
//! ground or a load applies to the foot, in H), and a torque `u` holds exactly one foot force,
//! `F_e = J⁻ᵀ (G − u)`, wherever J is regular. `det J = −a2 a3 ρ s3` with
//! `ρ = a2 c2 + a3 c23`: J is singular with the foot on the yaw axis (`ρ = 0`) or the knee
//! stretched or folded (`s3 = 0`).

use nalgebra::{SMatrix, SVector, Vector3};

use crate::configuration::Configuration;
use crate::error::LegError;
use crate::leg::Leg;
use crate::scalar::Real;

/// `Jᵀ F = w` solved in closed form, in the leg's plane: with `F_r` the component of `F`
/// along `(c1, s1, 0)`, `F_t` along `(−s1, c1, 0)`, `Jᵀ F = (ρ F_t, ρ F_z − ζ F_r,
/// a3 (c23 F_z − s23 F_r))`, whose in-plane 2×2 block has the determinant `−a2 a3 s3`.
#[derive(Debug, Clone, Copy)]
struct TransposeSolver<T: Real> {
    s1: T,
    c1: T,
    rho: T,
    zeta: T,
    a3_s23: T,
    a3_c23: T,
    /// `−a2 a3 s3`, the in-plane block's determinant (m²).
    in_plane: T,
}

impl<T: Real> TransposeSolver<T> {
    /// The foot force `F` (N, in H) with `Jᵀ F = w` (N m).
    #[inline(always)]
    fn solve(&self, w: &Vector3<T>) -> Vector3<T> {
        let tangential = w.x / self.rho;
        let vertical = (self.zeta * w.z - self.a3_s23 * w.y) / self.in_plane;
        let radial = (self.rho * w.z - self.a3_c23 * w.y) / self.in_plane;
        Vector3::new(
            self.c1 * radial - self.s1 * tangential,
            self.s1 * radial + self.c1 * tangential,
            vertical,
        )
    }
}

impl<T: Real> Configuration<'_, T> {
    /// The joint torques `u = G(q) − Jᵀ(q) F_e` (N m, 3) that hold the leg still, hip held,
    /// under the foot force `foot_force` = `F_e` (N, 3, in H: the force the ground or a load
    /// applies to the foot; a supporting ground has `F_e,z < 0`), `docs/model.md` §5a. It is
    /// [`Configuration::inverse_dynamics`] at `q̇ = q̈ = 0` with `f_ext = F_e` (friction is
    /// zero at rest), from [`Configuration::gravity_torque`] and
    /// [`Configuration::foot_force_torque`].
    #[inline]
    pub fn static_torque(&self, foot_force: &Vector3<T>) -> Vector3<T> {
        self.gravity_torque() - self.foot_force_torque(foot_force)
    }

    /// `det J` (m³) of the foot Jacobian, in closed form: `−a2 a3 ρ s3` with
    /// `ρ = a2 c2 + a3 c23` the foot's distance from the yaw axis (`docs/model.md` §5a).
    /// NaN if any joint angle is not finite (`q1` included, though the value does not
    /// depend on it).
    #[inline]
    pub fn jacobian_determinant(&self) -> T {
        let (rho, _) = self.reach_and_depth();
        let p = &self.leg.params;
        let (s1, _) = self.trig.yaw();
        // `s1 · 0` is ±0 for a finite q1 (leaving the value as it is) and NaN for a NaN one.
        -(p.a2 * p.a3 * rho * self.trig.s3) + s1 * T::zero()
    }

    /// `(ρ, ζ) = (a2 c2 + a3 c23, a2 s2 + a3 s23)` (m): the foot's horizontal distance from
    /// the yaw axis and depth below joint 2.
    #[inline(always)]
    fn reach_and_depth(&self) -> (T, T) {
        let p = &self.leg.params;
        let t = &self.trig;
        (p.a2 * t.c2 + p.a3 * t.c23, p.a2 * t.s2 + p.a3 * t.s23)
    }

    /// The closed-form solver of `Jᵀ F = w`, or the error of a singular J: `|det J|` not
    /// above `√ε · a2 a3 (a2 + a3)` (ε = `T::EPSILON`; `a2 a3 (a2 + a3)` is the largest
    /// `|det J|` can be), which also catches a non-finite `q`.
    fn transpose_solver(&self) -> Result<TransposeSolver<T>, LegError> {
        let p = &self.leg.params;
        let t = &self.trig;
        let (rho, zeta) = self.reach_and_depth();
        let determinant = self.jacobian_determinant();
        let limit = T::default_epsilon().sqrt() * p.a2 * p.a3 * (p.a2 + p.a3);
        if !(determinant.abs() > limit) {
            return Err(LegError::SingularJacobian {
                determinant: determinant.as_f64(),
                limit: limit.as_f64(),
                reach: rho.as_f64(),
                knee_sine: t.s3.as_f64(),
            });
        }
        let (s1, c1) = t.yaw();
        Ok(TransposeSolver {
            s1,
            c1,
            rho,
            zeta,
            a3_s23: p.a3 * t.s23,
            a3_c23: p.a3 * t.c23,
            in_plane: -(p.a2 * p.a3 * t.s3),
        })
    }

    /// The foot force `F_e = J⁻ᵀ (G − u)` (N, 3, in H) that the joint torques `torque` = `u`
    /// (N m, 3) hold at rest, hip held: the inverse of [`Configuration::static_torque`]
    /// (`docs/model.md` §5a). Solved in closed form in the leg's plane (no matrix inverse):
    /// with `w = G − u`, `ρ = a2 c2 + a3 c23`, `ζ = a2 s2 + a3 s23`, the force's components
    /// across the leg's plane, along it and down are `F_t = w1/ρ`,
    /// `F_r = (ρ w3 − a3 c23 w2)/(−a2 a3 s3)`, `F_z = (ζ w3 − a3 s23 w2)/(−a2 a3 s3)`. A
    /// non-finite `u` gives a non-finite force.
    ///
    /// # Errors
    /// [`LegError::SingularJacobian`] where `|det J| ≤ √ε · a2 a3 (a2 + a3)` (the foot on or
    /// near the yaw axis, the knee stretched or folded, or `q` not finite).
    pub fn static_foot_force(&self, torque: &Vector3<T>) -> Result<Vector3<T>, LegError> {
        let solver = self.transpose_solver()?;
        Ok(solver.solve(&(self.gravity_torque() - torque)))
    }

    /// The force polytope `{F_e : −τ_max ≤ G(q) − Jᵀ(q) F_e ≤ τ_max}` (N, in H) of the torque
    /// box `torque_limit` = `τ_max` (N m, 3, each positive and finite): the foot forces the
    /// leg holds at rest, hip held, within its torque limits (`docs/model.md` §5a). See
    /// [`ForcePolytope`] for its vertices, half-spaces and margin.
    ///
    /// # Errors
    /// [`LegError::InvalidTorqueBox`] naming the first joint whose limit is not positive and
    /// at most [`MAX_TORQUE_BOX`](crate::bounds::MAX_TORQUE_BOX) (`+∞` included: an
    /// unbounded box has no parallelepiped);
    /// [`LegError::SingularJacobian`] as for [`Configuration::static_foot_force`].
    pub fn force_polytope(&self, torque_limit: &Vector3<T>) -> Result<ForcePolytope<T>, LegError> {
        for (joint, &value) in torque_limit.iter().enumerate() {
            if !(value > T::zero() && value.as_f64() <= crate::bounds::MAX_TORQUE_BOX) {
                return Err(LegError::InvalidTorqueBox {
                    joint,
                    value: value.as_f64(),
                });
            }
        }
        let solver = self.transpose_solver()?;
        let g = self.gravity_torque();
        // J⁻ᵀ (G − τ) is affine in τ: the centre J⁻ᵀ G and each joint's edge J⁻ᵀ τ_j e_j,
        // four solves, then the eight corners as signed sums.
        let centre = solver.solve(&g);
        let edges = [
            solver.solve(&Vector3::new(torque_limit.x, T::zero(), T::zero())),
            solver.solve(&Vector3::new(T::zero(), torque_limit.y, T::zero())),
            solver.solve(&Vector3::new(T::zero(), T::zero(), torque_limit.z)),
        ];
        let vertices = core::array::from_fn(|corner| {
            let mut vertex = centre;
            for (joint, edge) in edges.iter().enumerate() {
                if (corner >> joint) & 1 == 1 {
                    vertex -= edge;
                } else {
                    vertex += edge;
                }
            }
            vertex
        });
        let jt = self.jacobian().transpose();
        let a = SMatrix::<T, 6, 3>::from_rows(&[
            -jt.row(0),
            -jt.row(1),
            -jt.row(2),
            jt.row(0).into_owned(),
            jt.row(1).into_owned(),
            jt.row(2).into_owned(),
        ]);
        let upper = torque_limit - g;
        let lower = torque_limit + g;
        let b = SVector::<T, 6>::new(upper.x, upper.y, upper.z, lower.x, lower.y, lower.z);
        Ok(ForcePolytope {
            vertices,
            a,
            b,
            torque_limit: *torque_limit,
        })
    }
}

/// The force polytope of one leg at one configuration `q`: the foot forces `F_e` (N, in H)
/// that the leg holds at rest with its hip held and every joint torque within its limit,
/// `{F_e : −τ_max ≤ G(q) − Jᵀ(q) F_e ≤ τ_max}` (`docs/model.md` §5a). The image of the
/// torque box under the affine map `u ↦ J⁻ᵀ (G − u)`: a parallelepiped.
///
/// Made by [`Configuration::force_polytope`] or [`Leg::force_polytope`].
///
/// ```
/// use leg_dynamics::{FrictionCone, Leg};
/// use nalgebra::Vector3;
///
/// let leg = Leg::<f64>::paper_default();
/// let q = Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2); // foot below the knee
/// let poly = leg.force_polytope(&q, &Vector3::new(3.0, 9.0, 4.0))?; // τ_max, N m
/// let support = Vector3::new(0.0, 0.0, -4.5 * 9.81); // the ground carries 4.5 kg (N, in H)
/// assert!(poly.contains(&support));
/// let u = leg.static_torque(&q, &support); // N m: G − Jᵀ F_e
/// assert!((u.y - (leg.gravity_torque(&q).y + 0.12 * 4.5 * 9.81)).abs() < 1e-12);
/// assert!((leg.static_foot_force(&q, &u)? - support).norm() < 1e-9);
/// let cone = FrictionCone::new(0.5, 1.0, 100.0)?; // μ, f_min, f_max (N)
/// assert!(cone.contains(&support, &Vector3::z()) && cone.pyramid::<4>(&Vector3::z()).contains(&support));
/// # Ok::<(), leg_dynamics::LegError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcePolytope<T: Real> {
    vertices: [Vector3<T>; 8],
    a: SMatrix<T, 6, 3>,
    b: SVector<T, 6>,
    torque_limit: Vector3<T>,
}

impl<T: Real> ForcePolytope<T> {
    /// The 8 vertices (N, in H): vertex `k` is `J⁻ᵀ (G − τ_k)` at the corner `τ_k` of the
    /// torque box whose joint `j` (0 to 2) is at `+τ_max,j` if bit `j` of `k` is set and at
    /// `−τ_max,j` if not. Vertex 0 has every joint at `−τ_max`, vertex 7 at `+τ_max`,
    /// vertex 1 = `0b001` only joint 0 (hip yaw) at `+τ_max`.
    pub fn vertices(&self) -> &[Vector3<T>; 8] {
        &self.vertices
    }

    /// The half-spaces' normals `A` (6×3, m/rad = N m per N) of `A F ≤ b`: rows 0–2 are
    /// `−Jᵀ`, rows 3–5 `+Jᵀ`. Row `j` (0 to 2) is joint `j`'s upper limit,
    /// `uⱼ = Gⱼ − (Jᵀ F)ⱼ ≤ τ_max,j ⇔ −(Jᵀ F)ⱼ ≤ τ_max,j − Gⱼ`; row `3 + j` its lower limit,
    /// `uⱼ ≥ −τ_max,j ⇔ (Jᵀ F)ⱼ ≤ τ_max,j + Gⱼ`.
    pub fn a(&self) -> &SMatrix<T, 6, 3> {
        &self.a
    }

    /// The half-spaces' offsets `b` (N m, 6) of `A F ≤ b`: `τ_max − G` (rows 0–2) and
    /// `τ_max + G` (rows 3–5); see [`ForcePolytope::a`].
    pub fn b(&self) -> &SVector<T, 6> {
        &self.b
    }

    /// The torque box's half-widths `τ_max` (N m, 3) the polytope was made for.
    pub fn torque_limit(&self) -> &Vector3<T> {
        &self.torque_limit
    }

    /// The slacks `b − A F` (N m, 6) of the foot force `force` (N, in H): rows 0–2 are
    /// `τ_max − u`, rows 3–5 `τ_max + u`, with `u = G − Jᵀ F` the torque that holds it.
    pub fn slack(&self, force: &Vector3<T>) -> SVector<T, 6> {
        self.b - self.a * force
    }

    /// Whether the foot force `force` (N, in H) is in the polytope: `A F ≤ b` row by row
    /// (boundary included). False for a non-finite force.
    pub fn contains(&self, force: &Vector3<T>) -> bool {
        self.slack(force).iter().all(|s| *s >= T::zero())
    }

    /// The margin of the foot force `force` (N, in H), unitless: the least slack of
    /// `b − A F`, each row divided by its joint's `τ_max`, i.e. `min_j (1 − |uⱼ| / τ_max,j)`
    /// with `u = G − Jᵀ F`. It is 1 where the force needs no torque, 0 on the polytope's
    /// boundary (a joint at its limit), negative outside (`−0.5`: a joint needs 1.5 times
    /// its limit), and the polytope holds `F` exactly when it is `≥ 0`. NaN for a non-finite
    /// force.
    pub fn margin(&self, force: &Vector3<T>) -> T {
        let limits = self.torque_limit.iter().chain(self.torque_limit.iter());
        self.slack(force)
            .iter()
            .zip(limits)
            .map(|(s, l)| *s / *l)
            .fold(T::one(), least)
    }
}

/// The lesser of `m` and `s`, NaN if either is.
#[inline(always)]
pub(crate) fn least<T: Real>(m: T, s: T) -> T {
    if s < m {
        s
    } else if s >= m {
        m
    } else {
        s + m
    }
}

impl<T: Real> Leg<T> {
    /// The joint torques `u = G(q) − Jᵀ(q) F_e` (N m, 3) that hold the leg still at `q`
    /// (rad) under the foot force `foot_force` (N, in H): `self.at(q).static_torque(..)`;
    /// see [`Configuration::static_torque`].
    pub fn static_torque(&self, q: &Vector3<T>, foot_force: &Vector3<T>) -> Vector3<T> {
        self.at(q).static_torque(foot_force)
    }

    /// The foot force `F_e = J⁻ᵀ (G − u)` (N, 3, in H) that the torques `torque` (N m) hold
    /// at `q` (rad): `self.at(q).static_foot_force(..)`; see
    /// [`Configuration::static_foot_force`].
    ///
    /// # Errors
    /// [`LegError::SingularJacobian`] where J is singular.
    pub fn static_foot_force(
        &self,
        q: &Vector3<T>,
        torque: &Vector3<T>,
    ) -> Result<Vector3<T>, LegError> {
        self.at(q).static_foot_force(torque)
    }

    /// The force polytope at `q` (rad) of the torque box `torque_limit` (N m, 3):
    /// `self.at(q).force_polytope(..)`; see [`Configuration::force_polytope`].
    ///
    /// # Errors
    /// [`LegError::InvalidTorqueBox`] or [`LegError::SingularJacobian`].
    pub fn force_polytope(
        &self,
        q: &Vector3<T>,
        torque_limit: &Vector3<T>,
    ) -> Result<ForcePolytope<T>, LegError> {
        self.at(q).force_polytope(torque_limit)
    }
}
