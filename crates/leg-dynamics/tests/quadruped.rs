//! The quadruped (`docs/model.md` §16): hips, mountings, body pose, nominal stance, stance
//! IK, gravity per leg, and the errors, in f32 and f64. Expected values come from the
//! geometry of the frames (corners, diagonals, inclines), and the rotation from nalgebra's
//! own Euler angles, not from the code's formulas.

use leg_dynamics::nalgebra::{Rotation3, Vector3};
use leg_dynamics::{
    BodyPose, FrictionCone, KneeBend, LegError, LegId, Quadruped, QuadrupedParams, Real,
};
use proptest::prelude::*;

fn v<T: Real>(x: f64, y: f64, z: f64) -> Vector3<T> {
    Vector3::new(T::cast_f64(x), T::cast_f64(y), T::cast_f64(z))
}

fn f64s<T: Real>(x: &Vector3<T>) -> Vector3<f64> {
    x.map(|c| c.as_f64())
}

/// The outward diagonal of each corner, in B: front is +x, right is +y.
fn outward(leg: LegId) -> Vector3<f64> {
    let s = core::f64::consts::FRAC_1_SQRT_2;
    match leg {
        LegId::FR => Vector3::new(s, s, 0.0),
        LegId::FL => Vector3::new(s, -s, 0.0),
        LegId::HR => Vector3::new(-s, s, 0.0),
        LegId::HL => Vector3::new(-s, -s, 0.0),
    }
}

/// Height of the preset's hips above the ground at the nominal stance: the shank hangs
/// `a3` below the thigh, which is `d1` below the hip: 0.03 + 0.08 m.
const STANCE_HEIGHT: f64 = 0.11;

fn preset<T: Real>() -> Quadruped<T> {
    Quadruped::new(QuadrupedParams::preset()).unwrap()
}

fn standing<T: Real>() -> BodyPose<T> {
    BodyPose::level(v(0.0, 0.0, -STANCE_HEIGHT))
}

fn hips_and_mountings<T: Real>(tol: f64) {
    let quad = preset::<T>();
    for leg in LegId::ALL {
        let hip = f64s(&quad.hip_position(leg));
        // At the platform's corner: 0.15 m from the centre along each axis, on the diagonal.
        assert!((hip.x.abs() - 0.15).abs() < tol && (hip.y.abs() - 0.15).abs() < tol);
        assert!(
            (hip.normalize() - outward(leg)).amax() < tol,
            "{leg}: {hip}"
        );
        // H's x axis, the leg's direction at q1 = 0, points outward along the diagonal.
        let x_h = f64s(&(quad.mounting_rotation(leg) * Vector3::x()));
        assert!((x_h - outward(leg)).amax() < tol, "{leg}: x_H = {x_h}");
        // H ← B takes the outward diagonal to x_H.
        let back = f64s(&(quad.hip_rotation(leg) * Vector3::from(outward(leg).map(T::cast_f64))));
        assert!((back - Vector3::x()).amax() < tol, "{leg}: {back}");
        let z_h = f64s(&(quad.mounting_rotation(leg) * Vector3::z()));
        assert!((z_h - Vector3::z()).amax() < tol);
    }
    assert_eq!(quad.hip_positions()[1], quad.hip_position(LegId::FL));
}

#[test]
fn hips_sit_at_the_corners_and_legs_point_outward() {
    hips_and_mountings::<f64>(1e-15);
    hips_and_mountings::<f32>(1e-6);
}

#[test]
fn leg_ids() {
    let names: Vec<_> = LegId::ALL.iter().map(|l| l.name()).collect();
    assert_eq!(names, ["FR", "FL", "HR", "HL"]);
    for (i, leg) in LegId::ALL.into_iter().enumerate() {
        assert_eq!(leg.index(), i);
        assert_eq!(leg.of(&[0, 1, 2, 3]), i);
        assert_eq!(leg.to_string(), leg.name());
    }
}

