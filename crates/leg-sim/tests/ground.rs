//! Ground contact: the contact law against its formula and its symmetries, and the leg on
//! the ground against mechanics (energy, statics) that the simulator does not use.

use leg_dynamics::control::{
    ControlLaw, Controller, Guard, Guarded, JointReference, JointState, Limits, Pd, PdGains,
};
use leg_dynamics::nalgebra::{Rotation3, Vector3};
use leg_dynamics::{Leg, Model};
use leg_sim::{Ground, GroundError, GroundParams, Integrator, LoopConfig, Plant, State, simulate};

/// No actuator torque.
struct Limp;

impl ControlLaw<f64> for Limp {
    fn torque(&self, _: &JointState<f64>, _: &JointReference<f64>) -> Vector3<f64> {
        Vector3::zeros()
    }
}

fn ground(params: GroundParams) -> Ground {
    Ground::new(params).unwrap()
}

#[test]
fn contact_law_on_level_ground() {
    let g = ground(GroundParams {
        stiffness: 2e4,
        damping: 100.0,
        friction: 0.8,
        slip_speed: 0.02,
        ..GroundParams::level(0.15)
    });
    // Above the surface, or exactly on it: no force, whatever the velocity.
    for z in [0.1, 0.15] {
        let f = g.force(&Vector3::new(0.01, 0.0, z), &Vector3::new(1.0, 0.0, 1.0));
        assert_eq!(f, Vector3::zeros(), "z = {z}");
    }
    // 2 mm in, sinking at 1 cm/s, sliding at 3 and -4 cm/s: f_n = k δ + c δ̇ = 40 + 1 N,
    // friction μ f_n |v_t| / √(|v_t|² + v_s²) against v_t.
    let p = Vector3::new(0.02, -0.01, 0.152);
    let v = Vector3::new(0.03, -0.04, 0.01);
    let f = g.force(&p, &v);
    let f_n = 2e4 * 0.002 + 100.0 * 0.01;
    let slip = (0.05f64.powi(2) + 0.02f64.powi(2)).sqrt();
    let expected = Vector3::new(-0.8 * f_n * 0.03 / slip, 0.8 * f_n * 0.04 / slip, -f_n);
    assert!(
        (f - expected).norm() <= 1e-12 * f_n,
        "{f} against {expected}"
    );
    // Leaving fast enough, the damper would pull: the ground never pulls.
    let f = g.force(&p, &Vector3::new(0.5, 0.0, -1.0));
    assert_eq!(f, Vector3::zeros());
    // Friction never exceeds μ f_n, and reaches it when sliding fast.
    let fast = g.force(&p, &Vector3::new(10.0, 0.0, 0.0));
    let f_n = -fast.z;
    assert!(fast.x < 0.0 && (-fast.x / f_n - 0.8).abs() < 1e-5 && -fast.x / f_n <= 0.8);
}

/// The law is a law of the plane, not of H: the same contact seen in a rotated frame gives
/// the rotated force.
#[test]
fn contact_law_turns_with_the_plane() {
    let level = ground(GroundParams::level(0.2));
    let p = Vector3::new(0.01, 0.03, 0.2015);
    let v = Vector3::new(-0.02, 0.05, 0.003);
    let f = level.force(&p, &v);
    assert!(f.z < 0.0);
    for (axis, angle) in [(Vector3::x_axis(), 0.3), (Vector3::y_axis(), -0.5)] {
        let r = Rotation3::from_axis_angle(&axis, angle);
        let tilted = ground(GroundParams {
            // Any length: the normal is normalised.
            normal: (r * Vector3::z() * 3.0).into(),
            ..GroundParams::level(0.2)
        });
        let f_tilted = tilted.force(&(r * p), &(r * v));
        assert!(
            (f_tilted - r * f).norm() <= 1e-12 * f.norm(),
            "{f_tilted} against {}",
            r * f
        );
    }
}

