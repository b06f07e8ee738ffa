//! Inverse kinematics within joint limits (`docs/model.md` §5): IK∘FK is the identity on
//! in-limit states of either knee branch, FK∘IK reaches reachable points, and points out of
//! reach or beyond a limit are errors that name the distance or the joint. In f32 and f64.
//! The checks go through forward kinematics and the geometry of the leg, not the closed form.

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{KneeBend, Leg, LegError, LegParams, QuadrupedParams, Real};

/// A small deterministic generator (xorshift64*), uniform in `[lo, hi)`.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// The preset's leg, and the same leg with its knee limits mirrored to `[−150°, 0°]`, so that
/// the negative branch has in-limit states too.
fn preset_leg<T: Real>() -> Leg<T> {
    Leg::new(QuadrupedParams::<T>::preset().leg).unwrap()
}

fn mirrored_knee_leg<T: Real>() -> Leg<T> {
    let mut p = QuadrupedParams::<T>::preset().leg;
    p.joint_lower.z = T::cast_f64(deg(-150.0));
    p.joint_upper.z = T::zero();
    Leg::new(p).unwrap()
}

fn v<T: Real>(x: f64, y: f64, z: f64) -> Vector3<T> {
    Vector3::new(T::cast_f64(x), T::cast_f64(y), T::cast_f64(z))
}

/// Whether every angle of `q` lies within the joint limits of `p`, ends included.
fn within_limits<T: Real>(q: &Vector3<T>, p: &LegParams<T>) -> bool {
    (0..3).all(|j| q[j] >= p.joint_lower[j] && q[j] <= p.joint_upper[j])
}

fn as_f64<T: Real>(q: &Vector3<T>) -> Vector3<f64> {
    q.map(|x| x.as_f64())
}

/// 10⁵ states uniform within the limits of `leg`, away from the yaw axis (`|ρ| > rho_min`)
/// and the knee's full extension and fold (`|sin q3| > s3_min`), where the solution is unique:
/// IK of their foot gives them back with the knee branch of their `q3`.
fn identity_on_random_states<T: Real>(
    leg: &Leg<T>,
    knee: KneeBend,
    rho_min: f64,
    s3_min: f64,
    tol: f64,
) {
    let p = *leg.params();
    let (lo, hi) = (as_f64(&p.joint_lower), as_f64(&p.joint_upper));
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut checked = 0;
    for _ in 0..100_000 {
        let q = Vector3::new(
            rng.uniform(lo.x, hi.x),
            rng.uniform(lo.y, hi.y),
            rng.uniform(lo.z, hi.z),
        );
        let (a2, a3) = (p.a2.as_f64(), p.a3.as_f64());
        let rho = a2 * q.y.cos() + a3 * (q.y + q.z).cos();
        if rho.abs() < rho_min || q.z.sin().abs() < s3_min {
            continue;
        }
        let qt = q.map(T::cast_f64);
        let foot = leg.forward_kinematics(&qt);
        let solved = leg
            .inverse_kinematics(&foot, knee)
            .unwrap_or_else(|e| panic!("{q}: {e}"));
        let err = (as_f64(&solved) - as_f64(&qt)).amax();
        assert!(err <= tol, "q = {q}, IK(FK(q)) = {solved}, error {err}");
        checked += 1;
    }
    assert!(checked > 80_000, "only {checked} states checked");
}

#[test]
fn ik_of_fk_is_the_identity_within_the_preset_limits_f64() {
    identity_on_random_states(&preset_leg::<f64>(), KneeBend::Positive, 1e-3, 1e-3, 1e-9);
}

#[test]
fn ik_of_fk_is_the_identity_within_the_preset_limits_f32() {
    identity_on_random_states(&preset_leg::<f32>(), KneeBend::Positive, 1e-2, 5e-2, 2e-3);
}

#[test]
fn ik_of_fk_is_the_identity_on_the_negative_knee_branch() {
    identity_on_random_states(
        &mirrored_knee_leg::<f64>(),
        KneeBend::Negative,
        1e-3,
        1e-3,
        1e-9,
    );
    identity_on_random_states(
        &mirrored_knee_leg::<f32>(),
        KneeBend::Negative,
        1e-2,
        5e-2,
        2e-3,
    );
}

