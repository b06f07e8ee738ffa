//! The closed loop: a controller ticking at a fixed rate, zero-order hold, the plant
//! integrated between ticks.

use std::sync::atomic::{AtomicBool, Ordering};

use leg_dynamics::control::{Controller, JointReference, JointState};
use leg_dynamics::nalgebra::Vector3;

use crate::integrate::{Integrator, Plant, PlantLanes, State};

/// The most control ticks one run may have (10⁶: 16 min at 1 kHz; its trajectory is about
/// 100 MB), so that a mistyped duration is an error rather than an allocation the machine
/// cannot make.
pub const MAX_TICKS: usize = 1_000_000;

/// The most integration steps one run may take: ticks × substeps (a Dormand–Prince tick
/// counts as [`DORMAND_PRINCE_MAX_STEPS`], its most). At 10⁸ the longest run is seconds of
/// work (about 80 ns per RK4 step), not hours.
pub const MAX_STEPS: f64 = 1e8;

/// The most steps Dormand–Prince may take over one control period before it gives up
/// (the state then stops the run as non-finite).
pub const DORMAND_PRINCE_MAX_STEPS: u32 = 1000;

/// The control rates a loop may run at (Hz): 10⁻³ to 10⁷.
pub const RATE_RANGE: (f64, f64) = (1e-3, 1e7);

/// The least Dormand–Prince tolerance, relative or absolute: `f64::EPSILON`, the spacing of
/// doubles at 1. The state's angles and speeds are of order 1 (rad, rad/s), and a step
/// cannot be checked to an accuracy finer than their rounding: below it the error
/// estimate is rounding noise, the step shrinks until the control period runs out of
/// steps ([`DORMAND_PRINCE_MAX_STEPS`]) and the run fails at its first tick (the settled
/// paper leg from `atol` ≈ 10⁻³⁰, `scenarios/custom_leg_computed_torque.toml` from
/// 10⁻²²). At this bound every scenario of the repository runs.
pub const MIN_TOLERANCE: f64 = f64::EPSILON;

/// The most substeps of a fixed-step integrator per control period.
pub const MAX_SUBSTEPS: u32 = 10_000;

/// The envelope a simulated state must stay in: every angle within ±10⁴ rad and every
/// speed within ±10⁴ rad/s (and finite). A run that leaves it stops there
/// ([`Trajectory::stopped`]).
pub const MAX_STATE: f64 = 1e4;

/// Timing of the loop. Build it with [`LoopConfig::new`], which checks it; a run's length
/// from its duration with [`LoopConfig::ticks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopConfig {
    /// Control rate (Hz), positive and finite.
    pub rate: f64,
    /// How the plant is integrated over each control period.
    pub integrator: Integrator,
}

impl Default for LoopConfig {
    /// 1 kHz, RK4 with 10 substeps (docs/model.md §12).
    fn default() -> Self {
        Self {
            rate: 1000.0,
            integrator: Integrator::default(),
        }
    }
}

/// Why a loop's timing or a run's length is rejected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopError {
    /// The control rate (Hz) is outside [`RATE_RANGE`] (or NaN).
    Rate {
        /// The rate given (Hz).
        rate: f64,
    },
    /// A fixed-step integrator with no substeps, or more than [`MAX_SUBSTEPS`].
    Substeps {
        /// The substeps given.
        substeps: u32,
    },
    /// A Dormand–Prince tolerance that is below [`MIN_TOLERANCE`] or not finite.
    Tolerance {
        /// `"rtol"` or `"atol"`.
        name: &'static str,
        /// The tolerance given.
        value: f64,
    },
    /// A run's duration (s) that is negative or not finite.
    Duration {
        /// The duration given (s).
        duration: f64,
    },
    /// A run of more than [`MAX_TICKS`] ticks.
    TooLong {
        /// `duration × rate`.
        ticks: f64,
    },
    /// A run of more than [`MAX_STEPS`] integration steps.
    TooMuchWork {
        /// Ticks × steps per tick.
        steps: f64,
    },
}