fn nominal_stance_on_the_ground<T: Real>(tol: f64) {
    let quad = preset::<T>();
    let p = quad.params().leg;
    let pose = standing::<T>();
    let feet = quad.nominal_feet(&pose);
    for leg in LegId::ALL {
        let foot = leg.of(&feet);
        // In H: the thigh along +x_H, the shank straight down.
        let in_hip = f64s(&quad.foot_in_hip(leg, &pose, &foot));
        let expected = Vector3::new(p.a2.as_f64(), 0.0, (p.d1 + p.a3).as_f64());
        assert!((in_hip - expected).amax() < tol, "{leg}: {in_hip}");
        // In W: on the ground, a2 out from the hip along the diagonal.
        let hip = f64s(&quad.hip_position(leg));
        let expected_w = hip + outward(leg) * p.a2.as_f64();
        let foot = f64s(&foot);
        assert!(foot.z.abs() < tol, "{leg}: {foot}");
        assert!((foot.xy() - expected_w.xy()).amax() < tol, "{leg}: {foot}");
    }
}

#[test]
fn the_nominal_stance_puts_each_foot_on_the_ground_below_its_thigh() {
    nominal_stance_on_the_ground::<f64>(1e-15);
    nominal_stance_on_the_ground::<f32>(1e-6);
}

fn rotation_convention<T: Real>(tol: f64) {
    for rpy in [
        [0.3, -0.2, 1.1],
        [-1.0, 0.7, -2.5],
        [0.0, 0.0, 0.0],
        [0.1, 1.5, 3.0],
    ] {
        let pose = BodyPose::<T>::new(Vector3::zeros(), v(rpy[0], rpy[1], rpy[2]));
        let ours = pose.rotation().matrix().map(|c| c.as_f64());
        // nalgebra's Euler angles: roll about x, then pitch about y, then yaw about z.
        let theirs = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        assert!((ours - theirs.matrix()).amax() < tol, "{rpy:?}");
    }
    // z down: a negative pitch dips the nose (x_B gains a downward, +z_W component); a
    // positive roll dips the right side.
    let nose_down = BodyPose::<T>::new(Vector3::zeros(), v(0.0, -0.2, 0.0));
    assert!((nose_down.rotation() * Vector3::x()).z.as_f64() > 0.19);
    let right_down = BodyPose::<T>::new(Vector3::zeros(), v(0.2, 0.0, 0.0));
    assert!((right_down.rotation() * Vector3::y()).z.as_f64() > 0.19);
}

#[test]
fn the_pose_is_roll_then_pitch_then_yaw() {
    rotation_convention::<f64>(1e-15);
    rotation_convention::<f32>(1e-6);
}

fn gravity_per_leg<T: Real>(tol: f64) {
    let quad = preset::<T>();
    let g = 9.81;
    for leg in LegId::ALL {
        let level = f64s(&quad.gravity_in_hip(leg, &standing()));
        assert!(
            (level - Vector3::new(0.0, 0.0, g)).amax() < tol * g,
            "{leg}: {level}"
        );
    }
    // Nose down by θ: the body is on an incline, and gravity has g sin θ along the body's
    // forward axis (toward the lower nose) and g cos θ along its z. Each leg sees the
    // forward part along its own axes: x_H at ψ from forward, y_H at ψ + 90°.
    let theta: f64 = 0.25;
    let pose = BodyPose::<T>::new(v(0.0, 0.0, -0.11), v(0.0, -theta, 0.0));
    let forward = g * theta.sin();
    for (leg, psi) in LegId::ALL.into_iter().zip([45.0f64, -45.0, 135.0, -135.0]) {
        let psi = psi.to_radians();
        let g_h = f64s(&quad.gravity_in_hip(leg, &pose));
        let expected = Vector3::new(forward * psi.cos(), -forward * psi.sin(), g * theta.cos());
        assert!(
            (g_h - expected).amax() < tol * g,
            "{leg}: {g_h} vs {expected}"
        );
        assert!((g_h.norm() - g).abs() < tol * g);
        // Front legs see gravity pulling outward along x_H (their feet are downhill).
        assert_eq!(g_h.x > 0.0, matches!(leg, LegId::FR | LegId::FL), "{leg}");
        let under = quad.leg_under(leg, &pose).unwrap();
        assert_eq!(under.params().gravity, quad.gravity_in_hip(leg, &pose));
    }
}

