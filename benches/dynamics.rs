//! Criterion benchmarks of leg-dynamics, in f64 and f32: each algorithm on one state of the
//! paper's leg, the full against the simplified model, and each controller's step.
//!
//! `cargo bench -p quadleg-benches --bench dynamics`; results and their reading are in
//! BENCHMARKS.md.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, Controller, Feedforward, FootReference, Impedance,
    ImpedanceFeedforward, ImpedanceGains, JointReference, JointState, Pd, PdGains, PdGravity,
};
use leg_dynamics::lanes::to_lanes;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegLanes, Model, Real};
use quadleg_benches::{naive, sample_state};

fn algorithms<T: Real>(c: &mut Criterion, scalar: &str) {
    // Opaque to the optimiser, as a leg loaded from configuration would be: no parameter is
    // folded into the code.
    let leg = black_box(Leg::<T>::paper_default());
    let [q, qd, tau, qdd] = sample_state::<T>();
    let mut group = c.benchmark_group(format!("{scalar}/algorithms"));
    // What every quantity pays first: `Leg::at` evaluates the sines and cosines of the two
    // pitch angles (the crate's own kernel, one two-lane pass), and those of the yaw angle
    // only when a quantity reads them. Against it, the platform's functions on the same two.
    group.bench_function("leg_at_pitch_sin_cos", |b| b.iter(|| leg.at(black_box(&q))));
    group.bench_function("trig_platform_sin_cos2", |b| {
        b.iter(|| {
            let x = black_box([q.y, q.z]);
            x.map(|v| (v.sin(), v.cos()))
        })
    });
    group.bench_function("forward_kinematics", |b| {
        b.iter(|| leg.forward_kinematics(black_box(&q)))
    });
    group.bench_function("jacobian", |b| b.iter(|| leg.jacobian(black_box(&q))));
    group.bench_function("mass_matrix", |b| b.iter(|| leg.mass_matrix(black_box(&q))));
    group.bench_function("coriolis_matrix", |b| {
        b.iter(|| leg.coriolis_matrix(black_box(&q), black_box(&qd)))
    });
    group.bench_function("coriolis_torque", |b| {
        b.iter(|| leg.coriolis_torque(black_box(&q), black_box(&qd)))
    });
    group.bench_function("gravity_torque", |b| {
        b.iter(|| leg.gravity_torque(black_box(&q)))
    });
    for (name, model) in [("full", Model::Full), ("simplified", Model::Simplified)] {
        group.bench_function(format!("forward_dynamics_{name}"), |b| {
            b.iter(|| {
                leg.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau), None, model)
            })
        });
        group.bench_function(format!("inverse_dynamics_{name}"), |b| {
            b.iter(|| {
                leg.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd), None, model)
            })
        });
    }
    lanes_bench::<T, 2>(&mut group, &leg, [q, qd, tau]);
    lanes_bench::<T, 4>(&mut group, &leg, [q, qd, tau]);
    lanes_bench::<T, 6>(&mut group, &leg, [q, qd, tau]);
    group.bench_function("all_of_d_c_g_j_one_configuration", |b| {
        b.iter(|| {
            let at = leg.at(black_box(&q));
            (
                at.mass_matrix(),
                at.coriolis_matrix(&qd),
                at.gravity_torque(),
                at.jacobian(),
            )
        })
    });
    group.finish();
}

/// The naive closed form of [`quadleg_benches::naive`] on the same state (f64 only): what
/// the speed targets are set against.
fn naive_baseline(c: &mut Criterion) {
    let params = black_box(*Leg::<f64>::paper_default().params());
    let [q, qd, tau, _] = sample_state::<f64>();
    let mut group = c.benchmark_group("f64/algorithms");
    for (name, model) in [("full", Model::Full), ("simplified", Model::Simplified)] {
        group.bench_function(format!("forward_dynamics_naive_{name}"), |b| {
            b.iter(|| {
                naive::forward_dynamics(
                    &params,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    model,
                )
            })
        });
    }
    group.finish();
}

