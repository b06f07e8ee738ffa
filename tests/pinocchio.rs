//! leg-dynamics against Pinocchio (CRBA, Coriolis matrix, generalized gravity, frame
//! kinematics, centres of mass, ABA, RNEA, energies) on the reference data of
//! `tests/pinocchio/generate_reference.py`: 36 parameter sets within ±50 % of the paper's,
//! with armature, friction and gravity level, tilted about a random horizontal axis or about
//! x_H or y_H alone, 10 random states each.

use leg_dynamics::{Leg, Model, Real};
use quadleg_tests::{ReferenceState, load, matrix, relative_error, vector};

/// Largest relative error over every state of every quantity, per quantity name.
fn worst_errors<T: Real + serde::de::DeserializeOwned>() -> Vec<(&'static str, f64)> {
    let reference = load();
    assert!(reference.sets.len() >= 30, "too few parameter sets");
    let states: usize = reference.sets.iter().map(|s| s.states.len()).sum();
    assert!(states >= 300, "too few states: {states}");
    let mut worst: Vec<(&'static str, f64)> = Vec::new();
    let mut record = |name: &'static str, err: f64| match worst.iter_mut().find(|(n, _)| *n == name)
    {
        Some(entry) => entry.1 = entry.1.max(err),
        None => worst.push((name, err)),
    };
    for set in &reference.sets {
        let leg = Leg::<T>::new(set.params::<T>()).expect("reference parameters are valid");
        for s in &set.states {
            compare(&leg, s, &mut record);
        }
    }
    worst
}

fn compare<T: Real>(leg: &Leg<T>, s: &ReferenceState, record: &mut impl FnMut(&'static str, f64)) {
    let wide =
        |v: leg_dynamics::nalgebra::Vector3<T>| v.iter().map(|x| x.as_f64()).collect::<Vec<_>>();
    let wide_m =
        |m: leg_dynamics::nalgebra::Matrix3<T>| m.iter().map(|x| x.as_f64()).collect::<Vec<_>>();
    let (q, qd, tau, qdd, f) = (
        vector::<T>(&s.q),
        vector::<T>(&s.qd),
        vector::<T>(&s.tau),
        vector::<T>(&s.qdd),
        vector::<T>(&s.f_ext),
    );
    let at = leg.at(&q);
    let c_ref = matrix(&s.coriolis_matrix);
    let coriolis_torque_ref = c_ref * vector::<f64>(&s.qd);
    record(
        "mass_matrix",
        relative_error(
            wide_m(at.mass_matrix()),
            matrix(&s.mass_matrix).iter().copied(),
        ),
    );
    record(
        "coriolis_matrix",
        relative_error(wide_m(at.coriolis_matrix(&qd)), c_ref.iter().copied()),
    );
    record(
        "coriolis_torque",
        relative_error(
            wide(at.coriolis_torque(&qd)),
            coriolis_torque_ref.iter().copied(),
        ),
    );
    record(
        "gravity_torque",
        relative_error(wide(at.gravity_torque()), s.gravity_torque),
    );
    record(
        "forward_kinematics",
        relative_error(wide(at.forward_kinematics()), s.foot),
    );
    record(
        "jacobian",
        relative_error(wide_m(at.jacobian()), matrix(&s.jacobian).iter().copied()),
    );
    // Per link, on the scale of that link's own distance from the hip.
    for (link, com) in at.com_positions().iter().enumerate() {
        let reference = &s.com_positions[3 * link..3 * link + 3];
        record(
            "com_positions",
            relative_error(wide(*com), reference.iter().copied()),
        );
    }
    let fd = |model| wide(at.forward_dynamics(&qd, &tau, Some(&f), model));
    let id = |model| wide(at.inverse_dynamics(&qd, &qdd, Some(&f), model));
    record(
        "forward_dynamics_full",
        relative_error(fd(Model::Full), s.forward_dynamics_full),
    );
    record(
        "forward_dynamics_simplified",
        relative_error(fd(Model::Simplified), s.forward_dynamics_simplified),
    );
    record(
        "inverse_dynamics_full",
        relative_error(id(Model::Full), s.inverse_dynamics_full),
    );
    record(
        "inverse_dynamics_simplified",
        relative_error(id(Model::Simplified), s.inverse_dynamics_simplified),
    );
    // The leg-level calls, which skip the yaw angle's trigonometry where it is not needed
    // (level gravity, no foot force): the foot force enters as Pinocchio's Jᵀ F.
    let tau_with_force = vector::<T>(
        &(vector::<f64>(&s.tau) + matrix(&s.jacobian).transpose() * vector::<f64>(&s.f_ext)).into(),
    );
    record(
        "leg_mass_matrix",
        relative_error(
            wide_m(leg.mass_matrix(&q)),
            matrix(&s.mass_matrix).iter().copied(),
        ),
    );
    record(
        "leg_coriolis_torque",
        relative_error(
            wide(leg.coriolis_torque(&q, &qd)),
            coriolis_torque_ref.iter().copied(),
        ),
    );
    record(
        "leg_gravity_torque",
        relative_error(wide(leg.gravity_torque(&q)), s.gravity_torque),
    );
    record(
        "leg_forward_dynamics_full",
        relative_error(
            wide(leg.forward_dynamics(&q, &qd, &tau_with_force, None, Model::Full)),
            s.forward_dynamics_full,
        ),
    );
    // Energies are compared on the scale of the state's total mechanical energy terms.
    let scale = s.kinetic_energy.abs() + s.potential_energy.abs();
    let (kinetic, potential) = leg.energy(&q, &qd);
    record(
        "kinetic_energy",
        (kinetic.as_f64() - s.kinetic_energy).abs() / scale,
    );
    record(
        "potential_energy",
        (potential.as_f64() - s.potential_energy).abs() / scale,
    );
}

fn assert_within(worst: &[(&'static str, f64)], tolerance: f64, scalar: &str) {
    let failures: Vec<_> = worst.iter().filter(|(_, e)| !(*e <= tolerance)).collect();
    assert!(
        failures.is_empty(),
        "{scalar}: relative error above {tolerance:e} for {failures:?} (all: {worst:?})"
    );
    assert_eq!(worst.len(), 17, "every quantity was compared");
}

#[test]
fn f64_agrees_with_pinocchio_to_1e_12() {
    let worst = worst_errors::<f64>();
    eprintln!("f64 worst relative errors: {worst:?}");
    assert_within(&worst, 1e-12, "f64");
}

#[test]
fn f32_agrees_with_pinocchio_to_1e_5() {
    let worst = worst_errors::<f32>();
    eprintln!("f32 worst relative errors: {worst:?}");
    assert_within(&worst, 1e-5, "f32");
}

/// The data holds a slope about x_H alone and one about y_H alone (one horizontal component of
/// gravity exactly zero, the other not), each way, besides level and generally tilted gravity:
/// a "level gravity" shortcut that looked at one component would pass the others.
#[test]
fn reference_data_has_slopes_about_one_horizontal_axis() {
    let reference = load();
    let gravity: Vec<[f64; 3]> = reference
        .sets
        .iter()
        .map(|set| {
            let g = set.params::<f64>().gravity;
            [g.x, g.y, g.z]
        })
        .collect();
    let has = |f: &dyn Fn(&[f64; 3]) -> bool| gravity.iter().any(f);
    assert!(has(&|g| g[0] == 0.0 && g[1] == 0.0), "level");
    assert!(
        has(&|g| g[0] != 0.0 && g[1] != 0.0),
        "tilted about a general axis"
    );
    assert!(has(&|g| g[0] == 0.0 && g[1] > 0.0), "about x_H, +");
    assert!(has(&|g| g[0] == 0.0 && g[1] < 0.0), "about x_H, −");
    assert!(has(&|g| g[1] == 0.0 && g[0] > 0.0), "about y_H, +");
    assert!(has(&|g| g[1] == 0.0 && g[0] < 0.0), "about y_H, −");
}

#[test]
fn reference_file_names_its_generator_version() {
    assert!(!load().pinocchio_version.is_empty());
}
