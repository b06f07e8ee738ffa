//! Criterion benchmarks of the quadruped: inverse kinematics and the force polytope of one
//! leg, force distribution over four stance feet (exact cone and pyramid; standing, where
//! the answer is closed-form, and under a side load, where the solver runs) and the load
//! margin, and the kinematic and static workspaces over grids of body positions.
//!
//! `cargo bench -p quadleg-benches --bench quadruped`; results in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use indicatif::ProgressBar;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, KneeBend, Quadruped};
use leg_sim::forces::{ConeModel, Load, distribute, load_margin, stance_problem};
use leg_sim::workspace::kinematic::robot_workspace;
use leg_sim::workspace::statics::static_workspace;
use leg_sim::workspace::{Grid, nominal_pose};

fn leg(c: &mut Criterion) {
    let quad = Quadruped::<f64>::preset().expect("the preset is valid");
    let leg = quad.leg();
    let q = Vector3::new(0.1, -0.2, 1.4);
    let foot = leg.forward_kinematics(&q);
    let limit = leg.params().torque_limit;
    let mut group = c.benchmark_group("quadruped_leg");
    group.bench_function("inverse_kinematics", |b| {
        b.iter(|| leg.inverse_kinematics(black_box(&foot), KneeBend::Positive))
    });
    group.bench_function("force_polytope", |b| {
        b.iter(|| leg.force_polytope(black_box(&q), &limit))
    });
    group.bench_function("static_torque", |b| {
        b.iter(|| leg.static_torque(black_box(&q), &Vector3::new(1.0, 2.0, -40.0)))
    });
    group.finish();
}

fn workspaces(c: &mut Criterion) {
    let quad = Quadruped::<f64>::preset().expect("the preset is valid");
    let pose = nominal_pose(&quad);
    let feet = quad.nominal_feet(&pose);
    let hidden = ProgressBar::hidden();
    let mut group = c.benchmark_group("workspace");
    group.sample_size(10);
    let grid = Grid::new([-0.15, -0.15, -0.26], [0.15, 0.15, 0.02], [100, 100, 100])
        .expect("a valid grid");
    group.bench_function("robot_kinematic_1e6_poses", |b| {
        b.iter(|| robot_workspace(&quad, &feet, black_box(&grid), &[0.0], &hidden))
    });
    // 10⁴ body positions over the box around the nominal stance (about 80 % reachable).
    let grid =
        Grid::new([-0.06, -0.06, -0.14], [0.06, 0.06, -0.08], [25, 25, 16]).expect("a valid grid");
    group.bench_function("static_1e4_poses_exact", |b| {
        b.iter(|| static_workspace(&quad, &feet, black_box(&grid), ConeModel::Exact, &hidden))
    });
    group.finish();
}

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
        stance_problem(&quad, &pose, &q, [true; 4], Load::NONE).expect("the pose is finite");
    let mut group = c.benchmark_group("forces");
    group.bench_function("stance_problem", |b| {
        b.iter(|| stance_problem(&quad, black_box(&pose), &q, [true; 4], Load::NONE))
    });
    for (name, cone) in [
        ("exact", ConeModel::Exact),
        ("pyramid4", ConeModel::Pyramid(4)),
    ] {
        group.bench_function(format!("distribute_four_feet_{name}"), |b| {
            b.iter(|| distribute(black_box(&problem), cone))
        });
    }
    // A side load at which torques and friction bind: no closed form, the solver's path.
    let side = stance_problem(
        &quad,
        &pose,
        &q,
        [true; 4],
        Load::force(Vector3::new(44.0, -26.4, 0.0)),
    )
    .expect("the pose is finite");
    for (name, cone) in [
        ("exact", ConeModel::Exact),
        ("pyramid4", ConeModel::Pyramid(4)),
    ] {
        let d = distribute(&side, cone).expect("a solvable problem");
        assert!(d.feasible && d.iterations > 0, "{d:?}");
        group.bench_function(format!("distribute_four_feet_side_load_{name}"), |b| {
            b.iter(|| distribute(black_box(&side), cone))
        });
    }
    group.bench_function("load_margin_four_feet_exact", |b| {
        b.iter(|| load_margin(black_box(&problem), ConeModel::Exact))
    });
    group.finish();
}

criterion_group!(benches, leg, forces, workspaces);
criterion_main!(benches);
