//! Coriolis and centrifugal terms: the Christoffel-form matrix C(q, q̇) (`docs/model.md`
//! §7, Eq. 24 corrected) and the vector C(q, q̇) q̇ computed without forming C.
//!
//! D depends on q2 and q3 only. With `e2 = −½ ∂D11/∂q2`, `e3 = −½ ∂D11/∂q3` and
//! `h = m3 a2 r3 s3` (so `∂D22/∂q3 = −2h`, `∂D23/∂q3 = −h`), the Christoffel symbols give
//!
//! ```text
//!     [ −(e2 q̇2 + e3 q̇3)  −e2 q̇1   −e3 q̇1        ]
//! C = [   e2 q̇1           −h q̇3    −h (q̇2 + q̇3) ]
//!     [   e3 q̇1            h q̇2     0            ]
//! ```
//!
//! where `e2 = α2 s2 c2 + α3 s23 c23 + m3 ρ3 ζ3` and `e3 = α3 s23 c23 + m3 r3 ρ3 s23`.

use nalgebra::{Matrix3, Vector3};

use crate::configuration::{Configuration, Kernel};
use crate::leg::Leg;
use crate::scalar::{Arithmetic, Real};

impl<S: Arithmetic> Kernel<'_, S> {
    /// `(e2, e3, h)` of the module documentation (kg m²).
    #[inline(always)]
    fn coriolis_coefficients(&self) -> (S, S, S) {
        let k = self.k;
        let t = self.trig;
        let m3 = k.m3;
        let rho3 = self.rho3();
        let shank = k.alpha3 * t.s23 * t.c23;
        let e2 = k.alpha2 * t.s2 * t.c2 + shank + m3 * rho3 * self.zeta3();
        let e3 = shank + k.moment_shank * rho3 * t.s23;
        (e2, e3, k.h0 * t.s3)
    }

    /// `C(q, q̇) q̇`; see [`Configuration::coriolis_torque`].
    #[inline(always)]
    pub(crate) fn coriolis_torque(&self, qd: &Vector3<S>) -> Vector3<S> {
        let (e2, e3, h) = self.coriolis_coefficients();
        let yaw_rate_sq = qd.x * qd.x;
        Vector3::new(
            -(qd.x + qd.x) * (e2 * qd.y + e3 * qd.z),
            e2 * yaw_rate_sq - h * (qd.y + qd.y + qd.z) * qd.z,
            e3 * yaw_rate_sq + h * qd.y * qd.y,
        )
    }
}

impl<T: Real> Configuration<'_, T> {
    /// The Coriolis matrix C(q, q̇) in Christoffel form (N m s/rad, 3×3), for the joint
    /// velocities `qd` (rad/s): `C_ij = Σ_k ½(∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i) q̇_k`,
    /// so that `Ḋ − 2C` is skew-symmetric (`docs/model.md` §7). With q̇ it is linear in q̇,
    /// and otherwise depends on q2 and q3 only:
    ///
    /// ```text
    ///     [ −(e2 q̇2 + e3 q̇3)  −e2 q̇1   −e3 q̇1        ]
    /// C = [   e2 q̇1           −h q̇3    −h (q̇2 + q̇3) ]
    ///     [   e3 q̇1            h q̇2     0            ]
    /// ```
    ///
    /// with `e2 = α2 s2 c2 + α3 s23 c23 + m3 ρ3 ζ3`, `e3 = α3 s23 c23 + m3 r3 ρ3 s23`,
    /// `h = m3 a2 r3 s3`, `α2 = I2zz + m2 r2² − I2xx`, `α3 = I3zz − I3xx`,
    /// `ρ3 = a2 c2 + r3 c23`, `ζ3 = a2 s2 + r3 s23`.
    #[inline]
    pub fn coriolis_matrix(&self, qd: &Vector3<T>) -> Matrix3<T> {
        let (e2, e3, h) = self.kernel().coriolis_coefficients();
        #[rustfmt::skip]
        let c = Matrix3::new(
            -(e2 * qd.y + e3 * qd.z), -e2 * qd.x, -e3 * qd.x,
              e2 * qd.x,              -h * qd.z,  -h * (qd.y + qd.z),
              e3 * qd.x,               h * qd.y,   T::zero(),
        );
        c
    }

    /// The Coriolis and centrifugal torque C(q, q̇) q̇ (N m, 3) for the joint velocities
    /// `qd` (rad/s), without forming C:
    /// `(−2 q̇1 (e2 q̇2 + e3 q̇3), e2 q̇1² − h (2 q̇2 + q̇3) q̇3, e3 q̇1² + h q̇2²)`, with `e2`,
    /// `e3`, `h` of [`Configuration::coriolis_matrix`] (`docs/model.md` §7).
    #[inline]
    pub fn coriolis_torque(&self, qd: &Vector3<T>) -> Vector3<T> {
        self.kernel().coriolis_torque(qd)
    }
}

impl<T: Real> Leg<T> {
    /// The Coriolis matrix C(q, q̇) (N m s/rad, 3×3) at `(q, q̇)` (rad, rad/s):
    /// `self.at(q).coriolis_matrix(qd)`; see [`Configuration::coriolis_matrix`].
    pub fn coriolis_matrix(&self, q: &Vector3<T>, qd: &Vector3<T>) -> Matrix3<T> {
        self.at(q).coriolis_matrix(qd)
    }

    /// The Coriolis torque C(q, q̇) q̇ (N m, 3) at `(q, q̇)` (rad, rad/s):
    /// `self.at(q).coriolis_torque(qd)`; see [`Configuration::coriolis_torque`].
    pub fn coriolis_torque(&self, q: &Vector3<T>, qd: &Vector3<T>) -> Vector3<T> {
        self.at(q).coriolis_torque(qd)
    }
}
