//! Criterion benchmarks of leg-sim: one RK4 substep of the full plant, the whole
//! `reproduce` computation, and Monte Carlo samples of the paper's study.
//!
//! `cargo bench -p quadleg-benches --bench sim`; results in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use indicatif::ProgressBar;
use leg_dynamics::control::PdGains;
use leg_dynamics::{Leg, Model};
use leg_sim::study::montecarlo::{self, Spread};
use leg_sim::study::paper::{measure_forward_dynamics, study_steps};
use leg_sim::{LoopConfig, Plant, State, paper_study};
use quadleg_benches::sample_state;

fn sim(c: &mut Criterion) {
    let leg = Leg::<f64>::paper_default();
    let [q, qd, tau, _] = sample_state::<f64>();
    let plant = Plant::unloaded(&leg, Model::Full);
    let state = State { q, qd };
    let mut group = c.benchmark_group("sim");
    group.bench_function("rk4_substep_full", |b| {
        b.iter(|| plant.rk4_step(black_box(&state), black_box(&tau), 1e-4))
    });
    group.sample_size(10);
    let gains = PdGains::paper_default();
    // The study and, measured apart from it, the cost of forward dynamics: what
    // `leg-sim reproduce` computes.
    group.bench_function("reproduce_computation", |b| {
        b.iter(|| {
            (
                paper_study(black_box(&leg), &gains, LoopConfig::default()),
                measure_forward_dynamics(black_box(&leg)),
            )
        })
    });
    group.bench_function("study_steps", |b| {
        b.iter(|| study_steps(black_box(&leg), &gains, LoopConfig::default()))
    });
    group.bench_function("montecarlo_100_samples", |b| {
        b.iter(|| {
            montecarlo::run(
                100,
                2007,
                Spread::Uniform,
                &gains,
                LoopConfig::default(),
                ProgressBar::hidden(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, sim);
criterion_main!(benches);
