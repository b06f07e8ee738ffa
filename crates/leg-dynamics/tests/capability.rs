//! Velocity and acceleration capability against their definition, solved with nalgebra's
//! general inverse rather than the adjugate: at the capability, no direction needs more than
//! a joint's limit, and the worst direction needs exactly its limit.

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{Leg, LegParams};
use proptest::prelude::*;

/// Unit directions spread over the sphere (a Fibonacci lattice).
fn directions(n: usize) -> impl Iterator<Item = Vector3<f64>> {
    let golden = core::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n).map(move |i| {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = golden * i as f64;
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// The largest `max_j |need_j(u)| / limit_j` over unit `u`, with `need(u)` linear in `u`:
/// `max_j |row_j(N)| / limit_j` for `need = N u`, found by trying the rows' own directions
/// (the maximisers) and a lattice of others.
fn worst_load(n: &Matrix3<f64>, offset: &Vector3<f64>, limit: &Vector3<f64>, s: f64) -> f64 {
    let rows = (0..3).map(|j| n.row(j).transpose().normalize());
    rows.chain(directions(2000))
        .flat_map(|u| [u, -u])
        .map(|u| {
            let need = offset + n * u * s;
            (0..3).map(|j| need[j].abs() / limit[j]).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn in_limits() -> impl Strategy<Value = Vector3<f64>> {
    // Away from the singular set (sin q3 = 0, the foot on the yaw axis).
    (-1.0..1.0f64, -1.4..1.4f64, 0.3..2.6f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn at_the_speed_capability_the_worst_direction_needs_exactly_a_joint_limit(q in in_limits()) {
        let leg = Leg::<f64>::paper_default();
        let omega = Vector3::new(6.0, 2.0 * core::f64::consts::PI, 9.0);
        let s = leg.velocity_capability(&q, &omega);
        let j_inv = leg.jacobian(&q).try_inverse().unwrap();
        let worst = worst_load(&j_inv, &Vector3::zeros(), &omega, s);
        prop_assert!((worst - 1.0).abs() < 1e-9, "worst {worst} at s = {s}");
    }

    #[test]
    fn at_the_acceleration_capability_gravity_and_the_worst_direction_use_a_joint_limit(
        q in in_limits(),
        tilt in -0.5..0.5f64,
    ) {
        let mut p = LegParams::paper_default();
        p.gravity = Vector3::new(9.81 * tilt.sin(), 0.0, 9.81 * tilt.cos());
        let leg = Leg::new(p).unwrap();
        let tau = Vector3::new(3.0, 9.0, 4.0);
        let s = leg.acceleration_capability(&q, &tau);
        // u = G + D J⁻¹ a from rest.
        let n = leg.mass_matrix(&q) * leg.jacobian(&q).try_inverse().unwrap();
        let g = leg.gravity_torque(&q);
        prop_assert!(s > 0.0);
        // Within s, every direction is held; a hair beyond, one is not.
        prop_assert!(worst_load(&n, &g, &tau, s) <= 1.0 + 1e-9);
        prop_assert!(worst_load(&n, &g, &tau, s * 1.001) > 1.0);
    }

    #[test]
    fn an_actuator_barely_holding_gravity_bounds_the_acceleration(
        q in in_limits(),
        tilt in 0.2..0.5f64,
        joint in 0..3usize,
    ) {
        // Gravity with a sideways part puts a torque on every joint, the yaw joint included;
        // a limit just above it on one joint makes that joint the one that bounds.
        let mut p = LegParams::paper_default();
        p.gravity = Vector3::new(0.0, 9.81 * tilt.sin(), 9.81 * tilt.cos());
        let leg = Leg::new(p).unwrap();
        let g = leg.gravity_torque(&q);
        prop_assume!(g[joint].abs() > 1e-3);
        let mut tau = Vector3::repeat(50.0);
        tau[joint] = g[joint].abs() * 1.05;
        let s = leg.acceleration_capability(&q, &tau);
        let n = leg.mass_matrix(&q) * leg.jacobian(&q).try_inverse().unwrap();
        prop_assert!(s > 0.0);
        prop_assert!(worst_load(&n, &g, &tau, s) <= 1.0 + 1e-9);
        prop_assert!(worst_load(&n, &g, &tau, s * 1.001) > 1.0);
    }
}

#[test]
fn a_singular_leg_has_no_capability_and_an_overloaded_one_a_negative_one() {
    let leg = Leg::<f64>::paper_default();
    let stretched = Vector3::new(0.3, 0.2, 0.0);
    // det J is zero but for rounding: the capabilities are too, in m/s and m/s².
    assert!(
        leg.velocity_capability(&stretched, &Vector3::repeat(6.0))
            .abs()
            < 1e-12
    );
    assert!(
        leg.acceleration_capability(&stretched, &Vector3::repeat(9.0))
            .abs()
            < 1e-9
    );
    // Bent, the same leg reaches 0.1 m/s and more.
    assert!(leg.velocity_capability(&Vector3::new(0.3, 0.2, 1.0), &Vector3::repeat(6.0)) > 0.1);
    // Hip pitch holding the horizontal leg needs G2 = g (m2 r2 + m3 a2 + …) ≈ 1.3 N m.
    let q = Vector3::new(0.0, 0.0, 1.2);
    let g2 = leg.gravity_torque(&q).y.abs();
    let weak = Vector3::new(3.0, 0.5 * g2, 4.0);
    assert!(leg.acceleration_capability(&q, &weak) < 0.0);
    // f32 agrees with f64.
    let leg32 = Leg::<f32>::paper_default();
    let q32 = Vector3::new(0.2f32, 0.3, 1.1);
    let v32 = leg32.velocity_capability(&q32, &Vector3::repeat(6.0));
    let v64 = leg.velocity_capability(&q32.cast(), &Vector3::repeat(6.0));
    assert!((f64::from(v32) - v64).abs() < 1e-5 * v64);
}
