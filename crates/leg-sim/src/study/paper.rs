//! The paper's study (docs/model.md §13): three manoeuvres, each settled on `from`, stepped to `to` for
//! 1 s and back for 1 s, under PD, with the full and the simplified plant.

use std::hint::black_box;
use std::sync::atomic::{AtomicBool, Ordering};

use leg_dynamics::control::{JointReference, Pd, PdGains};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model};
use serde::Serialize;

use crate::control::Gains;
use crate::integrate::{Plant, State};
use crate::settle::{pd_equilibrium, rest_point, settle_lanes_until};
use crate::simulate::{LoopConfig, Trajectory, simulate_lanes_until};
use crate::timing::median_ns_per_call;

/// One of the paper's manoeuvres, in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manoeuvre {
    /// 1 to 3.
    pub number: u32,
    /// Initial configuration `[θ1 θ2 θ3]` (deg).
    pub from_deg: [f64; 3],
    /// Commanded configuration (deg).
    pub to_deg: [f64; 3],
}

/// The three manoeuvres of Sect. 4 (Figs. 5–10).
pub const PAPER_MANOEUVRES: [Manoeuvre; 3] = [
    Manoeuvre {
        number: 1,
        from_deg: [0.0, 0.0, 90.0],
        to_deg: [45.0, 0.0, 90.0],
    },
    Manoeuvre {
        number: 2,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
    Manoeuvre {
        number: 3,
        from_deg: [90.0, 0.0, 90.0],
        to_deg: [90.0, 30.0, 45.0],
    },
];

/// Duration of each step (s).
pub const STEP_DURATION: f64 = 1.0;

/// The metrics of one step of one manoeuvre, per joint: what `summary.json` lists.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepMetrics {
    /// Manoeuvre number.
    pub manoeuvre: u32,
    /// 1 (to `to`) or 2 (back to `from`).
    pub step: u32,
    /// Where the step starts from, as commanded (deg).
    pub from_deg: [f64; 3],
    /// What the step commands (deg).
    pub to_deg: [f64; 3],
    /// `q_full − q_simplified` at the end of the step (deg).
    pub steady_state_diff_deg: [f64; 3],
    /// The same predicted from the full model's equilibrium `K_p (q_d − q) = G(q)`
    /// (the simplified plant settles on `q_d`) (deg).
    pub predicted_steady_state_diff_deg: [f64; 3],
    /// Largest `|q_full − q_simplified|` during the step (deg).
    pub max_abs_diff_deg: [f64; 3],
    /// Time to 90 % of the step, full minus simplified (ms); `None` (`null`) for a joint
    /// the step does not move.
    pub lag_ms: [Option<f64>; 3],
}

/// One step of one manoeuvre: both plants' runs and their metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResult {
    /// The metrics.
    pub metrics: StepMetrics,
    /// The full plant's run.
    pub full: Trajectory,
    /// The simplified plant's run.
    pub simplified: Trajectory,
}

/// Cost of one forward-dynamics evaluation of each model, measured on this machine: a time,
/// so reported apart from the study's results (`timing.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// Full model (ns).
    pub full_ns: f64,
    /// Simplified model (ns).
    pub simplified_ns: f64,
    /// `100 (full − simplified) / full`.
    pub saving_percent: f64,
}

impl Timing {
    /// The costs `full_ns` and `simplified_ns` (ns) and what the simplified model saves.
    pub fn of(full_ns: f64, simplified_ns: f64) -> Self {
        Self {
            full_ns,
            simplified_ns,
            saving_percent: 100.0 * (full_ns - simplified_ns) / full_ns,
        }
    }
}

/// The whole study: its setting and the six steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The leg.
    pub leg: Leg<f64>,
    /// The PD gains.
    pub gains: PdGains<f64>,
    /// The loop's rate and integrator.
    pub config: LoopConfig,
    /// Six entries: three manoeuvres, two steps each.
    pub steps: Vec<StepResult>,
}

/// The study's results without the runs: the `summary.json` document. Deterministic: two
/// runs of the study give the same summary, bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudySummary {
    /// The leg's parameters.
    pub params: LegParams<f64>,
    /// The PD gains, written as `kp` and `kd` beside `params`.
    #[serde(flatten)]
    pub gains: Gains,
    /// Control rate (Hz).
    pub control_rate_hz: f64,
    /// The six steps' metrics.
    pub steps: Vec<StepMetrics>,
}