#[test]
fn ik_of_fk_is_the_identity_for_the_paper_leg_with_either_knee_when_facing_forward() {
    // The paper's leg has limits of ±π: every state with |q1| < π/2 comes back, whichever
    // the sign of q3, when IK is asked for that sign.
    let leg = Leg::<f64>::paper_default();
    let mut rng = Rng(12345);
    for _ in 0..20_000 {
        let q = Vector3::new(
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.1, 3.1),
            rng.uniform(-3.1, 3.1),
        );
        let rho = 0.12 * q.y.cos() + 0.08 * (q.y + q.z).cos();
        if rho.abs() < 1e-3 || q.z.sin().abs() < 1e-3 {
            continue;
        }
        let knee = if q.z > 0.0 {
            KneeBend::Positive
        } else {
            KneeBend::Negative
        };
        let solved = leg
            .inverse_kinematics(&leg.forward_kinematics(&q), knee)
            .unwrap();
        assert!((solved - q).amax() < 1e-9, "{q} -> {solved}");
    }
}

/// Points uniform in the reachable shell around joint 2 and in every direction: with limits
/// of ±π the leg reaches each with either knee; with the preset's limits, a point is reached
/// (and then within the limits) or refused with a joint beyond its limits, never as out of
/// reach.
fn fk_of_ik_on_random_points<T: Real>(tol: f64) {
    let paper = Leg::<T>::paper_default();
    let preset = preset_leg::<T>();
    let p = *paper.params();
    let (d1, a2, a3) = (p.d1.as_f64(), p.a2.as_f64(), p.a3.as_f64());
    let mut rng = Rng(777);
    let (mut reached, mut refused) = (0, 0);
    for _ in 0..20_000 {
        let distance = rng.uniform((a2 - a3).abs() * 1.001, (a2 + a3) * 0.999);
        let azimuth = rng.uniform(-core::f64::consts::PI, core::f64::consts::PI);
        let elevation = rng.uniform(-1.5, 1.5);
        let target = Vector3::new(
            distance * elevation.cos() * azimuth.cos(),
            distance * elevation.cos() * azimuth.sin(),
            d1 + distance * elevation.sin(),
        );
        let foot = target.map(T::cast_f64);
        if foot.xy().norm().as_f64() < 1e-3 {
            continue;
        }
        for knee in KneeBend::ALL {
            let q = paper.inverse_kinematics(&foot, knee).unwrap();
            let err = (as_f64(&paper.forward_kinematics(&q)) - target).amax();
            assert!(err <= tol, "paper leg, {knee}, {target}: error {err}");
        }
        match preset.inverse_kinematics(&foot, KneeBend::Positive) {
            Ok(q) => {
                reached += 1;
                let err = (as_f64(&preset.forward_kinematics(&q)) - target).amax();
                assert!(err <= tol, "preset, {target}: error {err}");
                let pp = preset.params();
                assert!(within_limits(&q, pp), "{q}");
            }
            Err(LegError::BeyondJointLimit {
                joint,
                value,
                lower,
                upper,
            }) => {
                refused += 1;
                assert!(joint < 3);
                assert!(
                    value < lower || value > upper,
                    "{value} in [{lower}, {upper}]"
                );
            }
            Err(e) => panic!("{target}: {e}"),
        }
    }
    assert!(
        reached > 1000 && refused > 1000,
        "{reached} reached, {refused} refused"
    );
}

#[test]
fn fk_of_ik_reaches_random_points_f64() {
    fk_of_ik_on_random_points::<f64>(1e-12);
}

#[test]
fn fk_of_ik_reaches_random_points_f32() {
    fk_of_ik_on_random_points::<f32>(2e-6);
}

fn unreachable_points_name_their_distance<T: Real>() {
    let leg = preset_leg::<T>();
    let p = *leg.params();
    let (d1, a2, a3) = (p.d1.as_f64(), p.a2.as_f64(), p.a3.as_f64());
    for distance in [(a2 + a3) * 1.01, (a2 - a3).abs() * 0.99, 0.0] {
        let foot = v::<T>(distance * 0.6, distance * 0.8, d1);
        match leg.inverse_kinematics(&foot, KneeBend::Positive) {
            Err(LegError::Unreachable {
                distance: d,
                min,
                max,
            }) => {
                assert!(
                    (d - distance).abs() <= 1e-6 * (1.0 + distance),
                    "{d} vs {distance}"
                );
                assert!((min - (a2 - a3).abs()).abs() < 1e-6 && (max - (a2 + a3)).abs() < 1e-6);
            }
            other => panic!("{distance}: {other:?}"),
        }
    }
    let nan = v::<T>(f64::NAN, 0.0, 0.1);
    assert!(matches!(
        leg.inverse_kinematics(&nan, KneeBend::Positive),
        Err(LegError::Unreachable { .. })
    ));
}

#[test]
fn unreachable_points_are_errors_naming_the_distance() {
    unreachable_points_name_their_distance::<f64>();
    unreachable_points_name_their_distance::<f32>();
}

