//! Bad parameters and gains give the typed error naming the field and value, never a panic.

use leg_dynamics::control::PdGains;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegError, LegParams};

fn with(change: impl FnOnce(&mut LegParams<f64>)) -> Result<Leg<f64>, LegError> {
    let mut p = LegParams::paper_default();
    change(&mut p);
    Leg::new(p)
}

#[test]
fn paper_defaults_are_valid_and_match_spec_table() {
    let p = LegParams::<f64>::paper_default();
    assert!(Leg::new(p).is_ok());
    assert!(Leg::new(LegParams::<f32>::paper_default()).is_ok());
    assert_eq!(p.m1 + p.m2 + p.m3, 2.0);
    // Bar of square section t = 0.02 m: (m t²/6, m (L² + t²)/12, same).
    assert!((p.inertia2.x - 0.9 * 0.0004 / 6.0).abs() < 1e-18);
    assert!((p.inertia3.y - 0.5 * (0.0064 + 0.0004) / 12.0).abs() < 1e-18);
    assert_eq!(Leg::<f64>::paper_default(), Leg::new(p).unwrap());
}

#[test]
fn non_positive_lengths() {
    for (name, value) in [("d1", 0.0), ("a2", -0.1), ("a3", f64::NAN)] {
        let err = with(|p| match name {
            "d1" => p.d1 = value,
            "a2" => p.a2 = value,
            _ => p.a3 = value,
        })
        .unwrap_err();
        match err {
            LegError::NonPositiveLength { name: n, value: v } => {
                assert_eq!(n, name);
                assert!(v == value || v.is_nan());
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn non_positive_masses() {
    assert_eq!(
        with(|p| p.m2 = -0.9).unwrap_err(),
        LegError::NonPositiveMass {
            name: "m2",
            value: -0.9
        }
    );
    assert_eq!(
        with(|p| p.m1 = 0.0).unwrap_err(),
        LegError::NonPositiveMass {
            name: "m1",
            value: 0.0
        }
    );
    assert!(matches!(
        with(|p| p.m3 = f64::INFINITY),
        Err(LegError::NonPositiveMass { name: "m3", .. })
    ));
}

#[test]
fn centre_of_mass_beyond_link() {
    assert_eq!(
        with(|p| p.r2 = 0.13).unwrap_err(),
        LegError::ComBeyondLink {
            name: "r2",
            value: 0.13,
            link_length: 0.12
        }
    );
    assert!(matches!(
        with(|p| p.r3 = -0.01),
        Err(LegError::ComBeyondLink { name: "r3", .. })
    ));
    assert!(
        with(|p| p.r3 = 0.08).is_ok(),
        "at the link's end is allowed"
    );
}

#[test]
fn bad_inertias() {
    assert_eq!(
        with(|p| p.inertia2.y = -1e-5).unwrap_err(),
        LegError::NegativeInertia {
            name: "inertia2",
            axis: 1,
            value: -1e-5
        }
    );
    assert!(matches!(
        with(|p| p.inertia1.z = f64::NAN),
        Err(LegError::NegativeInertia {
            name: "inertia1",
            axis: 2,
            ..
        })
    ));
    assert!(matches!(
        with(|p| p.inertia3 = Vector3::new(1.0, 0.1, 0.1)),
        Err(LegError::InertiaTriangle {
            name: "inertia3",
            axis: 0,
            ..
        })
    ));
    assert!(
        with(|p| p.inertia1 = Vector3::zeros()).is_ok(),
        "point masses are allowed"
    );
}

#[test]
fn bad_gravity_friction_and_limits() {
    assert!(matches!(
        with(|p| p.gravity.x = f64::INFINITY),
        Err(LegError::NonFiniteGravity { axis: 0, .. })
    ));
    assert_eq!(
        with(|p| p.viscous.z = -0.1).unwrap_err(),
        LegError::NegativeCoefficient {
            name: "viscous",
            joint: 2,
            value: -0.1
        }
    );
    assert!(matches!(
        with(|p| p.armature.y = f64::NAN),
        Err(LegError::NegativeCoefficient {
            name: "armature",
            joint: 1,
            ..
        })
    ));
    assert_eq!(
        with(|p| p.friction_smoothing = 0.0).unwrap_err(),
        LegError::NonPositiveSmoothing { value: 0.0 }
    );
    assert_eq!(
        with(|p| p.torque_limit.x = 0.0).unwrap_err(),
        LegError::NonPositiveTorqueLimit {
            joint: 0,
            value: 0.0
        }
    );
    assert_eq!(
        with(|p| p.joint_lower.y = 4.0).unwrap_err(),
        LegError::InvalidJointLimits {
            joint: 1,
            lower: 4.0,
            upper: core::f64::consts::PI
        }
    );
}

#[test]
fn friction_smoothing_is_a_speed_whose_reciprocal_is_positive_and_finite() {
    // The friction law divides by ω_s: a NaN, a zero of either sign, a negative, an
    // infinite ω_s (1/ω_s = 0, Coulomb friction as a step) and one whose reciprocal
    // overflows are refused, each named with its value.
    for bad in [
        f64::NAN,
        0.0,
        -0.0,
        -1.0,
        f64::NEG_INFINITY,
        f64::INFINITY,
        5e-309,
    ] {
        match with(|p| p.friction_smoothing = bad) {
            Err(LegError::NonPositiveSmoothing { value }) => {
                assert_eq!(value.to_bits(), bad.to_bits());
            }
            other => panic!("friction_smoothing = {bad}: {other:?}"),
        }
    }
    // Tiny speeds with a finite reciprocal, and the largest finite one, are accepted.
    for good in [1e-307, 1e-300, f64::MAX] {
        assert!(with(|p| p.friction_smoothing = good).is_ok(), "{good}");
    }
    let f32_leg = |ws: f32| {
        let mut p = LegParams::<f32>::paper_default();
        p.friction_smoothing = ws;
        Leg::new(p)
    };
    assert!(f32_leg(f32::INFINITY).is_err());
    assert!(f32_leg(2e-39).is_err());
    assert!(f32_leg(1e-38).is_ok());
}

#[test]
fn bad_gains() {
    let ok = Vector3::new(30.0, 30.0, 10.0);
    assert_eq!(
        PdGains::new(Vector3::new(30.0, 0.0, 10.0), ok).unwrap_err(),
        LegError::InvalidGain {
            name: "kp",
            joint: 1,
            value: 0.0
        }
    );
    assert!(matches!(
        PdGains::new(ok, Vector3::new(0.7, 0.7, f64::NAN)),
        Err(LegError::InvalidGain {
            name: "kd",
            joint: 2,
            ..
        })
    ));
    assert!(
        PdGains::new(ok, Vector3::zeros()).is_ok(),
        "zero damping is allowed"
    );
}

#[test]
fn errors_read_as_sentences_naming_the_field() {
    let message = std::format!("{}", with(|p| p.m2 = -0.9).unwrap_err());
    assert!(
        message.contains("m2") && message.contains("-0.9"),
        "{message}"
    );
    let message = std::format!("{}", with(|p| p.r2 = 0.2).unwrap_err());
    assert!(
        message.contains("r2") && message.contains("0.12"),
        "{message}"
    );
}

#[test]
fn unreachable_foot_positions() {
    let leg = Leg::<f64>::paper_default();
    let far = leg.inverse_kinematics(
        &Vector3::new(0.3, 0.0, 0.03),
        leg_dynamics::KneeBend::Positive,
    );
    assert!(matches!(far, Err(LegError::Unreachable { max, .. }) if (max - 0.2).abs() < 1e-15));
    let near = leg.inverse_kinematics(
        &Vector3::new(0.01, 0.0, 0.03),
        leg_dynamics::KneeBend::Positive,
    );
    assert!(matches!(near, Err(LegError::Unreachable { min, .. }) if (min - 0.04).abs() < 1e-15));
    assert!(
        leg.inverse_kinematics(
            &Vector3::new(f64::NAN, 0.0, 0.1),
            leg_dynamics::KneeBend::Positive
        )
        .is_err()
    );
}

/// Second moments `(∫(y² + z²), ∫(x² + z²), ∫(x² + y²)) dm` of a uniform box of mass `m`,
/// `l` along x and `t × t` across, about its centre, by the midpoint rule on `n³` cells.
fn box_moments(m: f64, l: f64, t: f64, n: usize) -> Vector3<f64> {
    let dm = m / (n * n * n) as f64;
    let at = |i: usize, side: f64| ((i as f64 + 0.5) / n as f64 - 0.5) * side;
    let mut sum = Vector3::zeros();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let (x, y, z) = (at(i, l), at(j, t), at(k, t));
                sum += Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y) * dm;
            }
        }
    }
    sum
}