impl core::fmt::Display for LoopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Rate { rate } => write!(
                f,
                "the rate must be within [{}, {}] Hz, got {rate}",
                RATE_RANGE.0, RATE_RANGE.1
            ),
            Self::Substeps { substeps } => {
                write!(f, "substeps must be 1 to {MAX_SUBSTEPS}, got {substeps}")
            }
            Self::Tolerance { name, value } => write!(
                f,
                "{name} must be a finite number of at least {MIN_TOLERANCE:e} (the rounding of a state of order 1), got {}",
                crate::Shown(value)
            ),
            Self::Duration { duration } => write!(
                f,
                "the duration must be a non-negative, finite number of s, got {duration}"
            ),
            Self::TooLong { ticks } => write!(
                f,
                "duration × rate = {ticks} ticks is more than the {MAX_TICKS} a run may have"
            ),
            Self::TooMuchWork { steps } => write!(
                f,
                "ticks × integration steps per tick = {steps} is more than the {MAX_STEPS} a run may take (fewer substeps, a lower rate or a shorter run)"
            ),
        }
    }
}

impl std::error::Error for LoopError {}

impl LoopConfig {
    /// A loop at `rate` (Hz) integrating with `integrator`.
    ///
    /// # Errors
    /// [`LoopError::Rate`] for a rate that is not positive and finite,
    /// [`LoopError::Substeps`] for a fixed-step integrator with no substeps,
    /// [`LoopError::Tolerance`] for a Dormand–Prince tolerance below [`MIN_TOLERANCE`] or
    /// not finite.
    pub fn new(rate: f64, integrator: Integrator) -> Result<Self, LoopError> {
        if !(rate >= RATE_RANGE.0 && rate <= RATE_RANGE.1) {
            return Err(LoopError::Rate { rate });
        }
        match integrator {
            Integrator::Rk4 { substeps } | Integrator::SemiImplicitEuler { substeps } => {
                if !(1..=MAX_SUBSTEPS).contains(&substeps) {
                    return Err(LoopError::Substeps { substeps });
                }
            }
            Integrator::DormandPrince { rtol, atol } => {
                for (name, value) in [("rtol", rtol), ("atol", atol)] {
                    if !(value >= MIN_TOLERANCE && value.is_finite()) {
                        return Err(LoopError::Tolerance { name, value });
                    }
                }
            }
        }
        Ok(Self { rate, integrator })
    }

    /// The control period `1 / rate` (s).
    pub fn period(&self) -> f64 {
        1.0 / self.rate
    }

    /// The most integration steps one control period may take.
    pub fn steps_per_tick(&self) -> u32 {
        match self.integrator {
            Integrator::Rk4 { substeps } | Integrator::SemiImplicitEuler { substeps } => substeps,
            Integrator::DormandPrince { .. } => DORMAND_PRINCE_MAX_STEPS,
        }
    }

    /// The control ticks of a run of `duration` (s): `round(duration × rate)`, the run then
    /// having `ticks + 1` samples.
    ///
    /// # Errors
    /// [`LoopError::Duration`] for a duration that is negative or not finite,
    /// [`LoopError::TooLong`] for more than [`MAX_TICKS`] ticks,
    /// [`LoopError::TooMuchWork`] for more than [`MAX_STEPS`] integration steps.
    pub fn ticks(&self, duration: f64) -> Result<usize, LoopError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(LoopError::Duration { duration });
        }
        let ticks = duration * self.rate;
        if ticks > MAX_TICKS as f64 {
            return Err(LoopError::TooLong { ticks });
        }
        let steps = ticks.round() * f64::from(self.steps_per_tick());
        if steps > MAX_STEPS {
            return Err(LoopError::TooMuchWork { steps });
        }
        Ok(ticks.round() as usize)
    }
}

/// Samples of a run, one per control tick including t = 0 (`ticks + 1` rows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Times (s).
    pub t: Vec<f64>,
    /// Joint angles (rad).
    pub q: Vec<Vector3<f64>>,
    /// Joint velocities (rad/s).
    pub qd: Vec<Vector3<f64>>,
    /// The torque the controller commanded at that tick, held until the next (N m).
    pub tau: Vec<Vector3<f64>>,
    /// The reference angles at that tick (rad).
    pub q_des: Vec<Vector3<f64>>,
    /// The ground's force on the foot at that tick's state (N, in H): one per sample when
    /// the plant has a ground, empty otherwise.
    pub contact_force: Vec<Vector3<f64>>,
    /// Why the run ended before its last tick, if it did: the samples stop there.
    pub stopped: Option<Stop>,
}