fn beyond_limits_name_the_joint<T: Real>() {
    // Each state has one joint 10° beyond a preset limit; the other yaw solution turns q1 by
    // π, beyond ±60° too, so no in-limit solution exists and the error names that joint.
    let leg = preset_leg::<T>();
    for (q, knee, joint) in [
        ([70.0, 0.0, 90.0], KneeBend::Positive, 0),
        ([-70.0, 20.0, 60.0], KneeBend::Positive, 0),
        ([0.0, 100.0, 30.0], KneeBend::Positive, 1),
        ([10.0, -100.0, 120.0], KneeBend::Positive, 1),
        ([0.0, 0.0, 160.0], KneeBend::Positive, 2),
        ([0.0, 20.0, -30.0], KneeBend::Negative, 2),
    ] {
        let q = Vector3::from(q.map(deg));
        let foot = leg.forward_kinematics(&q.map(T::cast_f64));
        let e = leg.inverse_kinematics(&foot, knee).unwrap_err();
        let LegError::BeyondJointLimit {
            joint: j,
            value,
            lower,
            upper,
        } = e
        else {
            panic!("{q}: {e:?}");
        };
        assert_eq!(j, joint, "{q}: {e}");
        assert!((value - q[joint]).abs() < 1e-5, "{q}: {e}");
        let p = leg.params();
        assert_eq!(
            (lower, upper),
            (p.joint_lower[joint].as_f64(), p.joint_upper[joint].as_f64())
        );
        let text = e.to_string();
        assert!(
            text.contains(&format!("q{}", joint + 1)) && text.contains("beyond"),
            "{text}"
        );
    }
}

#[test]
fn beyond_limit_points_are_errors_naming_the_joint() {
    beyond_limits_name_the_joint::<f64>();
    beyond_limits_name_the_joint::<f32>();
}

fn on_the_limits_exactly<T: Real>(tol: f64) {
    // Each joint on each of its limits, the others at the nominal stance: IK gives the state
    // back, and never an angle past the limit, not even by rounding. The knee at full
    // extension (q3 = 0, its lower limit) comes back with either knee branch.
    let leg = preset_leg::<T>();
    let p = *leg.params();
    let nominal = Vector3::new(0.0, 0.0, deg(90.0));
    for joint in 0..3 {
        for limit in [p.joint_lower[joint], p.joint_upper[joint]] {
            let mut q = nominal.map(T::cast_f64);
            q[joint] = limit;
            let foot = leg.forward_kinematics(&q);
            let knees: &[KneeBend] = if joint == 2 && limit == T::zero() {
                &KneeBend::ALL
            } else {
                &[KneeBend::Positive]
            };
            for &knee in knees {
                let solved = leg
                    .inverse_kinematics(&foot, knee)
                    .unwrap_or_else(|e| panic!("{q}, {knee}: {e}"));
                assert!(
                    (as_f64(&solved) - as_f64(&q)).amax() <= tol,
                    "{q} -> {solved}"
                );
                assert!(within_limits(&solved, &p), "{q} -> {solved}");
            }
        }
    }
}

#[test]
fn angles_on_a_limit_exactly_are_within_it() {
    on_the_limits_exactly::<f64>(1e-7);
    on_the_limits_exactly::<f32>(2e-3);
}

#[test]
fn a_foot_behind_the_hip_is_reached_over_with_q1_near_zero() {
    // q3 = 150° folds the shank back past the yaw axis: the foot is behind the hip (x < 0)
    // with the leg facing forward. IK returns that q1, not the one turned by π.
    for leg in [preset_leg::<f64>(), Leg::paper_default()] {
        let q = Vector3::new(0.3, deg(80.0), deg(150.0));
        let foot = leg.forward_kinematics(&q);
        assert!(foot.x < 0.0, "{foot}");
        let solved = leg.inverse_kinematics(&foot, KneeBend::Positive).unwrap();
        assert!((solved - q).amax() < 1e-12, "{solved}");
    }
    // Straight behind: the reach-over solution has q1 = 0.
    let leg = Leg::<f64>::paper_default();
    let foot = Vector3::new(-0.1, 0.0, 0.1);
    let q = leg.inverse_kinematics(&foot, KneeBend::Positive).unwrap();
    assert_eq!(q.x, 0.0);
    assert!((leg.forward_kinematics(&q) - foot).amax() < 1e-15);
}

