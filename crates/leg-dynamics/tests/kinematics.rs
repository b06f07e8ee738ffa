//! Inverse kinematics per knee branch and the links' centres of mass, against the geometry of
//! `docs/model.md` §3 and §5 (law of cosines, the links' positions drawn from the frames), not
//! against the closed forms themselves.

use approx::assert_relative_eq;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{KneeBend, Leg, LegError, LegParams};

/// Feet all over the workspace of the paper's leg, away from full extension and from the yaw
/// axis: each made from joint angles with the knee bent either way.
fn feet(leg: &Leg<f64>) -> Vec<Vector3<f64>> {
    let mut feet = Vec::new();
    for q1 in [-2.5, -0.7, 0.0, 0.4, 1.9, 3.0] {
        for q2 in [-2.0, -0.6, 0.0, 0.5, 1.2, 2.8] {
            for q3 in [-2.6, -1.0, -0.3, 0.3, 1.0, 2.6] {
                let foot = leg.forward_kinematics(&Vector3::new(q1, q2, q3));
                if foot.xy().norm() > 1e-3 {
                    feet.push(foot);
                }
            }
        }
    }
    feet
}

#[test]
fn each_knee_branch_bends_its_own_way_and_reaches_the_foot() {
    let leg = Leg::<f64>::paper_default();
    let p = *leg.params();
    for foot in feet(&leg) {
        // The knee angle from the triangle hip pitch – knee – foot (law of cosines):
        // |foot − joint 2|² = a2² + a3² + 2 a2 a3 cos q3, whichever way the knee bends.
        let to_foot = foot - Vector3::new(0.0, 0.0, p.d1);
        let cos_q3 = (to_foot.norm_squared() - p.a2 * p.a2 - p.a3 * p.a3) / (2.0 * p.a2 * p.a3);
        let bend = (1.0 - cos_q3 * cos_q3).sqrt();
        for (knee, sign) in [(KneeBend::Positive, 1.0), (KneeBend::Negative, -1.0)] {
            let q = leg.inverse_kinematics(&foot, knee).unwrap();
            assert!(
                sign * q.z.sin() > 0.0,
                "{knee:?} at {foot}: sin q3 = {}",
                q.z.sin()
            );
            assert_relative_eq!(q.z.sin(), sign * bend, epsilon = 1e-9);
            assert_relative_eq!(q.z.cos(), cos_q3, epsilon = 1e-9);
            assert_relative_eq!(leg.forward_kinematics(&q), foot, epsilon = 1e-12);
        }
    }
}

#[test]
fn the_two_branches_mirror_the_knee_about_the_hip_foot_line() {
    // Same foot, knee bent the other way: the triangle joint 2 – knee – foot flips over its
    // side from joint 2 to the foot. q3 changes sign, the yaw stays, and the thigh lies at
    // the same angle on the other side of that side.
    let leg = Leg::<f64>::paper_default();
    let p = *leg.params();
    let q = Vector3::new(0.6, 0.4, 1.1);
    let foot = leg.forward_kinematics(&q);
    let positive = leg.inverse_kinematics(&foot, KneeBend::Positive).unwrap();
    let negative = leg.inverse_kinematics(&foot, KneeBend::Negative).unwrap();
    assert_relative_eq!(positive, q, epsilon = 1e-12);
    assert_relative_eq!(negative.z, -q.z, epsilon = 1e-12);
    assert_relative_eq!(negative.x, q.x, epsilon = 1e-12);
    // Direction of the hip-pitch-to-foot line in the leg's plane, from the geometry.
    let rho = foot.xy().norm();
    let zeta = foot.z - p.d1;
    let line = zeta.atan2(rho);
    assert_relative_eq!(positive.y - line, -(negative.y - line), epsilon = 1e-12);
}

#[test]
fn on_the_yaw_axis_the_yaw_angle_is_zero() {
    // docs/model.md §5: q1 = 0 on the yaw axis, whatever the sign of the zero in x.
    let leg = Leg::<f64>::paper_default();
    let p = *leg.params();
    let below = p.d1 + 0.5 * (p.a2 + p.a3);
    for x in [0.0, -0.0] {
        for knee in [KneeBend::Positive, KneeBend::Negative] {
            let q = leg
                .inverse_kinematics(&Vector3::new(x, 0.0, below), knee)
                .unwrap();
            assert_eq!(q.x, 0.0, "x = {x:?}, {knee:?}");
            assert_relative_eq!(
                leg.forward_kinematics(&q),
                Vector3::new(0.0, 0.0, below),
                epsilon = 1e-12
            );
        }
    }
}

#[test]
fn reach_is_inclusive_at_both_ends() {
    // docs/model.md §5: reachable iff |a2 − a3| ≤ distance ≤ a2 + a3. Lengths in binary
    // fractions, so that the ends are exact.
    let leg = Leg::new(LegParams::<f64> {
        d1: 0.125,
        a2: 0.25,
        a3: 0.125,
        r2: 0.125,
        r3: 0.0625,
        ..LegParams::paper_default()
    })
    .unwrap();
    let at = |distance: f64| Vector3::new(distance, 0.0, 0.125);
    let stretched = leg
        .inverse_kinematics(&at(0.375), KneeBend::Negative)
        .unwrap();
    assert_eq!(stretched, Vector3::new(0.0, 0.0, 0.0));
    let folded = leg
        .inverse_kinematics(&at(0.125), KneeBend::Positive)
        .unwrap();
    assert_relative_eq!(folded, Vector3::new(0.0, 0.0, core::f64::consts::PI));
    for distance in [0.375 * (1.0 + 1e-12), 0.125 * (1.0 - 1e-12)] {
        assert!(matches!(
            leg.inverse_kinematics(&at(distance), KneeBend::Positive),
            Err(LegError::Unreachable { .. })
        ));
    }
}

#[test]
fn centres_of_mass_are_where_the_links_put_them() {
    // docs/model.md §3: link 1 from the origin to joint 2 at (0, 0, d1), its centre of mass
    // halfway; link 2 from joint 2 to the knee along (c1 c2, s1 c2, s2), its centre at r2;
    // link 3 from the knee along (c1 c23, s1 c23, s23), its centre at r3.
    let leg = Leg::new(LegParams::<f64> {
        d1: 0.07,
        r2: 0.05,
        r3: 0.02,
        ..LegParams::paper_default()
    })
    .unwrap();
    let p = *leg.params();
    for q in [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2),
        Vector3::new(0.8, -0.5, 1.3),
        Vector3::new(-2.2, 2.0, -0.9),
    ] {
        let along = |angle: f64| {
            Vector3::new(
                q.x.cos() * angle.cos(),
                q.x.sin() * angle.cos(),
                angle.sin(),
            )
        };
        let hip_pitch = Vector3::new(0.0, 0.0, p.d1);
        let knee = hip_pitch + along(q.y) * p.a2;
        let expected = [
            hip_pitch * 0.5,
            hip_pitch + along(q.y) * p.r2,
            knee + along(q.y + q.z) * p.r3,
        ];
        let coms = leg.at(&q).com_positions();
        for (com, expected) in coms.iter().zip(expected) {
            assert_relative_eq!(*com, expected, epsilon = 1e-15);
        }
        // Link 1 does not move with any joint: halfway up, whatever q.
        assert_eq!(coms[0], Vector3::new(0.0, 0.0, 0.035));
        // The foot is the end of link 3.
        assert_relative_eq!(
            leg.forward_kinematics(&q),
            knee + along(q.y + q.z) * p.a3,
            epsilon = 1e-15
        );
    }
}
