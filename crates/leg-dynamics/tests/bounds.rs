//! What `Leg::new` proves of the dynamics (`leg_dynamics::bounds`), checked against the
//! dynamics themselves: the bounds hold at sampled configurations of legs spread over six
//! orders of magnitude (eigenvalues by nalgebra's symmetric eigensolver, not the closed
//! forms), and the legs that cannot move are refused, naming what breaks them.

use leg_dynamics::bounds::{
    MAX_CORIOLIS, MAX_COULOMB_TORQUE, MAX_GRAVITY_TORQUE, MAX_INERTIA, MAX_VISCOUS, MIN_INERTIA,
    max_condition,
};
use leg_dynamics::nalgebra::{SymmetricEigen, Vector3};
use leg_dynamics::{Leg, LegError, LegParams, Model, bar_inertia};
use proptest::prelude::*;

fn with(change: impl FnOnce(&mut LegParams<f64>)) -> Result<Leg<f64>, LegError> {
    let mut p = LegParams::paper_default();
    change(&mut p);
    Leg::new(p)
}

fn out_of_range_name(result: Result<Leg<f64>, LegError>) -> &'static str {
    match result {
        Err(LegError::DynamicsOutOfRange { name, .. }) => name,
        other => panic!("expected DynamicsOutOfRange, got {other:?}"),
    }
}

#[test]
fn legs_whose_dynamics_overflow_are_refused_naming_the_field() {
    assert_eq!(out_of_range_name(with(|p| p.a2 = f64::MAX)), "a2");
    assert_eq!(out_of_range_name(with(|p| p.a2 = 1e200)), "a2");
    assert_eq!(out_of_range_name(with(|p| p.m3 = 1e308)), "m3");
    assert_eq!(
        out_of_range_name(with(|p| p.gravity = Vector3::new(0.0, 0.0, 1e308))),
        "gravity"
    );
    assert_eq!(
        out_of_range_name(with(|p| p.inertia1 = Vector3::repeat(1e7))),
        "inertia1"
    );
    // Within the limits, a large leg is a leg.
    assert!(with(|p| p.m3 = 1e3).is_ok());
}

