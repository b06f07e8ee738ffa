//! The controllers: their laws against what they must achieve on the model, and the safe
//! output for NaN, infinite and out-of-range input.

mod common;

use approx::assert_relative_eq;
use common::*;
use leg_dynamics::control::{
    ComputedTorque, ControlOutput, Controller, Fault, Feedforward, JointReference, JointState, Pd,
    PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model};
use proptest::prelude::*;

fn gains() -> PdGains<f64> {
    PdGains::paper_default()
}

fn limited_leg(tau_max: f64) -> Leg<f64> {
    Leg::new(LegParams {
        torque_limit: Vector3::repeat(tau_max),
        ..LegParams::paper_default()
    })
    .unwrap()
}

/// Every controller kind, with both internal models, on `leg`.
fn all_controllers(leg: &Leg<f64>) -> Vec<(&'static str, Box<dyn Controller<f64>>)> {
    all_controllers_with(leg, gains())
}

/// [`all_controllers`] with the given gains.
fn all_controllers_with(
    leg: &Leg<f64>,
    gains: PdGains<f64>,
) -> Vec<(&'static str, Box<dyn Controller<f64>>)> {
    let mut all: Vec<(&'static str, Box<dyn Controller<f64>>)> =
        vec![("pd", Box::new(Pd::new(leg, gains)))];
    for model in [Model::Full, Model::Simplified] {
        all.push(("pd_gravity", Box::new(PdGravity::new(leg, model, gains))));
        all.push(("feedforward", Box::new(Feedforward::new(leg, model, gains))));
        all.push((
            "computed_torque",
            Box::new(ComputedTorque::new(leg, model, gains)),
        ));
    }
    all
}

fn assert_safe(out: &ControlOutput<f64>, leg: &Leg<f64>) {
    for (t, limit) in out.torque.iter().zip(leg.params().torque_limit.iter()) {
        assert!(
            t.is_finite() && t.abs() <= *limit,
            "torque {t} beyond ±{limit}"
        );
    }
}

#[test]
fn pd_is_equation_30() {
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.1, -0.2, 1.5),
        qd: Vector3::new(0.5, 0.0, -1.0),
    };
    let reference = JointReference {
        q: Vector3::new(0.3, 0.0, 1.2),
        qd: Vector3::new(0.0, 1.0, 0.0),
        qdd: Vector3::zeros(),
    };
    let out = Pd::new(&leg, gains()).torque(&state, &reference);
    // Kp = diag(30, 30, 10), Kd = diag(0.7, 0.7, 0.12), by hand:
    let expected = Vector3::new(
        30.0 * 0.2 - 0.7 * 0.5,
        30.0 * 0.2 + 0.7 * 1.0,
        10.0 * -0.3 + 0.12 * 1.0,
    );
    assert_relative_eq!(out.torque, expected, epsilon = 1e-12);
    assert_eq!(
        (out.fault, out.saturated, out.reference_clamped),
        (None, false, false)
    );
}

proptest! {
    #[test]
    fn gravity_compensation_holds_the_leg_at_the_reference(leg in leg(), q in angles()) {
        let out = PdGravity::new(&leg, Model::Full, gains()).torque(&JointState { q, qd: Vector3::zeros() }, &JointReference::hold(q));
        let qdd = leg.forward_dynamics(&q, &Vector3::zeros(), &out.torque, None, Model::Full);
        prop_assert!(qdd.amax() < 1e-9, "q̈ = {}", qdd);
    }

    #[test]
    fn feedforward_on_the_reference_produces_its_acceleration(
        leg in leg(), q in angles(), qd in velocities(), qdd in accelerations(),
    ) {
        let out = Feedforward::new(&leg, Model::Full, gains()).torque(&JointState { q, qd }, &JointReference { q, qd, qdd });
        let achieved = leg.forward_dynamics(&q, &qd, &out.torque, None, Model::Full);
        assert_relative_eq!(achieved, qdd, epsilon = 1e-9, max_relative = 1e-9);
    }

    #[test]
    fn computed_torque_with_exact_model_linearises_the_error(
        leg in leg_with_friction(), q in angles(), qd in velocities(), reference in angles(), qdd_d in accelerations(),
    ) {
        let r = JointReference { q: reference, qd: Vector3::zeros(), qdd: qdd_d };
        let out = ComputedTorque::new(&leg, Model::Full, gains()).torque(&JointState { q, qd }, &r);
        let achieved = leg.forward_dynamics(&q, &qd, &out.torque, None, Model::Full);
        // ë + Kd ė + Kp e = 0 with e = q_d − q: q̈ = q̈_d + Kp e + Kd ė.
        let expected = qdd_d + gains().kp().component_mul(&(reference - q)) - gains().kd().component_mul(&qd);
        assert_relative_eq!(achieved, expected, epsilon = 1e-9, max_relative = 1e-9);
    }

    #[test]
    fn any_input_gives_a_finite_torque_within_limits(
        q in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e300), -10.0..10.0f64]),
        qd in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(f64::NEG_INFINITY), Just(1e300), -100.0..100.0f64]),
        q_d in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(1e10), -10.0..10.0f64]),
        qdd_d in prop::array::uniform3(prop_oneof![Just(f64::INFINITY), -1e6..1e6f64]),
    ) {
        let leg = limited_leg(2.5);
        let state = JointState { q: q.into(), qd: qd.into() };
        let reference = JointReference { q: q_d.into(), qd: Vector3::zeros(), qdd: qdd_d.into() };
        for (name, controller) in all_controllers(&leg) {
            let out = controller.torque(&state, &reference);
            for t in out.torque.iter() {
                prop_assert!(t.is_finite() && t.abs() <= 2.5, "{}: torque {}", name, t);
            }
        }
    }
}

