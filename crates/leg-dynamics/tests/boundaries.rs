//! The validation rules of `docs/model.md` §4 at their boundaries: what the table allows
//! exactly at its edge is accepted, what it excludes exactly at its edge is rejected.

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegError, LegParams};

fn with(change: impl FnOnce(&mut LegParams<f64>)) -> Result<Leg<f64>, LegError> {
    let mut p = LegParams::paper_default();
    change(&mut p);
    Leg::new(p)
}

#[test]
fn joint_limits_must_leave_room_to_move() {
    // "lower < upper": a joint whose limits coincide cannot move, and is rejected on each
    // joint alone.
    for joint in 0..3 {
        let err = with(|p| {
            p.joint_lower[joint] = 0.5;
            p.joint_upper[joint] = 0.5;
        })
        .unwrap_err();
        assert_eq!(
            err,
            LegError::InvalidJointLimits {
                joint,
                lower: 0.5,
                upper: 0.5
            }
        );
    }
    // The smallest room there is, and unbounded joints, are fine.
    assert!(
        with(|p| {
            p.joint_lower.z = 0.5;
            p.joint_upper.z = 0.5f64.next_up();
        })
        .is_ok()
    );
    assert!(
        with(|p| {
            p.joint_lower = Vector3::repeat(f64::NEG_INFINITY);
            p.joint_upper = Vector3::repeat(f64::INFINITY);
        })
        .is_ok()
    );
}

#[test]
fn inertias_on_the_triangle_inequality_are_rigid_bodies() {
    // "each ≤ sum of the other two": equality is a body with no extent along one axis.
    // A flat plate a × b in its x-y plane: Izz = Ixx + Iyy (perpendicular axes), exactly
    // in binary fractions.
    let exact_plate = Vector3::new(2f64.powi(-16), 2f64.powi(-15), 3.0 * 2f64.powi(-16));
    assert_eq!(exact_plate.z, exact_plate.x + exact_plate.y);
    // A thin rod along x: Ixx = 0 and Iyy = Izz, so Iyy = Ixx + Izz exactly.
    let rod = Vector3::new(0.0, 3.0 * 2f64.powi(-14), 3.0 * 2f64.powi(-14));
    // A plate of real dimensions, whose sum rounds: m = 0.3 kg, 0.05 m × 0.02 m.
    let (m, a, b) = (0.3, 0.05, 0.02);
    let rounded_plate = Vector3::new(
        m * b * b / 12.0,
        m * a * a / 12.0,
        m * (a * a + b * b) / 12.0,
    );
    for (name, inertia) in [
        ("exact plate", exact_plate),
        (
            "plate, z first",
            Vector3::new(exact_plate.z, exact_plate.x, exact_plate.y),
        ),
        (
            "plate, y the sum",
            Vector3::new(exact_plate.x, exact_plate.z, exact_plate.y),
        ),
        ("rod", rod),
        ("rounded plate", rounded_plate),
        ("point mass", Vector3::zeros()),
    ] {
        for link in 0..3 {
            let result = with(|p| match link {
                0 => p.inertia1 = inertia,
                1 => p.inertia2 = inertia,
                _ => p.inertia3 = inertia,
            });
            assert!(result.is_ok(), "{name} on link {}: {result:?}", link + 1);
        }
    }
    // Beyond the boundary by more than rounding: no rigid body.
    for axis in 0..3 {
        let mut beyond = exact_plate;
        beyond[axis] = 0.0;
        beyond[(axis + 2) % 3] = exact_plate.z * (1.0 + 1e-6);
        beyond[(axis + 1) % 3] = exact_plate.z;
        let err = with(|p| p.inertia2 = beyond).unwrap_err();
        assert!(
            matches!(err, LegError::InertiaTriangle { name: "inertia2", axis: a, .. } if a == (axis + 2) % 3),
            "{beyond}: {err:?}"
        );
    }
}
