//! Monte Carlo: reproducible bit for bit, and drawing within Table 1's tolerances.

use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;

use indicatif::ProgressBar;
use leg_dynamics::control::PdGains;
use leg_dynamics::{Leg, LegParams};
use leg_sim::LoopConfig;
use leg_sim::study::montecarlo::{self, Spread, TABLE1_TOLERANCE, distribution, sample_params};

fn run_on_threads(threads: usize, seed: u64) -> montecarlo::MonteCarlo {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        montecarlo::run(
            6,
            seed,
            Spread::Uniform,
            &PdGains::paper_default(),
            LoopConfig::default(),
            ProgressBar::hidden(),
        )
        .unwrap()
    })
}

/// The six-sample run on one thread, run once for the tests that read it.
fn reference_run() -> &'static montecarlo::MonteCarlo {
    static RUN: OnceLock<montecarlo::MonteCarlo> = OnceLock::new();
    RUN.get_or_init(|| run_on_threads(1, 42))
}

#[test]
fn same_seed_gives_identical_results_on_any_thread_count() {
    let one = reference_run();
    let two = run_on_threads(2, 42);
    assert_eq!(*one, two, "bit-for-bit equal");
    let other = run_on_threads(2, 43);
    assert_ne!(one.samples, other.samples, "another seed draws other legs");
}

#[test]
fn samples_stay_within_the_tolerances() {
    let nominal = LegParams::<f64>::paper_default();
    for spread in [Spread::Uniform, Spread::Normal] {
        let mut a2_factors = Vec::new();
        for i in 0..400 {
            let p = sample_params(7, i, spread).unwrap();
            let f = p.a2 / nominal.a2;
            a2_factors.push(f);
            if spread == Spread::Uniform {
                for (x, x0) in [
                    (p.d1, nominal.d1),
                    (p.a2, nominal.a2),
                    (p.a3, nominal.a3),
                    (p.m1, nominal.m1),
                    (p.m2, nominal.m2),
                    (p.m3, nominal.m3),
                ] {
                    assert!(
                        (x / x0 - 1.0).abs() <= TABLE1_TOLERANCE + 1e-12,
                        "{x} vs {x0}"
                    );
                }
            }
            assert_eq!(p.r2, p.a2 / 2.0, "centre of mass at mid-link");
        }
        let d = distribution(&mut a2_factors).unwrap();
        assert!((d.mean - 1.0).abs() < 0.01, "{spread:?} mean {}", d.mean);
        // Uniform on ±10 %: percentiles at ±9 %; normal with σ = 5 %: at ±8.2 %.
        let expected = if spread == Spread::Uniform {
            0.09
        } else {
            0.082
        };
        assert!(
            (d.p95 - 1.0 - expected).abs() < 0.012,
            "{spread:?} p95 {}",
            d.p95
        );
    }
}

#[test]
fn percentiles_interpolate() {
    let mut v: Vec<f64> = (0..=100).map(f64::from).collect();
    let d = distribution(&mut v).unwrap();
    assert_eq!((d.mean, d.p5, d.p95), (50.0, 5.0, 95.0));
    assert!(distribution(&mut []).is_none());
    // Between samples, in any order: of 0, 10, 20, 30 the 5th percentile is 0.15 of the way
    // from the first to the second, the 95th 0.85 of the way from the third to the fourth.
    let d = distribution(&mut [30.0, 0.0, 20.0, 10.0]).unwrap();
    assert!(
        (d.mean - 15.0).abs() < 1e-12 && (d.p5 - 1.5).abs() < 1e-12,
        "{d:?}"
    );
    assert!((d.p95 - 28.5).abs() < 1e-12, "{d:?}");
    let d = distribution(&mut [-2.0]).unwrap();
    assert_eq!((d.mean, d.p5, d.p95), (-2.0, -2.0, -2.0));
}

/// One number of a leg's parameters.
type Quantity = fn(&LegParams<f64>) -> f64;

/// A drawn leg is one that could be built to Table 1's drawing: links of the drawn lengths
/// with their centres of mass at mid-link, thigh and shank bars of one drawn square section
/// (their moments those of a bar), the hip link's inertia scaled with its mass, and the
/// rest of the paper's leg unchanged. Each index draws its own leg.
#[test]
fn drawn_legs_are_bars_of_one_section() {
    let nominal = LegParams::<f64>::paper_default();
    let legs: Vec<LegParams<f64>> = (0..50)
        .map(|i| sample_params(11, i, Spread::Uniform).unwrap())
        .collect();
    for &p in &legs {
        assert!(Leg::new(p).is_ok());
        assert_eq!((p.r2, p.r3), (p.a2 / 2.0, p.a3 / 2.0));
        // A bar of mass m, length l, section t × t: I_xx = m t²/6, I_yy = I_zz = m (l² + t²)/12.
        let section = |inertia: leg_dynamics::nalgebra::Vector3<f64>, m: f64, l: f64| {
            let t = (6.0 * inertia.x / m).sqrt();
            assert!((inertia.y - m * (l * l + t * t) / 12.0).abs() < 1e-15);
            assert_eq!(inertia.y, inertia.z);
            t
        };
        let (t2, t3) = (
            section(p.inertia2, p.m2, p.a2),
            section(p.inertia3, p.m3, p.a3),
        );
        assert!(
            (t2 - t3).abs() < 1e-12 && (t2 / 0.02 - 1.0).abs() <= 0.1 + 1e-12,
            "{t2} {t3}"
        );
        assert!((p.inertia1 / p.m1 - nominal.inertia1 / nominal.m1).norm() < 1e-15);
        assert_eq!(
            (p.gravity, p.armature, p.viscous, p.torque_limit),
            (
                nominal.gravity,
                nominal.armature,
                nominal.viscous,
                nominal.torque_limit
            )
        );
    }
    let drawn: Vec<_> = legs.iter().map(|p| (p.a2, p.a3, p.m2)).collect();
    for (k, a) in drawn.iter().enumerate() {
        assert!(drawn[..k].iter().all(|b| b != a), "leg {k} drawn twice");
    }
    // Each drawn quantity spreads over the tolerance on its own.
    let quantities: [(&str, Quantity); 6] = [
        ("d1", |p| p.d1),
        ("a2", |p| p.a2),
        ("a3", |p| p.a3),
        ("m1", |p| p.m1),
        ("m2", |p| p.m2),
        ("m3", |p| p.m3),
    ];
    for (name, of) in quantities {
        let factors: Vec<f64> = legs.iter().map(|p| of(p) / of(&nominal)).collect();
        let spread = factors.iter().fold(0.0f64, |m, f| m.max((f - 1.0).abs()));
        assert!(spread > 0.08 && spread <= 0.1 + 1e-12, "{name}: {spread}");
    }
}

