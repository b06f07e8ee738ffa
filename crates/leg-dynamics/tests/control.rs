//! The controllers: their laws against what they must achieve on the model, and the safe
//! output for NaN, infinite and out-of-range input, for the crate's laws and for laws of a
//! user's own.

mod common;

use core::f64::consts::{FRAC_PI_2, PI};

use approx::assert_relative_eq;
use common::*;
use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, ControlLaw, ControlOutput, Controller, Fault, Feedforward,
    Guard, Guarded, JointReference, JointState, Limits, Pd, PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegError, LegParams, Model};
use proptest::prelude::*;

fn gains() -> PdGains<f64> {
    PdGains::paper_default()
}

fn ct_gains() -> ComputedTorqueGains<f64> {
    ComputedTorqueGains::comparison_default()
}

fn limited_leg(tau_max: f64) -> Leg<f64> {
    Leg::new(LegParams {
        torque_limit: Vector3::repeat(tau_max),
        ..LegParams::paper_default()
    })
    .unwrap()
}

/// A controller under test, its name and its guard's fallback damping (N m s/rad).
type Named = (&'static str, Box<dyn Controller<f64>>, Vector3<f64>);

fn named<L: ControlLaw<f64> + 'static>(name: &'static str, c: Guarded<f64, L>) -> Named {
    let damping = *c.guard().damping();
    (name, Box::new(c), damping)
}

/// Every controller kind, with both internal models, on `leg`.
fn all_controllers(leg: &Leg<f64>) -> Vec<Named> {
    all_controllers_with(leg, gains())
}