#[test]
fn non_finite_state_gives_damping_or_zero_torque() {
    let leg = limited_leg(5.0);
    let reference = JointReference::hold(Vector3::new(0.0, 0.0, 1.0));
    for (name, controller) in all_controllers(&leg) {
        let nan_angle = JointState {
            q: Vector3::new(0.0, f64::NAN, 1.0),
            qd: Vector3::new(1.0, -2.0, 0.5),
        };
        let out = controller.torque(&nan_angle, &reference);
        assert_eq!(out.fault, Some(Fault::NonFiniteState), "{name}");
        assert_relative_eq!(out.torque, Vector3::new(-0.7, 1.4, -0.06), epsilon = 1e-12);
        let inf_rate = JointState {
            q: Vector3::zeros(),
            qd: Vector3::new(f64::INFINITY, 0.0, 0.0),
        };
        let out = controller.torque(&inf_rate, &reference);
        assert_eq!(
            (out.fault, out.torque),
            (Some(Fault::NonFiniteState), Vector3::zeros()),
            "{name}"
        );
    }
}

/// Each single NaN or infinity, in each component of each input, is told apart by its
/// source, for every controller, with damping gains and without (where `K_d q̇` is `0 · ∞`):
/// the guard's one probe must miss none of them. With finite joint limits an infinite
/// reference angle clamps to a finite one, so the torque alone would not show it.
#[test]
fn every_single_non_finite_input_is_a_fault_of_its_source() {
    let leg = limited_leg(5.0);
    let no_damping = PdGains::new(*gains().kp(), Vector3::zeros()).unwrap();
    let state = JointState {
        q: Vector3::new(0.1, 0.2, 1.0),
        qd: Vector3::new(1.0, 0.5, -1.0),
    };
    let reference = JointReference {
        q: Vector3::new(0.0, 0.3, 0.9),
        qd: Vector3::new(0.2, 0.0, 0.1),
        qdd: Vector3::new(1.0, -1.0, 2.0),
    };
    for gains in [gains(), no_damping] {
        for (name, controller) in all_controllers_with(&leg, gains) {
            for (input, joint, bad) in (0..5)
                .flat_map(|input| (0..3).map(move |joint| (input, joint)))
                .flat_map(|(i, j)| [f64::NAN, f64::INFINITY, f64::NEG_INFINITY].map(|b| (i, j, b)))
            {
                let (mut s, mut r) = (state, reference);
                let slot = [&mut s.q, &mut s.qd, &mut r.q, &mut r.qd, &mut r.qdd];
                slot.into_iter().nth(input).unwrap()[joint] = bad;
                let out = controller.torque(&s, &r);
                let expected = if input < 2 {
                    Fault::NonFiniteState
                } else {
                    Fault::NonFiniteReference
                };
                assert_eq!(
                    out.fault,
                    Some(expected),
                    "{name}, kd = {:?}: input {input}, joint {joint} = {bad}",
                    gains.kd()
                );
                assert_safe(&out, &leg);
            }
        }
    }
}

#[test]
fn non_finite_reference_gives_pure_damping() {
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.1, 0.2, 1.0),
        qd: Vector3::new(1.0, 0.0, -1.0),
    };
    for (name, controller) in all_controllers(&leg) {
        for bad in [
            JointReference {
                q: Vector3::new(f64::NAN, 0.0, 0.0),
                ..JointReference::hold(Vector3::zeros())
            },
            JointReference {
                qd: Vector3::new(0.0, f64::INFINITY, 0.0),
                ..JointReference::hold(Vector3::zeros())
            },
            JointReference {
                qdd: Vector3::new(0.0, 0.0, f64::NAN),
                ..JointReference::hold(Vector3::zeros())
            },
        ] {
            let out = controller.torque(&state, &bad);
            assert_eq!(out.fault, Some(Fault::NonFiniteReference), "{name}");
            assert_relative_eq!(out.torque, Vector3::new(-0.7, 0.0, 0.12), epsilon = 1e-12);
        }
    }
}

