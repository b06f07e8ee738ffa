//! The leg itself, simulated on the target between control ticks: f32 forward dynamics of
//! leg-dynamics under a torque held over the period (zero-order hold), integrated by RK4
//! with [`SUBSTEPS`] equal substeps, the same operations in the same order as leg-sim's
//! f64 integrator, so that the two runs differ by rounding only.

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, Model};

/// Control rate (Hz).
pub const RATE_HZ: u32 = 1000;

/// RK4 substeps per control period.
pub const SUBSTEPS: u32 = 10;

/// The leg's state: angles `q` (rad) and velocities `qd` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Joint angles (rad).
    pub q: Vector3<f32>,
    /// Joint velocities (rad/s).
    pub qd: Vector3<f32>,
}

/// A leg and the model of its dynamics that is integrated.
#[derive(Debug, Clone, Copy)]
pub struct Plant {
    /// The leg.
    pub leg: Leg<f32>,
    /// Full or simplified dynamics.
    pub model: Model,
}

impl Plant {
    /// The state one control period (1/[`RATE_HZ`] s) after `state` under the torque `tau`
    /// (N m) held constant.
    pub fn advance(&self, state: &State, tau: &Vector3<f32>) -> State {
        // The step and its fractions in f64, as leg-sim computes them, then rounded once.
        let h = 1.0 / f64::from(RATE_HZ) / f64::from(SUBSTEPS);
        let steps = Steps {
            half: (h / 2.0) as f32,
            sixth: (h / 6.0) as f32,
            full: h as f32,
        };
        let mut s = *state;
        for _ in 0..SUBSTEPS {
            s = self.rk4_step(&s, tau, &steps);
        }
        s
    }

    /// One classical RK4 step, written as leg-sim's: stages at `h/2`, `h/2`, `h`, combined as
    /// `x + (k1 + (k2 + k3) 2 + k4) h/6` component by component.
    #[inline(always)]
    fn rk4_step(&self, s: &State, tau: &Vector3<f32>, h: &Steps) -> State {
        let f = |q: &Vector3<f32>, qd: &Vector3<f32>| {
            self.leg.forward_dynamics(q, qd, tau, None, self.model)
        };
        let k1 = (s.qd, f(&s.q, &s.qd));
        let stage = |k: &(Vector3<f32>, Vector3<f32>), c: f32| {
            let qs = add_scaled(&s.q, &k.0, c);
            let qds = add_scaled(&s.qd, &k.1, c);
            (qds, f(&qs, &qds))
        };
        let k2 = stage(&k1, h.half);
        let k3 = stage(&k2, h.half);
        let k4 = stage(&k3, h.full);
        let combine = |x: &Vector3<f32>,
                       a: &Vector3<f32>,
                       b: &Vector3<f32>,
                       c: &Vector3<f32>,
                       d: &Vector3<f32>| {
            let sum = |a: f32, b: f32, c: f32, d: f32| a + (b + c) * 2.0 + d;
            Vector3::new(
                x.x + sum(a.x, b.x, c.x, d.x) * h.sixth,
                x.y + sum(a.y, b.y, c.y, d.y) * h.sixth,
                x.z + sum(a.z, b.z, c.z, d.z) * h.sixth,
            )
        };
        State {
            q: combine(&s.q, &k1.0, &k2.0, &k3.0, &k4.0),
            qd: combine(&s.qd, &k1.1, &k2.1, &k3.1, &k4.1),
        }
    }
}

/// The fractions of one RK4 step (s).
struct Steps {
    half: f32,
    sixth: f32,
    full: f32,
}

/// `a + b c`, component by component.
#[inline(always)]
fn add_scaled(a: &Vector3<f32>, b: &Vector3<f32>, c: f32) -> Vector3<f32> {
    Vector3::new(a.x + b.x * c, a.y + b.y * c, a.z + b.z * c)
}
