//! Invariants of the model over random legs and states (proptest).

mod common;

use approx::assert_relative_eq;
use common::*;
use leg_dynamics::Model;
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(leg in leg(), q in angles()) {
        let d = leg.mass_matrix(&q);
        prop_assert_eq!(d, d.transpose());
        let eigen = d.symmetric_eigenvalues();
        prop_assert!(eigen.min() > 0.0, "eigenvalues {:?}", eigen);
        prop_assert!(d.cholesky().is_some());
    }

    #[test]
    fn mass_matrix_rate_minus_twice_coriolis_is_skew(leg in leg(), q in angles(), qd in velocities()) {
        let c = leg.coriolis_matrix(&q, &qd);
        let n = mass_matrix_rate(&leg, &q, &qd) - c * 2.0;
        let scale = max_abs(&c).max(1e-3);
        prop_assert!(max_abs(&(n + n.transpose())) <= 1e-7 * scale, "N + Nᵀ = {}", n + n.transpose());
    }

    #[test]
    fn coriolis_torque_is_coriolis_matrix_times_velocity(leg in leg(), q in angles(), qd in velocities()) {
        let direct = leg.coriolis_torque(&q, &qd);
        let via_matrix = leg.coriolis_matrix(&q, &qd) * qd;
        assert_relative_eq!(direct, via_matrix, epsilon = 1e-15, max_relative = 1e-12);
    }

    #[test]
    fn jacobian_is_derivative_of_forward_kinematics(leg in leg(), q in angles()) {
        let h = 1e-6;
        let mut numeric = Matrix3::zeros();
        for i in 0..3 {
            let dq = Vector3::ith(i, h);
            let column = (leg.forward_kinematics(&(q + dq)) - leg.forward_kinematics(&(q - dq))) / (2.0 * h);
            numeric.set_column(i, &column);
        }
        assert_relative_eq!(leg.jacobian(&q), numeric, epsilon = 1e-9);
    }

    #[test]
    fn inverse_kinematics_inverts_forward_kinematics(leg in leg(), q in angles()) {
        // Away from the yaw axis and from full extension, where the solution is unique.
        let foot = leg.forward_kinematics(&q);
        prop_assume!(foot.xy().norm() > 1e-3 && q.z.sin().abs() > 1e-3);
        let knee = if q.z.sin() > 0.0 { leg_dynamics::KneeBend::Positive } else { leg_dynamics::KneeBend::Negative };
        let solved = leg.inverse_kinematics(&foot, knee).unwrap();
        assert_relative_eq!(leg.forward_kinematics(&solved), foot, epsilon = 1e-12);
    }

    #[test]
    fn com_jacobians_are_derivatives_of_com_positions(leg in leg(), q in angles()) {
        let h = 1e-6;
        let jacobians = leg.at(&q).com_jacobians();
        for (link, jacobian) in jacobians.iter().enumerate() {
            for i in 0..3 {
                let dq = Vector3::ith(i, h);
                let plus = leg.at(&(q + dq)).com_positions()[link];
                let minus = leg.at(&(q - dq)).com_positions()[link];
                let column: Vector3<f64> = jacobian.column(i).into();
                assert_relative_eq!(column, (plus - minus) / (2.0 * h), epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn gravity_torque_is_gradient_of_potential_energy(leg in leg(), q in angles()) {
        let h = 1e-6;
        let v = |q: Vector3<f64>| leg.energy(&q, &Vector3::zeros()).1;
        let numeric = Vector3::from_fn(|i, _| {
            let dq = Vector3::ith(i, h);
            (v(q + dq) - v(q - dq)) / (2.0 * h)
        });
        assert_relative_eq!(leg.gravity_torque(&q), numeric, epsilon = 1e-8);
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics(
        leg in leg_with_friction(), q in angles(), qd in velocities(), qdd in accelerations(), f in forces(),
    ) {
        for model in [Model::Full, Model::Simplified] {
            let tau = leg.inverse_dynamics(&q, &qd, &qdd, Some(&f), model);
            let back = leg.forward_dynamics(&q, &qd, &tau, Some(&f), model);
            assert_relative_eq!(back, qdd, epsilon = 1e-9, max_relative = 1e-10);
        }
    }

    #[test]
    fn models_differ_by_bias_torque(leg in leg(), q in angles(), qd in velocities(), qdd in accelerations()) {
        let full = leg.inverse_dynamics(&q, &qd, &qdd, None, Model::Full);
        let simplified = leg.inverse_dynamics(&q, &qd, &qdd, None, Model::Simplified);
        let bias = leg.coriolis_matrix(&q, &qd) * qd + leg.gravity_torque(&q);
        assert_relative_eq!(full - simplified, bias, epsilon = 1e-12, max_relative = 1e-10);
    }

    #[test]
    fn friction_only_removes_power(leg in leg_with_friction(), qd in velocities()) {
        prop_assert!(leg.friction_torque(&qd).dot(&qd) <= 0.0);
    }

    #[test]
    fn foot_force_torque_is_jacobian_transpose(leg in leg(), q in angles(), f in forces()) {
        assert_relative_eq!(leg.foot_force_torque(&q, &f), leg.jacobian(&q).transpose() * f, epsilon = 1e-13);
    }

    #[test]
    fn lanes_equal_scalar_calls(
        legs in (leg(), leg_with_friction(), leg()),
        q in proptest::array::uniform3(angles()),
        qd in proptest::array::uniform3(velocities()),
        tau in proptest::array::uniform3(accelerations()),
    ) {
        use leg_dynamics::lanes::{from_lanes, to_lanes};
        let legs = [&legs.0, &legs.1, &legs.2];
        let models = [Model::Full, Model::Simplified, Model::Full];
        let lanes = leg_dynamics::LegLanes::new(legs, models);
        let qdd = from_lanes(&lanes.forward_dynamics(&to_lanes(&q), &to_lanes(&qd), &to_lanes(&tau)));
        for i in 0..3 {
            let scalar = legs[i].forward_dynamics(&q[i], &qd[i], &tau[i], None, models[i]);
            // Equal, not close: the lanes run the scalar formulas operation for operation.
            prop_assert_eq!(qdd[i], scalar, "lane {}", i);
        }
    }

    #[test]
    fn f32_matches_f64(leg in leg(), q in angles(), qd in velocities(), tau in accelerations()) {
        let leg32 = leg_dynamics::Leg::<f32>::new(leg_dynamics::LegParams {
            d1: leg.params().d1 as f32, a2: leg.params().a2 as f32, a3: leg.params().a3 as f32,
            r2: leg.params().r2 as f32, r3: leg.params().r3 as f32,
            m1: leg.params().m1 as f32, m2: leg.params().m2 as f32, m3: leg.params().m3 as f32,
            inertia1: leg.params().inertia1.cast(), inertia2: leg.params().inertia2.cast(),
            inertia3: leg.params().inertia3.cast(), gravity: leg.params().gravity.cast(),
            armature: leg.params().armature.cast(),
            ..leg_dynamics::LegParams::paper_default()
        }).expect("same leg in f32");
        let fd64 = leg.forward_dynamics(&q, &qd, &tau, None, Model::Full);
        let fd32 = leg32.forward_dynamics(&q.cast(), &qd.cast(), &tau.cast(), None, Model::Full);
        let err = (fd32.cast::<f64>() - fd64).amax() / fd64.amax().max(1.0);
        prop_assert!(err < 1e-4, "f32 error {}", err);
    }
}

proptest! {
    // Each case integrates 20 000 RK4 steps.
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn unactuated_frictionless_leg_conserves_energy(
        leg in leg(), q in angles(), qd in [-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0],
    ) {
        let qd = Vector3::from(qd);
        let total = |q: &Vector3<f64>, qd: &Vector3<f64>| { let (k, v) = leg.energy(q, qd); (k + v, k.abs() + v.abs()) };
        let (e0, scale0) = total(&q, &qd);
        let (mut q, mut qd) = (q, qd);
        let mut scale = scale0;
        for _ in 0..20_000 {
            (q, qd) = rk4_unactuated(&leg, &q, &qd, 1e-4);
            scale = scale.max(total(&q, &qd).1);
        }
        let drift = (total(&q, &qd).0 - e0).abs() / scale;
        prop_assert!(drift <= 1e-9, "relative energy drift {:e}", drift);
    }

    // The smoothed Coulomb term is stiff for |q̇| < ω_s (rate ≈ f_c / (ω_s D11)); ω_s of at
    // least 0.5 rad/s keeps the 0.1 ms RK4 step accurate, so that what is tested is the
    // dissipation, not the integrator's error on a stiff mode.
    #[test]
    fn friction_makes_energy_decrease(
        leg in leg_with_friction(), smoothing in 0.5f64..2.0, q in angles(), qd in velocities(),
    ) {
        let leg = leg_dynamics::Leg::new(leg_dynamics::LegParams { friction_smoothing: smoothing, ..*leg.params() })
            .expect("valid smoothing");
        let energy = |q: &Vector3<f64>, qd: &Vector3<f64>| { let (k, v) = leg.energy(q, qd); k + v };
        let (mut q, mut qd) = (q, qd);
        let h = 1e-4;
        let mut previous = energy(&q, &qd);
        let e0 = previous;
        for _ in 0..5_000 {
            (q, qd) = rk4_unactuated(&leg, &q, &qd, h);
            let now = energy(&q, &qd);
            prop_assert!(now <= previous + 1e-12 * e0.abs().max(1.0), "energy rose from {} to {}", previous, now);
            previous = now;
        }
    }
}
