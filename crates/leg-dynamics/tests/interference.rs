//! Interference of a leg with the platform and the ground: against hand-derived positions,
//! and against brute force (points sampled along the links tested against the box).

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, LegId, LegParams, Quadruped, QuadrupedParams};
use proptest::prelude::*;

fn preset() -> Quadruped<f64> {
    Quadruped::preset().unwrap()
}

fn nominal_pose() -> BodyPose<f64> {
    BodyPose::level(Vector3::new(0.0, 0.0, -0.11))
}

#[test]
fn the_nominal_stance_is_clear_with_the_knee_0_08_m_above_the_ground() {
    let quad = preset();
    let q = Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2);
    for leg in LegId::ALL {
        let i = quad.interference(leg, &nominal_pose(), &q);
        assert!(!i.platform);
        // Knee at joint 2's depth, d1 = 0.03 below the hip, 0.11 above the ground.
        assert!((i.knee_clearance - 0.08).abs() < 1e-12, "{leg}: {i:?}");
        assert!(i.is_clear());
    }
    // Lowered by 0.09 m, the knee is 0.01 m below the ground.
    let low = BodyPose::level(Vector3::new(0.0, 0.0, -0.02));
    let i = quad.interference(LegId::HL, &low, &q);
    assert!((i.knee_clearance + 0.01).abs() < 1e-12 && !i.is_clear());
}

#[test]
fn a_thigh_turned_inward_and_raised_enters_the_platform() {
    let quad = preset();
    // Turned to point at the platform's centre, raised 30°: the thigh climbs from 0.03 m
    // below the hip to 0.03 m above it, within the platform's 0.05 m.
    let inward = Vector3::new(core::f64::consts::PI, -30f64.to_radians(), 0.5);
    assert!(
        quad.interference(LegId::FR, &nominal_pose(), &inward)
            .platform
    );
    // Turned inward but level, the thigh runs under the platform (d1 below the hips), the
    // shank straight down: clear. (A segment parallel to a face of the box is clipped by
    // the other faces alone.)
    let under = Vector3::new(core::f64::consts::PI, 0.0, core::f64::consts::FRAC_PI_2);
    assert!(
        !quad
            .interference(LegId::FR, &nominal_pose(), &under)
            .platform
    );
    // The same turned outward stays clear of it.
    let outward = Vector3::new(0.0, -30f64.to_radians(), 0.5);
    assert!(
        !quad
            .interference(LegId::FR, &nominal_pose(), &outward)
            .platform
    );
}

