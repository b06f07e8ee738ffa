//! The force-control study against the dynamics and the simulator it summarises: the stance
//! forces hold the leg (forward dynamics gives q̈ = 0), the simplified model's error is the
//! predicted `J⁻ᵀ G` (from an LU of Jᵀ, not the study's statics), and the envelope's closed-form
//! position error is the sag a simulated leg shows.

use std::process::Command;

use leg_dynamics::control::{
    Controller, Impedance, ImpedanceFeedforward, ImpedanceGains, JointReference, JointState,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{KneeBend, Leg, Model};
use leg_sim::study::controllers::GaitPath;
use leg_sim::study::force::{ForceSettings, envelope, force_study, stance};
use leg_sim::{LoopConfig, Plant, State, simulate};

/// The study's impedance gains with `feedforward`, asking the ground for `force`.
fn impedance(
    settings: &ForceSettings,
    feedforward: ImpedanceFeedforward,
    force: Vector3<f64>,
) -> ImpedanceGains<f64> {
    ImpedanceGains::new(
        Vector3::from(settings.stiffness),
        Vector3::from(settings.damping),
        feedforward,
        Vector3::new(0.7, 0.7, 0.12),
    )
    .unwrap()
    .with_foot_force(force)
    .unwrap()
}

#[test]
fn stance_forces_hold_the_leg_and_the_simplified_error_is_j_inverse_transpose_g() {
    let leg = Leg::paper_default();
    let settings = ForceSettings::default();
    let q = Vector3::from(settings.stance_q);
    let results = stance(&leg, &settings).unwrap();
    // Table 1: the foot supports 4.5 g N, alone or with 1.0 g N along x or 0.5 g N along y,
    // each way (ground forces on the foot, z down, so the support is negative).
    let g = leg_sim::study::force::G_N;
    let cases: Vec<(String, [f64; 3])> = results
        .iter()
        .map(|r| (r.load.clone(), r.demand_n.map(|f| f / g)))
        .collect();
    let table1 = [
        ("supporting", [0.0, 0.0, -4.5]),
        ("supporting + longitudinal", [1.0, 0.0, -4.5]),
        ("supporting − longitudinal", [-1.0, 0.0, -4.5]),
        ("supporting + lateral", [0.0, 0.5, -4.5]),
        ("supporting − lateral", [0.0, -0.5, -4.5]),
    ];
    assert_eq!(cases.len(), table1.len());
    for ((name, demand), (expected_name, expected)) in cases.iter().zip(table1) {
        assert_eq!(name, expected_name);
        assert!(
            demand
                .iter()
                .zip(expected)
                .all(|(a, b)| (a - b).abs() < 1e-12),
            "{name}: {demand:?}"
        );
    }
    assert_eq!(g, 9.81);
    let j = leg.jacobian(&q);
    let predicted = j.transpose().lu().solve(&leg.gravity_torque(&q)).unwrap();
    let rest = JointState {
        q,
        qd: Vector3::zeros(),
    };
    for r in &results {
        let demand = Vector3::from(r.demand_n);
        for (model, ground) in [
            (Model::Full, Vector3::from(r.full_n)),
            (Model::Simplified, Vector3::from(r.simplified_n)),
        ] {
            let u = Impedance::new(
                &leg,
                model,
                impedance(&settings, ImpedanceFeedforward::Gravity, -demand),
            )
            .torque(&rest, &JointReference::hold(q))
            .torque;
            let qdd = leg.forward_dynamics(&q, &Vector3::zeros(), &u, Some(&ground), Model::Full);
            assert!(qdd.norm() < 1e-9, "{}, {model}: q̈ = {qdd}", r.load);
        }
        assert!(
            (Vector3::from(r.full_n) - demand).norm() < 1e-9,
            "{}",
            r.load
        );
        let error = Vector3::from(r.simplified_n) - demand;
        assert!(
            (error - predicted).norm() < 1e-9,
            "{}: {error} against {predicted}",
            r.load
        );
        assert!((Vector3::from(r.predicted_error_n) - predicted).norm() < 1e-9);
        assert!(
            (r.simplified_error_pct - 100.0 * predicted.norm() / demand.norm()).abs() < 1e-9,
            "{}",
            r.load
        );
        assert!(r.full_error_pct < 1e-9, "{}", r.load);
    }
}

#[test]
fn swing_with_the_simplified_model_misses_the_foot_path_by_millimetres() {
    let leg = Leg::paper_default();
    let study = force_study(&leg, &ForceSettings::default(), LoopConfig::default()).unwrap();
    let (full, simplified) = (&study.swing[0], &study.swing[1]);
    assert_eq!(
        (full.model, simplified.model),
        (Model::Full, Model::Simplified)
    );
    assert!(full.rms_error_mm < 0.2 && full.peak_error_mm >= full.rms_error_mm);
    assert!(
        simplified.rms_error_mm > 10.0 * full.rms_error_mm,
        "{simplified:?} {full:?}"
    );
    // force.md: one gain for three equal ones, the stance rows without a "-0.00", and the
    // envelope's medians (the middle of the sorted values).
    let md = leg_sim::output::markdown::force(&study);
    assert!(md.contains("K_c = 2000 N/m, B_c = 50 N s/m"), "{md}");
    assert!(!md.contains("-0.00"), "{md}");
    assert!(md.contains("| supporting | (0.00, 0.00, -44.15) |"), "{md}");
    // The median printed has at most half the positions' errors below it and at most
    // half above (to its printed 0.1 %).
    let printed: f64 = md
        .split(" % at the median position")
        .next()
        .and_then(|before| before.rsplit(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no median in {md}"));
    assert!(printed.is_finite(), "median {printed}");
    let errors = study.envelope.iter().map(|p| p.force_error_at_rest_pct);
    let below = errors.clone().filter(|e| *e < printed - 0.05).count();
    let above = errors.filter(|e| *e > printed + 0.05).count();
    let half = study.envelope.len() / 2;
    assert!(
        below <= half && above <= half,
        "{below} below, {above} above {printed}"
    );
    let mut uneven = study.clone();
    uneven.settings.stiffness = [1000.0, 2000.0, 3000.0];
    let md = leg_sim::output::markdown::force(&uneven);
    assert!(
        md.contains("K_c = 1000 / 2000 / 3000 N/m, B_c = 50 N s/m"),
        "{md}"
    );
}

/// The swing's errors are the foot's distances from the gait path over the swing
/// (`0.6 ≤ t/T < 1`) of a run of the impedance law with inverse-dynamics feed-forward.
#[test]
fn swing_errors_summarise_the_simulated_swing() {
    let leg = Leg::paper_default();
    let settings = ForceSettings::default();
    let config = LoopConfig::default();
    let swing = leg_sim::study::force::swing(&leg, &settings, config).unwrap();
    let path = GaitPath::table1(&leg);
    let ticks = 1000;
    let references: Vec<_> = (0..=ticks)
        .map(|k| {
            path.joint_reference(&leg, k as f64 * config.period())
                .unwrap()
        })
        .collect();
    let gains = impedance(
        &settings,
        ImpedanceFeedforward::InverseDynamics,
        Vector3::zeros(),
    );
    let plant = Plant::unloaded(&leg, Model::Full);
    assert_eq!(swing.len(), 2);
    for (result, model) in swing.iter().zip([Model::Full, Model::Simplified]) {
        assert_eq!(result.model, model);
        let run = simulate(
            &plant,
            &Impedance::new(&leg, model, gains),
            |k, _| references[k],
            State::at_rest(references[0].q),
            ticks,
            config,
        );
        let errors: Vec<f64> = (0..=ticks)
            .filter(|&k| (600..1000).contains(&k))
            .map(|k| (leg.forward_kinematics(&run.q[k]) - path.foot(run.t[k])).norm() * 1e3)
            .collect();
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        let peak = errors.iter().copied().fold(0.0, f64::max);
        assert!(
            (result.rms_error_mm - rms).abs() < 1e-9 * rms,
            "{model}: {result:?}"
        );
        assert!(
            (result.peak_error_mm - peak).abs() < 1e-9 * peak,
            "{model}: {result:?}"
        );
        if model == Model::Simplified {
            // The missed C q̇ + G is largest mid-swing, not where the swing starts or ends.
            assert!(peak > errors[0] && peak > errors[errors.len() - 1]);
        }
    }
}

/// A leg held in the air by the simplified impedance law sags under gravity until its spring
/// carries the weight: the sag of the simulation is the envelope's position error at rest.
#[test]
fn envelope_position_error_is_the_sag_of_a_simulated_leg() {
    let leg = Leg::paper_default();
    let settings = ForceSettings::default();
    let points = envelope(&leg, &settings);
    assert!(points.len() > 100);
    assert!(
        points
            .iter()
            .all(|p| p.max_speed_without_coriolis_rad_s.is_some())
    );
    let plant = Plant::unloaded(&leg, Model::Full);
    let controller = Impedance::new(
        &leg,
        Model::Simplified,
        impedance(&settings, ImpedanceFeedforward::Gravity, Vector3::zeros()),
    );
    for (x, z) in [(0.12, 0.11), (0.08, 0.15), (0.15, 0.06)] {
        let p = points
            .iter()
            .find(|p| (p.x - x).abs() < 1e-9 && (p.z - z).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no envelope point at ({x}, {z})"));
        let q_d = leg
            .inverse_kinematics(&Vector3::new(x, 0.0, z), KneeBend::Positive)
            .unwrap();
        let run = simulate(
            &plant,
            &controller,
            |_, _| JointReference::hold(q_d),
            State::at_rest(q_d),
            3000,
            LoopConfig::default(),
        );
        let sag = (leg.forward_kinematics(run.q.last().unwrap()) - Vector3::new(x, 0.0, z)).norm();
        // First order in the sag: J and G move with it.
        assert!(
            (sag * 1e3 - p.position_error_at_rest_mm).abs() < 0.05 * p.position_error_at_rest_mm,
            "({x}, {z}): simulated {} mm, envelope {} mm",
            sag * 1e3,
            p.position_error_at_rest_mm
        );
    }
}

#[test]
fn cli_writes_the_force_study() {
    let dir = std::env::temp_dir().join(format!("quadleg-force-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_leg-sim"))
        .args(["force", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("force.json")).unwrap()).unwrap();
    assert_eq!(json["stance"].as_array().unwrap().len(), 5);
    let csv = std::fs::read_to_string(dir.join("envelope.csv")).unwrap();
    assert!(csv.starts_with("x_m,z_m,force_error_at_rest_pct"));
    assert_eq!(
        csv.lines().count(),
        json["envelope"].as_array().unwrap().len() + 1
    );
    assert!(
        std::fs::read_to_string(dir.join("force.md"))
            .unwrap()
            .contains("Validity envelope")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The envelope computed again from its definition by other means: the missed torque
/// `C q̇ + G` as the full model's inverse dynamics less the simplified one's (friction and
/// inertia cancel), `C q̇` alone on a leg without gravity, `J⁻ᵀ` by an LU of `Jᵀ`, and every
/// speed direction of the 3×3×3 cube, both signs. The grid runs past the leg's reach, so
/// that a point left out at its edge shows.
#[test]
fn envelope_is_its_definition_over_the_whole_reachable_grid() {
    let leg = Leg::paper_default();
    let weightless = leg.with_gravity(Vector3::zeros()).unwrap();
    // Tolerances loose enough that the simplified model holds at rest over part of the grid
    // (at the study's 5 % and 1 mm it holds nowhere in this leg's sagittal plane).
    let settings = ForceSettings {
        speeds: 9,
        force_tolerance: 0.3,
        position_tolerance: 5e-3,
        ..ForceSettings::default()
    };
    let points = envelope(&leg, &settings);
    let p = leg.params();
    let load = 4.5 * leg_sim::study::force::G_N;
    let speeds: Vec<f64> = (0..settings.speeds)
        .map(|i| settings.max_speed * i as f64 / (settings.speeds - 1) as f64)
        .collect();
    let mut directions = Vec::new();
    for x in [-1.0, 0.0, 1.0] {
        for y in [-1.0, 0.0, 1.0] {
            for z in [-1.0, 0.0, 1.0] {
                let v: Vector3<f64> = Vector3::new(x, y, z);
                if v != Vector3::zeros() {
                    directions.push(v / v.norm());
                }
            }
        }
    }
    let mut expected = Vec::new();
    let beyond = ((p.a2 + p.a3) / settings.grid_step) as usize + 3;
    for iz in 0..beyond {
        for ix in 0..beyond {
            let (x, z) = (
                ix as f64 * settings.grid_step,
                p.d1 + iz as f64 * settings.grid_step,
            );
            let Ok(q) = leg.inverse_kinematics(&Vector3::new(x, 0.0, z), KneeBend::Positive) else {
                continue;
            };
            if leg.at(&q).static_foot_force(&Vector3::zeros()).is_err() {
                continue;
            }
            expected.push((x, z, q));
        }
    }
    assert_eq!(points.len(), expected.len());
    let mut valid = 0;
    for (point, (x, z, q)) in points.iter().zip(&expected) {
        assert_eq!((point.x, point.z), (*x, *z));
        let jt = leg.jacobian(q).transpose().lu();
        let errors = |b: Vector3<f64>| {
            let f = jt.solve(&b).unwrap();
            let sag = Vector3::from(settings.stiffness)
                .map(|k| 1.0 / k)
                .component_mul(&f);
            (f.norm() / load, sag.norm())
        };
        let within = |(force, position): (f64, f64)| {
            force <= settings.force_tolerance && position <= settings.position_tolerance
        };
        let zero = Vector3::zeros();
        let with_gravity = |qd: Vector3<f64>| {
            leg.inverse_dynamics(q, &qd, &zero, None, Model::Full)
                - leg.inverse_dynamics(q, &qd, &zero, None, Model::Simplified)
        };
        let coriolis = |qd: Vector3<f64>| {
            weightless.inverse_dynamics(q, &qd, &zero, None, Model::Full)
                - weightless.inverse_dynamics(q, &qd, &zero, None, Model::Simplified)
        };
        let rest = errors(with_gravity(zero));
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        assert!(
            close(point.force_error_at_rest_pct, 100.0 * rest.0),
            "{point:?}"
        );
        assert!(
            close(point.position_error_at_rest_mm, 1e3 * rest.1),
            "{point:?}"
        );
        let largest = |missed: &dyn Fn(Vector3<f64>) -> Vector3<f64>| {
            let holds = |s: f64| directions.iter().all(|u| within(errors(missed(u * s))));
            speeds.iter().take_while(|&&s| holds(s)).last().copied()
        };
        assert_eq!(point.max_speed_rad_s, largest(&with_gravity), "{point:?}");
        assert_eq!(
            point.max_speed_without_coriolis_rad_s,
            largest(&coriolis),
            "{point:?}"
        );
        valid += usize::from(within(rest));
    }
    // Both kinds of point are on the grid, and each envelope ends between rest and the
    // largest speed somewhere.
    assert!(
        valid > 0 && valid < points.len(),
        "{valid} of {}",
        points.len()
    );
    let inside = |s: Option<f64>| s.is_some_and(|s| s > 0.0 && s < settings.max_speed);
    assert!(points.iter().any(|p| inside(p.max_speed_rad_s)));
    assert!(
        points
            .iter()
            .any(|p| inside(p.max_speed_without_coriolis_rad_s))
    );
    let share = valid as f64 / points.len() as f64;
    let study = leg_sim::study::force::ForceStudy {
        settings,
        stance: Vec::new(),
        swing: Vec::new(),
        envelope: points,
    };
    assert_eq!(study.share_valid_at_rest(), share);
}