/// [`all_controllers`] with the given gains (computed torque reading them in 1/s², 1/s).
fn all_controllers_with(leg: &Leg<f64>, gains: PdGains<f64>) -> Vec<Named> {
    let ct = ComputedTorqueGains::new(*gains.kp(), *gains.kd()).unwrap();
    let mut all = vec![named("pd", Pd::new(leg, gains))];
    for model in [Model::Full, Model::Simplified] {
        all.push(named("pd_gravity", PdGravity::new(leg, model, gains)));
        all.push(named("feedforward", Feedforward::new(leg, model, gains)));
        all.push(named(
            "computed_torque",
            ComputedTorque::new(leg, model, ct),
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

// Laws of a user's own, which the guard must protect without knowing their form.

/// Velocity tracking that never reads the angles: `u = k (q̇_d − q̇)`.
#[derive(Debug, Clone, Copy)]
struct VelocityOnly {
    k: f64,
}

impl ControlLaw<f64> for VelocityOnly {
    fn torque(&self, state: &JointState<f64>, reference: &JointReference<f64>) -> Vector3<f64> {
        (reference.qd - state.qd) * self.k
    }
}

/// A law that reads nothing: a constant torque.
#[derive(Debug, Clone, Copy)]
struct Constant(Vector3<f64>);

impl ControlLaw<f64> for Constant {
    fn torque(&self, _: &JointState<f64>, _: &JointReference<f64>) -> Vector3<f64> {
        self.0
    }
}

/// A broken law: NaN whatever the input.
#[derive(Debug, Clone, Copy)]
struct AlwaysNan;

impl ControlLaw<f64> for AlwaysNan {
    fn torque(&self, _: &JointState<f64>, _: &JointReference<f64>) -> Vector3<f64> {
        Vector3::repeat(f64::NAN)
    }
}

fn user_controllers(leg: &Leg<f64>, damping: Vector3<f64>) -> Vec<Named> {
    let guard = Guard::new(Limits::of(leg), damping).unwrap();
    vec![
        named(
            "velocity only",
            Guarded::from_parts(VelocityOnly { k: 0.5 }, guard),
        ),
        named(
            "constant",
            Guarded::from_parts(Constant(Vector3::new(0.1, -0.2, 0.3)), guard),
        ),
        named("always NaN", Guarded::from_parts(AlwaysNan, guard)),
        named(
            "closure ignoring the state",
            Guarded::from_parts(|_: &JointState<f64>, r: &JointReference<f64>| r.qdd, guard),
        ),
    ]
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

    /// Off the reference, feed-forward is the model's torque along the reference plus the
    /// PD torque of the error, for either internal model.
    #[test]
    fn feedforward_off_the_reference_adds_pd_to_the_inverse_dynamics(
        leg in leg_with_friction(), q in angles(), qd in velocities(),
        q_d in angles(), qd_d in velocities(), qdd_d in accelerations(),
    ) {
        let state = JointState { q, qd };
        let r = JointReference { q: q_d, qd: qd_d, qdd: qdd_d };
        for model in [Model::Full, Model::Simplified] {
            let out = Feedforward::new(&leg, model, gains()).torque(&state, &r);
            let model_torque = leg.inverse_dynamics(&q_d, &qd_d, &qdd_d, None, model);
            // The paper's stiffness times the error plus its damping times the rate error.
            let pd = Vector3::new(30.0, 30.0, 10.0).component_mul(&(q_d - q))
                + Vector3::new(0.7, 0.7, 0.12).component_mul(&(qd_d - qd));
            assert_relative_eq!(out.torque, model_torque + pd, epsilon = 1e-9, max_relative = 1e-9);
        }
    }

    /// With an exact model the tracking error `e = q_d − q` obeys the linear, decoupled
    /// `ë + K_d ė + K_p e = 0`, whatever the leg, the state and the reference.
    #[test]
    fn computed_torque_with_exact_model_linearises_the_error(
        leg in leg_with_friction(), q in angles(), qd in velocities(),
        q_d in angles(), qd_d in velocities(), qdd_d in accelerations(),
        omega in 1.0f64..60.0,
    ) {
        let gains = ComputedTorqueGains::critically_damped(omega).unwrap();
        let r = JointReference { q: q_d, qd: qd_d, qdd: qdd_d };
        let out = ComputedTorque::new(&leg, Model::Full, gains).torque(&JointState { q, qd }, &r);
        prop_assert_eq!(out.fault, None);
        let achieved = leg.forward_dynamics(&q, &qd, &out.torque, None, Model::Full);
        let (e, e_dot, e_ddot) = (q_d - q, qd_d - qd, qdd_d - achieved);
        // Critically damped at ω: ë + 2ω ė + ω² e = 0.
        let residual = e_ddot + e_dot * (2.0 * omega) + e * (omega * omega);
        let scale = 1.0 + achieved.amax() + (e * omega * omega).amax();
        prop_assert!(residual.amax() < 1e-9 * scale, "residual {}", residual);
    }

    #[test]
    fn computed_torque_fallback_never_damps_faster_than_its_gains(
        leg in leg(), q in angles(), omega in 1.0f64..100.0,
    ) {
        let gains = ComputedTorqueGains::critically_damped(omega).unwrap();
        let b = gains.fallback_damping(&leg);
        let d = leg.mass_matrix(&q);
        for i in 0..3 {
            // The fallback decays joint i's velocity at b_i / D_ii(q), at most K_d,i.
            let rate = b[i] / d[(i, i)];
            prop_assert!(rate > 0.0 && rate <= 2.0 * omega * (1.0 + 1e-12), "joint {}: {} 1/s", i, rate);
        }
    }

    #[test]
    fn any_input_gives_a_finite_torque_within_limits(
        q in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e300), -10.0..10.0f64]),
        qd in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(f64::NEG_INFINITY), Just(1e300), -100.0..100.0f64]),
        q_d in prop::array::uniform3(prop_oneof![Just(f64::NAN), Just(1e10), -10.0..10.0f64]),
        qd_d in prop::array::uniform3(prop_oneof![Just(f64::INFINITY), Just(-1e300), -10.0..10.0f64]),
        qdd_d in prop::array::uniform3(prop_oneof![Just(f64::INFINITY), -1e6..1e6f64]),
    ) {
        let leg = limited_leg(2.5);
        let state = JointState { q: q.into(), qd: qd.into() };
        let reference = JointReference { q: q_d.into(), qd: qd_d.into(), qdd: qdd_d.into() };
        let controllers = all_controllers(&leg).into_iter().chain(user_controllers(&leg, Vector3::repeat(0.7)));
        for (name, controller, _) in controllers {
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
    let qd = Vector3::new(1.0, -2.0, 0.5);
    for (name, controller, damping) in all_controllers(&leg) {
        let nan_angle = JointState {
            q: Vector3::new(0.0, f64::NAN, 1.0),
            qd,
        };
        let out = controller.torque(&nan_angle, &reference);
        assert_eq!(out.fault, Some(Fault::NonFiniteState), "{name}");
        assert_relative_eq!(out.torque, -damping.component_mul(&qd), epsilon = 1e-12);
        assert!(damping.iter().all(|b| *b > 0.0), "{name}: {damping}");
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

#[test]
fn pd_gain_laws_fall_back_to_their_damping_gains() {
    let leg = Leg::paper_default();
    let kd = Vector3::new(0.7, 0.7, 0.12);
    assert_eq!(Pd::new(&leg, gains()).guard().damping(), &kd);
    for model in [Model::Full, Model::Simplified] {
        assert_eq!(PdGravity::new(&leg, model, gains()).guard().damping(), &kd);
        assert_eq!(
            Feedforward::new(&leg, model, gains()).guard().damping(),
            &kd
        );
    }
}

/// Links flatter across than along (`I_xx > I_zz`, so D11 is least with both links level,
/// not along the yaw axis): the fallback still damps the yaw joint at `K_d` times the least
/// D11 it ever sees, and never faster than `K_d` anywhere.
#[test]
fn computed_torque_fallback_damping_of_flat_links_is_kd_times_the_least_yaw_inertia() {
    let leg = Leg::new(flat_links()).unwrap();
    let gains = ct_gains();
    let kd = gains.kd().x;
    let b = gains.fallback_damping(&leg).x;
    let level = leg.mass_matrix(&Vector3::zeros())[(0, 0)];
    let along_yaw = leg.mass_matrix(&Vector3::new(0.0, FRAC_PI_2, 0.0))[(0, 0)];
    assert!(level < along_yaw, "{level} against {along_yaw}");
    assert!(
        b <= kd * level && b > kd * level * (1.0 - 1e-3),
        "{b} against {}",
        kd * level
    );
    for i in 0..24 {
        for j in 0..24 {
            let q = Vector3::new(0.3, f64::from(i) * PI / 12.0, f64::from(j) * PI / 12.0);
            let rate = b / leg.mass_matrix(&q)[(0, 0)];
            assert!(rate <= kd * (1.0 + 1e-12), "{q}: {rate} 1/s against {kd}");
        }
    }
}

/// The computed-torque fallback damps each joint at its gain `K_d` (1/s) times the smallest
/// inertia that joint ever sees (kg m²): here with both links along the yaw axis and the knee
/// folded back, `q = (0, π/2, π)`, where the paper's leg has the least inertia on every axis.
#[test]
fn computed_torque_fallback_damping_is_kd_times_the_least_inertia() {
    let leg = Leg::paper_default();
    let c = ComputedTorque::new(&leg, Model::Full, ct_gains());
    let d = leg.mass_matrix(&Vector3::new(0.0, FRAC_PI_2, PI));
    let least = Vector3::new(d[(0, 0)], d[(1, 1)], d[(2, 2)]);
    assert_relative_eq!(
        *c.guard().damping(),
        least * 60.0,
        max_relative = 1e-12,
        epsilon = 1e-15
    );
    // And the fallback torque is that damping against the velocity, in N m.
    let qd = Vector3::new(2.0, -1.0, 3.0);
    let out = c.torque(
        &JointState {
            q: Vector3::new(f64::NAN, 0.0, 0.0),
            qd,
        },
        &JointReference::hold(Vector3::zeros()),
    );
    assert_eq!(out.fault, Some(Fault::NonFiniteState));
    assert_relative_eq!(
        out.torque,
        -(least * 60.0).component_mul(&qd),
        max_relative = 1e-12
    );
}

/// Each single NaN or infinity, in each component of each input, is told apart by its
/// source, for every controller and for laws of a user's own that ignore some inputs or
/// return NaN, with damping and without (where `K_d q̇` is `0 · ∞`): the guard's one probe
/// must miss none of them. With finite joint limits an infinite reference angle clamps to a
/// finite one, so the torque alone would not show it.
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
        let controllers = all_controllers_with(&leg, gains)
            .into_iter()
            .chain(user_controllers(&leg, *gains.kd()));
        for (name, controller, _) in controllers {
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
                assert!(!out.saturated && !out.reference_clamped, "{name}");
            }
        }
    }
}

