//! The leg brought to rest: where PD holds it ([`pd_equilibrium`], [`rest_point`]) and the
//! closed loop run until it is still there ([`settle`], [`settle_lanes`]).

use leg_dynamics::control::{Controller, JointReference, PdGains};
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{Leg, Model};

use crate::integrate::{Plant, State};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::simulate::{LoopConfig, simulate_lanes_until};

/// The full model's rest point under PD toward `q_d`: the root of
/// `K_p (q_d − q) − G(q) = 0`, by Newton's method with a central-difference Jacobian of G.
/// Returns `None` if it does not converge to 1e-13 rad in 50 iterations.
pub fn pd_equilibrium(
    leg: &Leg<f64>,
    gains: &PdGains<f64>,
    q_d: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let kp = Matrix3::from_diagonal(gains.kp());
    let residual = |q: &Vector3<f64>| kp * (q_d - q) - leg.gravity_torque(q);
    let mut q = *q_d;
    for _ in 0..50 {
        let h = 1e-7;
        let mut jacobian = Matrix3::zeros();
        for i in 0..3 {
            let dq = Vector3::ith(i, h);
            jacobian.set_column(
                i,
                &((residual(&(q + dq)) - residual(&(q - dq))) / (2.0 * h)),
            );
        }
        let step = jacobian.lu().solve(&residual(&q))?;
        q -= step;
        if step.amax() < 1e-13 {
            return Some(q);
        }
    }
    None
}

/// The longest settling run (s): [`settle`] gives up after this many seconds of simulated
/// time. Its cost is that of a run this long ([`LoopConfig::ticks`] checks it).
pub const MAX_SETTLE_DURATION: f64 = 30.0;

/// The leg at rest under `controller` holding `q_d`: started at rest at `start` and run in
/// 0.1 s chunks until still (‖q̇‖∞ < 1e-10 rad/s, no angle moving by 1e-12 rad over a chunk),
/// at most [`MAX_SETTLE_DURATION`]. A chunk that diverges ends the settling with its last
/// sample. A start at the analytic rest point (see [`rest_point`]) only shortens the
/// run.
pub fn settle<C: Controller<f64>>(
    plant: &Plant<'_>,
    controller: &C,
    q_d: &Vector3<f64>,
    start: &Vector3<f64>,
    config: LoopConfig,
) -> State {
    let [state] = settle_lanes([*plant], controller, [*q_d], [*start], config);
    state
}

/// [`settle`], giving `None` if `cancel` is set (by another thread) before the leg is
/// still.
pub fn settle_until<C: Controller<f64>>(
    plant: &Plant<'_>,
    controller: &C,
    q_d: &Vector3<f64>,
    start: &Vector3<f64>,
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Option<State> {
    let [state] = settle_lanes_until([*plant], controller, [*q_d], [*start], config, cancel)?;
    Some(state)
}

/// [`settle`] for `N` plants in lockstep, plant `i` holding `q_d[i]` from `start[i]`: each
/// result is the one [`settle`] gives alone (a plant that is still stops changing while the
/// others run on).
pub fn settle_lanes<C: Controller<f64>, const N: usize>(
    plants: [Plant<'_>; N],
    controller: &C,
    q_d: [Vector3<f64>; N],
    start: [Vector3<f64>; N],
    config: LoopConfig,
) -> [State; N] {
    let never = AtomicBool::new(false);
    settle_lanes_until(plants, controller, q_d, start, config, &never)
        .unwrap_or_else(|| unreachable!("never cancelled"))
}

/// [`settle_lanes`], giving `None` if `cancel` is set (by another thread) before the plants
/// are still: the run stops at the next tick.
pub fn settle_lanes_until<C: Controller<f64>, const N: usize>(
    plants: [Plant<'_>; N],
    controller: &C,
    q_d: [Vector3<f64>; N],
    start: [Vector3<f64>; N],
    config: LoopConfig,
    cancel: &AtomicBool,
) -> Option<[State; N]> {
    let mut states = start.map(State::at_rest);
    let mut still = [false; N];
    let references = q_d.map(JointReference::hold);
    let ticks = (0.1 * config.rate).round().max(1.0) as usize;
    let chunks = (MAX_SETTLE_DURATION / 0.1).round() as usize;
    for _ in 0..chunks {
        let runs = simulate_lanes_until(
            plants,
            controller,
            |_, _| references,
            states,
            ticks,
            config,
            cancel,
        );
        if cancel.load(Ordering::Relaxed) {
            return None;
        }
        for ((state, still), run) in states.iter_mut().zip(&mut still).zip(&runs) {
            if *still {
                continue;
            }
            let Some(end) = run.final_state() else {
                *still = true;
                continue;
            };
            if run.stopped.is_some() {
                // Diverged (or out of memory): stop here, the run that follows reports it.
                *still = true;
                *state = end;
                continue;
            }
            *still = end.qd.amax() < 1e-10 && (end.q - state.q).amax() < 1e-12;
            *state = end;
        }
        if still.iter().all(|s| *s) {
            break;
        }
    }
    Some(states)
}

/// Where PD toward `q_d` holds the plant still: `q_d` for the simplified model,
/// [`pd_equilibrium`] for the full one (or `q_d` if Newton fails).
pub fn rest_point(plant: &Plant<'_>, gains: &PdGains<f64>, q_d: &Vector3<f64>) -> Vector3<f64> {
    match plant.model {
        Model::Full => pd_equilibrium(plant.leg, gains, q_d).unwrap_or(*q_d),
        Model::Simplified => *q_d,
    }
}
