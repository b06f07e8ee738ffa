//! Integration of the plant between control ticks, under a torque held constant
//! (zero-order hold).

use core::fmt::Debug;
use core::ops::{Add, Mul};

use leg_dynamics::lanes::{from_lanes, to_lanes};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Lanes, Leg, LegLanes, Model};

use crate::ground::Ground;

/// The leg's state `(q, q̇)` (rad, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Joint angles (rad).
    pub q: Vector3<f64>,
    /// Joint velocities (rad/s).
    pub qd: Vector3<f64>,
}

impl State {
    /// At rest at `q`.
    pub fn at_rest(q: Vector3<f64>) -> Self {
        Self {
            q,
            qd: Vector3::zeros(),
        }
    }
}

/// How the plant is integrated over one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta with this many equal substeps per period.
    Rk4 {
        /// Substeps per control period (≥ 1).
        substeps: u32,
    },
    /// Semi-implicit (symplectic) Euler, `q̇ += h q̈(q, q̇); q += h q̇`: what firmware runs.
    SemiImplicitEuler {
        /// Substeps per control period (≥ 1).
        substeps: u32,
    },
    /// Dormand–Prince 5(4) with adaptive, error-controlled steps (the `ode_solvers` crate):
    /// the reference against which the fixed-step integrators are judged.
    DormandPrince {
        /// Relative tolerance per step.
        rtol: f64,
        /// Absolute tolerance per step.
        atol: f64,
    },
}

impl Integrator {
    /// The integrators' names, as scenario files and Python's `simulate` write them.
    pub const NAMES: [&'static str; 3] = ["rk4", "semi_implicit_euler", "dormand_prince"];

    /// Dormand–Prince's tolerances (relative, absolute) where none are given.
    pub const DORMAND_PRINCE_TOLERANCES: (f64, f64) = (1e-10, 1e-12);

    /// The integrator named `name` (one of [`Integrator::NAMES`]): a fixed-step one with
    /// `substeps` per period, or Dormand–Prince with [`Integrator::DORMAND_PRINCE_TOLERANCES`];
    /// `None` for another name.
    pub fn named(name: &str, substeps: u32) -> Option<Self> {
        let (rtol, atol) = Self::DORMAND_PRINCE_TOLERANCES;
        match name {
            "rk4" => Some(Self::Rk4 { substeps }),
            "semi_implicit_euler" => Some(Self::SemiImplicitEuler { substeps }),
            "dormand_prince" => Some(Self::DormandPrince { rtol, atol }),
            _ => None,
        }
    }
}

impl Default for Integrator {
    /// RK4 with 10 substeps.
    fn default() -> Self {
        Self::Rk4 { substeps: 10 }
    }
}

/// The plant: a leg, the model its dynamics are integrated with, and the forces on its
/// foot: a schedule and, optionally, the ground's contact force.
#[derive(Debug, Clone, Copy)]
pub struct Plant<'a> {
    /// The leg.
    pub leg: &'a Leg<f64>,
    /// Full or simplified dynamics.
    pub model: Model,
    /// Piecewise-constant foot force (N, in H): `(t, F)` pairs, each force acting from its
    /// time (s) on, times increasing; before the first, and for an empty slice, none.
    pub foot_force: &'a [(f64, Vector3<f64>)],
    /// A ground the foot may touch: its contact force (a function of the state, evaluated
    /// at every stage of the integrator) adds to the scheduled force.
    pub ground: Option<Ground>,
}

/// A foot-force schedule that [`Plant::foot_force`] cannot take: what is wrong, where.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FootForceError {
    /// Entry `index`'s time (s) is NaN or infinite.
    NotFiniteTime {
        /// The entry.
        index: usize,
        /// Its time.
        value: f64,
    },
    /// Entry `index`'s time is not after the one before.
    NotIncreasing {
        /// The entry.
        index: usize,
        /// Its time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// Component `axis` of entry `index`'s force (N) is NaN or infinite.
    NotFiniteForce {
        /// The entry.
        index: usize,
        /// The component, 0 to 2 (x, y, z of H).
        axis: usize,
        /// Its value.
        value: f64,
    },
}