/// The summary lists each step's distributions over the samples, in the study's order, a
/// joint that a step does not move having no lag.
#[test]
fn the_summary_is_each_steps_distribution_over_the_samples() {
    let run = reference_run();
    let summary = run.summary();
    assert_eq!((summary.samples, summary.seed), (6, 42));
    assert_eq!(
        (summary.spread, summary.tolerance),
        (Spread::Uniform, TABLE1_TOLERANCE)
    );
    assert_eq!(summary.steps.len(), 6);
    for (i, step) in summary.steps.iter().enumerate() {
        let metrics: Vec<_> = run.samples.iter().map(|s| s[i]).collect();
        assert_eq!(
            (step.manoeuvre, step.step),
            (metrics[0].manoeuvre, metrics[0].step)
        );
        assert_eq!(
            (step.manoeuvre, step.step),
            (i as u32 / 2 + 1, i as u32 % 2 + 1)
        );
        for j in 0..3 {
            let mean = |values: Vec<f64>| values.iter().sum::<f64>() / values.len() as f64;
            let steady = mean(metrics.iter().map(|m| m.steady_state_diff_deg[j]).collect());
            let largest = mean(metrics.iter().map(|m| m.max_abs_diff_deg[j]).collect());
            let d = step.steady_state_diff_deg[j].unwrap();
            assert!((d.mean - steady).abs() < 1e-12 && d.p5 <= d.mean && d.mean <= d.p95);
            assert!((step.max_abs_diff_deg[j].unwrap().mean - largest).abs() < 1e-12);
            let lags: Vec<f64> = metrics.iter().filter_map(|m| m.lag_ms[j]).collect();
            match step.lag_ms[j] {
                Some(d) => assert!((d.mean - mean(lags)).abs() < 1e-12),
                None => assert!(lags.is_empty(), "step {i} joint {j}"),
            }
        }
        assert!(step.lag_ms.iter().any(Option::is_some) && step.lag_ms.iter().any(Option::is_none));
    }
}

/// A cancelled run returns nothing, and one with no samples an empty result.
#[test]
fn a_cancelled_run_returns_nothing() {
    let run = |samples, cancel: bool| {
        montecarlo::run_until(
            samples,
            1,
            Spread::Normal,
            &PdGains::paper_default(),
            LoopConfig::default(),
            ProgressBar::hidden(),
            &AtomicBool::new(cancel),
        )
        .unwrap()
    };
    assert_eq!(run(3, true), None);
    let empty = run(0, false).unwrap();
    assert_eq!(
        (empty.seed, empty.spread, empty.samples.len()),
        (1, Spread::Normal, 0)
    );
}

/// `montecarlo.json` is the summary and `montecarlo.md` its table: a row per step with each
/// joint's mean and percentiles, and "–" for a joint the step does not move.
#[test]
fn the_monte_carlo_files_are_its_summary() {
    use leg_sim::output::{markdown, write_monte_carlo};
    let run = reference_run();
    let summary = run.summary();
    let dir = std::env::temp_dir().join(format!("leg-sim-mc-files-{}", std::process::id()));
    write_monte_carlo(&dir, run).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("montecarlo.json")).unwrap())
            .unwrap();
    assert_eq!(json, serde_json::to_value(&summary).unwrap());
    let md = std::fs::read_to_string(dir.join("montecarlo.md")).unwrap();
    assert_eq!(md, markdown::monte_carlo(&summary));
    assert!(md.contains("6 samples, seed 42, Uniform spread"), "{md}");
    let rows: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| manoeuvre"))
        .collect();
    assert_eq!(rows.len(), 6);
    for (row, step) in rows.iter().zip(&summary.steps) {
        assert!(
            row.starts_with(&format!("| {} | {} | ", step.manoeuvre, step.step)),
            "{row}"
        );
        for d in step
            .steady_state_diff_deg
            .iter()
            .chain(&step.max_abs_diff_deg)
            .flatten()
        {
            assert!(
                row.contains(&format!("{:.2} [{:.2}, {:.2}]", d.mean, d.p5, d.p95)),
                "{row}"
            );
        }
        assert!(row.contains("–"), "an unmoved joint has no lag: {row}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
