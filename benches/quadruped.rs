//! Criterion benchmarks of the quadruped's statics: force distribution over four stance
//! feet (exact cone and pyramid) and the load margin, on the preset standing level.
//!
//! `cargo bench -p quadleg-benches --bench quadruped`; results in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, KneeBend, Quadruped};
use leg_sim::forces::{ConeModel, distribute, load_margin, stance_problem};

fn forces(c: &mut Criterion) {
    let quad = Quadruped::<f64>::preset().expect("the preset is valid");
    let pose = BodyPose::new(
        Vector3::new(0.01, -0.01, -0.11),
        Vector3::new(0.05, 0.0, 0.1),
    );
    let feet = quad.nominal_feet(&BodyPose::level(Vector3::new(0.0, 0.0, -0.11)));
    let q = quad
        .stance_ik(&pose, &feet, KneeBend::Positive)
        .expect("the pose is reachable");
    let problem =
        stance_problem(&quad, &pose, &q, [true; 4], Vector3::zeros()).expect("the pose is finite");
    let mut group = c.benchmark_group("forces");
    group.bench_function("stance_problem", |b| {
        b.iter(|| stance_problem(&quad, black_box(&pose), &q, [true; 4], Vector3::zeros()))
    });
    for (name, cone) in [
        ("exact", ConeModel::Exact),
        ("pyramid4", ConeModel::Pyramid(4)),
    ] {
        group.bench_function(format!("distribute_four_feet_{name}"), |b| {
            b.iter(|| distribute(black_box(&problem), cone))
        });
    }
    group.bench_function("load_margin_four_feet_exact", |b| {
        b.iter(|| load_margin(black_box(&problem), ConeModel::Exact))
    });
    group.finish();
}

criterion_group!(benches, forces);
criterion_main!(benches);
