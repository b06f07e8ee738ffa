//! `LegLanes` against the scalar calls, bit for bit, over every kind of input: angles within
//! and beyond the fast trigonometry's range (1e5 rad for f64, 8192 rad for f32) in any mix
//! across lanes, NaN and ±∞ among angles, velocities and torques, full and simplified lanes,
//! level and tilted gravity, legs with and without friction; in f64 and in f32.

mod common;

use common::*;
use leg_dynamics::lanes::{from_lanes, to_lanes};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegLanes, Model, Real};
use proptest::prelude::*;

/// The fast range's limit (rad) and the three floats either side of it, in f64 (1e5) and
/// in f32 (8192), as the crate documents them.
fn limit_f64() -> [f64; 7] {
    core::array::from_fn(|i| f64::from_bits(1.0e5f64.to_bits() + i as u64 - 3))
}

fn limit_f32() -> [f64; 7] {
    core::array::from_fn(|i| f64::from(f32::from_bits(8192.0f32.to_bits() + i as u32 - 3)))
}

/// An angle (rad) of every kind relative to the fast range `[−limit, limit]`: ordinary,
/// anywhere inside, at the limit and the floats next to it, beyond it (near and far), and
/// non-finite.
fn angle(near_limit: [f64; 7]) -> BoxedStrategy<f64> {
    let limit = near_limit[3];
    let sign = prop_oneof![Just(1.0), Just(-1.0)];
    let magnitude = prop_oneof![
        3 => 0.0f64..4.0,
        2 => 0.0..limit,
        2 => proptest::sample::select(near_limit.to_vec()),
        2 => limit..10.0 * limit,
        1 => 1.0e6f64..1.0e30,
        1 => Just(f64::INFINITY),
        1 => Just(f64::NAN),
    ];
    (sign, magnitude).prop_map(|(s, m)| s * m).boxed()
}

/// A velocity (rad/s) or torque (N m): mostly finite, now and then non-finite or zero.
fn value(scale: f64) -> BoxedStrategy<f64> {
    prop_oneof![
        12 => -scale..scale,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::NAN),
    ]
    .boxed()
}

/// `N` vectors of `component`s (boxed, as are the legs: unboxed, the strategies of a test
/// nest deep enough to overflow a test thread's stack in a debug build).
fn vectors<const N: usize>(
    component: impl Strategy<Value = f64> + Clone + 'static,
) -> BoxedStrategy<[Vector3<f64>; N]> {
    proptest::array::uniform::<_, N>(
        [component.clone(), component.clone(), component]
            .prop_map(|[x, y, z]| Vector3::new(x, y, z)),
    )
    .boxed()
}

fn models<const N: usize>() -> impl Strategy<Value = [Model; N]> {
    proptest::array::uniform::<_, N>(prop_oneof![Just(Model::Full), Just(Model::Simplified)])
}

