//! One test per misprint of `docs/model.md` §14 that can be checked numerically: the formula
//! as printed in the paper fails a check that the corrected one (the crate's) passes.

mod common;

use common::*;
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{Leg, LegParams};

/// Configurations away from the special poses where a misprint happens to vanish.
fn configurations() -> [Vector3<f64>; 4] {
    [
        Vector3::new(0.3, 0.4, 1.1),
        Vector3::new(-1.2, 0.9, 0.5),
        Vector3::new(2.0, -0.7, 1.8),
        Vector3::new(0.8, 1.3, -0.6),
    ]
}

fn leg() -> Leg<f64> {
    Leg::paper_default()
}

/// Central-difference Jacobian of a point function of q.
fn numeric_jacobian(
    point: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    q: &Vector3<f64>,
) -> Matrix3<f64> {
    let h = 1e-6;
    let mut jacobian = Matrix3::zeros();
    for i in 0..3 {
        let dq = Vector3::ith(i, h);
        jacobian.set_column(i, &((point(&(q + dq)) - point(&(q - dq))) / (2.0 * h)));
    }
    jacobian
}

/// `sᵢ, cᵢ, s23, c23` of q.
fn trig(q: &Vector3<f64>) -> (f64, f64, f64, f64, f64, f64) {
    (
        q.x.sin(),
        q.x.cos(),
        q.y.sin(),
        q.y.cos(),
        (q.y + q.z).sin(),
        (q.y + q.z).cos(),
    )
}

/// Eq. 20 exactly as printed.
fn printed_eq20(p: &LegParams<f64>, q: &Vector3<f64>) -> Matrix3<f64> {
    let (s1, c1, s2, c2, s23, c23) = trig(q);
    let (a2, a3) = (p.a2, p.a3);
    Matrix3::new(
        -a2 * s1 * c2 - a3 * s1 * c23,
        -a2 * c1 * s1 - a3 * c1 * s23,
        -a3 * c1 * s23,
        a2 * c1 * c2 + a3 * c1 * c23,
        -a2 * s1 * s2 - a3 * s1 * s23,
        -a3 * s1 * s23,
        0.0,
        a2 * c2 + a3 * c23,
        a3 * s2 * c23,
    )
}

/// Eq. 21's ṗ2 and ṗ3 Jacobians exactly as printed (r1 read as r2's misprint would give).
fn printed_eq21(p: &LegParams<f64>, q: &Vector3<f64>) -> [Matrix3<f64>; 2] {
    let (s1, c1, s2, c2, s23, c23) = trig(q);
    let (a2, r2, r3) = (p.a2, p.r2, p.r3);
    let r1 = p.d1 / 2.0; // the printed r1: link 1's centre-of-mass distance
    [
        Matrix3::new(
            -r2 * s1 * c2,
            -r2 * c1 * s1,
            0.0,
            r1 * c1 * c2,
            -r2 * s1 * s2,
            0.0,
            0.0,
            r2 * c2,
            0.0,
        ),
        Matrix3::new(
            -a2 * s1 * c2 - r3 * s1 * c23,
            -a2 * c1 * s1 - r3 * c1 * s23,
            -r3 * c1 * s23,
            a2 * c1 * c2 + r3 * c1 * c23,
            -a2 * s1 * s2 - r3 * s1 * s23,
            -r3 * s1 * s23,
            0.0,
            a2 * c2 + r3 * c23,
            r3 * s2 * c23,
        ),
    ]
}

#[test]
fn eq20_as_printed_fails_the_finite_difference_check_and_the_correction_passes() {
    let leg = leg();
    for q in configurations() {
        let numeric = numeric_jacobian(|q| leg.forward_kinematics(q), &q);
        assert!(
            max_abs(&(leg.jacobian(&q) - numeric)) < 1e-9,
            "corrected J at {q}"
        );
        let printed = printed_eq20(leg.params(), &q);
        let (j12, j33) = ((printed - numeric)[(0, 1)], (printed - numeric)[(2, 2)]);
        assert!(
            j12.abs() > 1e-3 && j33.abs() > 1e-3,
            "printed J12 or J33 passes at {q}"
        );
    }
}

#[test]
fn eq21_as_printed_fails_the_finite_difference_check_and_the_correction_passes() {
    let leg = leg();
    for q in configurations() {
        let corrected = leg.at(&q).com_jacobians();
        let printed = printed_eq21(leg.params(), &q);
        for link in [1usize, 2] {
            let numeric = numeric_jacobian(|q| leg.at(q).com_positions()[link], &q);
            assert!(
                max_abs(&(corrected[link] - numeric)) < 1e-9,
                "corrected J_L{} at {q}",
                link + 1
            );
            assert!(
                max_abs(&(printed[link - 1] - numeric)) > 1e-3,
                "printed ṗ{} passes at {q}",
                link + 1
            );
        }
    }
}

/// The power identity `q̇ᵀ c(q, q̇) = ½ q̇ᵀ Ḋ q̇` that any correct Coriolis vector satisfies
/// (it is what makes the unactuated leg conserve energy). Returns both sides.
fn power_identity(
    leg: &Leg<f64>,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    coriolis: &Vector3<f64>,
) -> (f64, f64) {
    (
        qd.dot(coriolis),
        0.5 * qd.dot(&(mass_matrix_rate(leg, q, qd) * qd)),
    )
}