/// Whether any of `n` points along the leg's links 2 and 3 is strictly inside the platform.
fn sampled_inside(quad: &Quadruped<f64>, leg: LegId, q: &Vector3<f64>, n: usize) -> bool {
    let p = quad.leg().params();
    let (hip, r) = (quad.hip_position(leg), quad.mounting_rotation(leg));
    let half = quad.params().side / 2.0;
    let t = quad.params().thickness;
    let thigh = Vector3::new(q.x.cos() * q.y.cos(), q.x.sin() * q.y.cos(), q.y.sin());
    let shank = Vector3::new(
        q.x.cos() * (q.y + q.z).cos(),
        q.x.sin() * (q.y + q.z).cos(),
        (q.y + q.z).sin(),
    );
    let joint2 = Vector3::new(0.0, 0.0, p.d1);
    (0..=n).any(|k| {
        let s = k as f64 / n as f64 * (p.a2 + p.a3);
        let point_h = if s <= p.a2 {
            joint2 + thigh * s
        } else {
            joint2 + thigh * p.a2 + shank * (s - p.a2)
        };
        let b = hip + r * point_h;
        b.x.abs() < half && b.y.abs() < half && b.z > -t && b.z < 0.0
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn a_leg_seen_inside_the_platform_is_reported(
        q1 in -3.2..3.2f64, q2 in -3.2..3.2f64, q3 in -3.2..3.2f64, which in 0..4usize,
    ) {
        let quad = preset();
        let leg = LegId::ALL[which];
        let q = Vector3::new(q1, q2, q3);
        if sampled_inside(&quad, leg, &q, 400) {
            prop_assert!(quad.interference(leg, &nominal_pose(), &q).platform);
        }
    }

    #[test]
    fn the_knee_clearance_is_the_height_of_a_leg_without_its_shank(
        q1 in -1.0..1.0f64, q2 in -1.5..1.5f64, q3 in 0.0..2.6f64,
        roll in -0.3..0.3f64, pitch in -0.3..0.3f64, yaw in -0.5..0.5f64, which in 0..4usize,
    ) {
        // The knee is the foot of a leg whose shank has (almost) no length.
        let quad = preset();
        let mut params = QuadrupedParams::preset();
        params.leg = LegParams { a3: 1e-9, r3: 0.0, ..params.leg };
        let stub = Quadruped::new(params).unwrap();
        let leg = LegId::ALL[which];
        let pose = BodyPose::new(Vector3::new(0.01, -0.02, -0.11), Vector3::new(roll, pitch, yaw));
        let q = Vector3::new(q1, q2, q3);
        let knee = stub.foot_in_world(leg, &pose, &q);
        let clearance = quad.interference(leg, &pose, &q).knee_clearance;
        prop_assert!((clearance + knee.z).abs() < 1e-8, "{clearance} vs {}", -knee.z);
    }
}

#[test]
fn adjacent_feet_are_l_plus_2_a2_sin_45_apart_in_the_nominal_stance() {
    let quad = preset();
    let feet = quad.nominal_feet(&nominal_pose());
    let (distance, pair) = quad.adjacent_feet_distance(&feet);
    let expected = 0.30 + 2.0 * 0.12 * core::f64::consts::FRAC_1_SQRT_2;
    assert!((distance - expected).abs() < 1e-12, "{distance}");
    // All four pairs are equally far apart (to rounding): the first of them is named.
    assert_eq!(pair, (LegId::FR, LegId::FL));
    // Bring HR's foot next to FR's: that pair is named.
    let mut close = feet;
    close[2] = feet[0] + Vector3::new(-0.01, 0.0, 0.0);
    let (distance, pair) = quad.adjacent_feet_distance(&close);
    assert!((distance - 0.01).abs() < 1e-12);
    assert_eq!(pair, (LegId::FR, LegId::HR));
}

#[test]
fn the_platform_clearance_is_the_height_of_its_lowest_corner() {
    let quad = preset();
    let (half, t, h) = (0.15, 0.05, 0.11);
    // Level: the bottom face, where the hips are, is the lowest: h above the ground.
    assert!((quad.platform_clearance(&nominal_pose()) - h).abs() < 1e-12);
    for angle in [0.2f64, -0.35] {
        // Rolled (about x) or pitched (about y) by θ: a bottom edge at ±L/2 dips by
        // L/2 |sin θ|.
        for rpy in [Vector3::new(angle, 0.0, 0.0), Vector3::new(0.0, angle, 0.0)] {
            let pose = BodyPose::new(Vector3::new(0.02, -0.01, -h), rpy);
            let expected = h - half * angle.abs().sin();
            let got = quad.platform_clearance(&pose);
            assert!((got - expected).abs() < 1e-12, "{rpy}: {got} vs {expected}");
        }
    }
    // Upside down (rolled by π), the top face is the lowest, t below the hips' plane.
    let flipped = BodyPose::new(
        Vector3::new(0.0, 0.0, -h),
        Vector3::new(core::f64::consts::PI, 0.0, 0.0),
    );
    assert!((quad.platform_clearance(&flipped) - (h - t)).abs() < 1e-12);
    // Yaw changes nothing; a lower body comes closer by as much.
    let turned = BodyPose::new(Vector3::new(0.0, 0.0, -0.04), Vector3::new(0.0, 0.0, 0.7));
    assert!((quad.platform_clearance(&turned) - 0.04).abs() < 1e-12);
}