#[test]
fn each_leg_sees_gravity_of_the_body_pose() {
    gravity_per_leg::<f64>(1e-15);
    gravity_per_leg::<f32>(1e-6);
}

fn nominal_round_trip<T: Real>(pose: BodyPose<T>, tol: f64) {
    let quad = preset::<T>();
    let nominal = f64s(&quad.params().nominal_stance);
    let q = quad
        .stance_ik(&pose, &quad.nominal_feet(&pose), KneeBend::Positive)
        .unwrap();
    for (leg, q) in LegId::ALL.into_iter().zip(q) {
        assert!((f64s(&q) - nominal).amax() < tol, "{leg}: {q}");
    }
}

fn random_stance<T: Real>(pose: BodyPose<T>, offsets: [[f64; 3]; 4], tol: f64) {
    // Feet where the standing robot put them, moved by up to 1.5 cm, under a body moved and
    // turned: the angles stance IK returns put the feet on the targets.
    let quad = preset::<T>();
    let planted = quad.nominal_feet(&standing());
    let targets: [Vector3<T>; 4] =
        core::array::from_fn(|i| planted[i] + v::<T>(offsets[i][0], offsets[i][1], offsets[i][2]));
    let q = match quad.stance_ik(&pose, &targets, KneeBend::Positive) {
        Ok(q) => q,
        // A pose at the edge of the ranges may stretch a leg beyond its reach or a limit:
        // then the error's numbers must say so.
        Err(LegError::StanceIk {
            value,
            lower,
            upper,
            ..
        }) if value < lower || value > upper => return,
        Err(e) => panic!("{pose:?}: {e}"),
    };
    for (i, leg) in LegId::ALL.into_iter().enumerate() {
        let reached = f64s(&quad.foot_in_world(leg, &pose, &q[i]));
        assert!(
            (reached - f64s(&targets[i])).amax() < tol,
            "{leg}: {reached}"
        );
        let p = quad.params().leg;
        let within = |j: usize| q[i][j] >= p.joint_lower[j] && q[i][j] <= p.joint_upper[j];
        assert!((0..3).all(within), "{leg}: {}", q[i]);
    }
}

fn pose_strategy() -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    (
        [-0.01f64..0.01, -0.01f64..0.01, -0.12f64..-0.10],
        [-0.1f64..0.1, -0.1f64..0.1, -0.1f64..0.1],
    )
}

