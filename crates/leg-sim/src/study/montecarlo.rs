//! Monte Carlo over Table 1's ± 10 % tolerances: how the paper's results spread over the legs
//! that could be built to its drawing.

use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use leg_dynamics::control::PdGains;
use leg_dynamics::{Leg, LegError, LegParams, bar_inertia};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use crate::simulate::LoopConfig;
use crate::study::study_steps;

/// How a toleranced parameter is drawn around its nominal value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Spread {
    /// Uniform over `nominal · (1 ± tolerance)`.
    #[default]
    Uniform,
    /// Normal with mean `nominal` and standard deviation `nominal · tolerance / 2`, so that
    /// ± tolerance is the 95 % range.
    Normal,
}

/// Table 1's relative tolerance on every dimension, mass and load.
pub const TABLE1_TOLERANCE: f64 = 0.10;

/// The study's metrics of one sample, in the order of the study's six steps.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleMetrics {
    /// Per step: steady-state difference per joint (deg).
    pub steady_state_diff_deg: Vec<[f64; 3]>,
    /// Per step: largest difference per joint (deg).
    pub max_abs_diff_deg: Vec<[f64; 3]>,
    /// Per step: 90 % lag per joint (ms), `None` where the joint does not move.
    pub lag_ms: Vec<[Option<f64>; 3]>,
}

/// Mean and the 5th and 95th percentiles of one metric over the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distribution3 {
    /// Mean.
    pub mean: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// A Monte Carlo run's result: the per-sample metrics and their distributions per step and
/// joint.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// The seed.
    pub seed: u64,
    /// How parameters were drawn.
    pub spread: Spread,
    /// One entry per sample, in sample order.
    pub samples: Vec<SampleMetrics>,
}

/// The leg of sample `index` of the run with `seed`: lengths (`d1`, `a2`, `a3`, centres of
/// mass at mid-link), link thickness and each link's mass drawn within Table 1's ± 10 %;
/// inertias of links 2 and 3 recomputed as bars of the drawn size, link 1's scaled with its
/// mass. Each sample has its own random stream, so results do not depend on scheduling.
///
/// # Errors
/// A [`LegError`] if a drawn leg is invalid (possible only for a normal spread's far tails).
pub fn sample_params(seed: u64, index: u64, spread: Spread) -> Result<LegParams<f64>, LegError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let normal = Normal::new(0.0, TABLE1_TOLERANCE / 2.0).expect("positive standard deviation");
    let mut factor = || match spread {
        Spread::Uniform => 1.0 + rng.random_range(-TABLE1_TOLERANCE..=TABLE1_TOLERANCE),
        Spread::Normal => 1.0 + normal.sample(&mut rng),
    };
    let nominal = LegParams::<f64>::paper_default();
    let (d1, a2, a3, t) = (
        nominal.d1 * factor(),
        nominal.a2 * factor(),
        nominal.a3 * factor(),
        0.02 * factor(),
    );
    let (f1, f2, f3) = (factor(), factor(), factor());
    let (m1, m2, m3) = (nominal.m1 * f1, nominal.m2 * f2, nominal.m3 * f3);
    let params = LegParams {
        d1,
        a2,
        a3,
        r2: a2 / 2.0,
        r3: a3 / 2.0,
        m1,
        m2,
        m3,
        inertia1: nominal.inertia1 * f1,
        inertia2: bar_inertia(m2, a2, t),
        inertia3: bar_inertia(m3, a3, t),
        ..nominal
    };
    params.validate()?;
    Ok(params)
}

/// Runs the paper's study on `samples` legs drawn with `seed`, in parallel, showing
/// `progress` (a hidden bar for none).
///
/// # Errors
/// The first invalid drawn leg's error, with its sample index.
pub fn run(
    samples: usize,
    seed: u64,
    spread: Spread,
    gains: &PdGains<f64>,
    config: LoopConfig,
    progress: ProgressBar,
) -> Result<MonteCarlo, (usize, LegError)> {
    let results: Vec<Result<SampleMetrics, (usize, LegError)>> = (0..samples)
        .into_par_iter()
        .progress_with(progress)
        .map(|i| {
            let params = sample_params(seed, i as u64, spread).map_err(|e| (i, e))?;
            let leg = Leg::new(params).map_err(|e| (i, e))?;
            let steps = study_steps(&leg, gains, config);
            Ok(SampleMetrics {
                steady_state_diff_deg: steps.iter().map(|s| s.steady_state_diff_deg).collect(),
                max_abs_diff_deg: steps.iter().map(|s| s.max_abs_diff_deg).collect(),
                lag_ms: steps.iter().map(|s| s.lag_ms).collect(),
            })
        })
        .collect();
    Ok(MonteCarlo {
        seed,
        spread,
        samples: results.into_iter().collect::<Result<_, _>>()?,
    })
}

/// A progress bar for `samples` samples, drawn on standard error when it is a terminal.
pub fn progress_bar(samples: usize) -> ProgressBar {
    let bar = ProgressBar::new(samples as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} [{bar:40}] {pos}/{len} samples, {elapsed} elapsed, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message("Monte Carlo");
    bar
}

/// Mean and 5th/95th percentiles (linear interpolation) of `values`; `None` if empty.
pub fn distribution(values: &mut [f64]) -> Option<Distribution3> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let percentile = |p: f64| {
        let x = p * (values.len() - 1) as f64;
        let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
        values[lo] + (values[hi] - values[lo]) * (x - lo as f64)
    };
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    Some(Distribution3 {
        mean,
        p5: percentile(0.05),
        p95: percentile(0.95),
    })
}

impl MonteCarlo {
    /// The distribution of one metric at `step` (0–5) and `joint` (0–2), chosen by `metric`.
    pub fn distribution_of(
        &self,
        step: usize,
        joint: usize,
        metric: impl Fn(&SampleMetrics, usize, usize) -> Option<f64>,
    ) -> Option<Distribution3> {
        let mut values: Vec<f64> = self
            .samples
            .iter()
            .filter_map(|s| metric(s, step, joint))
            .collect();
        distribution(&mut values)
    }
}
