//! Monte Carlo: reproducible bit for bit, and drawing within Table 1's tolerances.

use indicatif::ProgressBar;
use leg_dynamics::LegParams;
use leg_dynamics::control::PdGains;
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

#[test]
fn same_seed_gives_identical_results_on_any_thread_count() {
    let one = run_on_threads(1, 42);
    let two = run_on_threads(2, 42);
    assert_eq!(one, two, "bit-for-bit equal");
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
}