fn offsets() -> impl Strategy<Value = [[f64; 3]; 4]> {
    let one = || [-0.015f64..0.015, -0.015f64..0.015, -0.015f64..0.015];
    [one(), one(), one(), one()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn stance_ik_of_the_nominal_feet_is_the_nominal_stance((p, rpy) in pose_strategy()) {
        nominal_round_trip(BodyPose::<f64>::new(Vector3::from(p), Vector3::from(rpy)), 1e-9);
        nominal_round_trip(BodyPose::<f32>::new(v(p[0], p[1], p[2]), v(rpy[0], rpy[1], rpy[2])), 2e-3);
    }

    #[test]
    fn stance_ik_puts_the_feet_on_their_targets((p, rpy) in pose_strategy(), offsets in offsets()) {
        random_stance(BodyPose::<f64>::new(Vector3::from(p), Vector3::from(rpy)), offsets, 1e-12);
        random_stance(BodyPose::<f32>::new(v(p[0], p[1], p[2]), v(rpy[0], rpy[1], rpy[2])), offsets, 2e-6);
    }

    #[test]
    fn gravity_in_each_hip_has_the_norm_of_gravity(rpy in [-3.2f64..3.2, -1.6f64..1.6, -3.2f64..3.2]) {
        let quad = preset::<f64>();
        let pose = BodyPose::new(Vector3::zeros(), Vector3::from(rpy));
        for leg in LegId::ALL {
            prop_assert!((quad.gravity_in_hip(leg, &pose).norm() - 9.81).abs() < 1e-13);
        }
    }

    #[test]
    fn foot_in_hip_undoes_foot_in_world((p, rpy) in pose_strategy(), q in [-1.0f64..1.0, -1.5f64..1.5, 0.0f64..2.6]) {
        let quad = preset::<f64>();
        let pose = BodyPose::new(Vector3::from(p), Vector3::from(rpy));
        let q = Vector3::from(q);
        for leg in LegId::ALL {
            let w = quad.foot_in_world(leg, &pose, &q);
            let h = quad.foot_in_hip(leg, &pose, &w);
            prop_assert!((h - quad.leg().forward_kinematics(&q)).amax() < 1e-15);
        }
    }
}

fn stance_errors_name_leg_and_joint<T: Real>() {
    let quad = preset::<T>();
    let pose = standing::<T>();
    let nominal = quad.nominal_feet(&pose);
    let deg = |d: f64| d.to_radians();
    // FR's foot where q1 = 70° would put it (10° beyond its limit; the other yaw solution is
    // 110° the other way): FR, joint 0.
    let mut feet = nominal;
    feet[0] = quad.foot_in_world(LegId::FR, &pose, &v(deg(70.0), 0.0, deg(90.0)));
    match quad.stance_ik(&pose, &feet, KneeBend::Positive) {
        Err(
            e @ LegError::StanceIk {
                leg: "FR",
                joint: Some(0),
                value,
                lower,
                upper,
            },
        ) => {
            assert!((value - deg(70.0)).abs() < 1e-5 && upper < value && lower < upper);
            let text = e.to_string();
            assert!(text.contains("FR") && text.contains("q1"), "{text}");
        }
        other => panic!("{other:?}"),
    }
    // HL's knee folded to 160°: HL, joint 2.
    let mut feet = nominal;
    feet[3] = quad.foot_in_world(LegId::HL, &pose, &v(0.0, 0.0, deg(160.0)));
    assert!(matches!(
        quad.stance_ik(&pose, &feet, KneeBend::Positive),
        Err(LegError::StanceIk {
            leg: "HL",
            joint: Some(2),
            ..
        })
    ));
    // FL's foot 0.3 m further out: out of reach.
    let mut feet = nominal;
    feet[1] += v(0.3, -0.3, 0.0);
    match quad.stance_ik(&pose, &feet, KneeBend::Positive) {
        Err(
            e @ LegError::StanceIk {
                leg: "FL",
                joint: None,
                value,
                upper,
                ..
            },
        ) => {
            assert!(value > upper && (upper - 0.2).abs() < 1e-6);
            assert!(e.to_string().contains("FL") && e.to_string().contains("unreachable"));
        }
        other => panic!("{other:?}"),
    }
    // A body too high for any leg: the first leg, FR, is named.
    let high = BodyPose::level(v(0.0, 0.0, -0.5));
    assert!(matches!(
        quad.stance_ik(&high, &nominal, KneeBend::Positive),
        Err(LegError::StanceIk {
            leg: "FR",
            joint: None,
            ..
        })
    ));
    let nan = BodyPose::new(v(0.0, f64::NAN, 0.0), Vector3::zeros());
    assert!(matches!(
        quad.stance_ik(&nan, &nominal, KneeBend::Positive),
        Err(LegError::NonFinitePose {
            name: "position",
            axis: 1,
            ..
        })
    ));
    assert!(matches!(
        quad.leg_under(
            LegId::HR,
            &BodyPose::new(Vector3::zeros(), v(0.0, 0.0, f64::INFINITY))
        ),
        Err(LegError::NonFinitePose {
            name: "rpy",
            axis: 2,
            ..
        })
    ));
}

#[test]
fn a_stance_out_of_reach_or_limits_names_the_leg_and_the_joint() {
    stance_errors_name_leg_and_joint::<f64>();
    stance_errors_name_leg_and_joint::<f32>();
}

#[test]
fn the_preset_is_the_contract_table() {
    let p = QuadrupedParams::<f64>::preset();
    assert!(Quadruped::new(p).is_ok());
    assert_eq!((p.side, p.thickness, p.body_mass), (0.30, 0.05, 5.0));
    assert_eq!(p.leg.torque_limit, Vector3::new(3.0, 9.0, 4.0));
    let deg = |x: Vector3<f64>| x.map(f64::to_degrees);
    assert!((deg(p.leg.joint_lower) - Vector3::new(-60.0, -90.0, 0.0)).amax() < 1e-12);
    assert!((deg(p.leg.joint_upper) - Vector3::new(60.0, 90.0, 150.0)).amax() < 1e-12);
    assert_eq!(p.joint_speed_limit, Vector3::repeat(core::f64::consts::TAU));
    assert_eq!((p.mu, p.normal_min, p.normal_max), (0.5, 1.0, 100.0));
    assert_eq!(
        p.nominal_stance,
        Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2)
    );
    // Everything but the limits is the paper's leg.
    let paper = leg_dynamics::LegParams::<f64>::paper_default();
    assert_eq!(p.leg.inertia2, paper.inertia2);
    assert_eq!(
        (p.leg.a2, p.leg.a3, p.leg.d1),
        (paper.a2, paper.a3, paper.d1)
    );
    assert!(Quadruped::new(QuadrupedParams::<f32>::preset()).is_ok());
}