#[test]
fn the_other_yaw_solution_is_taken_when_only_it_is_within_the_limits() {
    // q1 limited to [2, 3]: the solution nearest 0 (q1 = 2.5 − π) is beyond, the one facing
    // the foot is not.
    let leg = Leg::new(LegParams::<f64> {
        joint_lower: Vector3::new(2.0, -3.0, -3.0),
        joint_upper: Vector3::new(3.0, 3.0, 3.0),
        ..LegParams::paper_default()
    })
    .unwrap();
    let q = Vector3::new(2.5, 0.2, 1.0);
    let solved = leg
        .inverse_kinematics(&leg.forward_kinematics(&q), KneeBend::Positive)
        .unwrap();
    assert!((solved - q).amax() < 1e-12, "{solved}");
}

#[test]
fn on_the_yaw_axis_q1_is_zero_or_the_limit_nearest_it() {
    let below = Vector3::new(0.0, 0.0, 0.03 + 0.15);
    let leg = preset_leg::<f64>();
    for knee in KneeBend::ALL {
        // q3 of the negative branch is beyond the preset's knee limits, except at extension.
        if let Ok(q) = leg.inverse_kinematics(&below, knee) {
            assert_eq!(q.x, 0.0);
            assert!((leg.forward_kinematics(&q) - below).amax() < 1e-15);
        } else {
            assert_eq!(knee, KneeBend::Negative);
        }
    }
    let turned = Leg::new(LegParams::<f64> {
        joint_lower: Vector3::new(0.2, -3.0, -3.0),
        joint_upper: Vector3::new(1.0, 3.0, 3.0),
        ..LegParams::paper_default()
    })
    .unwrap();
    let q = turned
        .inverse_kinematics(&below, KneeBend::Positive)
        .unwrap();
    assert_eq!(q.x, 0.2);
    assert!((turned.forward_kinematics(&q) - below).amax() < 1e-15);
}

#[test]
fn knee_bend_names_round_trip() {
    for knee in KneeBend::ALL {
        assert_eq!(knee.name().parse::<KneeBend>(), Ok(knee));
        assert_eq!(knee.to_string(), knee.name());
    }
    // The error says what a knee bend may be called.
    let message = "preset".parse::<KneeBend>().unwrap_err().to_string();
    for knee in KneeBend::ALL {
        assert!(message.contains(&format!("\"{knee}\"")), "{message}");
    }
}

#[test]
fn every_answer_reaches_the_foot_within_limits_of_either_sign() {
    // Random joint limits over [−5π, 5π] (wholly negative, wholly positive or across zero,
    // some whole turns from zero) and random states in (−π, π]³: every answer reaches the
    // foot and keeps every limit, and a state with a representative (`q + 2πk` per joint)
    // within the limits, away from the yaw axis and the knee's singularities, is always
    // found (it is one of the two yaw solutions, or the other is within the limits).
    let mut rng = Rng(0x1f2e_3d4c_5b6a_7988);
    let (mut answered, mut refused) = (0, 0);
    for _ in 0..2_000 {
        let mut p = LegParams::<f64>::paper_default();
        for j in 0..3 {
            let width = rng.uniform(0.2, 2.0 * std::f64::consts::PI);
            let lower = rng.uniform(
                -5.0 * std::f64::consts::PI,
                5.0 * std::f64::consts::PI - width,
            );
            p.joint_lower[j] = lower;
            p.joint_upper[j] = lower + width;
        }
        let leg = Leg::new(p).unwrap();
        for _ in 0..20 {
            let q = Vector3::from_fn(|_, _| rng.uniform(-3.1, 3.1));
            let foot = leg.forward_kinematics(&q);
            let knee = if q.z >= 0.0 {
                KneeBend::Positive
            } else {
                KneeBend::Negative
            };
            let regular = foot.xy().norm() > 1e-3 && q.z.sin().abs() > 0.05;
            match leg.inverse_kinematics(&foot, knee) {
                Ok(solved) => {
                    answered += 1;
                    assert!(within_limits(&solved, &p), "{q} -> {solved} beyond {p:?}");
                    let reached = leg.forward_kinematics(&solved);
                    assert!(
                        (reached - foot).amax() < 1e-12,
                        "{q} -> {solved}: {reached}"
                    );
                }
                Err(e) => {
                    refused += 1;
                    let turned = (0..3).all(|j| {
                        (-3..=3).any(|k| {
                            let r = q[j] + f64::from(k) * std::f64::consts::TAU;
                            r >= p.joint_lower[j] && r <= p.joint_upper[j]
                        })
                    });
                    assert!(
                        !(regular && turned),
                        "{q} is within the limits, whole turns apart, and was refused: {e}"
                    );
                    assert!(matches!(e, LegError::BeyondJointLimit { .. }), "{e}");
                }
            }
        }
    }
    // Both outcomes are exercised.
    assert!(
        answered > 2_000 && refused > 2_000,
        "{answered} answered, {refused} refused"
    );
}