impl core::fmt::Display for FootForceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::NotFiniteTime { index, value } => {
                write!(f, "entry {index}: the time must be finite (s), got {value}")
            }
            Self::NotIncreasing { index, t, previous } => write!(
                f,
                "entry {index}: the time {t} s must be after the one before, {previous} s"
            ),
            Self::NotFiniteForce { index, axis, value } => write!(
                f,
                "entry {index}: force[{axis}] must be finite (N), got {value}"
            ),
        }
    }
}

impl std::error::Error for FootForceError {}

/// Checks a schedule for [`Plant::foot_force`]: finite times, strictly increasing, and
/// finite forces.
///
/// # Errors
/// The first entry that is not, as a [`FootForceError`].
pub fn check_foot_force(schedule: &[(f64, Vector3<f64>)]) -> Result<(), FootForceError> {
    let mut previous: Option<f64> = None;
    for (index, &(t, force)) in schedule.iter().enumerate() {
        if !t.is_finite() {
            return Err(FootForceError::NotFiniteTime { index, value: t });
        }
        if let Some(previous) = previous
            && t <= previous
        {
            return Err(FootForceError::NotIncreasing { index, t, previous });
        }
        if let Some(axis) = force.iter().position(|x| !x.is_finite()) {
            return Err(FootForceError::NotFiniteForce {
                index,
                axis,
                value: force[axis],
            });
        }
        previous = Some(t);
    }
    Ok(())
}