#[test]
fn invalid_parameters_name_the_field() {
    let base = QuadrupedParams::<f64>::preset();
    type Change = fn(&mut QuadrupedParams<f64>);
    let cases: [(&str, Change); 11] = [
        ("side", |p| p.side = 0.0),
        ("thickness", |p| p.thickness = -0.05),
        ("body_mass", |p| p.body_mass = -5.0),
        ("mounting_yaw[2]", |p| p.mounting_yaw[2] = f64::INFINITY),
        ("joint_speed_limit[1]", |p| p.joint_speed_limit.y = 0.0),
        ("mu", |p| p.mu = -0.5),
        ("normal_min", |p| p.normal_min = -1.0),
        ("normal_max", |p| p.normal_max = 0.5),
        ("nominal_stance[2]", |p| p.nominal_stance.z = 3.0),
        ("gravity[0]", |p| p.gravity.x = f64::INFINITY),
        ("m2", |p| p.leg.m2 = 0.0),
    ];
    for (name, change) in cases {
        let mut p = base;
        change(&mut p);
        let e = Quadruped::new(p).unwrap_err();
        assert_eq!(p.validate(), Err(e));
        let text = e.to_string();
        assert!(text.starts_with(name), "{name}: {text}");
    }
    // Nominal stance beyond a limit carries the limits.
    let mut p = base;
    p.nominal_stance.z = 3.0;
    assert!(matches!(
        p.validate(),
        Err(LegError::InvalidQuadrupedParameter { name: "nominal_stance", index: Some(2), value: 3.0, lower: 0.0, upper, .. })
            if (upper - 150f64.to_radians()).abs() < 1e-12
    ));
}

#[test]
fn quadrupeds_are_equal_when_their_parameters_are() {
    let a = Quadruped::new(QuadrupedParams::<f64>::preset()).unwrap();
    let b = Quadruped::new(QuadrupedParams::<f64>::preset()).unwrap();
    assert!(a == b);
    let mut p = QuadrupedParams::<f64>::preset();
    p.side *= 1.5;
    let wider = Quadruped::new(p).unwrap();
    assert!(a != wider);
    assert_eq!(wider.params(), &p);
}

