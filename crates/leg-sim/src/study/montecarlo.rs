//! Monte Carlo over Table 1's ± 10 % tolerances: how the paper's results spread over the legs
//! that could be built to its drawing.

use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use leg_dynamics::control::PdGains;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegError, LegParams, bar_inertia};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use serde::Serialize;

use crate::simulate::LoopConfig;
use crate::study::paper::{PAPER_MANOEUVRES, StepMetrics, study_steps_until};

/// How a toleranced parameter is drawn around its nominal value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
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

/// The most samples a Monte Carlo run may draw (each runs the whole study, about 15 ms on
/// one core): the CLI and the Python binding refuse more before starting.
pub const MAX_SAMPLES: usize = 100_000;

/// Mean and the 5th and 95th percentiles of one metric over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
    /// Per sample, in sample order, the metrics of the study's six steps.
    pub samples: Vec<Vec<StepMetrics>>,
}

/// The leg of sample `index` of the run with `seed`: lengths (`d1`, `a2`, `a3`, centres of
/// mass at mid-link), link thickness and each link's mass drawn within Table 1's ± 10 %;
/// inertias of links 2 and 3 recomputed as bars of the drawn size, link 1's scaled with its
/// mass. Each sample has its own random stream, so results do not depend on scheduling.
/// The paper's leg drawn by [`sample_around`].
///
/// # Errors
/// A [`LegError`] if a drawn leg is invalid (possible only for a normal spread's far tails).
pub fn sample_params(seed: u64, index: u64, spread: Spread) -> Result<LegParams<f64>, LegError> {
    sample_around(&LegParams::paper_default(), seed, index, spread)
}

/// The leg of sample `index` of the run with `seed` drawn around `nominal`: `d1`, `a2`,
/// `a3`, a link thickness and each link's mass within Table 1's ± 10 % of `nominal`'s; the
/// centres of mass at the same fraction of their links; link 1's inertia scaled with its
/// mass, links 2 and 3's as a bar's of the drawn mass, length and thickness (each link's
/// nominal section `t = √(6 I_xx / m)`, so that a nominal bar stays a bar); the rest of
/// `nominal` unchanged. Each sample has its own random stream.
///
/// # Errors
/// A [`LegError`] if a drawn leg is invalid.
pub fn sample_around(
    nominal: &LegParams<f64>,
    seed: u64,
    index: u64,
    spread: Spread,
) -> Result<LegParams<f64>, LegError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let normal = Normal::new(0.0, TABLE1_TOLERANCE / 2.0).expect("positive standard deviation");
    let mut factor = || match spread {
        Spread::Uniform => 1.0 + rng.random_range(-TABLE1_TOLERANCE..=TABLE1_TOLERANCE),
        Spread::Normal => 1.0 + normal.sample(&mut rng),
    };
    let (f_d1, f_a2, f_a3, f_t) = (factor(), factor(), factor(), factor());
    let (d1, a2, a3) = (nominal.d1 * f_d1, nominal.a2 * f_a2, nominal.a3 * f_a3);
    let (f1, f2, f3) = (factor(), factor(), factor());
    let (m1, m2, m3) = (nominal.m1 * f1, nominal.m2 * f2, nominal.m3 * f3);
    // A bar's moments scaled from the nominal link's (componentwise; a zero one stays zero).
    let bar = |inertia: Vector3<f64>, m0: f64, l0: f64, m: f64, l: f64| {
        let t0 = (6.0 * inertia.x / m0).sqrt();
        let (from, to) = (bar_inertia(m0, l0, t0), bar_inertia(m, l, t0 * f_t));
        inertia.zip_zip_map(&from, &to, |i, a, b| if a == 0.0 { i } else { i * (b / a) })
    };
    let params = LegParams {
        d1,
        a2,
        a3,
        r2: a2 * (nominal.r2 / nominal.a2),
        r3: a3 * (nominal.r3 / nominal.a3),
        m1,
        m2,
        m3,
        inertia1: nominal.inertia1 * f1,
        inertia2: bar(nominal.inertia2, nominal.m2, nominal.a2, m2, a2),
        inertia3: bar(nominal.inertia3, nominal.m3, nominal.a3, m3, a3),
        ..*nominal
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
    let never = AtomicBool::new(false);
    let run = run_until(samples, seed, spread, gains, config, progress, &never)?;
    Ok(run.unwrap_or(MonteCarlo {
        seed,
        spread,
        samples: Vec::new(),
    }))
}