#[test]
fn an_angle_within_the_slack_of_a_limit_is_put_on_it() {
    // The solution of each joint with the limit moved 4·10⁻¹⁵ rad past it, inside the 64 ε
    // (1.4·10⁻¹⁴ rad) that rounding is allowed: the angle comes back on the limit exactly.
    let wide = LegParams::<f64> {
        joint_lower: Vector3::new(-3.0, -3.0, -3.0),
        joint_upper: Vector3::new(3.0, 3.0, 3.0),
        ..LegParams::paper_default()
    };
    let q = Vector3::new(0.4, -0.3, 1.2);
    let leg = Leg::new(wide).unwrap();
    let foot = leg.forward_kinematics(&q);
    let solved = leg.inverse_kinematics(&foot, KneeBend::Positive).unwrap();
    for joint in 0..3 {
        for side in [-1.0, 1.0] {
            let mut p = wide;
            let limit = solved[joint] - side * 4e-15;
            if side < 0.0 {
                p.joint_lower[joint] = limit;
            } else {
                p.joint_upper[joint] = limit;
            }
            let got = Leg::new(p)
                .unwrap()
                .inverse_kinematics(&foot, KneeBend::Positive)
                .unwrap();
            assert_eq!(got[joint], limit, "joint {joint}, limit {limit}, {solved}");
        }
    }
}

#[test]
fn a_fully_folded_knee_is_at_pi_not_minus_pi() {
    // At full fold the knee's sine is zero, of either sign with the knee's branch, and the
    // arc tangent of (−0, −1) is −π. Angles are returned in (−π, π]: π for both branches.
    let p = LegParams::<f64> {
        joint_lower: Vector3::new(-3.0, -3.0, -std::f64::consts::PI),
        joint_upper: Vector3::new(3.0, 3.0, std::f64::consts::PI),
        ..LegParams::paper_default()
    };
    let leg = Leg::new(p).unwrap();
    let foot = leg.forward_kinematics(&Vector3::new(0.2, 0.3, std::f64::consts::PI));
    for knee in KneeBend::ALL {
        let q = leg.inverse_kinematics(&foot, knee).unwrap();
        assert_eq!(q.z, std::f64::consts::PI, "{knee}: {q}");
        assert!(
            (leg.forward_kinematics(&q) - foot).amax() < 1e-12,
            "{knee}: {q}"
        );
    }
}

#[test]
fn angles_on_limits_whole_turns_from_zero_come_back_on_them() {
    // Joint limits set whole turns from zero (a joint that counts its turns) with random `q`
    // on one of them: IK(FK(q)) is q on the limit, within the limits and to the rounding of
    // the arc tangent and the turns added to it at the limit's magnitude (up to 2.5·10³ rad
    // here), which must not make it a point beyond the limit.
    let mut rng = Rng(0x51a7_e0f1_0c4b_9d23);
    for _ in 0..50 {
        let q = Vector3::new(
            rng.uniform(-1.2, 1.2),
            rng.uniform(-1.2, 1.2),
            rng.uniform(0.3, 2.8),
        );
        for turns in [3_i32, 40, 79, 400, -41] {
            let t = f64::from(turns) * std::f64::consts::TAU;
            for (on_lower, joint) in [(true, 0), (false, 1), (true, 2), (false, 2)] {
                let mut p = LegParams::<f64> {
                    joint_lower: Vector3::repeat(-3.0),
                    joint_upper: Vector3::repeat(3.0),
                    ..LegParams::paper_default()
                };
                let limit = q[joint] + t;
                if on_lower {
                    p.joint_lower[joint] = limit;
                    p.joint_upper[joint] = limit + 1.0;
                } else {
                    p.joint_lower[joint] = limit - 1.0;
                    p.joint_upper[joint] = limit;
                }
                let leg = Leg::new(p).unwrap();
                let foot = leg.forward_kinematics(&q);
                let solved = leg
                    .inverse_kinematics(&foot, KneeBend::Positive)
                    .unwrap_or_else(|e| panic!("{turns} turns, joint {joint}: {e}"));
                assert!(
                    within_limits(&solved, &p)
                        && (solved[joint] - limit).abs() <= 16.0 * f64::EPSILON * limit.abs(),
                    "{turns} turns, joint {joint}: {solved} for {limit}"
                );
                assert!(
                    (leg.forward_kinematics(&solved) - foot).amax() < 1e-12,
                    "{turns} turns, joint {joint}"
                );
            }
        }
    }
}