impl Study {
    /// The summary of the results.
    pub fn summary(&self) -> StudySummary {
        StudySummary {
            params: *self.leg.params(),
            gains: Gains::from(&self.gains),
            control_rate_hz: self.config.rate,
            steps: self.steps.iter().map(|s| s.metrics).collect(),
        }
    }
}

fn radians(deg: &[f64; 3]) -> Vector3<f64> {
    Vector3::from_fn(|i, _| deg[i].to_radians())
}

fn degrees(v: &Vector3<f64>) -> [f64; 3] {
    [v.x.to_degrees(), v.y.to_degrees(), v.z.to_degrees()]
}

/// First time (s) at which `q` has gone `fraction` of the way from `start` to `target`,
/// linearly interpolated between samples.
fn time_to_fraction(t: &[f64], q: &[f64], start: f64, target: f64, fraction: f64) -> Option<f64> {
    let progress = |x: f64| (x - start) / (target - start);
    let mut previous: Option<(f64, f64)> = None;
    for (&ti, &qi) in t.iter().zip(q) {
        let p = progress(qi);
        if p >= fraction {
            // The previous sample fell short of `fraction`, so `p0 < fraction <= p`.
            return Some(match previous {
                Some((t0, p0)) => t0 + (ti - t0) * (fraction - p0) / (p - p0),
                None => ti,
            });
        }
        previous = Some((ti, p));
    }
    None
}

/// Runs the paper's study on `leg` with PD `gains` at `config`. The cost of each model's
/// forward dynamics, which the paper also asks, is measured apart:
/// [`measure_forward_dynamics`].
pub fn paper_study(leg: &Leg<f64>, gains: &PdGains<f64>, config: LoopConfig) -> Study {
    Study {
        leg: *leg,
        gains: *gains,
        config,
        steps: study_steps(leg, gains, config),
    }
}

/// The six steps of the paper's study.
///
/// The three manoeuvres on the two plants are six independent runs, advanced in lockstep
/// ([`simulate_lanes`](crate::simulate::simulate_lanes)) in two groups: manoeuvres 1 and 2
/// (four lanes, one AVX register of `f64`, two of SSE2) and manoeuvre 3 (two lanes). Lane
/// `2m` of a group is a manoeuvre on the full plant, lane `2m + 1` on the simplified one.
/// Each run is what
/// [`simulate`](crate::simulate::simulate) gives it alone.
pub fn study_steps(leg: &Leg<f64>, gains: &PdGains<f64>, config: LoopConfig) -> Vec<StepResult> {
    let never = AtomicBool::new(false);
    study_steps_until(leg, gains, config, &never).unwrap_or_else(|| unreachable!("never cancelled"))
}

