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

mod common;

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

/// The condition limit is `1/(256 ε)` of the scalar the leg is built in, and it is enforced
/// at that value: a leg whose bound of κ lies between `1/(256 ε)` and `1/ε` is refused, one
/// just below it accepted. A featherweight shank (10 µg) under a heavy hip yaw (inertia1)
/// puts κ where it is wanted.
#[test]
fn the_condition_limit_is_one_over_256_epsilon() {
    let shank = |yaw_inertia: f64| {
        let mut p = LegParams::paper_default();
        p.m3 = 1e-8;
        p.inertia3 = Vector3::zeros();
        p.inertia1 = Vector3::repeat(yaw_inertia);
        p
    };
    let limit = 1.0 / (256.0 * f64::EPSILON);
    assert_eq!(max_condition::<f64>(), limit);
    let accepted = Leg::new(shank(10.0)).expect("κ within the limit");
    let kappa = accepted.dynamics_bounds().condition();
    assert!(kappa > 1e-3 * limit && kappa <= limit, "{kappa:e}");
    // A hundred times the yaw inertia: κ a hundred times larger, past the limit, not past 1/ε.
    match Leg::new(shank(1000.0)) {
        Err(LegError::IllConditionedMassMatrix {
            block: "pitch",
            lambda_min,
            lambda_max,
            limit: reported,
            ..
        }) => {
            assert_eq!(reported, limit);
            let refused = lambda_max / lambda_min;
            assert!(
                refused > limit && refused < 1.0 / f64::EPSILON,
                "{refused:e}"
            );
            assert!(
                lambda_min >= MIN_INERTIA,
                "refused for its condition, not its size"
            );
        }
        other => panic!("expected the condition to refuse it, got {other:?}"),
    }
    // In f32 the limit is 1/(256 ε₃₂) ≈ 3.3·10⁴: the paper's leg (κ ≤ 72) passes, a leg
    // with a 1 g shank and a heavy yaw does not, which f64 accepts.
    let limit32 = 1.0 / (256.0 * f32::EPSILON);
    assert_eq!(max_condition::<f32>(), limit32);
    let mut heavy = LegParams::<f32>::paper_default();
    heavy.m3 = 1e-3;
    heavy.inertia3 = Vector3::zeros();
    heavy.inertia1 = Vector3::repeat(1.0);
    match Leg::new(heavy) {
        Err(LegError::IllConditionedMassMatrix {
            lambda_min,
            lambda_max,
            limit,
            ..
        }) => {
            assert_eq!(limit, f64::from(limit32));
            let refused = lambda_max / lambda_min;
            assert!(
                refused > limit && refused < 1.0 / f64::from(f32::EPSILON),
                "{refused:e}"
            );
        }
        other => panic!("expected f32 to refuse it, got {other:?}"),
    }
    let mut same = LegParams::<f64>::paper_default();
    same.m3 = 1e-3;
    same.inertia3 = Vector3::zeros();
    same.inertia1 = Vector3::repeat(1.0);
    assert!(
        Leg::new(same).is_ok(),
        "f64 keeps 8 bits of this leg's solve"
    );
}

/// Extremes of D's eigenvalues over a grid of (q2, q3) (D does not depend on q1).
fn sampled_eigenvalues(leg: &Leg<f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for i in 0..=120 {
        for j in 0..=120 {
            let angle = |k: i32| -std::f64::consts::PI + std::f64::consts::PI * f64::from(k) / 60.0;
            let e = SymmetricEigen::new(leg.mass_matrix(&Vector3::new(0.0, angle(i), angle(j))))
                .eigenvalues;
            lo = lo.min(e.min());
            hi = hi.max(e.max());
        }
    }
    (lo, hi)
}

