//! Any parameters: `Leg::new` refuses them with a typed error, or its leg's dynamics are
//! finite within the documented envelope (|q̇| ≤ 100 rad/s, |u| ≤ 10¹⁰ N m), in f64 and f32,
//! and within the bounds `Leg::dynamics_bounds` states.
#![no_main]

use arbitrary::Arbitrary;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model, Real};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
struct Input {
    /// Read the numbers as factors of 10^±4 on the paper's leg (most such legs are valid)
    /// rather than as raw values (most of which are refused).
    scaled: bool,
    scalars: [f64; 9],
    vectors: [[f64; 3]; 10],
    q: [f64; 3],
    qd: [f64; 3],
    u: [f64; 3],
}

/// `x` folded into [−limit, limit] (NaN to 0), so that the state is within the envelope.
fn fold(x: f64, limit: f64) -> f64 {
    if x.is_finite() { x % limit } else { 0.0 }
}

fn check<T: Real>(input: &Input, cast: impl Fn(f64) -> T) {
    let paper = LegParams::<f64>::paper_default();
    let base_scalars = [
        paper.d1,
        paper.a2,
        paper.a3,
        paper.r2,
        paper.r3,
        paper.m1,
        paper.m2,
        paper.m3,
        paper.friction_smoothing,
    ];
    let base_vectors = [
        paper.inertia1,
        paper.inertia2,
        paper.inertia3,
        paper.gravity,
        Vector3::repeat(1e-4),
        Vector3::repeat(0.01),
        Vector3::repeat(0.01),
        Vector3::repeat(5.0),
        paper.joint_lower,
        paper.joint_upper,
    ];
    let value = |x: f64, base: f64| {
        if input.scaled {
            base * 10f64.powf(fold(x, 4.0))
        } else {
            x
        }
    };
    let scalars: Vec<f64> = input
        .scalars
        .iter()
        .zip(base_scalars)
        .map(|(x, b)| value(*x, b))
        .collect();
    let s = &scalars;
    let v = |i: usize| {
        let raw = input.vectors[i];
        Vector3::new(
            cast(value(raw[0], base_vectors[i].x)),
            cast(value(raw[1], base_vectors[i].y)),
            cast(value(raw[2], base_vectors[i].z)),
        )
    };
    let params = LegParams {
        d1: cast(s[0]),
        a2: cast(s[1]),
        a3: cast(s[2]),
        r2: cast(s[3]),
        r3: cast(s[4]),
        m1: cast(s[5]),
        m2: cast(s[6]),
        m3: cast(s[7]),
        friction_smoothing: cast(s[8]),
        inertia1: v(0),
        inertia2: v(1),
        inertia3: v(2),
        gravity: v(3),
        armature: v(4),
        viscous: v(5),
        coulomb: v(6),
        torque_limit: v(7),
        joint_lower: v(8),
        joint_upper: v(9),
    };
    let Ok(leg) = Leg::new(params) else {
        return;
    };
    let q = Vector3::from(input.q.map(|x| cast(fold(x, 100.0))));
    let qd = Vector3::from(input.qd.map(|x| cast(fold(x, 100.0))));
    let u = Vector3::from(input.u.map(|x| cast(fold(x, 1e10))));
    let b = leg.dynamics_bounds();
    let g = leg.gravity_torque(&q);
    assert!(
        g.iter()
            .all(|x| x.is_finite() && x.abs() <= b.gravity * cast(1.0 + 1e-5))
    );
    let c = leg.coriolis_torque(&q, &qd);
    assert!(c.iter().all(|x| x.is_finite()), "C q̇ {c:?}");
    for model in Model::ALL {
        let qdd = leg.forward_dynamics(&q, &qd, &u, None, model);
        assert!(
            qdd.iter().all(|x| x.is_finite()),
            "{model}: {qdd:?} for {params:?}"
        );
    }
}

fuzz_target!(|input: Input| {
    check::<f64>(&input, |x| x);
    check::<f32>(&input, |x| x as f32);
});