#[test]
fn user_laws_on_finite_input() {
    let leg = limited_leg(0.25);
    let damping = Vector3::new(0.1, 0.2, 0.3);
    let guard = Guard::new(Limits::of(&leg), damping).unwrap();
    let state = JointState {
        q: Vector3::new(0.1, 0.2, 1.0),
        qd: Vector3::new(1.0, 0.5, -1.0),
    };
    let reference = JointReference::hold(Vector3::zeros());
    // A law that returns NaN from finite input: its own fault, pure damping.
    let out = Guarded::from_parts(AlwaysNan, guard).torque(&state, &reference);
    assert_eq!(out.fault, Some(Fault::NonFiniteTorque));
    // −b ⊙ q̇ = (−0.1, −0.1, 0.3) N m, within the 0.25 N m limit.
    assert_relative_eq!(out.torque, Vector3::new(-0.1, -0.1, 0.25), epsilon = 1e-12);
    // A law that ignores the state: nominal, saturated on joint 3 only.
    let c = Guarded::from_parts(Constant(Vector3::new(0.1, -0.2, 0.3)), guard);
    let out = c.torque(&state, &reference);
    assert_eq!(out.torque, Vector3::new(0.1, -0.2, 0.25));
    assert!(out.fault.is_none() && out.saturated && !out.reference_clamped);
    assert_eq!(c.guard().damping(), &damping);
    assert_eq!(c.law().0, Vector3::new(0.1, -0.2, 0.3));
}