/// Forward dynamics of `N` states in lockstep, half of the lanes full and half simplified,
/// as the study advances its runs: the time per call divided by `N` is the cost of a state.
fn lanes_bench<T: Real, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    leg: &Leg<T>,
    [q, qd, tau]: [Vector3<T>; 3],
) {
    let models = core::array::from_fn(|i| [Model::Full, Model::Simplified][i % 2]);
    let lanes = black_box(LegLanes::<T, N>::splat(leg, models));
    let spread = |v: Vector3<T>| core::array::from_fn(|i| v * T::cast_f64(1.0 + 0.01 * i as f64));
    let (q, qd, tau) = (
        to_lanes(&spread(q)),
        to_lanes(&spread(qd)),
        to_lanes(&spread(tau)),
    );
    group.bench_function(format!("forward_dynamics_{N}_lanes"), |b| {
        b.iter(|| lanes.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
    });
}

/// One controller's step, monomorphised so that the law inlines as it would in firmware.
fn step<T: Real, C: Controller<T>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    controller: &C,
    state: &JointState<T>,
    reference: &JointReference<T>,
) {
    group.bench_function(name, |b| {
        b.iter(|| controller.torque(black_box(state), black_box(reference)))
    });
}

fn controllers<T: Real>(c: &mut Criterion, scalar: &str) {
    let leg = black_box(Leg::<T>::paper_default());
    let gains = black_box(PdGains::<T>::paper_default());
    let ct_gains = black_box(ComputedTorqueGains::<T>::comparison_default());
    let [q, qd, _, qdd] = sample_state::<T>();
    let state = JointState { q, qd };
    let reference = JointReference {
        q: q * T::cast_f64(1.1),
        qd: qd * T::cast_f64(0.5),
        qdd,
    };
    let (s, r) = (&state, &reference);
    let mut group = c.benchmark_group(format!("{scalar}/controllers"));
    step(&mut group, "pd", &Pd::new(&leg, gains), s, r);
    // The law alone, no guard and no saturation: what the guard costs on top of it.
    group.bench_function("pd_law_unguarded", |b| {
        b.iter(|| gains.pd_torque(black_box(s), black_box(r)))
    });
    for (name, model) in [("full", Model::Full), ("simplified", Model::Simplified)] {
        step(
            &mut group,
            &format!("pd_gravity_{name}"),
            &PdGravity::new(&leg, model, gains),
            s,
            r,
        );
        step(
            &mut group,
            &format!("feedforward_{name}"),
            &Feedforward::new(&leg, model, gains),
            s,
            r,
        );
        let computed = ComputedTorque::new(&leg, model, ct_gains);
        step(
            &mut group,
            &format!("computed_torque_{name}"),
            &computed,
            s,
            r,
        );
        // Cartesian impedance with gravity compensation and a stance force (issue 13's
        // target: 40 ns for a host f64 step).
        let stance = ImpedanceGains::new(
            Vector3::repeat(T::cast_f64(800.0)),
            Vector3::repeat(T::cast_f64(20.0)),
            ImpedanceFeedforward::Gravity,
            Vector3::repeat(T::cast_f64(0.5)),
        )
        .and_then(|g| g.with_foot_force(Vector3::new(T::zero(), T::zero(), T::cast_f64(-30.0))))
        .expect("valid gains");
        let impedance = Impedance::new(&leg, model, stance);
        step(&mut group, &format!("impedance_{name}"), &impedance, s, r);
        // Toward a foot reference given in H: no FK(q_d), no J(q_d) q̇_d.
        let wanted = leg.at(&r.q);
        let foot = FootReference {
            position: wanted.forward_kinematics(),
            velocity: wanted.jacobian() * r.qd,
        };
        group.bench_function(format!("impedance_toward_foot_{name}"), |b| {
            b.iter(|| impedance.torque_toward_foot(black_box(s), black_box(&foot)))
        });
        group.bench_function(format!("impedance_law_unguarded_{name}"), |b| {
            b.iter(|| {
                leg_dynamics::control::ControlLaw::torque(
                    impedance.law(),
                    black_box(s),
                    black_box(r),
                )
            })
        });
    }
    group.finish();
}

fn all(c: &mut Criterion) {
    algorithms::<f64>(c, "f64");
    naive_baseline(c);
    algorithms::<f32>(c, "f32");
    controllers::<f64>(c, "f64");
    controllers::<f32>(c, "f32");
}

criterion_group!(benches, all);
criterion_main!(benches);
