//! A foot's contact with the ground: the Coulomb friction cone with bounds on the normal
//! force, exact and as an inscribed pyramid (`docs/model.md` §5a).
//!
//! With `n` the contact's unit normal pointing **into** the ground (`+z_H` on level ground
//! under a level body) and `F` the force the ground applies to the foot (N, in H), the normal
//! force is `f_n = −n·F` (positive when the ground pushes the foot away) and the tangential
//! force `f_t = F + f_n n` (F less its component along `n`). The contact holds `F` when
//! `‖f_t‖ ≤ μ f_n` and `f_min ≤ f_n ≤ f_max`.

use nalgebra::Vector3;

use crate::error::LegError;
use crate::scalar::{Real, lit};
use crate::statics::least;

/// A foot contact: the friction coefficient `μ` and the bounds of the normal force
/// `f_min ≤ f_n ≤ f_max` (N), validated by [`FrictionCone::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCone<T: Real> {
    mu: T,
    normal_min: T,
    normal_max: T,
}

/// How far a foot force is inside each constraint of a [`FrictionCone`] (N each): positive
/// inside, zero on the constraint, negative beyond it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMargin<T: Real> {
    /// `μ f_n − ‖f_t‖`: the tangential force that could still be added before slipping (a
    /// slack in force, not the Euclidean distance to the cone's surface).
    pub friction: T,
    /// `f_n − f_min`: how far the normal force is above its lower bound.
    pub normal_min: T,
    /// `f_max − f_n`: how far the normal force is below its upper bound.
    pub normal_max: T,
}

impl<T: Real> ContactMargin<T> {
    /// The least of the three margins (N): `≥ 0` exactly when the contact holds the force,
    /// NaN if any is NaN.
    pub fn least(&self) -> T {
        least(least(self.friction, self.normal_min), self.normal_max)
    }
}

impl<T: Real> FrictionCone<T> {
    /// A contact with friction coefficient `mu` (unitless) and normal-force bounds
    /// `normal_min ≤ f_n ≤ normal_max` (N).
    ///
    /// # Errors
    /// [`LegError::InvalidFrictionCoefficient`] unless `mu` is finite and `≥ 0`;
    /// [`LegError::InvalidNormalForceBounds`] unless `0 ≤ normal_min < normal_max < ∞`,
    /// naming `"normal_min"` if it is negative or not finite, else `"normal_max"`.
    pub fn new(mu: T, normal_min: T, normal_max: T) -> Result<Self, LegError> {
        if !(mu >= T::zero() && mu.is_finite()) {
            return Err(LegError::InvalidFrictionCoefficient { value: mu.as_f64() });
        }
        let bounds = |name| LegError::InvalidNormalForceBounds {
            name,
            normal_min: normal_min.as_f64(),
            normal_max: normal_max.as_f64(),
        };
        if !(normal_min >= T::zero() && normal_min.is_finite()) {
            return Err(bounds("normal_min"));
        }
        if !(normal_max > normal_min && normal_max.is_finite()) {
            return Err(bounds("normal_max"));
        }
        Ok(Self {
            mu,
            normal_min,
            normal_max,
        })
    }

    /// The friction coefficient `μ`.
    pub fn mu(&self) -> T {
        self.mu
    }

    /// The least normal force `f_min` (N).
    pub fn normal_min(&self) -> T {
        self.normal_min
    }

    /// The largest normal force `f_max` (N).
    pub fn normal_max(&self) -> T {
        self.normal_max
    }

    /// The normal force `f_n = −n·F` (N) of the foot force `force` = `F` (N, 3, in H, the
    /// ground's force on the foot) at a contact of unit normal `normal` = `n` (in H, into
    /// the ground; not normalised here): positive when the ground pushes the foot away.
    pub fn normal_force(&self, force: &Vector3<T>, normal: &Vector3<T>) -> T {
        -normal.dot(force)
    }

    /// The tangential force `f_t = F + f_n n = F − (n·F) n` (N, 3, in H) of the foot force
    /// `force` at a contact of unit normal `normal` (into the ground): `F` less its
    /// component along `n`, perpendicular to `n`.
    pub fn tangential_force(&self, force: &Vector3<T>, normal: &Vector3<T>) -> Vector3<T> {
        force + normal * self.normal_force(force, normal)
    }

    /// The margins of the foot force `force` (N, in H) at a contact of unit normal `normal`
    /// (into the ground): `μ f_n − ‖f_t‖`, `f_n − f_min` and `f_max − f_n` (N); see
    /// [`ContactMargin`].
    pub fn margin(&self, force: &Vector3<T>, normal: &Vector3<T>) -> ContactMargin<T> {
        let f_n = self.normal_force(force, normal);
        let f_t = self.tangential_force(force, normal);
        ContactMargin {
            friction: self.mu * f_n - f_t.norm(),
            normal_min: f_n - self.normal_min,
            normal_max: self.normal_max - f_n,
        }
    }

