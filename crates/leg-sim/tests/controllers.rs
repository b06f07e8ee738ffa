//! The controllers comparison: the gait path, and what the internal model buys.

use leg_dynamics::{KneeBend, Leg, Model};
use leg_sim::study::controllers::{GaitPath, LIFT, STANCE_SHARE, STRIDE, compare_controllers};
use leg_sim::{ControllerKind, LoopConfig};

#[test]
fn controller_kinds_read_and_write_their_names() {
    for (name, kind) in [
        ("pd", ControllerKind::Pd),
        ("pd_gravity", ControllerKind::PdGravity),
        ("feedforward", ControllerKind::Feedforward),
        ("computed_torque", ControllerKind::ComputedTorque),
    ] {
        assert_eq!(name.parse::<ControllerKind>(), Ok(kind));
        assert_eq!(kind.to_string(), name);
        assert_eq!(serde_json::to_string(&kind).unwrap(), format!("\"{name}\""));
        assert_eq!(
            serde_json::from_str::<ControllerKind>(&format!("\"{name}\"")).unwrap(),
            kind
        );
    }
    let err = "pid".parse::<ControllerKind>().unwrap_err().to_string();
    for expected in [
        "\"pid\"",
        "\"pd\"",
        "\"pd_gravity\"",
        "\"feedforward\"",
        "\"computed_torque\"",
    ] {
        assert!(err.contains(expected), "{err}");
    }
    assert!(
        "PD".parse::<ControllerKind>().is_err(),
        "names are case-sensitive"
    );
    let gains = ControllerKind::ComputedTorque.default_gains();
    let law = ControllerKind::ComputedTorque
        .build(&Leg::paper_default(), Model::Simplified, &gains)
        .unwrap();
    assert_eq!(law.kind(), ControllerKind::ComputedTorque);
    assert_eq!((gains.kp[0], gains.kd[2]), (900.0, 60.0));
    let negative = leg_sim::control::Gains {
        kp: [1.0, -1.0, 1.0],
        ..gains
    };
    let e = ControllerKind::Pd
        .build(&Leg::paper_default(), Model::Full, &negative)
        .unwrap_err();
    assert!(e.to_string().contains("kp[1]"), "{e}");
}

/// What a built law reports of itself (its kind, internal model and gains) is what it was
/// built from, so that the binding's pickling can build the same law again: the rebuilt
/// law's torque is the original's, bit for bit, away from its reference.
#[test]
fn a_law_reports_what_it_was_built_from() {
    use leg_dynamics::control::{Controller, JointReference, JointState};
    use leg_dynamics::nalgebra::Vector3;
    let leg = Leg::paper_default();
    let state = JointState {
        q: Vector3::new(0.1, -0.4, 1.2),
        qd: Vector3::new(0.5, -1.0, 2.0),
    };
    let reference = JointReference {
        q: Vector3::new(0.3, -0.2, 1.5),
        qd: Vector3::new(-0.2, 0.4, 0.1),
        qdd: Vector3::new(1.0, -2.0, 3.0),
    };
    for kind in ControllerKind::ALL {
        for model in [Model::Full, Model::Simplified] {
            let gains = leg_sim::control::Gains {
                kp: [11.0, 12.0, 13.0],
                kd: [0.5, 0.6, 0.7],
            };
            let law = kind.build(&leg, model, &gains).unwrap();
            assert_eq!(law.kind(), kind);
            assert_eq!((law.gains().kp, law.gains().kd), (gains.kp, gains.kd));
            let expected = (kind != ControllerKind::Pd).then_some(model);
            assert_eq!(law.internal_model(), expected, "{kind} {model:?}");
            let again = law
                .kind()
                .build(
                    &leg,
                    law.internal_model().unwrap_or(Model::Full),
                    &law.gains(),
                )
                .unwrap();
            assert_eq!(
                again.torque(&state, &reference).torque,
                law.torque(&state, &reference).torque
            );
        }
    }
}