/// Why a run stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The state left the envelope of [`MAX_STATE`] (or became non-finite) at `tick`
    /// (time `t`, s); the samples end at the tick before.
    Diverged {
        /// The tick whose state left the envelope.
        tick: usize,
        /// Its time (s).
        t: f64,
        /// What left it: `"a non-finite state"`, `"an angle beyond 1e4 rad"`,
        /// `"a joint speed beyond 1e4 rad/s"`.
        what: &'static str,
    },
    /// The caller's cancel flag was set ([`simulate_until`]); the samples end before
    /// `tick`.
    Cancelled {
        /// The first tick not run.
        tick: usize,
    },
    /// The trajectory's memory (`ticks + 1` samples) could not be reserved; no sample was
    /// taken.
    Memory {
        /// The samples asked for.
        samples: usize,
    },
}

impl core::fmt::Display for Stop {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Diverged { tick, t, what } => write!(
                f,
                "the simulation diverged at t = {t} s (tick {tick}): {what}; the model or the controller cannot hold this motion (a smaller step, a lower gain or a slower reference may)"
            ),
            Self::Cancelled { tick } => write!(f, "cancelled before tick {tick}"),
            Self::Memory { samples } => {
                write!(f, "not enough memory for a trajectory of {samples} samples")
            }
        }
    }
}

impl std::error::Error for Stop {}

/// An initial state outside the envelope of [`MAX_STATE`], which the loop would stop at
/// before its first tick: refused up front ([`check_initial`]), as a scenario file's
/// `initial` is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfEnvelope {
    /// `"q"` (rad) or `"qd"` (rad/s).
    pub what: &'static str,
    /// Joint index, 0 to 2.
    pub joint: usize,
    /// The offending value.
    pub value: f64,
}

impl core::fmt::Display for OutOfEnvelope {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let unit = if self.what == "q" { "rad" } else { "rad/s" };
        // `{:?}`: a float's shortest form (1e308, not 309 digits).
        write!(
            f,
            "{}[{}] must be finite and within ±{MAX_STATE:e} {unit}, got {:?}",
            self.what, self.joint, self.value
        )
    }
}

impl std::error::Error for OutOfEnvelope {}

/// Whether `state` may start a run: every angle and speed finite and within ±[`MAX_STATE`].
///
/// # Errors
/// [`OutOfEnvelope`] naming the first value outside (angles first).
pub fn check_initial(state: &State) -> Result<(), OutOfEnvelope> {
    for (what, v) in [("q", &state.q), ("qd", &state.qd)] {
        if let Some(joint) = v.iter().position(|x| !(x.abs() <= MAX_STATE)) {
            return Err(OutOfEnvelope {
                what,
                joint,
                value: v[joint],
            });
        }
    }
    Ok(())
}

/// Whether `state` is within the envelope of [`MAX_STATE`]: `None`, or what left it.
fn outside_envelope(state: &State) -> Option<&'static str> {
    let finite = state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite());
    if !finite {
        Some("a non-finite state")
    } else if state.q.amax() > MAX_STATE {
        Some("an angle beyond 1e4 rad")
    } else if state.qd.amax() > MAX_STATE {
        Some("a joint speed beyond 1e4 rad/s")
    } else {
        None
    }
}

impl Trajectory {
    /// Reserves room for `samples` samples in every column, fallibly.
    fn reserve(&mut self, samples: usize) -> Result<(), std::collections::TryReserveError> {
        self.t.try_reserve_exact(samples)?;
        self.q.try_reserve_exact(samples)?;
        self.qd.try_reserve_exact(samples)?;
        self.tau.try_reserve_exact(samples)?;
        self.q_des.try_reserve_exact(samples)
    }

    /// Reserves room for `samples` contact forces, fallibly.
    fn reserve_contact(&mut self, samples: usize) -> Result<(), std::collections::TryReserveError> {
        self.contact_force.try_reserve_exact(samples)
    }

    /// The state at the last sample.
    pub fn final_state(&self) -> Option<State> {
        Some(State {
            q: *self.q.last()?,
            qd: *self.qd.last()?,
        })
    }
}