#[test]
fn overflowing_model_gives_non_finite_torque_fault() {
    // Finite but enormous velocities overflow C q̇ to infinity inside the model.
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.0, 0.3, 1.0),
        qd: Vector3::new(1e160, 1e160, 1e160),
    };
    let out = ComputedTorque::new(&leg, Model::Full, gains())
        .torque(&state, &JointReference::hold(Vector3::zeros()));
    assert_eq!(out.fault, Some(Fault::NonFiniteTorque));
    assert!(out.torque.iter().all(|t| t.is_finite()));
}

#[test]
fn torque_saturates_at_the_actuator_limit() {
    let leg = limited_leg(2.0);
    let state = JointState {
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
    };
    let out =
        Pd::new(&leg, gains()).torque(&state, &JointReference::hold(Vector3::new(1.0, -1.0, 0.1)));
    assert_eq!(out.torque, Vector3::new(2.0, -2.0, 1.0));
    assert!(out.saturated && out.fault.is_none());
    assert_safe(&out, &leg);
}

#[test]
fn huge_finite_inputs_whose_sum_overflows_are_nominal() {
    // The guard probes the sum of the inputs; here it overflows although every input and the
    // torque are finite, so the exact test behind the probe must keep the nominal output.
    let leg = Leg::paper_default();
    let huge = Vector3::repeat(1.7e308);
    let state = JointState {
        q: Vector3::zeros(),
        qd: huge,
    };
    let reference = JointReference {
        q: Vector3::zeros(),
        qd: huge,
        qdd: huge,
    };
    let out = Pd::new(&leg, gains()).torque(&state, &reference);
    assert_eq!(out.fault, None);
    assert_eq!(out.torque, Vector3::zeros());
    assert!(!out.saturated && !out.reference_clamped);
}

#[test]
fn reference_beyond_joint_limits_is_clamped() {
    let leg = Leg::new(LegParams {
        joint_lower: Vector3::new(-1.0, -1.0, 0.0),
        joint_upper: Vector3::new(1.0, 1.0, 2.5),
        ..LegParams::paper_default()
    })
    .unwrap();
    let state = JointState {
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
    };
    let out =
        Pd::new(&leg, gains()).torque(&state, &JointReference::hold(Vector3::new(3.0, 0.5, -1.0)));
    assert!(out.reference_clamped);
    assert_relative_eq!(out.torque, Vector3::new(30.0, 15.0, 0.0), epsilon = 1e-12);
}

#[test]
fn simplified_gravity_compensation_is_plain_pd() {
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.2, 0.4, 1.1),
        qd: Vector3::new(0.3, -0.1, 0.2),
    };
    let reference = JointReference::hold(Vector3::new(0.0, 0.5, 1.0));
    let pd = Pd::new(&leg, gains()).torque(&state, &reference);
    let simplified = PdGravity::new(&leg, Model::Simplified, gains()).torque(&state, &reference);
    assert_eq!(pd, simplified);
    let full = PdGravity::new(&leg, Model::Full, gains()).torque(&state, &reference);
    assert_relative_eq!(
        full.torque - pd.torque,
        leg.gravity_torque(&state.q),
        epsilon = 1e-12
    );
}

#[test]
fn f32_controllers_are_safe_too() {
    let leg = Leg::<f32>::paper_default();
    let gains = PdGains::<f32>::paper_default();
    let c = ComputedTorque::new(&leg, Model::Full, gains);
    let out = c.torque(
        &JointState {
            q: Vector3::new(f32::NAN, 0.0, 0.0),
            qd: Vector3::zeros(),
        },
        &JointReference::hold(Vector3::zeros()),
    );
    assert_eq!(
        (out.fault, out.torque),
        (Some(Fault::NonFiniteState), Vector3::zeros())
    );
}

#[test]
fn damping_fallback_that_overflows_gives_zero_torque() {
    // No torque limit, Kd = 10 and |q̇| near the float range: −Kd q̇ is infinite.
    let leg = Leg::paper_default();
    let gains = PdGains::new(Vector3::repeat(30.0), Vector3::repeat(10.0)).unwrap();
    let state = JointState {
        q: Vector3::new(f64::NAN, 0.0, 0.0),
        qd: Vector3::repeat(1e308),
    };
    let out = Pd::new(&leg, gains).torque(&state, &JointReference::hold(Vector3::zeros()));
    assert_eq!(
        (out.fault, out.torque),
        (Some(Fault::NonFiniteState), Vector3::zeros())
    );
}