#[test]
fn gait_path_follows_table1_and_inverse_kinematics_reproduces_it() {
    let leg = Leg::paper_default();
    let gait = GaitPath::table1(&leg);
    // Mid-stride, the foot is 0.08 m ahead of the hip, 0.02 m beside it and 0.14 m below hip
    // pitch: the leg's own reach (ρ, ζ) at the joint angles that put it there.
    let q = leg
        .inverse_kinematics(&gait.centre, KneeBend::Positive)
        .unwrap();
    let (a2, a3) = (leg.params().a2, leg.params().a3);
    let reach = a2 * q.y.cos() + a3 * (q.y + q.z).cos();
    let below_pitch = a2 * q.y.sin() + a3 * (q.y + q.z).sin();
    for (got, want, what) in [
        (q.x.cos() * reach, 0.08, "ahead"),
        (q.x.sin() * reach, 0.02, "beside"),
        (below_pitch, 0.14, "below hip pitch"),
    ] {
        assert!((got - want).abs() < 1e-12, "{what}: {got}");
    }
    let samples: Vec<f64> = (0..=1000).map(|k| f64::from(k) / 1000.0).collect();
    let feet: Vec<_> = samples.iter().map(|&t| gait.foot(t)).collect();
    let (min_x, max_x) = feet
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.x), b.max(p.x)));
    let min_z = feet.iter().map(|p| p.z).fold(f64::MAX, f64::min);
    assert!(
        (max_x - min_x - STRIDE).abs() < 1e-9,
        "stride {}",
        max_x - min_x
    );
    assert!(
        (gait.centre.z - min_z - LIFT).abs() < 1e-9,
        "lift {}",
        gait.centre.z - min_z
    );
    for &t in &samples {
        let r = gait.joint_reference(&leg, t).unwrap();
        assert!(
            (leg.forward_kinematics(&r.q) - gait.foot(t)).norm() < 1e-12,
            "at {t}"
        );
        // q̇_d maps to the foot's velocity through J, away from lift-off and touch-down,
        // where the lift profile's acceleration jumps and differences straddle the jump.
        let phase = t.rem_euclid(1.0);
        if [0.0, 0.6, 1.0].iter().any(|b| (phase - b).abs() < 2e-4) {
            continue;
        }
        let foot_velocity = (gait.foot(t + 1e-5) - gait.foot(t - 1e-5)) / 2e-5;
        assert!(
            (leg.jacobian(&r.q) * r.qd - foot_velocity).norm() < 1e-5,
            "velocity at {t}"
        );
        // q̈_d is the rate of q̇_d, away from the jumps.
        if [0.0, 0.6, 1.0].iter().any(|b| (phase - b).abs() < 2e-3) {
            continue;
        }
        let delta = 2e-4;
        let qd = |t: f64| gait.joint_reference(&leg, t).unwrap().qd;
        let rate = (qd(t + delta) - qd(t - delta)) / (2.0 * delta);
        assert!(
            (r.qdd - rate).norm() < 1e-3 * (1.0 + r.qdd.norm()),
            "acceleration at {t}: {} against {rate}",
            r.qdd
        );
    }
}

#[test]
fn a_gait_cycle_lasts_its_period_in_control_ticks() {
    let leg = Leg::paper_default();
    for (period, rate, ticks) in [(1.0, 1000.0, 1000), (0.5, 1000.0, 500), (0.8, 250.0, 200)] {
        let gait = GaitPath {
            period,
            ..GaitPath::table1(&leg)
        };
        assert_eq!(gait.cycle_ticks(rate), ticks, "{period} s at {rate} Hz");
    }
    // A cycle of half the period is the same path twice as fast.
    let table1 = GaitPath::table1(&leg);
    let fast = GaitPath {
        period: 0.5,
        ..table1
    };
    for t in [-0.3, 0.0, 0.1, 0.29, 0.31, 0.45, 0.6, 1.7] {
        assert!(
            (fast.phase(t) - table1.phase(2.0 * t)).abs() < 1e-12,
            "at {t}"
        );
        assert!(
            (fast.foot(t) - table1.foot(2.0 * t)).norm() < 1e-12,
            "at {t}"
        );
    }
    assert!((fast.phase(0.4) - 0.8).abs() < 1e-12 && (fast.phase(-0.1) - 0.8).abs() < 1e-12);
    // The foot is on the ground (at the centre's height) in stance, above it in swing.
    for k in 0..100 {
        let t = f64::from(k) / 100.0;
        let lifted = table1.foot(t).z < table1.centre.z - 1e-9;
        assert_eq!(lifted, table1.phase(t) > STANCE_SHARE, "at {t}");
    }
}