#[test]
fn each_bound_holds_at_its_edge_and_errors_carry_the_allowed_range() {
    // The edges themselves: a massless body and equal normal-force limits are refused (the
    // bounds are strict), a frictionless ground, a zero least normal force and unlimited
    // speeds and normal forces are accepted (the bounds include them).
    let base = QuadrupedParams::<f64>::preset();
    let mut p = base;
    p.body_mass = 0.0;
    assert_eq!(
        p.validate(),
        Err(LegError::NonPositiveMass {
            name: "body_mass",
            value: 0.0
        })
    );
    let mut p = base;
    (p.normal_min, p.normal_max) = (2.0, 2.0);
    assert!(matches!(
        p.validate(),
        Err(LegError::InvalidQuadrupedParameter { name: "normal_max", index: None, value: 2.0, lower: 2.0, upper, .. })
            if upper == f64::INFINITY
    ));
    let mut p = base;
    p.mu = 0.0;
    p.normal_min = 0.0;
    p.normal_max = f64::MAX;
    p.joint_speed_limit = Vector3::repeat(f64::INFINITY);
    assert_eq!(p.validate(), Ok(()));
    // An unbounded normal force is refused here, as every foot's friction cone refuses it.
    p.normal_max = f64::INFINITY;
    assert!(FrictionCone::new(p.mu, p.normal_min, p.normal_max).is_err());
    assert!(matches!(
        p.validate(),
        Err(LegError::InvalidQuadrupedParameter { name: "normal_max", index: None, value, .. })
            if value == f64::INFINITY
    ));
    // A field that must only be finite allows every finite value: its range is (−∞, ∞).
    let mut p = base;
    p.mounting_yaw[1] = f64::NAN;
    assert!(matches!(
        p.validate(),
        Err(LegError::InvalidQuadrupedParameter { name: "mounting_yaw", index: Some(1), value, lower, upper, .. })
            if value.is_nan() && lower == f64::NEG_INFINITY && upper == f64::INFINITY
    ));
    let mut p = base;
    p.gravity.z = f64::NEG_INFINITY;
    assert!(matches!(
        p.validate(),
        Err(LegError::InvalidQuadrupedParameter { name: "gravity", index: Some(2), value, lower, upper, .. })
            if value == f64::NEG_INFINITY && lower == f64::NEG_INFINITY && upper == f64::INFINITY
    ));
}

#[test]
fn a_leg_under_any_tilt_stays_within_the_bounds_checked_at_construction() {
    // The bound of G is |g|₁ (m1 + m2 + m3)(d1 + a2 + a3) ≤ 1e8 N m (2.0 kg, 0.23 m): a level
    // g of 1.5e8 m/s² passes it (0.69e8), but tilted toward (1, 1, 1) its |g|₁ is √3 times
    // larger (1.2e8): the quadruped refuses it. At 1e8 m/s² every tilt stays within.
    let with_g = |g: f64| QuadrupedParams::<f64> {
        gravity: Vector3::new(0.0, 0.0, g),
        ..QuadrupedParams::preset()
    };
    assert!(matches!(
        Quadruped::new(with_g(1.5e8)),
        Err(LegError::DynamicsOutOfRange {
            name: "gravity",
            ..
        })
    ));
    let quad = Quadruped::new(with_g(1e8)).unwrap();
    let leg = quad.leg();
    let tilted = Vector3::repeat(1e8 / 3f64.sqrt());
    assert!(leg.with_gravity(tilted).is_ok());
    let level_1_5 = leg.with_gravity(Vector3::new(0.0, 0.0, 1.5e8));
    assert!(level_1_5.is_ok());
    assert!(
        leg.with_gravity(Vector3::repeat(1.5e8 / 3f64.sqrt()))
            .is_err()
    );
    assert!(matches!(
        leg.with_gravity(Vector3::new(0.0, f64::NAN, 0.0)),
        Err(LegError::NonFiniteGravity { axis: 1, .. })
    ));
    // With the same gravity, the same leg as Leg::new builds.
    let g = Vector3::new(1.0, -2.0, 9.0);
    let direct = leg_dynamics::Leg::new(leg_dynamics::LegParams {
        gravity: g,
        ..*leg.params()
    })
    .unwrap();
    assert_eq!(leg.with_gravity(g).unwrap(), direct);
    let pose = BodyPose::new(Vector3::zeros(), Vector3::new(0.3, -0.4, 2.0));
    let under = quad.leg_under(LegId::HR, &pose).unwrap();
    assert_eq!(
        under,
        leg.with_gravity(quad.gravity_in_hip(LegId::HR, &pose))
            .unwrap()
    );
}