/// `∂D/∂qᵢ` by central differences.
fn mass_matrix_partial(leg: &Leg<f64>, q: &Vector3<f64>, i: usize) -> Matrix3<f64> {
    let dq = Vector3::ith(i, 1e-6);
    (leg.mass_matrix(&(q + dq)) - leg.mass_matrix(&(q - dq))) / 2e-6
}

#[test]
fn eq24_as_printed_breaks_skew_symmetry_and_energy_balance() {
    let leg = leg();
    let qd = Vector3::new(1.3, -0.8, 2.1);
    for q in configurations() {
        // Printed: C_ij = Σ_k ∂D_ij/∂q_k q̇_k, which is Ḋ itself.
        let printed = mass_matrix_rate(&leg, &q, &qd);
        let n = mass_matrix_rate(&leg, &q, &qd) - printed * 2.0;
        assert!(
            max_abs(&(n + n.transpose())) > 1e-3,
            "printed Eq. 24 is skew at {q}"
        );
        let (lhs, rhs) = power_identity(&leg, &q, &qd, &(printed * qd));
        assert!(
            (lhs - rhs).abs() > 1e-3 * rhs.abs(),
            "printed Eq. 24 balances power at {q}"
        );
        let (lhs, rhs) = power_identity(&leg, &q, &qd, &leg.coriolis_torque(&q, &qd));
        assert!(
            (lhs - rhs).abs() < 1e-8 * rhs.abs().max(1.0),
            "corrected C fails at {q}"
        );
    }
}

#[test]
fn eq13_sign_as_printed_breaks_energy_balance() {
    // Lagrange's equations give c = Ḋ q̇ − ∂E_c/∂q. Printed: ∂E_c/∂qᵢ = −½ q̇ᵀ ∂D/∂qᵢ q̇;
    // correct: +½.
    let leg = leg();
    let qd = Vector3::new(-0.9, 1.7, 0.6);
    for q in configurations() {
        let gradient =
            Vector3::from_fn(|i, _| 0.5 * qd.dot(&(mass_matrix_partial(&leg, &q, i) * qd)));
        let d_dot_qd = mass_matrix_rate(&leg, &q, &qd) * qd;
        let (lhs, rhs) = power_identity(&leg, &q, &qd, &(d_dot_qd + gradient));
        assert!(
            (lhs - rhs).abs() > 1e-3 * rhs.abs(),
            "printed Eq. 13 balances power at {q}"
        );
        let corrected = d_dot_qd - gradient;
        let (lhs, rhs) = power_identity(&leg, &q, &qd, &corrected);
        assert!((lhs - rhs).abs() < 1e-8 * rhs.abs().max(1.0));
        let crate_c = leg.coriolis_torque(&q, &qd);
        assert!(
            (corrected - crate_c).amax() < 1e-7 * crate_c.amax().max(1.0),
            "Lagrange vs closed form at {q}"
        );
    }
}

#[test]
fn eq17_as_printed_has_no_coriolis_terms() {
    // Printed h_ijk = ∂H_ij/∂q̇_k vanishes identically (D does not depend on q̇), so Eq. 17
    // would lose the Coriolis torque altogether; the corrected h_ijk reproduces it.
    let leg = leg();
    let qd = Vector3::new(0.7, 1.1, -1.4);
    for q in configurations() {
        let partials = [0, 1, 2].map(|k| mass_matrix_partial(&leg, &q, k));
        let corrected = Vector3::from_fn(|i, _| {
            let mut sum = 0.0;
            for j in 0..3 {
                for k in 0..3 {
                    let h = partials[k][(i, j)] - 0.5 * partials[i][(j, k)];
                    sum += h * qd[j] * qd[k];
                }
            }
            sum
        });
        let c = leg.coriolis_torque(&q, &qd);
        assert!(c.amax() > 1e-3, "non-trivial Coriolis torque at {q}");
        assert!(
            (corrected - c).amax() < 1e-7 * c.amax(),
            "corrected Eq. 17 at {q}"
        );
    }
}

#[test]
fn eq16_gravity_from_each_links_own_jacobian() {
    // Printed G_i = Σ_j m_j gᵀ J_{L_i}^{(i)} uses one link's Jacobian for every mass; the
    // correction uses column i of link j's Jacobian, and matches the potential's gradient.
    let p = LegParams {
        gravity: Vector3::new(1.5, -2.0, 9.5),
        ..LegParams::paper_default()
    };
    let leg = Leg::new(p).unwrap();
    for q in configurations() {
        let jacobians = leg.at(&q).com_jacobians();
        let masses = [p.m1, p.m2, p.m3];
        let corrected: Vector3<f64> = -(0..3)
            .map(|j| jacobians[j].transpose() * p.gravity * masses[j])
            .sum::<Vector3<f64>>();
        let printed = Vector3::from_fn(|i, _| {
            -(0..3)
                .map(|j| masses[j] * p.gravity.dot(&jacobians[i].column(i)))
                .sum::<f64>()
        });
        let g = leg.gravity_torque(&q);
        assert!((corrected - g).amax() < 1e-12, "corrected Eq. 16 at {q}");
        assert!((printed - g).amax() > 1e-2, "printed Eq. 16 passes at {q}");
    }
}