impl Plant<'_> {
    /// A plant with no foot force.
    pub fn unloaded(leg: &Leg<f64>, model: Model) -> Plant<'_> {
        Plant {
            leg,
            model,
            foot_force: &[],
            ground: None,
        }
    }

    /// The ground's force on the foot at `state` (N, in H), if there is a ground.
    pub fn contact_force(&self, state: &State) -> Option<Vector3<f64>> {
        self.ground
            .map(|ground| ground.force_on(self.leg, &state.q, &state.qd))
    }

    /// `q̈` at `(q, q̇)` under the torque `tau` and the scheduled foot force `scheduled`,
    /// plus the ground's force if there is a ground.
    fn acceleration(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        tau: &Vector3<f64>,
        scheduled: Option<&Vector3<f64>>,
    ) -> Vector3<f64> {
        let Some(ground) = &self.ground else {
            return self.leg.forward_dynamics(q, qd, tau, scheduled, self.model);
        };
        // One configuration for the contact's kinematics and the dynamics.
        let at = self.leg.at(q);
        let contact = ground.force_at(&at, qd);
        let total = scheduled.map_or(contact, |f| f + contact);
        at.forward_dynamics(qd, tau, Some(&total), self.model)
    }

    /// The foot force acting at time `t` (s), if any.
    pub fn foot_force_at(&self, t: f64) -> Option<Vector3<f64>> {
        self.foot_force
            .iter()
            .take_while(|(start, _)| *start <= t)
            .last()
            .map(|(_, f)| *f)
    }

    /// `(q̇, q̈)` at `state` under the torque `tau` (N m) and the scheduled foot force
    /// `force`, plus the ground's if there is a ground.
    pub fn derivative_with(
        &self,
        state: &State,
        tau: &Vector3<f64>,
        force: Option<&Vector3<f64>>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        (state.qd, self.acceleration(&state.q, &state.qd, tau, force))
    }

    /// `(q̇, q̈)` at `state` under the torque `tau` (N m), without scheduled foot force.
    pub fn derivative(&self, state: &State, tau: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        self.derivative_with(state, tau, None)
    }

    /// Advances `state` by `period` (s) from time `t` under the constant torque `tau`; the
    /// foot force is the one acting at `t` (forces change at control ticks).
    pub fn advance(
        &self,
        state: &State,
        tau: &Vector3<f64>,
        t: f64,
        period: f64,
        integrator: Integrator,
    ) -> State {
        let force = self.foot_force_at(t);
        let force = force.as_ref();
        match integrator {
            Integrator::Rk4 { substeps } => {
                let n = substeps.max(1);
                let h = period / f64::from(n);
                (0..n).fold(*state, |s, _| self.rk4_step_with(&s, tau, force, h))
            }
            Integrator::SemiImplicitEuler { substeps } => {
                let n = substeps.max(1);
                let h = period / f64::from(n);
                (0..n).fold(*state, |s, _| {
                    let (_, qdd) = self.derivative_with(&s, tau, force);
                    let qd = s.qd + qdd * h;
                    State {
                        q: s.q + qd * h,
                        qd,
                    }
                })
            }
            Integrator::DormandPrince { rtol, atol } => {
                self.dormand_prince(state, tau, force, period, rtol, atol)
            }
        }
    }

    /// Dormand–Prince over `period` from `state`; on a solver failure (step size underflow,
    /// too many steps) the state is returned as NaN, which the controller then faults on.
    fn dormand_prince(
        &self,
        state: &State,
        tau: &Vector3<f64>,
        force: Option<&Vector3<f64>>,
        period: f64,
        rtol: f64,
        atol: f64,
    ) -> State {
        struct Ode<'p, 'l> {
            plant: &'p Plant<'l>,
            tau: Vector3<f64>,
            force: Option<Vector3<f64>>,
        }
        impl ode_solvers::System<f64, ode_solvers::Vector6<f64>> for Ode<'_, '_> {
            fn system(
                &self,
                _t: f64,
                y: &ode_solvers::Vector6<f64>,
                dy: &mut ode_solvers::Vector6<f64>,
            ) {
                let s = State {
                    q: Vector3::new(y[0], y[1], y[2]),
                    qd: Vector3::new(y[3], y[4], y[5]),
                };
                let (qd, qdd) = self
                    .plant
                    .derivative_with(&s, &self.tau, self.force.as_ref());
                *dy = ode_solvers::Vector6::new(qd.x, qd.y, qd.z, qdd.x, qdd.y, qdd.z);
            }
        }
        let y0 = ode_solvers::Vector6::new(
            state.q.x, state.q.y, state.q.z, state.qd.x, state.qd.y, state.qd.z,
        );
        // Sparse output: the solution at each accepted step, the last one exactly at `period`
        // (dense output would interpolate it with the lower-order continuous extension).
        let mut solver = ode_solvers::Dopri5::from_param(
            Ode {
                plant: self,
                tau: *tau,
                force: force.copied(),
            },
            0.0,
            period,
            period,
            y0,
            rtol,
            atol,
            0.9,
            0.04,
            0.2,
            10.0,
            period,
            0.0,
            crate::simulate::DORMAND_PRINCE_MAX_STEPS,
            1000,
            ode_solvers::OutputType::Sparse,
        );
        match (solver.integrate(), solver.y_out().last()) {
            (Ok(_), Some(y)) => State {
                q: Vector3::new(y[0], y[1], y[2]),
                qd: Vector3::new(y[3], y[4], y[5]),
            },
            _ => State {
                q: Vector3::repeat(f64::NAN),
                qd: Vector3::repeat(f64::NAN),
            },
        }
    }

    /// One classical RK4 step of length `h` without scheduled foot force.
    pub fn rk4_step(&self, s: &State, tau: &Vector3<f64>, h: f64) -> State {
        self.rk4_step_with(s, tau, None, h)
    }

    /// One classical RK4 step of length `h` under the scheduled foot force `force` (and the
    /// ground's, if there is a ground).
    pub fn rk4_step_with(
        &self,
        s: &State,
        tau: &Vector3<f64>,
        force: Option<&Vector3<f64>>,
        h: f64,
    ) -> State {
        let (q, qd) = rk4(&s.q, &s.qd, h, |q, qd| self.acceleration(q, qd, tau, force));
        State { q, qd }
    }
}

/// The arithmetic the RK4 step is written in: `f64` for one plant, [`Lanes`] of `f64` for
/// `N` plants in lockstep. Only `+`, `×` and constants are needed, so that a lane's step is
/// the scalar step's operations, in the same order, and so bit for bit its result.
trait StepArithmetic:
    Copy + PartialEq + Debug + 'static + Add<Output = Self> + Mul<Output = Self>
{
    /// `x` (in every lane).
    fn splat(x: f64) -> Self;
}

impl StepArithmetic for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
}

impl<const N: usize> StepArithmetic for Lanes<f64, N> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes::splat(x)
    }
}

/// `a + b c`, component by component.
#[inline(always)]
fn add_scaled<S: StepArithmetic>(a: &Vector3<S>, b: &Vector3<S>, c: S) -> Vector3<S> {
    Vector3::new(a.x + b.x * c, a.y + b.y * c, a.z + b.z * c)
}