/// Each closed-form bound is attained where the module says it is, on a leg built so that
/// it is the one that binds; so a bound that is off by a term fails here even where it
/// stays a valid bound.
#[test]
fn each_eigenvalue_bound_is_attained_on_a_leg_where_it_binds() {
    // The yaw entry's least value: links flatter across than along (D11 least with both
    // links level), with armature on the pitch joints so that the pitch block does not bind.
    let yaw_min_leg = Leg::new(LegParams {
        armature: Vector3::new(0.0, 0.01, 0.01),
        ..common::flat_links()
    })
    .unwrap();
    let (lo, _) = sampled_eigenvalues(&yaw_min_leg);
    let b = yaw_min_leg.dynamics_bounds();
    assert!(
        b.lambda_min <= lo && b.lambda_min > lo * (1.0 - 1e-4),
        "{} against {lo}",
        b.lambda_min
    );
    // The yaw entry's largest value: a heavy hip (inertia1), both links level and stretched.
    let yaw_max_leg = Leg::new(LegParams {
        inertia1: Vector3::repeat(1.0),
        ..LegParams::paper_default()
    })
    .unwrap();
    let (_, hi) = sampled_eigenvalues(&yaw_max_leg);
    let b = yaw_max_leg.dynamics_bounds();
    assert!(
        b.lambda_max >= hi && b.lambda_max < hi * (1.0 + 1e-12),
        "{} against {hi}",
        b.lambda_max
    );
    // The pitch block with a geared knee (armature on joint 3, so that D33 ≠ D23 at
    // c3 = 0 and the determinant differs between the stretched and the folded knee): the
    // bound `min(Δ(1), Δ(−1)) / trace` stays below every sampled eigenvalue and within a
    // factor of four of the least.
    for knee in [1e-3, 1e-2, 1e-1] {
        let leg = Leg::new(LegParams {
            armature: Vector3::new(0.05, 0.0, knee),
            m3: 1.0,
            ..LegParams::paper_default()
        })
        .unwrap();
        let (lo, hi) = sampled_eigenvalues(&leg);
        let b = leg.dynamics_bounds();
        assert!(
            b.lambda_min <= lo && b.lambda_min > 0.25 * lo,
            "{knee}: {} against {lo}",
            b.lambda_min
        );
        assert!(b.lambda_max >= hi, "{knee}: {} against {hi}", b.lambda_max);
    }
}

/// The Coriolis coefficient's limit is enforced at `K_C = 10⁶ N m s²`: `K_C` grows in
/// proportion to the shank's mass (all of its terms but the links' own inertias do), so
/// the mass at which it crosses the limit is found from two legs, and a part per million
/// on either side of it is accepted or refused.
#[test]
fn the_coriolis_limit_is_enforced_at_its_value() {
    let shank = |m3: f64| LegParams {
        m3,
        ..LegParams::paper_default()
    };
    let k = |m3: f64| Leg::new(shank(m3)).unwrap().dynamics_bounds().coriolis;
    let (k1, k2) = (k(1.0), k(2.0));
    let slope = k2 - k1;
    let crossing = 1.0 + (MAX_CORIOLIS - k1) / slope;
    let below = Leg::new(shank(crossing * (1.0 - 1e-6))).expect("K_C just under the limit");
    assert!(below.dynamics_bounds().coriolis <= MAX_CORIOLIS);
    assert!(below.dynamics_bounds().coriolis > MAX_CORIOLIS * (1.0 - 1e-5));
    match Leg::new(shank(crossing * (1.0 + 1e-6))) {
        Err(LegError::DynamicsOutOfRange {
            quantity,
            bound,
            limit,
            ..
        }) => {
            assert!(quantity.starts_with("Coriolis"), "{quantity}");
            assert_eq!(limit, MAX_CORIOLIS);
            assert!(
                bound > MAX_CORIOLIS && bound < MAX_CORIOLIS * (1.0 + 1e-5),
                "{bound}"
            );
        }
        other => panic!("expected the Coriolis limit to refuse it, got {other:?}"),
    }
}

/// `K_C` is a bound, and not a careless one: within 40 times the largest
/// `|C(q, q̇) q̇|_∞ / |q̇|²_∞` sampled (20–25 times on these legs: the Christoffel sum
/// `27B/2` counts every term at its worst at once).
#[test]
fn the_coriolis_coefficient_is_within_a_small_factor_of_the_sampled_worst() {
    let legs = [
        LegParams::paper_default(),
        LegParams {
            m3: 5.0,
            ..LegParams::paper_default()
        },
        LegParams {
            r2: 0.0,
            inertia2: Vector3::new(2e-3, 1e-3, 1e-3),
            ..LegParams::paper_default()
        },
    ];
    // A fixed xorshift stream: the same samples every run.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = move |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for p in legs {
        let leg = Leg::new(p).unwrap();
        let k_c = leg.dynamics_bounds().coriolis;
        let mut worst = 0.0_f64;
        for _ in 0..20_000 {
            let pi = std::f64::consts::PI;
            let q = Vector3::new(uniform(-pi, pi), uniform(-pi, pi), uniform(-pi, pi));
            let qd = Vector3::new(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0));
            let c = leg.coriolis_matrix(&q, &qd) * qd;
            worst = worst.max(c.amax() / (qd.amax() * qd.amax()));
        }
        assert!(
            k_c >= worst && k_c <= 40.0 * worst,
            "K_C {k_c} against {worst}"
        );
    }
}