/// Runs the loop for `ticks` control periods from `initial`, with the reference of tick `k`
/// (time `k / rate`) given by `reference(k, t)`. A state that leaves the envelope of
/// [`MAX_STATE`], or memory that cannot be reserved, ends the samples early with
/// [`Trajectory::stopped`] saying when and why: a run never records a NaN state.
pub fn simulate<C: Controller<f64>>(
    plant: &Plant<'_>,
    controller: &C,
    reference: impl Fn(usize, f64) -> JointReference<f64>,
    initial: State,
    ticks: usize,
    config: LoopConfig,
) -> Trajectory {
    simulate_until(
        plant,
        controller,
        reference,
        initial,
        ticks,
        config,
        &AtomicBool::new(false),
    )
}

/// [`simulate`], stopping with [`Stop::Cancelled`] at the first tick after `cancel` is set
/// (by another thread: a user's interrupt, a deadline).
pub fn simulate_until<C: Controller<f64>>(
    plant: &Plant<'_>,
    controller: &C,
    reference: impl Fn(usize, f64) -> JointReference<f64>,
    initial: State,
    ticks: usize,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Trajectory {
    let [run] = simulate_lanes_until(
        [*plant],
        controller,
        |k, t| [reference(k, t)],
        [initial],
        ticks,
        config,
        cancel,
    );
    run
}

/// [`simulate`] for `N` plants under one controller, advanced together in lockstep
/// ([`PlantLanes`]), with the references of tick `k` (time `k / rate`) given, one per plant,
/// by `reference(k, t)`. Each trajectory is bit for bit the one [`simulate`] gives alone.
pub fn simulate_lanes<C: Controller<f64>, const N: usize>(
    plants: [Plant<'_>; N],
    controller: &C,
    reference: impl Fn(usize, f64) -> [JointReference<f64>; N],
    initial: [State; N],
    ticks: usize,
    config: LoopConfig,
) -> [Trajectory; N] {
    simulate_lanes_until(
        plants,
        controller,
        reference,
        initial,
        ticks,
        config,
        &AtomicBool::new(false),
    )
}

/// [`simulate_lanes`], stopping every lane with [`Stop::Cancelled`] at the first tick after
/// `cancel` is set (by another thread).
pub fn simulate_lanes_until<C: Controller<f64>, const N: usize>(
    plants: [Plant<'_>; N],
    controller: &C,
    reference: impl Fn(usize, f64) -> [JointReference<f64>; N],
    initial: [State; N],
    ticks: usize,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> [Trajectory; N] {
    let period = config.period();
    let lanes = PlantLanes::new(plants);
    let samples = ticks.saturating_add(1);
    let mut out = [(); N].map(|()| Trajectory::default());
    let reserved = out.iter_mut().zip(&plants).all(|(run, plant)| {
        run.reserve(samples).is_ok()
            && (plant.ground.is_none() || run.reserve_contact(samples).is_ok())
    });
    if !reserved {
        return [(); N].map(|()| Trajectory {
            stopped: Some(Stop::Memory { samples }),
            ..Trajectory::default()
        });
    }
    let mut states = initial;
    for k in 0..=ticks {
        if cancel.load(Ordering::Relaxed) {
            for run in out.iter_mut().filter(|run| run.stopped.is_none()) {
                run.stopped = Some(Stop::Cancelled { tick: k });
            }
            break;
        }
        let t = k as f64 * period;
        let references = reference(k, t);
        let mut taus = [Vector3::zeros(); N];
        for ((((trajectory, state), r), tau), plant) in out
            .iter_mut()
            .zip(&states)
            .zip(&references)
            .zip(&mut taus)
            .zip(&plants)
        {
            if trajectory.stopped.is_some() {
                continue;
            }
            if let Some(what) = outside_envelope(state) {
                trajectory.stopped = Some(Stop::Diverged { tick: k, t, what });
                continue;
            }
            *tau = controller
                .torque(
                    &JointState {
                        q: state.q,
                        qd: state.qd,
                    },
                    r,
                )
                .torque;
            trajectory.t.push(t);
            trajectory.q.push(state.q);
            trajectory.qd.push(state.qd);
            trajectory.tau.push(*tau);
            trajectory.q_des.push(r.q);
            if let Some(force) = plant.contact_force(state) {
                trajectory.contact_force.push(force);
            }
        }
        if out.iter().all(|run| run.stopped.is_some()) {
            break;
        }
        if k < ticks {
            states = lanes.advance(&states, &taus, t, period, config.integrator);
        }
    }
    out
}
