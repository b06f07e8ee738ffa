//! Velocity and acceleration capability of the foot (`docs/model.md` §17): the largest foot
//! speed, and acceleration from rest, that the leg can reach in *every* direction within its
//! joint speed and torque limits.
//!
//! With `J⁻¹ = adj(J)/det J` and `adj(J)`'s rows `aⱼ = c_{j+1} × c_{j+2}` (the cross
//! products of J's columns), a foot velocity `v = s u` (`|u| = 1`) needs `q̇ⱼ = s aⱼ·u / det J`,
//! whose largest magnitude over the directions `u` is `s |aⱼ| / |det J|`. So
//!
//! - speed: `s_v = minⱼ ωⱼ |det J| / |aⱼ|`, for joint speed limits `ωⱼ`;
//! - acceleration from rest (`q̇ = 0`, so `ẍ = J q̈`): the joints must produce
//!   `u = G + D J⁻¹ a`, so `s_a = minⱼ (τⱼ − |Gⱼ|) |det J| / |Σ_k D_jk a_k|`: the torque left
//!   after holding gravity, through `D J⁻¹`.
//!
//! Both are zero at a singular configuration (`det J = 0`: some direction cannot be reached),
//! computed without a division by `det J`. The acceleration capability is negative when a
//! joint's gravity torque alone exceeds its limit.

use nalgebra::{Matrix3, Vector3};

use crate::configuration::Configuration;
use crate::scalar::Real;

/// `adj(J)`'s rows (the cross products of J's columns) and `det J`.
fn adjugate_rows<T: Real>(j: &Matrix3<T>) -> ([Vector3<T>; 3], T) {
    let (c0, c1, c2) = (
        j.column(0).into_owned(),
        j.column(1).into_owned(),
        j.column(2).into_owned(),
    );
    let first = c1.cross(&c2);
    ([first, c2.cross(&c0), c0.cross(&c1)], c0.dot(&first))
}

/// `minⱼ limitⱼ |det| / |rowⱼ|`, with `0` for a zero row (only at `det = 0`).
fn least_ratio<T: Real>(limits: [T; 3], rows: [Vector3<T>; 3], det: T) -> T {
    let ratio = |limit: T, row: Vector3<T>| {
        let norm = row.norm();
        if norm > T::zero() {
            limit * det.abs() / norm
        } else {
            T::zero()
        }
    };
    let [l0, l1, l2] = limits;
    let [r0, r1, r2] = rows;
    ratio(l0, r0).min(ratio(l1, r1)).min(ratio(l2, r2))
}

impl<T: Real> Configuration<'_, T> {
    /// The largest foot speed `s_v` (m/s) reachable in every direction at this
    /// configuration within the joint speed limits `speed_limit` (rad/s, 3, positive):
    /// `minⱼ ωⱼ |det J| / |aⱼ|` with `aⱼ` the rows of `adj(J)` (module docs). Zero at a
    /// singular configuration.
    pub fn velocity_capability(&self, speed_limit: &Vector3<T>) -> T {
        let (rows, det) = adjugate_rows(&self.jacobian());
        least_ratio([speed_limit.x, speed_limit.y, speed_limit.z], rows, det)
    }

    /// The largest foot acceleration `s_a` (m/s²) reachable from rest in every direction at
    /// this configuration within the torque limits `torque_limit` (N m, 3, positive), with
    /// gravity held: `minⱼ (τⱼ − |Gⱼ|) |det J| / |(D adj J)ⱼ|` (module docs). Zero at a
    /// singular configuration, negative if gravity alone exceeds a joint's limit.
    pub fn acceleration_capability(&self, torque_limit: &Vector3<T>) -> T {
        let (rows, det) = adjugate_rows(&self.jacobian());
        let d = self.mass_matrix();
        let g = self.gravity_torque();
        let [a0, a1, a2] = rows;
        // D's yaw row and column are zero off the diagonal (D12 = D13 = 0).
        let through_d = [a0 * d.m11, a1 * d.m22 + a2 * d.m23, a1 * d.m32 + a2 * d.m33];
        let left = [
            torque_limit.x - g.x.abs(),
            torque_limit.y - g.y.abs(),
            torque_limit.z - g.z.abs(),
        ];
        least_ratio(left, through_d, det)
    }
}

impl<T: Real> crate::Leg<T> {
    /// [`Configuration::velocity_capability`] at `q` (rad): `self.at(q).velocity_capability(…)`.
    pub fn velocity_capability(&self, q: &Vector3<T>, speed_limit: &Vector3<T>) -> T {
        self.at(q).velocity_capability(speed_limit)
    }

    /// [`Configuration::acceleration_capability`] at `q` (rad):
    /// `self.at(q).acceleration_capability(…)`.
    pub fn acceleration_capability(&self, q: &Vector3<T>, torque_limit: &Vector3<T>) -> T {
        self.at(q).acceleration_capability(torque_limit)
    }
}