/// [`study_steps`], giving `None` if `cancel` is set (by another thread) before the last
/// step is done: the run in progress stops at its next tick.
pub fn study_steps_until(
    leg: &Leg<f64>,
    gains: &PdGains<f64>,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Option<Vec<StepResult>> {
    let pd = Pd::new(leg, *gains);
    let mut steps = Vec::new();
    steps.extend(manoeuvres_in_lockstep::<4>(
        leg, gains, &pd, 0, config, cancel,
    )?);
    steps.extend(manoeuvres_in_lockstep::<2>(
        leg, gains, &pd, 2, config, cancel,
    )?);
    Some(steps)
}

/// [`paper_study`], giving `None` if `cancel` is set (by another thread) before it is done.
pub fn paper_study_until(
    leg: &Leg<f64>,
    gains: &PdGains<f64>,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Option<Study> {
    Some(Study {
        leg: *leg,
        gains: *gains,
        config,
        steps: study_steps_until(leg, gains, config, cancel)?,
    })
}

/// The two steps of the `L / 2` manoeuvres from index `first` on, their `L` runs in
/// lockstep.
fn manoeuvres_in_lockstep<const L: usize>(
    leg: &Leg<f64>,
    gains: &PdGains<f64>,
    pd: &Pd<f64>,
    first: usize,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Option<Vec<StepResult>> {
    let models = [Model::Full, Model::Simplified];
    let plants: [Plant<'_>; L] = core::array::from_fn(|i| Plant::unloaded(leg, models[i % 2]));
    let manoeuvres: [Manoeuvre; L] = core::array::from_fn(|i| PAPER_MANOEUVRES[first + i / 2]);
    let ticks = (STEP_DURATION * config.rate).round() as usize;
    let from = manoeuvres.map(|m| radians(&m.from_deg));
    let to = manoeuvres.map(|m| radians(&m.to_deg));
    let rest: [Vector3<f64>; L] = core::array::from_fn(|i| rest_point(&plants[i], gains, &from[i]));
    let mut starts = settle_lanes_until(plants, pd, from, rest, config, cancel)?;
    let mut phases = Vec::new();
    for (step, targets) in [(1u32, to), (2, from)] {
        let references = targets.map(JointReference::hold);
        let runs =
            simulate_lanes_until(plants, pd, |_, _| references, starts, ticks, config, cancel);
        if cancel.load(Ordering::Relaxed) {
            return None;
        }
        let ends = runs.each_ref().map(Trajectory::final_state);
        phases.push((step, starts, targets, runs));
        for (start, end) in starts.iter_mut().zip(ends) {
            if let Some(end) = end {
                *start = end;
            }
        }
    }
    let mut steps = Vec::new();
    for m in 0..L / 2 {
        let (full, simplified) = (2 * m, 2 * m + 1);
        for (step, starts, targets, runs) in &mut phases {
            let full_run = std::mem::take(&mut runs[full]);
            let simplified_run = std::mem::take(&mut runs[simplified]);
            steps.push(step_result(
                leg,
                gains,
                manoeuvres[full],
                *step,
                &targets[full],
                [&starts[full], &starts[simplified]],
                [full_run, simplified_run],
            ));
        }
    }
    Some(steps)
}

/// The metrics of one step of manoeuvre `m` toward `target`, from the runs of the two plants
/// started at `starts`.
fn step_result(
    leg: &Leg<f64>,
    gains: &PdGains<f64>,
    m: Manoeuvre,
    step: u32,
    target: &Vector3<f64>,
    starts: [&State; 2],
    [full, simplified]: [Trajectory; 2],
) -> StepResult {
    let (start_cmd, target_deg) = if step == 1 {
        (m.from_deg, m.to_deg)
    } else {
        (m.to_deg, m.from_deg)
    };
    let diff = |a: &Vector3<f64>, b: &Vector3<f64>| degrees(&(a - b));
    let end_diff = match (full.q.last(), simplified.q.last()) {
        (Some(a), Some(b)) => diff(a, b),
        _ => [f64::NAN; 3],
    };
    let predicted =
        pd_equilibrium(leg, gains, target).map_or([f64::NAN; 3], |q_eq| degrees(&(q_eq - target)));
    let mut max_abs = [0.0f64; 3];
    for (a, b) in full.q.iter().zip(&simplified.q) {
        for (j, d) in diff(a, b).iter().enumerate() {
            max_abs[j] = max_abs[j].max(d.abs());
        }
    }
    let lag_ms = [0usize, 1, 2].map(|j| {
        // A joint the step does not command to move has no 90 % time.
        if start_cmd[j] == target_deg[j] {
            return None;
        }
        let t90 = |run: &Trajectory, start: &State| {
            let qj: Vec<f64> = run.q.iter().map(|q| q[j]).collect();
            time_to_fraction(&run.t, &qj, start.q[j], target[j], 0.9)
        };
        Some((t90(&full, starts[0])? - t90(&simplified, starts[1])?) * 1e3)
    });
    StepResult {
        metrics: StepMetrics {
            manoeuvre: m.number,
            step,
            from_deg: start_cmd,
            to_deg: target_deg,
            steady_state_diff_deg: end_diff,
            predicted_steady_state_diff_deg: predicted,
            max_abs_diff_deg: max_abs,
            lag_ms,
        },
        full,
        simplified,
    }
}

/// Median over 15 batches of the cost of one forward-dynamics evaluation of each model, on
/// states cycling through the manoeuvres' range.
pub fn measure_forward_dynamics(leg: &Leg<f64>) -> Timing {
    let states: Vec<[Vector3<f64>; 3]> = (0..64)
        .map(|i| {
            let x = f64::from(i) / 64.0;
            [
                Vector3::new(1.6 * x, 0.5 * x, 0.8 + 0.8 * x),
                Vector3::new(1.0 - x, x, 0.5),
                Vector3::new(0.3, -1.0 + x, 0.2),
            ]
        })
        .collect();
    let rounds = 2000;
    let measure = |model: Model| {
        median_ns_per_call(15, rounds * states.len(), || {
            for _ in 0..rounds {
                for [q, qd, tau] in &states {
                    black_box(leg.forward_dynamics(
                        black_box(q),
                        black_box(qd),
                        black_box(tau),
                        None,
                        model,
                    ));
                }
            }
        })
    };
    Timing::of(measure(Model::Full), measure(Model::Simplified))
}