/// A law is called on finite inputs only: a non-finite input is answered before it runs,
/// and every input it does see is finite, on the nominal path and on the clamping one.
#[test]
fn a_law_never_sees_a_non_finite_input() {
    use core::cell::Cell;
    let leg = limited_leg(5.0);
    let guard = Guard::new(Limits::of(&leg), Vector3::repeat(0.1)).unwrap();
    let calls = Cell::new(0u32);
    let spy = Guarded::from_parts(
        |s: &JointState<f64>, r: &JointReference<f64>| {
            calls.set(calls.get() + 1);
            let all = [s.q, s.qd, r.q, r.qd, r.qdd];
            assert!(
                all.iter().all(|v| v.iter().all(|x| x.is_finite())),
                "{s:?} {r:?}"
            );
            Vector3::zeros()
        },
        guard,
    );
    let state = JointState {
        q: Vector3::new(0.1, 0.2, 1.0),
        qd: Vector3::new(1.0, 0.5, -1.0),
    };
    let reference = JointReference::hold(Vector3::new(0.0, 0.3, 0.9));
    for input in 0..5 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (mut s, mut r) = (state, reference);
            let slot = [&mut s.q, &mut s.qd, &mut r.q, &mut r.qd, &mut r.qdd];
            slot.into_iter().nth(input).unwrap()[1] = bad;
            assert!(spy.torque(&s, &r).fault.is_some());
        }
    }
    assert_eq!(calls.get(), 0, "the law ran on a non-finite input");
    // Finite inputs reach it, beyond the limits (clamped) and with an overflowing sum too.
    let far = JointReference::hold(Vector3::new(0.0, 1e300, -1e300));
    let huge = JointState {
        q: Vector3::repeat(f64::MAX),
        qd: Vector3::repeat(f64::MAX),
    };
    for (s, r) in [(state, reference), (state, far), (huge, reference)] {
        assert!(spy.torque(&s, &r).fault.is_none());
    }
    assert_eq!(calls.get(), 3);
}

/// The reference a law receives has its angles clamped into the joint limits.
#[test]
fn a_law_sees_the_reference_clamped() {
    let leg = Leg::new(LegParams {
        joint_lower: Vector3::new(-1.0, -0.5, 0.0),
        joint_upper: Vector3::new(1.0, 0.5, 2.5),
        ..LegParams::paper_default()
    })
    .unwrap();
    let guard = Guard::new(Limits::of(&leg), Vector3::zeros()).unwrap();
    // A law that outputs, as N m, the reference angles it was given.
    let echo = Guarded::from_parts(|_: &JointState<f64>, r: &JointReference<f64>| r.q, guard);
    let still = JointState {
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
    };
    let out = echo.torque(
        &still,
        &JointReference::hold(Vector3::new(0.3, f64::MAX, -3.0)),
    );
    assert_eq!(out.torque, Vector3::new(0.3, 0.5, 0.0));
    assert!(out.reference_clamped && out.fault.is_none());

    // One joint at a time with limits that exclude zero, the others at zero within theirs:
    // the angle mirrored onto its lower limit (−0.25 to 0.25) is clamped and flagged.
    for joint in 0..3 {
        let mut lower = Vector3::repeat(-1.0);
        lower[joint] = 0.25;
        let leg = Leg::new(LegParams {
            joint_lower: lower,
            joint_upper: Vector3::repeat(1.0),
            ..LegParams::paper_default()
        })
        .unwrap();
        let guard = Guard::new(Limits::of(&leg), Vector3::zeros()).unwrap();
        let echo = Guarded::from_parts(|_: &JointState<f64>, r: &JointReference<f64>| r.q, guard);
        let mut q_d = Vector3::zeros();
        q_d[joint] = -0.25;
        let out = echo.torque(&still, &JointReference::hold(q_d));
        assert_eq!(out.torque, -q_d, "joint {joint}");
        assert!(
            out.reference_clamped && out.fault.is_none(),
            "joint {joint}"
        );
    }
}

