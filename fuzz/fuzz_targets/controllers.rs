//! Every controller on any input (any bit pattern in any state or reference component, any
//! valid gains, torque limits): the torque is finite and within ±τ_max, and a fault is
//! reported exactly when an input is not finite (or the law's torque is not).
#![no_main]

use arbitrary::Arbitrary;
use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, Controller, Fault, Feedforward, JointReference,
    JointState, Pd, PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
struct Input {
    inputs: [[u64; 3]; 5],
    gains: [[f64; 3]; 2],
    torque_limit: [f64; 3],
}

fn vec(bits: [u64; 3]) -> Vector3<f64> {
    Vector3::from(bits.map(f64::from_bits))
}

fuzz_target!(|input: Input| {
    let limit = Vector3::from(input.torque_limit.map(|x| x.abs()));
    let Ok(leg) = Leg::new(LegParams {
        torque_limit: limit,
        ..LegParams::paper_default()
    }) else {
        return;
    };
    let [q, qd, rq, rqd, rqdd] = input.inputs.map(vec);
    let state = JointState { q, qd };
    let reference = JointReference {
        q: rq,
        qd: rqd,
        qdd: rqdd,
    };
    let inputs_finite = [q, qd, rq, rqd, rqdd]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()));
    let [kp, kd] = input.gains.map(Vector3::from);
    let mut outputs = Vec::new();
    if let Ok(gains) = PdGains::new(kp, kd) {
        outputs.push(Pd::new(&leg, gains).torque(&state, &reference));
        for model in Model::ALL {
            outputs.push(PdGravity::new(&leg, model, gains).torque(&state, &reference));
            outputs.push(Feedforward::new(&leg, model, gains).torque(&state, &reference));
        }
    }
    if let Ok(gains) = ComputedTorqueGains::new(kp, kd) {
        for model in Model::ALL {
            outputs.push(ComputedTorque::new(&leg, model, gains).torque(&state, &reference));
        }
    }
    for out in outputs {
        for (t, l) in out.torque.iter().zip(limit.iter()) {
            assert!(t.is_finite() && t.abs() <= *l, "{out:?}");
        }
        match out.fault {
            None => assert!(inputs_finite, "{out:?}"),
            Some(Fault::NonFiniteTorque) => assert!(inputs_finite, "{out:?}"),
            Some(_) => assert!(!inputs_finite, "{out:?}"),
        }
    }
});