#[test]
fn a_bar_link_keeps_its_centre_of_mass_and_inertia_with_its_length() {
    let paper = LegParams::<f64>::paper_default();
    // The paper's links are such bars (Table 1): rebuilding them changes nothing.
    assert_eq!(
        paper
            .with_thigh_bar(paper.a2, paper.m2, 0.02)
            .with_shank_bar(paper.a3, paper.m3, 0.02),
        paper
    );
    let (l, m, t) = (0.11, 0.65, 0.025);
    for (p, (a, r, mass, inertia)) in [
        {
            let p = paper.with_shank_bar(l, m, t);
            (p, (p.a3, p.r3, p.m3, p.inertia3))
        },
        {
            let p = paper.with_thigh_bar(l, m, t);
            (p, (p.a2, p.r2, p.m2, p.inertia2))
        },
    ] {
        assert_eq!((a, mass), (l, m));
        assert!((r - l / 2.0).abs() < 1e-15, "centre of mass {r}");
        let expected = box_moments(m, l, t, 60);
        assert!(
            (inertia - expected).amax() < 1e-3 * expected.amax(),
            "{inertia} against {expected}"
        );
        assert!(Leg::new(p).is_ok());
    }
    // Every other field is the leg's own.
    let p = paper.with_shank_bar(l, m, t);
    assert_eq!(
        (p.a2, p.r2, p.inertia2, p.d1),
        (paper.a2, paper.r2, paper.inertia2, paper.d1)
    );
}