#[test]
fn non_finite_reference_gives_pure_damping() {
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.1, 0.2, 1.0),
        qd: Vector3::new(1.0, 0.0, -1.0),
    };
    for (name, controller, damping) in all_controllers(&leg) {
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
            assert_relative_eq!(
                out.torque,
                -damping.component_mul(&state.qd),
                epsilon = 1e-12
            );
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
    let out = ComputedTorque::new(&leg, Model::Full, ct_gains())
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

/// Saturating one joint alone, or clamping one joint's reference alone, sets its flag, for
/// each joint and sign; a step within every limit sets neither.
#[test]
fn one_joint_alone_sets_the_saturation_and_clamping_flags() {
    let leg = Leg::new(LegParams {
        torque_limit: Vector3::repeat(2.0),
        joint_lower: Vector3::repeat(-1.0),
        joint_upper: Vector3::repeat(1.0),
        ..LegParams::paper_default()
    })
    .unwrap();
    // Unit stiffness, no damping: the torque (N m) is the angle error (rad).
    let unit = PdGains::new(Vector3::repeat(1.0), Vector3::zeros()).unwrap();
    let pd = Pd::new(&leg, unit);
    let nominal_q = Vector3::new(0.5, -0.5, 0.25);
    let at = |q: Vector3<f64>| JointState {
        q,
        qd: Vector3::zeros(),
    };
    let hold = JointReference::hold(Vector3::zeros());
    let out = pd.torque(&at(nominal_q), &hold);
    assert_eq!(out.torque, -nominal_q);
    assert!(!out.saturated && !out.reference_clamped && out.fault.is_none());
    for joint in 0..3 {
        for sign in [1.0, -1.0] {
            // 3 rad of error on this joint only: 3 N m, limited to 2 N m.
            let mut q = nominal_q;
            q[joint] = -3.0 * sign;
            let out = pd.torque(&at(q), &hold);
            let mut expected = -nominal_q;
            expected[joint] = 2.0 * sign;
            assert_eq!(out.torque, expected, "joint {joint}, sign {sign}");
            assert!(out.saturated && !out.reference_clamped && out.fault.is_none());
            // A reference 1.5 rad on this joint only, beyond the ±1 rad limit.
            let mut q_d = Vector3::zeros();
            q_d[joint] = 1.5 * sign;
            let out = pd.torque(&at(Vector3::zeros()), &JointReference::hold(q_d));
            let mut expected = Vector3::zeros();
            expected[joint] = sign;
            assert_eq!(out.torque, expected, "joint {joint}, sign {sign}");
            assert!(out.reference_clamped && !out.saturated && out.fault.is_none());
        }
    }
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

/// The guard's probe multiplies velocity errors by accelerations: here that product
/// overflows although every input and the torque are finite, and the output must be the
/// law's torque with no flag, as without the probe.
#[test]
fn huge_finite_inputs_whose_probe_product_overflows_are_nominal() {
    let leg = Leg::paper_default(); // no torque limit
    let state = JointState {
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
    };
    let reference = JointReference {
        q: Vector3::zeros(),
        qd: Vector3::new(1e200, -1e200, 1e200),
        qdd: Vector3::new(1e200, 1e200, -1e200),
    };
    let pd = Pd::new(&leg, gains());
    let out = pd.torque(&state, &reference);
    assert_eq!(out.fault, None);
    assert_eq!(out.torque, gains().kd().component_mul(&reference.qd));
    assert!(!out.saturated && !out.reference_clamped);
}

/// Every input at the largest finite value, or its negative: finite, so no fault of the
/// state or the reference (the exact test must not overflow), and the reference clamped.
#[test]
fn inputs_at_the_float_range_are_finite_inputs() {
    let leg = Leg::paper_default();
    let guard = Guard::new(Limits::of(&leg), Vector3::repeat(1.0)).unwrap();
    let law = Guarded::from_parts(Constant(Vector3::new(0.1, -0.2, 0.3)), guard);
    for sign in [1.0, -1.0] {
        let big = Vector3::repeat(sign * f64::MAX);
        let state = JointState { q: big, qd: big };
        let reference = JointReference {
            q: big,
            qd: big,
            qdd: big,
        };
        let out = law.torque(&state, &reference);
        assert_eq!(out.fault, None, "sign {sign}");
        assert_eq!(out.torque, Vector3::new(0.1, -0.2, 0.3));
        assert!(out.reference_clamped && !out.saturated);
        // The reference opposite to the state: `q_d − q` overflows, so the probe does too,
        // and the exact test of fifteen components at the range must still find them finite.
        let opposite = JointReference {
            q: -big,
            qd: -big,
            qdd: big,
        };
        let out = law.torque(&state, &opposite);
        assert_eq!(out.fault, None, "sign {sign}, opposite");
        assert_eq!(out.torque, Vector3::new(0.1, -0.2, 0.3));
        // And a NaN among them is still found, in the state or in the reference.
        let mut bad_state = state;
        bad_state.qd.z = f64::NAN;
        let out = law.torque(&bad_state, &opposite);
        assert_eq!(out.fault, Some(Fault::NonFiniteState), "sign {sign}");
        let mut bad_reference = opposite;
        bad_reference.qdd.y = f64::INFINITY;
        let out = law.torque(&state, &bad_reference);
        assert_eq!(out.fault, Some(Fault::NonFiniteReference), "sign {sign}");
    }
}

/// Without a torque limit any finite torque passes as it is, up to the largest finite
/// value; an infinite one is a fault. At a finite limit, a torque exactly at `±τ_max` is
/// not saturated.
#[test]
fn torque_at_the_limit_or_the_float_range() {
    let hold = JointReference::hold(Vector3::zeros());
    let rest = JointState {
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
    };
    let unlimited = Leg::paper_default();
    let guard = Guard::new(Limits::of(&unlimited), Vector3::repeat(1.0)).unwrap();
    for torque in [
        Vector3::new(f64::MAX, -f64::MAX, 1.0),
        Vector3::new(1.0, 1.0, -f64::MAX),
    ] {
        let out = Guarded::from_parts(Constant(torque), guard).torque(&rest, &hold);
        assert_eq!(
            (out.torque, out.fault, out.saturated),
            (torque, None, false)
        );
    }
    for joint in 0..3 {
        let mut torque = Vector3::new(1.0, -1.0, 1.0);
        torque[joint] = f64::INFINITY;
        let out = Guarded::from_parts(Constant(torque), guard).torque(&rest, &hold);
        assert_eq!(out.fault, Some(Fault::NonFiniteTorque), "joint {joint}");
        assert_eq!(out.torque, Vector3::zeros());
    }
    let limited = limited_leg(2.0);
    let guard = Guard::new(Limits::of(&limited), Vector3::repeat(1.0)).unwrap();
    for torque in [Vector3::new(2.0, -2.0, 2.0), Vector3::new(-2.0, 2.0, -2.0)] {
        let out = Guarded::from_parts(Constant(torque), guard).torque(&rest, &hold);
        assert_eq!(
            (out.torque, out.fault, out.saturated),
            (torque, None, false)
        );
    }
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
    let c = ComputedTorque::new(&leg, Model::Full, ComputedTorqueGains::comparison_default());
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

#[test]
fn controllers_expose_what_they_were_built_from() {
    let leg = Leg::paper_default();
    let pd = Pd::new(&leg, gains());
    assert_eq!(pd.gains(), &gains());
    assert_eq!(pd.guard().limits(), &Limits::of(&leg));
    let ff = Feedforward::new(&leg, Model::Simplified, gains());
    assert_eq!(
        (ff.leg(), ff.model(), ff.gains()),
        (&leg, Model::Simplified, &gains())
    );
    let g = PdGravity::new(&leg, Model::Full, gains());
    assert_eq!(
        (g.leg(), g.model(), g.gains()),
        (&leg, Model::Full, &gains())
    );
    let ct = ComputedTorque::new(&leg, Model::Full, ct_gains());
    assert_eq!(
        (ct.leg(), ct.model(), ct.gains()),
        (&leg, Model::Full, &ct_gains())
    );
    let (law, guard) = ct.into_parts();
    assert_eq!(Guarded::from_parts(law, guard), ct);
}

#[test]
fn comparison_gains_are_critically_damped_at_30_rad_per_s() {
    let g = ComputedTorqueGains::<f64>::comparison_default();
    assert_eq!(ComputedTorqueGains::<f64>::COMPARISON_OMEGA, 30.0);
    assert_eq!(ComputedTorqueGains::critically_damped(30.0).unwrap(), g);
    for (kp, kd) in g.kp().iter().zip(g.kd().iter()) {
        // ë + K_d ė + K_p e = 0: natural frequency √K_p, damping ratio K_d / (2 √K_p).
        assert_relative_eq!(kp.sqrt(), 30.0, max_relative = 1e-15);
        assert_relative_eq!(kd / (2.0 * kp.sqrt()), 1.0, max_relative = 1e-15);
    }
    let g32 = ComputedTorqueGains::<f32>::comparison_default();
    assert_eq!((g32.kp().x, g32.kd().z), (900.0, 60.0));
}

#[test]
fn bad_computed_torque_gains() {
    let ok = Vector3::new(900.0, 900.0, 400.0);
    assert_eq!(
        ComputedTorqueGains::new(Vector3::new(900.0, 900.0, -1.0), ok).unwrap_err(),
        LegError::InvalidGain {
            name: "kp",
            joint: 2,
            value: -1.0
        }
    );
    assert_eq!(
        ComputedTorqueGains::new(Vector3::new(0.0, 900.0, 1.0), ok).unwrap_err(),
        LegError::InvalidGain {
            name: "kp",
            joint: 0,
            value: 0.0
        }
    );
    assert_eq!(
        ComputedTorqueGains::new(ok, Vector3::new(60.0, f64::INFINITY, 40.0)).unwrap_err(),
        LegError::InvalidGain {
            name: "kd",
            joint: 1,
            value: f64::INFINITY
        }
    );
    assert!(matches!(
        ComputedTorqueGains::new(Vector3::new(f64::NAN, 1.0, 1.0), ok),
        Err(LegError::InvalidGain {
            name: "kp",
            joint: 0,
            ..
        })
    ));
    assert!(
        ComputedTorqueGains::new(ok, Vector3::zeros()).is_ok(),
        "zero damping is allowed"
    );
    // ω must be positive and finite, and so must ω² (1e200² overflows, 1e-200² underflows).
    for omega in [0.0, -30.0, f64::NAN, f64::INFINITY, 1e200, 1e-200] {
        let err = ComputedTorqueGains::critically_damped(omega).unwrap_err();
        assert!(
            matches!(err, LegError::InvalidBandwidth { value } if value.to_bits() == omega.to_bits()),
            "ω = {omega}: {err:?}"
        );
        assert!(format!("{err}").contains("omega"));
    }
    assert!(ComputedTorqueGains::<f32>::critically_damped(1e20).is_err());
    let message = format!(
        "{}",
        ComputedTorqueGains::new(ok, Vector3::new(1.0, -2.0, 1.0)).unwrap_err()
    );
    assert!(
        message.contains("kd[1]") && message.contains("-2"),
        "{message}"
    );
}

#[test]
fn bad_guards() {
    let limits = Limits::of(&Leg::<f64>::paper_default());
    assert_eq!(
        Guard::new(limits, Vector3::new(0.7, -0.1, 0.1)).unwrap_err(),
        LegError::InvalidGain {
            name: "damping",
            joint: 1,
            value: -0.1
        }
    );
    assert!(matches!(
        Guard::new(limits, Vector3::new(0.7, 0.7, f64::NAN)),
        Err(LegError::InvalidGain {
            name: "damping",
            joint: 2,
            ..
        })
    ));
    let nan_torque = Limits {
        torque: Vector3::new(1.0, f64::NAN, 1.0),
        ..limits
    };
    assert!(matches!(
        Guard::new(nan_torque, Vector3::zeros()),
        Err(LegError::NonPositiveTorqueLimit { joint: 1, .. })
    ));
    let crossed = Limits {
        lower: Vector3::new(0.0, 0.0, 1.0),
        upper: Vector3::new(1.0, 1.0, 1.0),
        ..limits
    };
    assert_eq!(
        Guard::new(crossed, Vector3::zeros()).unwrap_err(),
        LegError::InvalidJointLimits {
            joint: 2,
            lower: 1.0,
            upper: 1.0
        }
    );
    assert!(Guard::new(limits, Vector3::zeros()).is_ok());
}
