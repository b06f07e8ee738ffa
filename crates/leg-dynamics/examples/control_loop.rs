//! A firmware-style control loop: the computed-torque law in f32, stepped at 1 kHz (no
//! allocation, no panic: every input goes through the guard), against a plant integrated
//! here in f64 from the full model's forward dynamics; once with the simplified internal
//! model (no C, no G: the paper's), once with the full one. At t = 0.3 s one sensor sample
//! is NaN, as a broken encoder read would be: the guard answers with its damping fallback
//! and says why.
//!
//!     cargo run --release -p leg-dynamics --example control_loop

use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, Controller, JointReference, JointState,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, Model};

const RATE: f64 = 1000.0; // Hz: the control loop
const SUBSTEPS: usize = 10; // the plant's semi-implicit Euler steps per control period

fn main() {
    for model in [Model::Simplified, Model::Full] {
        let error = run(model);
        println!("{model:?} internal model: error after 1 s {error:.3?} deg");
    }
}

/// One second of the loop toward a held target; the final error (deg) per joint.
fn run(model: Model) -> [f64; 3] {
    // The controller's leg and the plant's: the same parameters, in f32 and f64.
    let leg_f32 = Leg::<f32>::paper_default();
    let plant = Leg::<f64>::paper_default();
    // ω = 30 rad/s, critically damped: Kp = ω², Kd = 2ω (1/s², 1/s).
    let gains = ComputedTorqueGains::<f32>::critically_damped(30.0).expect("ω is positive");
    let controller = ComputedTorque::new(&leg_f32, model, gains);

    let target = Vector3::new(0.4_f32, 0.3, 1.2);
    let reference = JointReference::hold(target);
    let (mut q, mut qd) = (Vector3::new(0.0, 0.0, 1.5), Vector3::<f64>::zeros());
    let period = 1.0 / RATE;
    let mut faults = 0;
    for tick in 0..1000 {
        // The sensors, as the firmware reads them (f32); one bad sample at 0.3 s.
        let mut measured = JointState {
            q: q.cast::<f32>(),
            qd: qd.cast::<f32>(),
        };
        if tick == 300 {
            measured.q.y = f32::NAN;
        }
        let out = controller.torque(&measured, &reference);
        if let Some(fault) = out.fault {
            faults += 1;
            println!(
                "  t = {:.3} s: {fault:?}, torque {:.5?} N m (the damping fallback)",
                tick as f64 * period,
                out.torque.as_slice()
            );
        }
        // Zero-order hold: the torque acts on the plant for the whole period.
        let tau = out.torque.cast::<f64>();
        let h = period / SUBSTEPS as f64;
        for _ in 0..SUBSTEPS {
            let qdd = plant.forward_dynamics(&q, &qd, &tau, None, Model::Full);
            qd += qdd * h;
            q += qd * h;
        }
    }
    assert_eq!(faults, 1, "one bad sample, one faulted tick");
    let error = (target.cast::<f64>() - q).map(f64::to_degrees);
    [error.x, error.y, error.z]
}
