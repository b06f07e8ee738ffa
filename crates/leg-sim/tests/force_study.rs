//! The force-control study against the dynamics and the simulator it summarises: the stance
//! forces hold the leg (forward dynamics gives q̈ = 0), the simplified model's error is the
//! SPEC's `J⁻ᵀ G` (from an LU of Jᵀ, not the study's statics), and the envelope's closed-form
//! position error is the sag a simulated leg shows.

use std::process::Command;

use leg_dynamics::control::{
    Controller, Impedance, ImpedanceFeedforward, ImpedanceGains, JointReference, JointState,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{KneeBend, Leg, Model};
use leg_sim::study::force::{ForceSettings, envelope, force_study, stance, table1_loads};
use leg_sim::{LoopConfig, Plant, State, simulate};

fn impedance(settings: &ForceSettings, force: Vector3<f64>) -> ImpedanceGains<f64> {
    ImpedanceGains::new(
        Vector3::from(settings.stiffness),
        Vector3::from(settings.damping),
        ImpedanceFeedforward::Gravity,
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
    assert_eq!(results.len(), table1_loads().len());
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
            let u = Impedance::new(&leg, model, impedance(&settings, -demand))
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
            (r.simplified_error_pct - 100.0 * predicted.norm() / demand.norm()).abs() < 5.0,
            "{}",
            r.load
        );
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
        impedance(&settings, Vector3::zeros()),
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
