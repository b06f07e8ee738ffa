//! The closed loop: a controller ticking at a fixed rate, zero-order hold, the plant
//! integrated between ticks.

use leg_dynamics::control::{Controller, JointReference, JointState};
use leg_dynamics::nalgebra::Vector3;

use crate::integrate::{Integrator, Plant, PlantLanes, State};

/// The most control ticks one run may have (10⁸: a day at 1 kHz), so that a mistyped
/// duration is an error rather than an allocation the machine cannot make.
pub const MAX_TICKS: usize = 100_000_000;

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
    /// The control rate (Hz) is not positive and finite.
    Rate {
        /// The rate given (Hz).
        rate: f64,
    },
    /// A fixed-step integrator with no substeps.
    Substeps,
    /// A Dormand–Prince tolerance that is not positive and finite.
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
}

impl core::fmt::Display for LoopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Rate { rate } => write!(
                f,
                "the rate must be a positive, finite number of Hz, got {rate}"
            ),
            Self::Substeps => f.write_str("substeps must be at least 1"),
            Self::Tolerance { name, value } => {
                write!(f, "{name} must be a positive, finite number, got {value}")
            }
            Self::Duration { duration } => write!(
                f,
                "the duration must be a non-negative, finite number of s, got {duration}"
            ),
            Self::TooLong { ticks } => write!(
                f,
                "duration × rate = {ticks} ticks is more than the {MAX_TICKS} a run may have"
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
    /// [`LoopError::Tolerance`] for a Dormand–Prince tolerance that is not positive and
    /// finite.
    pub fn new(rate: f64, integrator: Integrator) -> Result<Self, LoopError> {
        if !(rate > 0.0 && rate.is_finite()) {
            return Err(LoopError::Rate { rate });
        }
        match integrator {
            Integrator::Rk4 { substeps } | Integrator::SemiImplicitEuler { substeps } => {
                if substeps == 0 {
                    return Err(LoopError::Substeps);
                }
            }
            Integrator::DormandPrince { rtol, atol } => {
                for (name, value) in [("rtol", rtol), ("atol", atol)] {
                    if !(value > 0.0 && value.is_finite()) {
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

    /// The control ticks of a run of `duration` (s): `round(duration × rate)`, the run then
    /// having `ticks + 1` samples.
    ///
    /// # Errors
    /// [`LoopError::Duration`] for a duration that is negative or not finite,
    /// [`LoopError::TooLong`] for more than [`MAX_TICKS`] ticks.
    pub fn ticks(&self, duration: f64) -> Result<usize, LoopError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(LoopError::Duration { duration });
        }
        let ticks = duration * self.rate;
        if ticks > MAX_TICKS as f64 {
            return Err(LoopError::TooLong { ticks });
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
}

impl Trajectory {
    /// The state at the last sample.
    pub fn final_state(&self) -> Option<State> {
        Some(State {
            q: *self.q.last()?,
            qd: *self.qd.last()?,
        })
    }
}

/// Runs the loop for `ticks` control periods from `initial`, with the reference of tick `k`
/// (time `k / rate`) given by `reference(k, t)`.
pub fn simulate<C: Controller<f64>>(
    plant: &Plant<'_>,
    controller: &C,
    reference: impl Fn(usize, f64) -> JointReference<f64>,
    initial: State,
    ticks: usize,
    config: LoopConfig,
) -> Trajectory {
    let [run] = simulate_lanes(
        [*plant],
        controller,
        |k, t| [reference(k, t)],
        [initial],
        ticks,
        config,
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
    let period = config.period();
    let lanes = PlantLanes::new(plants);
    let mut out = [(); N].map(|()| Trajectory {
        t: Vec::with_capacity(ticks + 1),
        q: Vec::with_capacity(ticks + 1),
        qd: Vec::with_capacity(ticks + 1),
        tau: Vec::with_capacity(ticks + 1),
        q_des: Vec::with_capacity(ticks + 1),
    });
    let mut states = initial;
    for k in 0..=ticks {
        let t = k as f64 * period;
        let references = reference(k, t);
        let mut taus = [Vector3::zeros(); N];
        for (((trajectory, state), r), tau) in
            out.iter_mut().zip(&states).zip(&references).zip(&mut taus)
        {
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
        }
        if k < ticks {
            states = lanes.advance(&states, &taus, t, period, config.integrator);
        }
    }
    out
}