/// [`run`], giving `None` if `cancel` is set (by another thread) before the last sample:
/// the samples not yet started are skipped, those running stop at their next tick.
///
/// # Errors
/// As [`run`].
pub fn run_until(
    samples: usize,
    seed: u64,
    spread: Spread,
    gains: &PdGains<f64>,
    config: LoopConfig,
    progress: ProgressBar,
    cancel: &AtomicBool,
) -> Result<Option<MonteCarlo>, (usize, LegError)> {
    // A sample's metrics, `None` if skipped after a cancel, or its invalid leg.
    type Sample = Result<Option<Vec<StepMetrics>>, (usize, LegError)>;
    let results: Vec<Sample> = (0..samples)
        .into_par_iter()
        .progress_with(progress)
        .map(|i| {
            if cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let params = sample_params(seed, i as u64, spread).map_err(|e| (i, e))?;
            let leg = Leg::new(params).map_err(|e| (i, e))?;
            // A cancel also stops the samples running, at their next tick.
            let Some(steps) = study_steps_until(&leg, gains, config, cancel) else {
                return Ok(None);
            };
            Ok(Some(steps.iter().map(|s| s.metrics).collect()))
        })
        .collect();
    let samples: Option<Vec<_>> = results.into_iter().collect::<Result<_, _>>()?;
    Ok(samples.map(|samples| MonteCarlo {
        seed,
        spread,
        samples,
    }))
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

/// The distribution over the samples of each metric of one step, per joint (`None`, `null`,
/// where no sample has the metric: the lag of a joint the step does not move).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepDistributions {
    /// Manoeuvre number.
    pub manoeuvre: u32,
    /// 1 or 2.
    pub step: u32,
    /// Steady-state difference (deg).
    pub steady_state_diff_deg: [Option<Distribution3>; 3],
    /// Largest difference (deg).
    pub max_abs_diff_deg: [Option<Distribution3>; 3],
    /// 90 % lag (ms).
    pub lag_ms: [Option<Distribution3>; 3],
}

/// A Monte Carlo run summarised: the `montecarlo.json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloSummary {
    /// Number of samples.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// How parameters were drawn.
    pub spread: Spread,
    /// The relative tolerance drawn within ([`TABLE1_TOLERANCE`]).
    pub tolerance: f64,
    /// Per step of the study, in its order.
    pub steps: Vec<StepDistributions>,
}

impl MonteCarlo {
    /// The distributions of every metric per step and joint.
    pub fn summary(&self) -> MonteCarloSummary {
        let steps = PAPER_MANOEUVRES
            .iter()
            .flat_map(|m| [(m.number, 1), (m.number, 2)])
            .enumerate()
            .map(|(i, (manoeuvre, step))| {
                let of = |metric: fn(&StepMetrics, usize) -> Option<f64>| {
                    [0, 1, 2].map(|j| {
                        let mut values: Vec<f64> = self
                            .samples
                            .iter()
                            .filter_map(|s| metric(s.get(i)?, j))
                            .collect();
                        distribution(&mut values)
                    })
                };
                StepDistributions {
                    manoeuvre,
                    step,
                    steady_state_diff_deg: of(|m, j| Some(m.steady_state_diff_deg[j])),
                    max_abs_diff_deg: of(|m, j| Some(m.max_abs_diff_deg[j])),
                    lag_ms: of(|m, j| m.lag_ms[j]),
                }
            })
            .collect();
        MonteCarloSummary {
            samples: self.samples.len(),
            seed: self.seed,
            spread: self.spread,
            tolerance: TABLE1_TOLERANCE,
            steps,
        }
    }
}