#[test]
fn legs_that_cannot_move_are_refused() {
    // No inertia and the shank's mass at the knee: D33 = 0 at every q.
    let err = with(|p| {
        p.inertia1 = Vector3::zeros();
        p.inertia2 = Vector3::zeros();
        p.inertia3 = Vector3::zeros();
        p.r3 = 0.0;
    })
    .unwrap_err();
    assert!(
        matches!(err, LegError::IllConditionedMassMatrix { .. }),
        "{err:?}"
    );
    // A subnormal shank mass: D33 is subnormal, its condition hopeless.
    let err = with(|p| {
        p.inertia3 = Vector3::zeros();
        p.m3 = 5e-324;
    })
    .unwrap_err();
    assert!(
        matches!(
            err,
            LegError::IllConditionedMassMatrix { block: "pitch", .. }
        ),
        "{err:?}"
    );
    // No yaw inertia at all: thin links along the yaw axis have D11 = 0.
    let err = with(|p| {
        p.inertia1 = Vector3::zeros();
        p.inertia2 = Vector3::new(0.0, 1e-3, 1e-3);
        p.inertia3 = Vector3::new(0.0, 1e-4, 1e-4);
    })
    .unwrap_err();
    assert!(
        matches!(err, LegError::IllConditionedMassMatrix { block: "yaw", .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("inertia1"), "{err}");
    // A smoothing speed whose reciprocal overflows.
    assert!(matches!(
        with(|p| p.friction_smoothing = 1e-310).unwrap_err(),
        LegError::NonPositiveSmoothing { .. }
    ));
}

/// The paper's leg: the bound of κ is tight (71.6 by sampling the configurations).
#[test]
fn the_paper_legs_bounds_are_tight() {
    let leg = Leg::<f64>::paper_default();
    let b = leg.dynamics_bounds();
    let mut sampled = 0.0f64;
    for i in 0..=90 {
        for j in 0..=90 {
            let q = Vector3::new(0.0, -3.2 + 0.07 * f64::from(i), -3.2 + 0.07 * f64::from(j));
            let e = SymmetricEigen::new(leg.mass_matrix(&q)).eigenvalues;
            sampled = sampled.max(e.max() / e.min());
        }
    }
    assert!(
        sampled > 71.0 && b.condition() >= sampled,
        "{sampled} {b:?}"
    );
    assert!(
        b.condition() < 1.05 * sampled,
        "{} against {sampled}",
        b.condition()
    );
    assert!(Leg::new(LegParams::<f32>::paper_default()).is_ok());
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

/// Legs from millimetres to tens of metres and grams to tonnes, with bar inertias of any
/// thickness (including none), centres of mass anywhere on their links (ends included),
/// tilted gravity and armature.
fn wide_leg_params() -> impl Strategy<Value = LegParams<f64>> {
    (
        [
            log_uniform(1e-3, 30.0),
            log_uniform(1e-3, 30.0),
            log_uniform(1e-3, 30.0),
        ],
        [
            log_uniform(1e-3, 3e3),
            log_uniform(1e-3, 3e3),
            log_uniform(1e-3, 3e3),
        ],
        [0.0f64..=1.0, 0.0f64..=1.0],
        [
            prop_oneof![Just(0.0), 0.0f64..0.3],
            prop_oneof![Just(0.0), 0.0f64..0.3],
        ],
        prop_oneof![Just(0.0), 0.0f64..0.1],
        (0.0f64..1.5, -3.2f64..3.2, log_uniform(0.1, 100.0)),
    )
        .prop_map(|(l, m, [f2, f3], [t2, t3], arm, (tilt, heading, g))| {
            let base = LegParams::<f64>::paper_default();
            let (a2, a3) = (l[1], l[2]);
            LegParams {
                d1: l[0],
                a2,
                a3,
                r2: a2 * f2,
                r3: a3 * f3,
                m1: m[0],
                m2: m[1],
                m3: m[2],
                inertia1: bar_inertia(m[0], l[0], l[0] * 0.2),
                inertia2: bar_inertia(m[1], a2, a2 * t2),
                inertia3: bar_inertia(m[2], a3, a3 * t3),
                armature: Vector3::new(arm, arm * 0.5, arm * 0.25),
                gravity: Vector3::new(
                    g * tilt.sin() * heading.cos(),
                    g * tilt.sin() * heading.sin(),
                    g * tilt.cos(),
                ),
                ..base
            }
        })
}

fn max_abs(v: &Vector3<f64>) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_accepted_leg_keeps_its_bounds(
        params in wide_leg_params(),
        qs in prop::collection::vec(
            (prop::array::uniform3(-7.0f64..7.0), prop::array::uniform3(-100.0f64..100.0)),
            8,
        ),
    ) {
        let Ok(leg) = Leg::new(params) else { return Ok(()) };
        let b = leg.dynamics_bounds();
        prop_assert!(b.lambda_max <= MAX_INERTIA && b.coriolis <= MAX_CORIOLIS);
        prop_assert!(b.gravity <= MAX_GRAVITY_TORQUE);
        prop_assert!(b.lambda_min >= MIN_INERTIA && b.condition() <= max_condition::<f64>());
        let slack = 1.0 + 1e-9;
        for (q, qd) in qs {
            let (q, qd) = (Vector3::from(q), Vector3::from(qd));
            let e = SymmetricEigen::new(leg.mass_matrix(&q)).eigenvalues;
            // Both the eigensolver and the bound's determinant round to within a few ε of
            // λ_max in absolute terms (which the κ limit keeps below 1 % of λ_min).
            let rounding = 64.0 * f64::EPSILON * b.lambda_max;
            prop_assert!(e.min() >= b.lambda_min - rounding, "λ_min {} < {}", e.min(), b.lambda_min);
            prop_assert!(e.max() <= b.lambda_max * slack, "λ_max {} > {}", e.max(), b.lambda_max);
            let cqd = leg.coriolis_torque(&q, &qd);
            prop_assert!(max_abs(&cqd) <= b.coriolis * max_abs(&qd).powi(2) * slack + 1e-12);
            prop_assert!(max_abs(&leg.gravity_torque(&q)) <= b.gravity * slack + 1e-12);
            // Within 10¹⁰ N m at up to 100 rad/s, and forward dynamics is finite.
            prop_assert!(max_abs(&cqd) <= 1e10);
            for model in Model::ALL {
                let qdd = leg.forward_dynamics(&q, &qd, &Vector3::repeat(10.0), None, model);
                prop_assert!(qdd.iter().all(|x| x.is_finite()), "{model}: {qdd:?}");
            }
        }
    }

    /// Most legs of the spread are legs (the check is not refusing by default).
    #[test]
    fn ordinary_legs_are_accepted(params in wide_leg_params()) {
        let small = params.m1.max(params.m2).max(params.m3) <= 100.0
            && params.a2.max(params.a3).max(params.d1) <= 3.0
            && params.r3 > 0.1 * params.a3
            && params.inertia3.y > 0.0;
        if small {
            prop_assert!(Leg::new(params).is_ok(), "{params:?}: {:?}", Leg::new(params).err());
        }
    }
}

#[test]
fn friction_that_overflows_the_dynamics_is_refused_naming_the_field() {
    // 10³⁰⁷ N m s/rad at 100 rad/s is 10³⁰⁹ N m: forward dynamics would be infinite.
    assert_eq!(
        out_of_range_name(with(|p| p.viscous = Vector3::new(0.0, 1e307, 0.0))),
        "viscous"
    );
    assert_eq!(
        out_of_range_name(with(|p| p.coulomb = Vector3::new(0.0, 0.0, f64::MAX))),
        "coulomb"
    );
    // The largest accepted coefficients keep forward dynamics finite in f32 at the
    // envelope's edge (100 rad/s, 10¹⁰ N m).
    let mut p = LegParams::<f32>::paper_default();
    p.viscous = Vector3::repeat(MAX_VISCOUS as f32);
    p.coulomb = Vector3::repeat(MAX_COULOMB_TORQUE as f32);
    let leg = Leg::new(p).unwrap();
    let (q, qd, u) = (
        Vector3::new(0.3f32, -0.4, 1.2),
        Vector3::new(100.0f32, -100.0, 100.0),
        Vector3::repeat(1e10f32),
    );
    for model in Model::ALL {
        let qdd = leg.forward_dynamics(&q, &qd, &u, None, model);
        assert!(qdd.iter().all(|x| x.is_finite()), "{model}: {qdd:?}");
    }
    assert!(with(|p| p.viscous = Vector3::repeat(MAX_VISCOUS * 1.01)).is_err());
    assert!(with(|p| p.coulomb = Vector3::repeat(MAX_COULOMB_TORQUE * 1.01)).is_err());
}