/// Equal bits, or both NaN.
fn same<T: Real>(a: T, b: T) -> bool {
    let (a, b) = (a.as_f64(), b.as_f64());
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

/// Each lane of `LegLanes::forward_dynamics` against `Leg::forward_dynamics` of the lane.
fn lanes_match_scalar<T: Real, const N: usize>(
    legs: &[Leg<T>; N],
    models: [Model; N],
    [q, qd, tau]: [[Vector3<f64>; N]; 3],
) -> Result<(), TestCaseError> {
    let cast = |v: [Vector3<f64>; N]| v.map(|v| v.map(T::cast_f64));
    let (q, qd, tau) = (cast(q), cast(qd), cast(tau));
    let lanes = LegLanes::new(legs.each_ref(), models);
    let qdd = from_lanes(&lanes.forward_dynamics(&to_lanes(&q), &to_lanes(&qd), &to_lanes(&tau)));
    for i in 0..N {
        let scalar = legs[i].forward_dynamics(&q[i], &qd[i], &tau[i], None, models[i]);
        for j in 0..3 {
            prop_assert!(
                same(qdd[i][j], scalar[j]),
                "lane {} of {}, q̈{}: lanes {:?}, scalar {:?} (q {:?}, q̇ {:?}, τ {:?}, {:?})",
                i,
                N,
                j + 1,
                qdd[i][j],
                scalar[j],
                q[i],
                qd[i],
                tau[i],
                models[i]
            );
        }
    }
    Ok(())
}

fn f32_legs<const N: usize>(legs: &[Leg<f64>; N]) -> Option<[Leg<f32>; N]> {
    let legs = legs.each_ref().map(to_f32);
    if legs.iter().any(Option::is_none) {
        return None;
    }
    Some(legs.map(|l| l.expect("checked")))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn f64_four_lanes(
        legs in proptest::array::uniform4(any_leg()),
        models in models::<4>(),
        q in vectors::<4>(angle(limit_f64())),
        qd in vectors::<4>(value(5.0)),
        tau in vectors::<4>(value(50.0)),
    ) {
        lanes_match_scalar(&legs, models, [q, qd, tau])?;
    }

    #[test]
    fn f64_one_and_three_lanes(
        legs in proptest::array::uniform3(any_leg()),
        models in models::<3>(),
        q in vectors::<3>(angle(limit_f64())),
        qd in vectors::<3>(value(5.0)),
        tau in vectors::<3>(value(50.0)),
    ) {
        lanes_match_scalar(&legs, models, [q, qd, tau])?;
        let one = |v: [Vector3<f64>; 3]| [v[0]];
        lanes_match_scalar(&[legs[0]], [models[0]], [one(q), one(qd), one(tau)])?;
    }

    #[test]
    fn f32_four_lanes(
        legs in proptest::array::uniform4(any_leg()),
        models in models::<4>(),
        q in vectors::<4>(angle(limit_f32())),
        qd in vectors::<4>(value(5.0)),
        tau in vectors::<4>(value(50.0)),
    ) {
        let legs = f32_legs(&legs);
        prop_assume!(legs.is_some());
        lanes_match_scalar(&legs.expect("assumed"), models, [q, qd, tau])?;
    }

    #[test]
    fn f32_one_and_three_lanes(
        legs in proptest::array::uniform3(any_leg()),
        models in models::<3>(),
        q in vectors::<3>(angle(limit_f32())),
        qd in vectors::<3>(value(5.0)),
        tau in vectors::<3>(value(50.0)),
    ) {
        let legs = f32_legs(&legs);
        prop_assume!(legs.is_some());
        let legs = legs.expect("assumed");
        lanes_match_scalar(&legs, models, [q, qd, tau])?;
        let one = |v: [Vector3<f64>; 3]| [v[0]];
        lanes_match_scalar(&[legs[0]], [models[0]], [one(q), one(qd), one(tau)])?;
    }
}

/// The cases the old all-lanes decision got wrong, pinned: one lane beyond the fast range
/// used to send every lane to the platform's functions, and a NaN yaw angle or a −0 in a
/// level lane leaked through the tilted lanes' gravity.
#[test]
fn one_lane_beyond_the_range_leaves_the_others_on_the_kernel() {
    let level = Leg::<f64>::paper_default();
    let tilted = Leg::new(leg_dynamics::LegParams {
        gravity: Vector3::new(2.0, -1.0, 9.5),
        ..*level.params()
    })
    .expect("valid");
    let q = [
        Vector3::new(0.3, 0.7, 1.1),
        Vector3::new(2.0e5, -0.4, 3.0e9),
        Vector3::new(f64::NAN, 0.2, 0.9),
        Vector3::new(-1.0e5, 1.0e5, f64::INFINITY),
    ];
    let qd = [Vector3::new(0.5, -1.0, 2.0); 4];
    let tau = [Vector3::new(0.1, -0.2, 0.3); 4];
    let legs = [tilted, tilted, level, tilted];
    let models = [Model::Full, Model::Full, Model::Full, Model::Simplified];
    lanes_match_scalar(&legs, models, [q, qd, tau]).expect("lanes equal scalar calls");
    // Lane 0 is the kernel's: finite, and the same as a lane alone.
    let alone = legs[0].forward_dynamics(&q[0], &qd[0], &tau[0], None, models[0]);
    assert!(alone.iter().all(|x| x.is_finite()));
    // The level lane ignores its NaN yaw angle, as its scalar call does.
    let level_alone = legs[2].forward_dynamics(&q[2], &qd[2], &tau[2], None, models[2]);
    assert!(level_alone.iter().all(|x| x.is_finite()));
}
