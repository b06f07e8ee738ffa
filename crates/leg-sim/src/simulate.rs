//! The closed loop: a controller ticking at a fixed rate, zero-order hold, the plant
//! integrated between ticks.

use leg_dynamics::control::{Controller, JointReference, JointState};
use leg_dynamics::nalgebra::Vector3;

use crate::integrate::{Integrator, Plant, PlantLanes, State};

/// The most control ticks one run may have (10⁸: a day at 1 kHz), so that a mistyped
/// duration is an error rather than an allocation the machine cannot make.
pub const MAX_TICKS: usize = 100_000_000;

/// Timing of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopConfig {
    /// Control rate (Hz).
    pub rate: f64,
    /// How the plant is integrated over each control period.
    pub integrator: Integrator,
}

impl Default for LoopConfig {
    /// 1 kHz, RK4 with 10 substeps (SPEC §4).
    fn default() -> Self {
        Self {
            rate: 1000.0,
            integrator: Integrator::default(),
        }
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
    let period = 1.0 / config.rate;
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
