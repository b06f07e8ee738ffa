//! The joint-space mass matrix D(q) (`docs/model.md` §6, Eq. 23 corrected) and its
//! structured solve.

use nalgebra::{Matrix3, Vector3};

use crate::configuration::{Configuration, Kernel};
use crate::leg::Leg;
use crate::scalar::{Arithmetic, Real};

/// The mass matrix D(q) in its block structure (kg m², joint order 1–3): yaw decouples from
/// the pitch joints (`D12 = D13 = 0`), leaving a scalar and a symmetric 2×2 block. D is
/// symmetric positive definite for every valid leg and configuration.
///
/// ```text
///     [ d11   0    0  ]
/// D = [  0   d22  d23 ]
///     [  0   d23  d33 ]
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassMatrix<T> {
    /// `D11`, the inertia about the yaw axis z_H (kg m²).
    pub d11: T,
    /// `D22`, the inertia of links 2 and 3 about the hip pitch axis (kg m²).
    pub d22: T,
    /// `D23 = D32`, the coupling of hip and knee pitch (kg m²).
    pub d23: T,
    /// `D33`, the inertia of link 3 about the knee axis (kg m²).
    pub d33: T,
}

impl<T: Real> MassMatrix<T> {
    /// The full 3×3 matrix D (kg m²).
    #[inline]
    pub fn matrix(&self) -> Matrix3<T> {
        let z = T::zero();
        #[rustfmt::skip]
        let d = Matrix3::new(
            self.d11, z,        z,
            z,        self.d22, self.d23,
            z,        self.d23, self.d33,
        );
        d
    }

    /// `D v`: for joint accelerations `v` (rad/s², 3) the inertial torques (N m, 3).
    #[inline]
    pub fn mul(&self, v: &Vector3<T>) -> Vector3<T> {
        self.times(v)
    }

    /// The solution `x` of `D x = b` (for torques `b` in N m, accelerations `x` in rad/s²),
    /// by D's structure, without forming any inverse: the yaw row is decoupled,
    /// `x1 = b1 / d11`, and the pitch block's solution is `x2 = (d33 b2 − d23 b3)/Δ`,
    /// `x3 = (d22 b3 − d23 b2)/Δ` with `Δ = d22 d33 − d23²`. A D that is not positive
    /// definite gives non-finite components.
    #[inline]
    pub fn solve(&self, b: &Vector3<T>) -> Vector3<T> {
        self.solved(b)
    }
}

impl<S: Arithmetic> MassMatrix<S> {
    /// [`MassMatrix::mul`], in scalars or lanes.
    #[inline(always)]
    pub(crate) fn times(&self, v: &Vector3<S>) -> Vector3<S> {
        Vector3::new(
            self.d11 * v.x,
            self.d22 * v.y + self.d23 * v.z,
            self.d23 * v.y + self.d33 * v.z,
        )
    }

    /// [`MassMatrix::solve`], in scalars or lanes. `Δ` is the product of the pitch block's
    /// LDLᵀ pivots `d22` and `d33 − d23²/d22`; the two divisions are independent (Δ depends
    /// on q3 alone, so its division overlaps the computation of d11), where a textbook
    /// LDLᵀ chains two dependent divisions.
    #[inline(always)]
    pub(crate) fn solved(&self, b: &Vector3<S>) -> Vector3<S> {
        let inv_det = S::constant(1.0) / (self.d22 * self.d33 - self.d23 * self.d23);
        Vector3::new(
            b.x / self.d11,
            (self.d33 * b.y - self.d23 * b.z) * inv_det,
            (self.d22 * b.z - self.d23 * b.y) * inv_det,
        )
    }
}

impl<S: Arithmetic> Kernel<'_, S> {
    /// D's entries; see [`Configuration::mass_matrix_structured`].
    #[inline(always)]
    pub(crate) fn mass_matrix(&self) -> MassMatrix<S> {
        let k = self.k;
        let t = self.trig;
        let rho3 = self.rho3();
        let h = k.h0 * t.c3;
        MassMatrix {
            // Summed as a tree: two levels of additions instead of a chain of three.
            d11: (k.d11_0 + k.alpha2 * t.c2 * t.c2)
                + (k.alpha3 * t.c23 * t.c23 + k.m3 * rho3 * rho3),
            d22: k.d22_0 + h + h,
            d23: k.d23_0 + h,
            d33: k.d33,
        }
    }
}

impl<T: Real> Configuration<'_, T> {
    /// The mass matrix D(q) in block form (kg m²; `docs/model.md` §6), with the link-frame
    /// inertias `(Ixx, Iyy, Izz)` of the parameters, `ρ3 = a2 c2 + r3 c23` and the
    /// armature `arm`:
    /// `D11 = I1zz + I2xx s2² + I2zz c2² + I3xx s23² + I3zz c23² + m2 r2² c2² + m3 ρ3² + arm1`,
    /// `D22 = I2yy + I3yy + m2 r2² + m3 (a2² + r3² + 2 a2 r3 c3) + arm2`,
    /// `D23 = I3yy + m3 (r3² + a2 r3 c3)`, `D33 = I3yy + m3 r3² + arm3`.
    /// Depends on q2 and q3 only.
    #[inline]
    pub fn mass_matrix_structured(&self) -> MassMatrix<T> {
        self.kernel().mass_matrix()
    }

    /// The mass matrix D(q) (kg m², 3×3, symmetric positive definite), so that the kinetic
    /// energy is `½ q̇ᵀ D q̇`; see [`Configuration::mass_matrix_structured`] for its entries.
    #[inline]
    pub fn mass_matrix(&self) -> Matrix3<T> {
        self.mass_matrix_structured().matrix()
    }
}

impl<T: Real> Leg<T> {
    /// The mass matrix D(q) (kg m², 3×3) at `q` (rad): `self.at(q).mass_matrix()`; see
    /// [`Configuration::mass_matrix`].
    pub fn mass_matrix(&self, q: &Vector3<T>) -> Matrix3<T> {
        self.at(q).mass_matrix()
    }
}