/// A gravity torque out of range names `gravity` when gravity is what is furthest from the
/// paper's scale (its |g|₁ against 9.81 m/s²), whichever way it points: along two axes
/// equally or not at all equally, along one, along three; on a thigh of a tonne, 10³ times
/// the paper's, so that a gravity misjudged names `m2` instead.
#[test]
fn an_excessive_gravity_is_named_whichever_way_it_points() {
    for gravity in [
        Vector3::new(3e8, 3e8, 0.0),
        Vector3::new(3e8, 1e-9, 0.0),
        Vector3::new(0.0, 1e-9, 3e8),
        Vector3::new(0.0, -2e8, 2e8),
        Vector3::new(-1e8, 1e8, 1e8),
    ] {
        let name = out_of_range_name(with(|p| {
            p.gravity = gravity;
            p.m2 = 900.0;
        }));
        assert_eq!(name, "gravity", "{gravity}");
    }
    // Gravity a thousand times the Earth's on a 100 kg hip 500 m above the thigh: the
    // length is the furthest from the paper's scale (5·10³ against 10³ and 10²).
    let name = out_of_range_name(with(|p| {
        p.gravity = Vector3::new(0.0, 0.0, 9.81e3);
        p.m1 = 100.0;
        p.d1 = 500.0;
    }));
    assert_eq!(name, "d1");
    // A leg 10⁷ times the paper's mass names the heaviest link under a normal gravity.
    assert_eq!(out_of_range_name(with(|p| p.m2 = 9e7)), "m2");
    assert_eq!(
        out_of_range_name(with(|p| {
            p.a3 = 4e7;
            p.r3 = 0.0;
        })),
        "a3"
    );
}

/// A mass matrix out of range names the link whose inertia is the largest in total, not
/// the one with the largest single moment: inertia1's 2·10⁷ kg m² in two moments against
/// inertia2's 1.5·10⁷ in three.
#[test]
fn an_excessive_inertia_is_named_by_its_total() {
    let name = out_of_range_name(with(|p| {
        p.inertia1 = Vector3::new(1e7, 1e-9, 1e7);
        p.inertia2 = Vector3::repeat(5e6);
    }));
    assert_eq!(name, "inertia1");
    let name = out_of_range_name(with(|p| {
        p.inertia1 = Vector3::repeat(5e6);
        p.inertia3 = Vector3::new(1e-9, 1e7, 1e7);
    }));
    assert_eq!(name, "inertia3");
    // The point masses' terms, m2 r2² and m3 (a2 + r3)², against a heavy hip: a thigh of
    // 10⁸ kg with its centre 6 cm out (3.6·10⁵ kg m²) does not outweigh 1.5·10⁷ kg m² of
    // hip, a shank of 10⁹ kg reaching 16 cm (2.6·10⁷ kg m²) does.
    let heavy_hip = |p: &mut LegParams<f64>| p.inertia1 = Vector3::repeat(5e6);
    let name = out_of_range_name(with(|p| {
        heavy_hip(p);
        p.m2 = 1e8;
    }));
    assert_eq!(name, "inertia1");
    let name = out_of_range_name(with(|p| {
        heavy_hip(p);
        p.m3 = 1e9;
    }));
    assert_eq!(name, "m3");
    // Nor does a shank of 10⁸ kg (2.6·10⁶ kg m²), nor the thigh of 10⁸ kg against a lighter
    // hip of 3·10⁶ kg m²: each term squares its lever arm.
    let name = out_of_range_name(with(|p| {
        heavy_hip(p);
        p.m3 = 1e8;
    }));
    assert_eq!(name, "inertia1");
    let name = out_of_range_name(with(|p| {
        p.inertia1 = Vector3::repeat(1e6);
        p.m2 = 1e8;
    }));
    assert_eq!(name, "inertia1");
    // A light thigh on a 3 km lever: the lever arm, not the 5 kg, is what is out of scale.
    let name = out_of_range_name(with(|p| {
        p.a2 = 3000.0;
        p.r2 = 3000.0;
        p.m2 = 5.0;
    }));
    assert_eq!(name, "r2");
}