    /// Whether the contact of unit normal `normal` (into the ground) holds the foot force
    /// `force` (N, in H): the exact cone `‖f_t‖ ≤ μ f_n` and `f_min ≤ f_n ≤ f_max`
    /// (boundaries included). False for a non-finite force.
    pub fn contains(&self, force: &Vector3<T>, normal: &Vector3<T>) -> bool {
        self.margin(force, normal).least() >= T::zero()
    }

    /// The friction pyramid with `N ≥ 3` faces (checked at compile time) **inscribed** in
    /// this cone at the contact of unit normal `normal` (into the ground), the cone's
    /// linearised variant: every force it holds the cone holds too. See [`FrictionPyramid`]
    /// for its faces.
    pub fn pyramid<const N: usize>(&self, normal: &Vector3<T>) -> FrictionPyramid<T, N> {
        const { assert!(N >= 3, "a friction pyramid needs at least three faces") };
        FrictionPyramid {
            faces: core::array::from_fn(|k| self.pyramid_face(normal, k, N)),
            normal: *normal,
            normal_min: self.normal_min,
            normal_max: self.normal_max,
        }
    }

    /// Face `k` of the pyramid with `faces` faces inscribed in this cone at the contact of
    /// unit normal `normal` (into the ground): `a_k = t_k + μ cos(π/faces) n` of the
    /// half-space `a_k · F ≤ 0`, with `t_k` at `θ_k = 2π k / faces` in the tangent basis of
    /// [`FrictionPyramid`]. For a number of faces known only at run time (a solver's rows);
    /// [`FrictionCone::pyramid`] gives them all. Meaningful for `faces ≥ 3`.
    pub fn pyramid_face(&self, normal: &Vector3<T>, k: usize, faces: usize) -> Vector3<T> {
        let n = *normal;
        let (e1, e2) = tangent_basis(&n);
        let faces = faces as f64;
        let (_, cos_half) = lit::<T>(core::f64::consts::PI / faces).sin_cos_of();
        let theta = lit::<T>(2.0 * core::f64::consts::PI * k as f64 / faces);
        let (s, c) = theta.sin_cos_of();
        e1 * c + e2 * s + n * (self.mu * cos_half)
    }
}

/// An orthonormal basis `(e1, e2)` of the plane perpendicular to the unit vector `n`, with
/// `(e1, e2, n)` right-handed: `e1` is the coordinate axis along which `n` has its least
/// magnitude (the first of equals), made perpendicular to `n`; `e2 = n × e1`. For
/// `n = +z_H`: `e1 = x_H`, `e2 = y_H`.
fn tangent_basis<T: Real>(n: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
    let (x, y, z) = (n.x.abs(), n.y.abs(), n.z.abs());
    let axis = if x <= y && x <= z {
        Vector3::x()
    } else if y <= z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = (axis - n * n.dot(&axis)).normalize();
    let e2 = n.cross(&e1);
    (e1, e2)
}

/// The friction pyramid with `N` faces inscribed in a [`FrictionCone`] at a contact of unit
/// normal `n` (into the ground), with the cone's normal-force bounds: the half-spaces
/// `a_k · F ≤ 0` (k = 0 … N − 1) and `f_min ≤ −n·F ≤ f_max` (`docs/model.md` §5a).
///
/// With `(e1, e2)` the tangent basis of [`FrictionCone::pyramid`] (`x_H`, `y_H` for
/// `n = +z_H`), face `k` faces the tangent direction `t_k = cos θ_k e1 + sin θ_k e2`,
/// `θ_k = 2π k / N`, and reads `t_k · f_t ≤ μ cos(π/N) f_n`, i.e.
/// `a_k = t_k + μ cos(π/N) n`. Inscribed: its `N` edges, at `θ = 2π (k + ½)/N`, lie on the
/// cone, and between them it is inside (the circle of radius `μ f_n` circumscribes its
/// section). For `N = 4`: `|f_t · e1|, |f_t · e2| ≤ μ f_n / √2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionPyramid<T: Real, const N: usize> {
    faces: [Vector3<T>; N],
    normal: Vector3<T>,
    normal_min: T,
    normal_max: T,
}

impl<T: Real, const N: usize> FrictionPyramid<T, N> {
    /// The friction faces' rows `(a_k, b_k)` of `a_k · F ≤ b_k` (`a_k` unitless, `b_k = 0`
    /// N), face `k` toward the tangent direction at `θ_k = 2π k / N`.
    pub fn face_rows(&self) -> [(Vector3<T>, T); N] {
        self.faces.map(|a| (a, T::zero()))
    }

    /// The normal-force bounds as rows `(a, b)` of `a · F ≤ b` (N): `(n, −f_min)` for
    /// `f_n ≥ f_min` and `(−n, f_max)` for `f_n ≤ f_max`.
    pub fn bound_rows(&self) -> [(Vector3<T>, T); 2] {
        [
            (self.normal, -self.normal_min),
            (-self.normal, self.normal_max),
        ]
    }

    /// Whether the pyramid holds the foot force `force` (N, in H): every face row and both
    /// bound rows (boundaries included). False for a non-finite force.
    pub fn contains(&self, force: &Vector3<T>) -> bool {
        self.face_rows()
            .iter()
            .chain(self.bound_rows().iter())
            .all(|(a, b)| a.dot(force) <= *b)
    }
}