/// One classical RK4 step of length `h` of `q̈ = f(q, q̇)` from `(q, q̇)`, in scalars or in
/// lanes: the same operations either way, so a lane's step is bit for bit the scalar one.
#[inline(always)]
fn rk4<S: StepArithmetic>(
    q: &Vector3<S>,
    qd: &Vector3<S>,
    h: f64,
    f: impl Fn(&Vector3<S>, &Vector3<S>) -> Vector3<S>,
) -> (Vector3<S>, Vector3<S>) {
    let (half, sixth, two, full) = (
        S::splat(h / 2.0),
        S::splat(h / 6.0),
        S::splat(2.0),
        S::splat(h),
    );
    let k1 = (*qd, f(q, qd));
    let stage = |k: &(Vector3<S>, Vector3<S>), c: S| {
        let (qs, qds) = (add_scaled(q, &k.0, c), add_scaled(qd, &k.1, c));
        (qds, f(&qs, &qds))
    };
    let k2 = stage(&k1, half);
    let k3 = stage(&k2, half);
    let k4 = stage(&k3, full);
    // x + (k1 + (k2 + k3) 2 + k4) h/6, component by component.
    let combine = |x: &Vector3<S>, k: [&Vector3<S>; 4]| {
        let sum = |i: usize| k[0][i] + (k[1][i] + k[2][i]) * two + k[3][i];
        Vector3::new(
            x.x + sum(0) * sixth,
            x.y + sum(1) * sixth,
            x.z + sum(2) * sixth,
        )
    };
    (
        combine(q, [&k1.0, &k2.0, &k3.0, &k4.0]),
        combine(qd, [&k1.1, &k2.1, &k3.1, &k4.1]),
    )
}

/// `N` plants advanced together, in lockstep: RK4 on `N` lanes of [`LegLanes`], so that
/// the `N` chains of forward dynamics become one chain of SIMD operations instead of `N`
/// chains each waiting on its own latency. Each plant's result is bit for bit what
/// [`Plant::advance`] gives it alone.
#[derive(Debug, Clone, Copy)]
pub struct PlantLanes<'a, const N: usize> {
    plants: [Plant<'a>; N],
    lanes: LegLanes<f64, N>,
}

impl<'a, const N: usize> PlantLanes<'a, N> {
    /// The plants, lane `i` being `plants[i]`.
    pub fn new(plants: [Plant<'a>; N]) -> Self {
        Self {
            plants,
            lanes: LegLanes::new(plants.map(|p| p.leg), plants.map(|p| p.model)),
        }
    }

    /// Advances each `states[i]` by `period` (s) from time `t` under the constant torque
    /// `torques[i]`, as [`Plant::advance`]; in lockstep for RK4 without foot force or
    /// ground, plant by plant otherwise.
    pub fn advance(
        &self,
        states: &[State; N],
        torques: &[Vector3<f64>; N],
        t: f64,
        period: f64,
        integrator: Integrator,
    ) -> [State; N] {
        let loaded = self
            .plants
            .iter()
            .any(|p| p.ground.is_some() || p.foot_force_at(t).is_some());
        let substeps = match integrator {
            Integrator::Rk4 { substeps } if !loaded => substeps,
            _ => {
                let mut out = *states;
                for ((o, plant), tau) in out.iter_mut().zip(&self.plants).zip(torques) {
                    *o = plant.advance(o, tau, t, period, integrator);
                }
                return out;
            }
        };
        let n = substeps.max(1);
        let h = period / f64::from(n);
        let tau = to_lanes(torques);
        let mut q: Vector3<Lanes<f64, N>> = to_lanes(&states.map(|s| s.q));
        let mut qd = to_lanes(&states.map(|s| s.qd));
        for _ in 0..n {
            (q, qd) = rk4(&q, &qd, h, |q, qd| self.lanes.forward_dynamics(q, qd, &tau));
        }
        let (q, qd) = (from_lanes(&q), from_lanes(&qd));
        let mut out = *states;
        for ((o, q), qd) in out.iter_mut().zip(q).zip(qd) {
            *o = State { q, qd };
        }
        out
    }
}
