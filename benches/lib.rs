//! Inputs shared by the benchmarks: a representative state of the paper's leg.

use leg_dynamics::Real;
use leg_dynamics::nalgebra::Vector3;

/// A state away from every special pose: `(q, q̇, τ, q̈)` in rad, rad/s, N m, rad/s².
pub fn sample_state<T: Real>() -> [Vector3<T>; 4] {
    let v = |x: f64, y: f64, z: f64| Vector3::new(T::cast_f64(x), T::cast_f64(y), T::cast_f64(z));
    [
        v(0.4, 0.3, 1.2),
        v(0.8, -1.1, 2.0),
        v(0.5, -1.2, 0.3),
        v(3.0, -4.0, 7.0),
    ]
}

/// The baseline the leg-dynamics issue's targets are set against: a naive closed form of the
/// forward dynamics (`docs/model.md` §11), as one would first write it from the paper. Two
/// calls of the platform's `sin_cos`, D and C formed as full 3 × 3 matrices in the terms of
/// `docs/model.md` §6–§7 (ρ3, ζ3), level gravity, viscous friction, and nalgebra's general
/// 3 × 3 inverse. f64 only; `q̈` in rad/s².
pub mod naive {
    use leg_dynamics::nalgebra::{Matrix3, Vector3};
    use leg_dynamics::{LegParams, Model};

    /// `q̈ = D⁻¹ (τ − b q̇ − C q̇ − G)` (full) or `D⁻¹ (τ − b q̇)` (simplified), for gravity
    /// along z_H.
    pub fn forward_dynamics(
        p: &LegParams<f64>,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        tau: &Vector3<f64>,
        model: Model,
    ) -> Vector3<f64> {
        let (s2, c2) = q.y.sin_cos();
        let (s3, c3) = q.z.sin_cos();
        let (s23, c23) = (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3);
        let (i1, i2, i3) = (p.inertia1, p.inertia2, p.inertia3);
        let rho3 = p.a2 * c2 + p.r3 * c23;
        let zeta3 = p.a2 * s2 + p.r3 * s23;
        let d11 = i1.z
            + i2.x * s2 * s2
            + i2.z * c2 * c2
            + i3.x * s23 * s23
            + i3.z * c23 * c23
            + p.m2 * p.r2 * p.r2 * c2 * c2
            + p.m3 * rho3 * rho3
            + p.armature.x;
        let d22 = i2.y
            + i3.y
            + p.m2 * p.r2 * p.r2
            + p.m3 * (p.a2 * p.a2 + p.r3 * p.r3 + 2.0 * p.a2 * p.r3 * c3)
            + p.armature.y;
        let d23 = i3.y + p.m3 * (p.r3 * p.r3 + p.a2 * p.r3 * c3);
        let d33 = i3.y + p.m3 * p.r3 * p.r3 + p.armature.z;
        #[rustfmt::skip]
        let d = Matrix3::new(
            d11, 0.0, 0.0,
            0.0, d22, d23,
            0.0, d23, d33,
        );
        let mut rhs = tau - p.viscous.component_mul(qd);
        if model == Model::Full {
            // Christoffel symbols of D (`docs/model.md` §7).
            let alpha2 = i2.z + p.m2 * p.r2 * p.r2 - i2.x;
            let alpha3 = i3.z - i3.x;
            let e2 = alpha2 * s2 * c2 + alpha3 * s23 * c23 + p.m3 * rho3 * zeta3;
            let e3 = alpha3 * s23 * c23 + p.m3 * p.r3 * rho3 * s23;
            let h = p.m3 * p.a2 * p.r3 * s3;
            #[rustfmt::skip]
            let c = Matrix3::new(
                -(e2 * qd.y + e3 * qd.z), -e2 * qd.x, -e3 * qd.x,
                e2 * qd.x,                -h * qd.z,  -h * (qd.y + qd.z),
                e3 * qd.x,                h * qd.y,   0.0,
            );
            let gz = p.gravity.z;
            let g = Vector3::new(
                0.0,
                -gz * (p.m2 * p.r2 * c2 + p.m3 * rho3),
                -gz * p.m3 * p.r3 * c23,
            );
            rhs -= c * qd + g;
        }
        d.try_inverse().unwrap_or_else(Matrix3::zeros) * rhs
    }

    #[cfg(test)]
    mod tests {
        use leg_dynamics::nalgebra::Vector3;
        use leg_dynamics::{Leg, Model};

        /// The baseline computes what leg-dynamics computes, so that timing one against the
        /// other compares equal work.
        #[test]
        fn naive_baseline_agrees_with_leg_dynamics() {
            let leg = Leg::<f64>::paper_default();
            for i in 0..200 {
                let t = f64::from(i);
                let q = Vector3::new(
                    (0.7 * t).sin(),
                    2.0 * (0.3 * t).cos(),
                    2.5 * (1.1 * t).sin(),
                );
                let qd = Vector3::new((0.5 * t).cos(), -(0.9 * t).sin(), 3.0 * (0.2 * t).cos());
                let tau = Vector3::new(0.3 * (1.3 * t).sin(), (0.4 * t).cos(), -0.5);
                for model in [Model::Full, Model::Simplified] {
                    let ours = leg.forward_dynamics(&q, &qd, &tau, None, model);
                    let naive = super::forward_dynamics(leg.params(), &q, &qd, &tau, model);
                    let error = (ours - naive).norm() / ours.norm();
                    assert!(error <= 1e-12, "{model:?} at {q}: relative error {error}");
                }
            }
        }
    }
}