#[test]
fn bad_ground_parameters_name_their_field() {
    let cases: [(GroundParams, &str); 7] = [
        (GroundParams::level(f64::NAN), "depth"),
        (
            GroundParams {
                stiffness: 0.0,
                ..GroundParams::level(0.1)
            },
            "stiffness",
        ),
        (
            GroundParams {
                stiffness: f64::INFINITY,
                ..GroundParams::level(0.1)
            },
            "stiffness",
        ),
        (
            GroundParams {
                damping: -1.0,
                ..GroundParams::level(0.1)
            },
            "damping",
        ),
        (
            GroundParams {
                friction: f64::NAN,
                ..GroundParams::level(0.1)
            },
            "friction",
        ),
        (
            GroundParams {
                slip_speed: 0.0,
                ..GroundParams::level(0.1)
            },
            "slip_speed",
        ),
        (
            GroundParams {
                normal: [0.0; 3],
                ..GroundParams::level(0.1)
            },
            "normal",
        ),
    ];
    for (params, field) in cases {
        let error = Ground::new(params).unwrap_err();
        assert_eq!(error.field(), field, "{error}");
        assert!(error.to_string().starts_with(field), "{error}");
    }
    assert!(matches!(
        Ground::new(GroundParams {
            normal: [f64::INFINITY, 0.0, 1.0],
            ..GroundParams::level(0.1)
        }),
        Err(GroundError::Normal { .. })
    ));
    // The edges of the ranges are accepted.
    for params in [
        GroundParams {
            damping: 0.0,
            friction: 0.0,
            ..GroundParams::level(-0.3)
        },
        GroundParams {
            stiffness: 1e-300,
            slip_speed: 1e-300,
            ..GroundParams::level(0.0)
        },
    ] {
        assert!(Ground::new(params).is_ok(), "{params:?}");
    }
}

/// The defaults hold Table 1's largest load, 4.5 g N, with the foot sunk at most 1 mm.
#[test]
fn default_ground_holds_the_largest_load_within_a_millimetre() {
    let g = Ground::level(0.2).unwrap();
    let load = 4.5 * 9.81;
    let sink = load / g.params().stiffness;
    assert!(sink <= 1e-3, "sinks {sink} m");
    let f = g.force(&Vector3::new(0.0, 0.0, 0.2 + sink), &Vector3::zeros());
    assert!((f.z + load).abs() <= 1e-9 * load, "{f}");
}

/// A leg that falls onto a frictionless, undamped ground with no actuator torque keeps its
/// energy: kinetic, gravitational and the spring's `½ k δ²` — a check of the contact force's
/// sign, point of application and Jacobian inside the dynamics.
#[test]
fn a_leg_bouncing_on_an_elastic_ground_keeps_its_energy() {
    let leg = Leg::paper_default();
    let q0 = Vector3::new(0.2, 0.3, 1.0);
    let foot0 = leg.forward_kinematics(&q0);
    let g = ground(GroundParams {
        damping: 0.0,
        friction: 0.0,
        stiffness: 2e4,
        ..GroundParams::level(foot0.z + 0.01)
    });
    let plant = Plant {
        ground: Some(g),
        ..Plant::unloaded(&leg, Model::Full)
    };
    let limp = Guarded::from_parts(
        Limp,
        Guard::new(Limits::of(&leg), Vector3::zeros()).unwrap(),
    );
    let config = LoopConfig::new(1000.0, Integrator::Rk4 { substeps: 50 }).unwrap();
    let start = State {
        q: q0,
        qd: Vector3::new(0.5, 4.0, 3.0),
    };
    let run = simulate(
        &plant,
        &limp,
        |_, _| JointReference::hold(q0),
        start,
        600,
        config,
    );
    assert!(run.stopped.is_none());
    let energy = |i: usize| {
        let (k, v) = leg.energy(&run.q[i], &run.qd[i]);
        let delta = g.penetration(&leg.forward_kinematics(&run.q[i])).max(0.0);
        k + v + 0.5 * g.params().stiffness * delta * delta
    };
    let e0 = energy(0);
    let spread = (0..run.t.len())
        .map(|i| (energy(i) - e0).abs())
        .fold(0.0, f64::max);
    let kinetic0 = leg.energy(&q0, &start.qd).0;
    // RK4 is fourth order away from the contact's onset, where the force has a kink; a
    // reversed or misplaced contact force would move energy by ½ k δ², about 10⁻³ J here.
    assert!(
        spread <= 1e-5 * kinetic0,
        "energy drifts {spread} J of {kinetic0}"
    );
    // It did touch, and hard: the contact force was recorded at every sample.
    assert_eq!(run.contact_force.len(), run.t.len());
    let peak = run.contact_force.iter().map(|f| -f.z).fold(0.0, f64::max);
    assert!(peak > 5.0, "peak contact force {peak} N");
}

