//! The Cartesian impedance law against what it must do on the model: hold a commanded
//! ground force at rest (exactly with the full internal model, off by `J⁻ᵀ G` with the
//! simplified one, checked by forward dynamics), act as a spring and a damper at the foot
//! (finite differences of the foot's position and velocity), feed forward the inverse
//! dynamics (against computed torque on its reference), and the guard's safe output.

mod common;

use common::*;
use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, Controller, Fault, FootReference, Impedance,
    ImpedanceFeedforward, ImpedanceGains, JointReference, JointState,
};
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{Leg, LegError, Model};
use proptest::prelude::*;

fn gains(stiffness: f64, damping: f64, feedforward: ImpedanceFeedforward) -> ImpedanceGains<f64> {
    ImpedanceGains::new(
        Vector3::repeat(stiffness),
        Vector3::repeat(damping),
        feedforward,
        Vector3::repeat(0.5),
    )
    .unwrap()
}

/// Away from the Jacobian's singularities (the foot on the yaw axis, the knee straight).
fn regular(leg: &Leg<f64>, q: &Vector3<f64>) -> bool {
    leg.jacobian(q).determinant().abs() > 1e-5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn at_rest_the_full_model_holds_the_commanded_ground_force_and_the_simplified_errs_by_j_inv_t_g(
        leg in leg(), q in angles(), wanted in forces()
    ) {
        prop_assume!(regular(&leg, &q));
        let state = JointState { q, qd: Vector3::zeros() };
        let reference = JointReference::hold(q);
        let stance = gains(800.0, 20.0, ImpedanceFeedforward::Gravity)
            .with_foot_force(-wanted)
            .unwrap();
        let j_t: Matrix3<f64> = leg.jacobian(&q).transpose();
        let j_inv_t_g = j_t.lu().solve(&leg.gravity_torque(&q)).unwrap();
        for (model, ground) in [(Model::Full, wanted), (Model::Simplified, wanted + j_inv_t_g)] {
            let mut limited = *leg.params();
            limited.torque_limit = Vector3::repeat(f64::INFINITY);
            let plant = Leg::new(limited).unwrap();
            let out = Impedance::new(&plant, model, stance).torque(&state, &reference);
            prop_assert!(out.fault.is_none() && !out.saturated);
            // The leg at rest under these torques and this ground force does not move.
            let qdd = plant.forward_dynamics(&q, &Vector3::zeros(), &out.torque, Some(&ground), Model::Full);
            let scale = 1.0 + plant.mass_matrix(&q).lu().solve(&out.torque).unwrap().norm();
            prop_assert!(qdd.norm() <= 1e-9 * scale, "{model:?}: {qdd}");
        }
    }

    #[test]
    fn the_foot_is_a_spring_and_a_damper_toward_its_reference(
        leg in leg(), q in angles(), step in angles(), qd in velocities()
    ) {
        prop_assume!(regular(&leg, &q));
        let k = Vector3::new(500.0, 800.0, 1200.0);
        let b = Vector3::new(10.0, 15.0, 25.0);
        // Simplified model with gravity feed-forward: τ_ff = 0, so u is the foot force alone.
        let law = ImpedanceGains::new(k, b, ImpedanceFeedforward::Gravity, Vector3::repeat(0.5)).unwrap();
        let mut limited = *leg.params();
        limited.torque_limit = Vector3::repeat(f64::INFINITY);
        let leg = Leg::new(limited).unwrap();
        let c = Impedance::new(&leg, Model::Simplified, law);
        let foot = |q: &Vector3<f64>| leg.forward_kinematics(q);
        // Spring: moved off the reference by a small δq, at rest, the torque is the work-
        // conjugate of the spring force −K (p(q) − p(q_d)), to first order in δq.
        let h = 1e-6;
        let moved = q + step * h;
        let u = c.torque(&JointState { q: moved, qd: Vector3::zeros() }, &JointReference::hold(q)).torque;
        let spring = -k.component_mul(&(foot(&moved) - foot(&q)));
        let by_work = |f: &Vector3<f64>, dq: &Vector3<f64>| {
            // The virtual work of a foot force over δq: f · (p(q + δq) − p(q)), centred.
            f.dot(&(foot(&(moved + dq * 1e-7)) - foot(&(moved - dq * 1e-7)))) / 2e-7
        };
        for axis in 0..3 {
            let dq = Vector3::ith(axis, 1.0);
            let work = by_work(&spring, &dq);
            prop_assert!((u[axis] - work).abs() <= 1e-6 * (1.0 + work.abs()) + 1e-9, "axis {axis}: {} vs {work}", u[axis]);
        }
        // Damper: on the reference angle, moving at q̇ toward a reference at rest, the power
        // is −Σ B_i v_i², v the foot's velocity (a centred difference of its position).
        let u = c.torque(&JointState { q, qd }, &JointReference::hold(q)).torque;
        let v = (foot(&(q + qd * 1e-7)) - foot(&(q - qd * 1e-7))) / 2e-7;
        let power = -b.component_mul(&v).dot(&v);
        prop_assert!((qd.dot(&u) - power).abs() <= 1e-5 * (1.0 + power.abs()), "{} vs {power}", qd.dot(&u));
    }

    #[test]
    fn on_its_reference_the_inverse_dynamics_feedforward_is_computed_torques(
        leg in leg_with_friction(), q in angles(), qd in velocities(), qdd in accelerations()
    ) {
        // On the reference (q = q_d, q̇ = q̇_d) the foot errors vanish: with no foot force,
        // impedance is ID(q_d, q̇_d, q̈_d), as computed torque is there, for either model.
        let mut limited = *leg.params();
        limited.torque_limit = Vector3::repeat(f64::INFINITY);
        limited.joint_lower = Vector3::repeat(-4.0);
        limited.joint_upper = Vector3::repeat(4.0);
        let leg = Leg::new(limited).unwrap();
        let state = JointState { q, qd };
        let reference = JointReference { q, qd, qdd };
        for model in [Model::Full, Model::Simplified] {
            let ours = Impedance::new(&leg, model, gains(900.0, 30.0, ImpedanceFeedforward::InverseDynamics))
                .torque(&state, &reference);
            let ct = ComputedTorque::new(&leg, model, ComputedTorqueGains::comparison_default())
                .torque(&state, &reference);
            prop_assert!((ours.torque - ct.torque).norm() <= 1e-9 * (1.0 + ct.torque.norm()));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Toward a foot reference in H: a spring and a damper at the foot, read off by finite
    /// differences of the torque in the reference (`∂u/∂p_d = Jᵀ K_c`, `∂u/∂v_d = Jᵀ B_c`),
    /// and the joint-reference step's torque when the foot reference is that step's foot.
    #[test]
    fn toward_a_foot_reference_the_law_is_a_spring_and_a_damper_at_the_foot(
        leg in leg(), q in angles(), qd in velocities(), q_d in angles(), qd_d in velocities()
    ) {
        prop_assume!(regular(&leg, &q));
        let mut unlimited = *leg.params();
        unlimited.torque_limit = Vector3::repeat(f64::INFINITY);
        let leg = Leg::new(unlimited).unwrap();
        let stiffness = Vector3::new(700.0, 900.0, 1100.0);
        let damping = Vector3::new(15.0, 20.0, 25.0);
        for model in [Model::Full, Model::Simplified] {
            let g = ImpedanceGains::new(stiffness, damping, ImpedanceFeedforward::Gravity, Vector3::repeat(0.5))
                .and_then(|g| g.with_foot_force(Vector3::new(1.0, -2.0, 30.0)))
                .unwrap();
            let c = Impedance::new(&leg, model, g);
            let state = JointState { q, qd };
            let wanted = leg.at(&q_d);
            let foot = FootReference { position: wanted.forward_kinematics(), velocity: wanted.jacobian() * qd_d };
            let toward = c.torque_toward_foot(&state, &foot);
            let joint = c.torque(&state, &JointReference { q: q_d, qd: qd_d, qdd: Vector3::zeros() });
            prop_assert!(toward.fault.is_none());
            prop_assert_eq!(toward.torque, joint.torque);
            let j_t = leg.jacobian(&q).transpose();
            for axis in 0..3 {
                let h = 1e-6;
                let mut moved = foot;
                moved.position[axis] += h;
                let du = (c.torque_toward_foot(&state, &moved).torque - toward.torque) / h;
                let expected = j_t.column(axis) * stiffness[axis];
                prop_assert!((du - expected).norm() <= 1e-5 * (1.0 + expected.norm()), "{du} {expected}");
                let mut faster = foot;
                faster.velocity[axis] += h;
                let du = (c.torque_toward_foot(&state, &faster).torque - toward.torque) / h;
                let expected = j_t.column(axis) * damping[axis];
                prop_assert!((du - expected).norm() <= 1e-5 * (1.0 + expected.norm()), "{du} {expected}");
            }
        }
    }
}

#[test]
fn toward_a_foot_reference_bad_input_gets_the_safe_output() {
    let leg = Leg::new(leg_dynamics::LegParams {
        torque_limit: Vector3::repeat(2.0),
        ..leg_dynamics::LegParams::paper_default()
    })
    .unwrap();
    let c = Impedance::new(
        &leg,
        Model::Full,
        gains(5000.0, 20.0, ImpedanceFeedforward::InverseDynamics),
    );
    let qd = Vector3::new(0.3, -0.2, 0.1);
    let state = JointState {
        q: Vector3::new(0.0, -0.5, 1.0),
        qd,
    };
    let here = leg.forward_kinematics(&state.q);
    let foot =
        |position: Vector3<f64>, velocity: Vector3<f64>| FootReference { position, velocity };
    for bad in [
        foot(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()),
        foot(here, Vector3::new(0.0, f64::INFINITY, 0.0)),
    ] {
        let out = c.torque_toward_foot(&state, &bad);
        assert_eq!(out.fault, Some(Fault::NonFiniteReference));
        assert_eq!(out.torque, -qd * 0.5);
    }
    let lost = JointState {
        q: state.q,
        qd: Vector3::new(0.0, f64::NAN, 0.0),
    };
    let out = c.torque_toward_foot(&lost, &foot(here, Vector3::zeros()));
    assert_eq!(out.fault, Some(Fault::NonFiniteState));
    assert!(out.torque.iter().all(|t| t.is_finite()));
    // Half a metre away: the spring asks more than τ_max, which is applied.
    let far = c.torque_toward_foot(
        &state,
        &foot(here + Vector3::new(0.5, 0.0, 0.0), Vector3::zeros()),
    );
    assert!(far.saturated && far.fault.is_none());
    assert!(far.torque.iter().all(|t| t.abs() <= 2.0));
    // At rest on the foot reference: the feed-forward is gravity compensation, G(q) with
    // the full model, whatever the gains say.
    let rest = JointState {
        q: state.q,
        qd: Vector3::zeros(),
    };
    let out = c.torque_toward_foot(&rest, &foot(here, Vector3::zeros()));
    assert!(
        (out.torque - leg.gravity_torque(&state.q)).norm() < 1e-12,
        "{}",
        out.torque
    );
}

#[test]
fn a_non_finite_state_falls_back_to_damping_and_the_torque_is_saturated() {
    let leg = Leg::<f64>::paper_default();
    let c = Impedance::new(
        &leg,
        Model::Full,
        gains(800.0, 20.0, ImpedanceFeedforward::Gravity),
    );
    let qd = Vector3::new(0.3, -0.2, 0.1);
    let out = c.torque(
        &JointState {
            q: Vector3::new(f64::NAN, 0.0, 0.0),
            qd,
        },
        &JointReference::hold(Vector3::zeros()),
    );
    assert_eq!(out.fault, Some(Fault::NonFiniteState));
    assert_eq!(out.torque, -qd * 0.5);
    // A reference 1 m of foot travel away: the spring asks more than τ_max, which is applied.
    let limited = Leg::new(leg_dynamics::LegParams {
        torque_limit: Vector3::repeat(2.0),
        ..*leg.params()
    })
    .unwrap();
    let far = Impedance::new(
        &limited,
        Model::Full,
        gains(5000.0, 0.0, ImpedanceFeedforward::Gravity),
    )
    .torque(
        &JointState {
            q: Vector3::new(0.0, -0.5, 1.0),
            qd: Vector3::zeros(),
        },
        &JointReference::hold(Vector3::new(0.0, 0.5, 0.2)),
    );
    assert!(far.saturated && far.fault.is_none());
    assert!(far.torque.iter().all(|t| t.abs() <= 2.0));
}

#[test]
fn bad_gains_and_forces_name_themselves() {
    let ok = Vector3::repeat(1.0);
    let bad = Vector3::new(1.0, -1.0, 1.0);
    let g = ImpedanceFeedforward::Gravity;
    for (args, name) in [
        ((bad, ok, ok), "stiffness"),
        ((ok, bad, ok), "damping"),
        ((ok, ok, bad), "fallback_damping"),
    ] {
        let err = ImpedanceGains::new(args.0, args.1, g, args.2).unwrap_err();
        assert_eq!(
            err,
            LegError::InvalidGain {
                name,
                joint: 1,
                value: -1.0
            }
        );
    }
    let nan = Vector3::new(0.0, 0.0, f64::NAN);
    let err = ImpedanceGains::new(ok, ok, g, ok)
        .unwrap()
        .with_foot_force(nan)
        .unwrap_err();
    assert!(matches!(err, LegError::NonFiniteFootForce { axis: 2, value } if value.is_nan()));
}

#[test]
fn f32_agrees_with_f64() {
    let leg = Leg::<f64>::paper_default();
    let leg32 = to_f32(&leg).unwrap();
    let q = Vector3::new(0.2, -0.4, 1.1);
    let qd = Vector3::new(0.5, -1.0, 2.0);
    let reference = JointReference {
        q: Vector3::new(0.1, -0.3, 1.0),
        qd: Vector3::zeros(),
        qdd: Vector3::zeros(),
    };
    let g64 = gains(800.0, 20.0, ImpedanceFeedforward::Gravity)
        .with_foot_force(Vector3::new(1.0, -2.0, -30.0))
        .unwrap();
    let g32 = ImpedanceGains::<f32>::new(
        Vector3::repeat(800.0),
        Vector3::repeat(20.0),
        ImpedanceFeedforward::Gravity,
        Vector3::repeat(0.5),
    )
    .unwrap()
    .with_foot_force(Vector3::new(1.0, -2.0, -30.0))
    .unwrap();
    let u64 = Impedance::new(&leg, Model::Full, g64)
        .torque(&JointState { q, qd }, &reference)
        .torque;
    let u32 = Impedance::new(&leg32, Model::Full, g32)
        .torque(
            &JointState {
                q: q.cast(),
                qd: qd.cast(),
            },
            &JointReference {
                q: reference.q.cast(),
                qd: reference.qd.cast(),
                qdd: reference.qdd.cast(),
            },
        )
        .torque;
    assert!((u32.cast::<f64>() - u64).norm() <= 1e-5 * u64.norm());
}