#[test]
fn the_full_internal_model_tracks_better() {
    let (comparison, timing) =
        compare_controllers(&Leg::paper_default(), LoopConfig::default()).unwrap();
    let results = &comparison.results;
    assert_eq!(results.len(), 4 * 7);
    assert_eq!(timing.results.len(), results.len());
    let find = |task: &str, controller: &str, model: Option<Model>| {
        let controller: ControllerKind = controller.parse().unwrap();
        results
            .iter()
            .find(|r| r.task == task && r.controller == controller && r.internal_model == model)
            .unwrap()
    };
    // Every run lasted its whole task: a manoeuvre's 0.5 s move and 0.5 s hold, two gait
    // cycles.
    let cycle = GaitPath::table1(&Leg::paper_default()).period;
    for r in results {
        let length = if r.task == "gait" { 2.0 * cycle } else { 1.0 };
        assert!((r.duration_s - length).abs() < 1e-9, "{r:?}");
    }
    for task in ["manoeuvre 1", "manoeuvre 2", "manoeuvre 3", "gait"] {
        let pd = find(task, "pd", None);
        for controller in ["feedforward", "computed_torque"] {
            let full = find(task, controller, Some(Model::Full));
            let simplified = find(task, controller, Some(Model::Simplified));
            assert!(
                full.rms_error_deg < 0.1 * simplified.rms_error_deg,
                "{task} {controller}: {full:?} vs {simplified:?}"
            );
            assert!(
                full.rms_error_deg < pd.rms_error_deg,
                "{task} {controller} full beats PD"
            );
        }
        // PD + gravity with no gravity in its model is PD.
        let pdg = find(task, "pd_gravity", Some(Model::Simplified));
        assert_eq!(
            (pdg.rms_error_deg, pdg.peak_error_deg),
            (pd.rms_error_deg, pd.peak_error_deg)
        );
        assert!(
            timing
                .results
                .iter()
                .all(|r| r.cost_ns > 0.0 && r.cost_ns.is_finite())
        );
    }
    // The files: the results as JSON, a table row per result (with its cost when the costs
    // are given), and the costs apart.
    let dir = std::env::temp_dir().join(format!("leg-sim-controllers-{}", std::process::id()));
    for with_costs in [true, false] {
        let costs = with_costs.then_some(&timing);
        leg_sim::output::write_controllers(&dir, &comparison, costs).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("controllers.json")).unwrap())
                .unwrap();
        assert_eq!(json, serde_json::to_value(&comparison).unwrap());
        let md = std::fs::read_to_string(dir.join("controllers.md")).unwrap();
        assert!(md.contains("Kp = 900 s⁻², Kd = 60 s⁻¹"), "{md}");
        let rows: Vec<&str> = md
            .lines()
            .filter(|l| l.starts_with("| manoeuvre") || l.starts_with("| gait"))
            .collect();
        assert_eq!(rows.len(), results.len());
        for ((row, r), cost) in rows.iter().zip(results).zip(&timing.results) {
            let model = r.internal_model.map_or("none", Model::name);
            let expected = format!(
                "| {} | {} | {model} | {:.3} | {:.3} | {:.3} |",
                r.task, r.controller, r.rms_error_deg, r.peak_error_deg, r.duration_s
            );
            let expected = if with_costs {
                format!("{expected} {:.1} |", cost.cost_ns)
            } else {
                expected
            };
            assert_eq!(*row, expected);
        }
        assert_eq!(dir.join("controllers_timing.json").exists(), with_costs);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