/// A leg that holds a reference below the surface comes to rest pressing on the ground, and
/// its controller's torque is then the statics of that force: `u = G(q) − Jᵀ F`
/// (leg-dynamics' statics, not the dynamics the simulator integrates).
#[test]
fn a_leg_pressing_on_the_ground_comes_to_static_equilibrium() {
    let leg = Leg::paper_default();
    let q_d = Vector3::new(0.0, 0.4, 1.3);
    let foot = leg.forward_kinematics(&q_d);
    // The reference foot 4 mm below the surface.
    let g = Ground::level(foot.z - 0.004).unwrap();
    let plant = Plant {
        ground: Some(g),
        ..Plant::unloaded(&leg, Model::Full)
    };
    let pd = Pd::new(&leg, PdGains::paper_default());
    let config = LoopConfig::default();
    let run = simulate(
        &plant,
        &pd,
        |_, _| JointReference::hold(q_d),
        State::at_rest(q_d),
        3000,
        config,
    );
    assert!(run.stopped.is_none());
    let last = run.t.len() - 1;
    let (q, qd) = (run.q[last], run.qd[last]);
    // Regularised friction creeps under the PD's tangential push, slowly: nearly at rest.
    assert!(qd.norm() < 1e-2, "still moving: {qd}");
    let force = run.contact_force[last];
    assert!(-force.z > 1.0, "not pressing: {force}");
    let statics = leg.at(&q).static_torque(&force);
    let tau = pd
        .torque(&JointState { q, qd }, &JointReference::hold(q_d))
        .torque;
    assert!(
        (tau - statics).norm() <= 1e-4 * tau.norm(),
        "controller {tau} against statics {statics}"
    );
    // At rest the normal force is the spring's alone.
    let delta = g.penetration(&leg.forward_kinematics(&q));
    assert!((-force.z - g.params().stiffness * delta).abs() <= 1e-3 * -force.z);
}

/// A scheduled foot force on a foot in the ground adds to the ground's force: the plant's
/// q̈ is that of the ground alone with the force's joint torque `Jᵀ F` added to the
/// actuators' (virtual work), for either model.
#[test]
fn a_scheduled_force_on_a_foot_in_the_ground_adds_to_the_grounds() {
    let leg = Leg::<f64>::paper_default();
    let q = Vector3::new(0.2, 0.4, 1.1);
    let sunk = ground(GroundParams::level(leg.forward_kinematics(&q).z - 0.003));
    let state = State {
        q,
        qd: Vector3::new(0.3, -0.2, 0.5),
    };
    let tau = Vector3::new(0.1, -0.3, 0.2);
    let schedule = [(0.0, Vector3::new(1.5, -2.0, -4.0))];
    for model in [Model::Full, Model::Simplified] {
        let loaded = Plant {
            leg: &leg,
            model,
            foot_force: &schedule,
            ground: Some(sunk),
        };
        let force = loaded.foot_force_at(0.0);
        assert_eq!(force, Some(schedule[0].1));
        let (_, qdd) = loaded.derivative_with(&state, &tau, force.as_ref());
        let ground_alone = Plant {
            foot_force: &[],
            ..loaded
        };
        let by_torque = tau + leg.jacobian(&q).transpose() * schedule[0].1;
        let (_, expected) = ground_alone.derivative(&state, &by_torque);
        assert!(
            (qdd - expected).norm() <= 1e-9 * expected.norm(),
            "{model:?}: {qdd} against {expected}"
        );
        // The ground does push here (3 mm in): its force is part of both.
        let (_, free) = Plant::unloaded(&leg, model).derivative(&state, &by_torque);
        assert!((free - expected).norm() > 1e-3 * expected.norm());
    }
}
