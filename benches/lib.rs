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
