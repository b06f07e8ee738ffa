//! Statics with the hip held, the force polytope and the friction cone (docs/model.md §5a),
//! each against an independent route: inverse dynamics at rest, nalgebra's LU, the torque box
//! itself, and forces built geometrically at a known angle off the contact normal.

mod common;

use common::{angles, any_leg, forces, leg, to_f32};
use leg_dynamics::nalgebra::{Rotation3, Unit, Vector3};
use leg_dynamics::{FrictionCone, Leg, LegError, Model};
use proptest::prelude::*;

const TAU: f64 = core::f64::consts::TAU;

/// Whether `q` is a configuration where J is well away from singular: the knee at least
/// 3° from stretched or folded and the foot at least 2 % of the reach from the yaw axis.
fn regular(leg: &Leg<f64>, q: &Vector3<f64>) -> bool {
    let p = leg.params();
    let rho = p.a2 * q.y.cos() + p.a3 * (q.y + q.z).cos();
    q.z.sin().abs() > 0.05 && rho.abs() > 0.02 * (p.a2 + p.a3)
}

/// Torque limits (N m) of the order of the quadruped preset's.
fn limits() -> impl Strategy<Value = Vector3<f64>> {
    [0.5f64..10.0, 0.5f64..10.0, 0.5f64..10.0].prop_map(Vector3::from)
}

/// The torque box's corner `k`, written out: joint j at +τ_max,j when bit j of k is set.
fn corner(k: usize, limit: &Vector3<f64>) -> Vector3<f64> {
    let signs: [[f64; 3]; 8] = [
        [-1.0, -1.0, -1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
        [1.0, -1.0, 1.0],
        [-1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let s = signs[k];
    Vector3::new(s[0] * limit.x, s[1] * limit.y, s[2] * limit.z)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// `u = G − Jᵀ F_e` is what inverse dynamics asks for at rest with the foot force F_e,
    /// friction included (it vanishes at q̇ = 0).
    #[test]
    fn static_torque_is_inverse_dynamics_at_rest(leg in any_leg(), q in angles(), f in forces()) {
        let zero = Vector3::zeros();
        let id = leg.inverse_dynamics(&q, &zero, &zero, Some(&f), Model::Full);
        let u = leg.static_torque(&q, &f);
        prop_assert!((u - id).amax() <= 1e-12 * (1.0 + id.amax()), "{u} vs {id}");
        prop_assert_eq!(u, leg.at(&q).static_torque(&f));
    }

    /// The foot force a torque holds, against nalgebra's LU of Jᵀ, and both round trips:
    /// `F → u → F` and `u → F → u`.
    #[test]
    fn static_foot_force_inverts_static_torque(
        leg in leg(), q in angles(), f in forces(), u in [-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0],
    ) {
        prop_assume!(regular(&leg, &q));
        let u = Vector3::from(u);
        let back = leg.static_foot_force(&q, &leg.static_torque(&q, &f)).unwrap();
        prop_assert!((back - f).amax() <= 1e-9 * (1.0 + f.amax()), "{back} vs {f}");

        let held = leg.static_foot_force(&q, &u).unwrap();
        let lu = leg.jacobian(&q).transpose().lu().solve(&(leg.gravity_torque(&q) - u)).unwrap();
        prop_assert!((held - lu).amax() <= 1e-9 * (1.0 + lu.amax()), "{held} vs LU {lu}");
        let again = leg.static_torque(&q, &held);
        prop_assert!((again - u).amax() <= 1e-9 * (1.0 + u.amax()), "{again} vs {u}");
    }

    /// The closed-form determinant is the matrix's.
    #[test]
    fn jacobian_determinant_is_the_matrix_determinant(leg in leg(), q in angles()) {
        let at = leg.at(&q);
        let det = at.jacobian().determinant();
        prop_assert!((at.jacobian_determinant() - det).abs() <= 1e-15, "{} vs {det}", at.jacobian_determinant());
    }

    /// Vertex k holds exactly the torque box's corner k; at it exactly three rows of
    /// `A v ≤ b` are active (row j if joint j is at +τ_max, else row 3 + j), the other three
    /// have slack 2 τ_max,j.
    #[test]
    fn polytope_vertices_are_the_corners_with_three_active_rows(
        leg in any_leg(), q in angles(), limit in limits(),
    ) {
        prop_assume!(regular(&leg, &q));
        let poly = leg.force_polytope(&q, &limit).unwrap();
        prop_assert_eq!(poly.torque_limit(), &limit);
        for (k, v) in poly.vertices().iter().enumerate() {
            let c = corner(k, &limit);
            let u = leg.static_torque(&q, v);
            prop_assert!((u - c).amax() <= 1e-9, "vertex {k}: holds {u}, corner {c}");
            let slack = poly.b() - poly.a() * v;
            let tol = 1e-9 * limit.amax();
            prop_assert!(slack.iter().all(|s| *s >= -tol), "vertex {k}: slack {slack}");
            let active: Vec<usize> = (0..6).filter(|&i| slack[i].abs() <= tol).collect();
            let expected: Vec<usize> = (0..3).map(|j| if (k >> j) & 1 == 1 { j } else { 3 + j }).collect();
            let mut expected = expected;
            expected.sort_unstable();
            prop_assert_eq!(&active, &expected, "vertex {}: slack {}", k, slack);
            for j in 0..3 {
                let other = if (k >> j) & 1 == 1 { 3 + j } else { j };
                prop_assert!((slack[other] - 2.0 * limit[j]).abs() <= tol);
            }
        }
    }

    /// Forces spread over and beyond the polytope: `contains` agrees with checking the
    /// holding torque against the box, the margin is `min_j (1 − |u_j|/τ_max,j)`, and a
    /// convex combination of the vertices pulled toward the centre `J⁻ᵀ G` is inside.
    #[test]
    fn polytope_contains_agrees_with_the_torque_box(
        leg in any_leg(), q in angles(), limit in limits(),
        weights in proptest::array::uniform8(0.0f64..1.0), scale in 0.0f64..2.0,
    ) {
        prop_assume!(regular(&leg, &q));
        let poly = leg.force_polytope(&q, &limit).unwrap();
        let total: f64 = weights.iter().sum::<f64>().max(1e-9);
        let mix = poly.vertices().iter().zip(weights).fold(Vector3::zeros(), |a, (v, w)| a + v * (w / total));
        let centre = leg.static_foot_force(&q, &Vector3::zeros()).unwrap();
        let f = centre + (mix - centre) * scale;
        let u = leg.static_torque(&q, &f);
        let margin = (0..3).map(|j| 1.0 - u[j].abs() / limit[j]).fold(f64::INFINITY, f64::min);
        prop_assert!((poly.margin(&f) - margin).abs() <= 1e-9, "{} vs {margin}", poly.margin(&f));
        prop_assume!(margin.abs() > 1e-9);
        let in_box = (0..3).all(|j| u[j].abs() <= limit[j]);
        prop_assert_eq!(poly.contains(&f), in_box, "u = {}, limit {}", u, limit);
        if scale < 1.0 {
            prop_assert!(poly.contains(&f));
        }
    }

    /// f32: the round trip and the vertices hold to f32's precision.
    #[test]
    fn statics_in_f32(leg in leg(), q in angles(), f in forces(), limit in limits()) {
        prop_assume!(regular(&leg, &q));
        let Some(leg32) = to_f32(&leg) else { return Ok(()) };
        let (q32, f32_, limit32) = (q.cast::<f32>(), f.cast::<f32>(), limit.cast::<f32>());
        let u = leg32.static_torque(&q32, &f32_);
        let u64_ = leg.static_torque(&q, &f);
        prop_assert!((u.cast::<f64>() - u64_).amax() <= 1e-4 * (1.0 + u64_.amax()));
        let back = leg32.static_foot_force(&q32, &u).unwrap();
        prop_assert!((back - f32_).amax() <= 2e-3 * (1.0 + f32_.amax()), "{back} vs {f32_}");
        let poly = leg32.force_polytope(&q32, &limit32).unwrap();
        for (k, v) in poly.vertices().iter().enumerate() {
            let c = corner(k, &limit).cast::<f32>();
            let held = leg32.static_torque(&q32, v);
            prop_assert!((held - c).amax() <= 1e-3 * limit32.amax(), "vertex {k}: {held} vs {c}");
        }
    }
}

#[test]
fn singular_configurations_are_typed_errors() {
    let leg = Leg::<f64>::paper_default();
    let p = *leg.params();
    let limit = Vector3::new(3.0, 9.0, 4.0);
    // The knee stretched, and the foot on the yaw axis with the knee bent 90°:
    // a2 c2 + a3 c23 = a2 c2 − a3 s2 = 0 at tan q2 = a2 / a3.
    let on_axis = Vector3::new(0.3, (p.a2 / p.a3).atan(), core::f64::consts::FRAC_PI_2);
    for (q, why) in [
        (Vector3::new(0.2, 0.4, 0.0), "stretched"),
        (Vector3::new(0.2, 0.4, core::f64::consts::PI), "folded"),
        (on_axis, "on the yaw axis"),
        (Vector3::new(f64::NAN, 0.4, 1.0), "NaN"),
    ] {
        for result in [
            leg.static_foot_force(&q, &Vector3::zeros()),
            leg.force_polytope(&q, &limit).map(|p| p.vertices()[0]),
        ] {
            match result {
                Err(
                    e @ LegError::SingularJacobian {
                        determinant,
                        limit,
                        reach,
                        knee_sine,
                    },
                ) => {
                    assert!(!(determinant.abs() > limit), "{why}: {e}");
                    assert!(limit > 0.0 && limit < 1e-9, "{why}: {limit}");
                    if why == "on the yaw axis" {
                        assert!(reach.abs() < 1e-15 && knee_sine > 0.99, "{why}: {e}");
                    } else if why != "NaN" {
                        assert!(knee_sine.abs() < 1e-15 && reach.abs() > 0.03, "{why}: {e}");
                    }
                    assert!(e.to_string().contains("singular"), "{e}");
                }
                other => panic!("{why}: {other:?}"),
            }
        }
    }
    // Just beyond the threshold the force is determined, and large.
    let q = Vector3::new(0.0, 0.0, 1e-6);
    let f = leg
        .static_foot_force(&q, &Vector3::new(0.0, 1.0, 0.0))
        .unwrap();
    assert!(f.amax() > 1e4, "{f}");
    let back = leg.static_torque(&q, &f);
    assert!((back - Vector3::new(0.0, 1.0, 0.0)).amax() < 1e-6, "{back}");
    // The threshold is |det J| = √ε · a2 a3 (a2 + a3), the largest |det J| scaled: a knee
    // bent to half of it is singular, to twice it is not, on legs with unequal links too.
    for leg in [
        Leg::<f64>::paper_default(),
        Leg::new(leg_dynamics::LegParams {
            a3: 0.11,
            ..*leg.params()
        })
        .unwrap(),
    ] {
        let p = *leg.params();
        let threshold = f64::EPSILON.sqrt() * p.a2 * p.a3 * (p.a2 + p.a3);
        for (factor, singular) in [(0.5, true), (2.0, false)] {
            // |det J| = a2 a3 ρ s3: solve for s3 with ρ at a nearly stretched knee.
            let mut q3 = 0.0f64;
            for _ in 0..3 {
                let rho = p.a2 * 0.3f64.cos() + p.a3 * (0.3 + q3).cos();
                q3 = (factor * threshold / (p.a2 * p.a3 * rho)).asin();
            }
            let q = Vector3::new(0.1, 0.3, q3);
            let det = leg.at(&q).jacobian_determinant().abs();
            assert!((det / threshold - factor).abs() < 1e-6, "{det} {threshold}");
            let result = leg.static_foot_force(&q, &Vector3::zeros());
            assert_eq!(
                result.is_err(),
                singular,
                "|det J| = {factor} × threshold: {result:?}"
            );
            if let Err(LegError::SingularJacobian { limit, .. }) = result {
                assert!(
                    (limit / threshold - 1.0).abs() < 1e-12,
                    "{limit} {threshold}"
                );
            }
        }
    }
    // f32: the threshold scales with √ε.
    let leg32 = Leg::<f32>::paper_default();
    assert!(matches!(
        leg32.static_foot_force(&Vector3::new(0.0, 0.0, 1e-5), &Vector3::zeros()),
        Err(LegError::SingularJacobian { .. })
    ));
    assert!(
        leg32
            .static_foot_force(&Vector3::new(0.0, 0.0, 0.1), &Vector3::zeros())
            .is_ok()
    );
}

#[test]
fn polytope_limits_must_be_positive_and_finite() {
    let leg = Leg::<f64>::paper_default();
    let q = Vector3::new(0.0, 0.0, 1.5);
    let beyond = leg_dynamics::bounds::MAX_TORQUE_BOX * (1.0 + f64::EPSILON);
    for (joint, bad) in [
        (0, f64::INFINITY),
        (1, 0.0),
        (2, -1.0),
        (1, f64::NAN),
        (0, 1e308),
        (2, beyond),
    ] {
        let mut limit = Vector3::new(3.0, 9.0, 4.0);
        limit[joint] = bad;
        match leg.force_polytope(&q, &limit) {
            Err(e @ LegError::InvalidTorqueBox { joint: j, value }) => {
                assert_eq!(j, joint);
                assert!(value.to_bits() == bad.to_bits(), "{e}");
                assert!(
                    e.to_string().starts_with(&format!("torque_limit[{joint}]")),
                    "{e}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    // The largest box has finite vertices that still hold its corners' torques.
    let max = leg_dynamics::bounds::MAX_TORQUE_BOX;
    let limit = Vector3::new(max, max, max);
    let p = leg.force_polytope(&q, &limit).unwrap();
    for v in p.vertices() {
        assert!(v.iter().all(|x| x.is_finite()), "{v}");
        let u = leg.static_torque(&q, v);
        assert!((u.amax() - max).abs() <= 1e-6 * max, "{u} against {max}");
    }
    // The leg's own default limit is +∞: no polytope.
    assert!(matches!(
        leg.force_polytope(&q, &leg.params().torque_limit),
        Err(LegError::InvalidTorqueBox { joint: 0, .. })
    ));
}

/// At the nominal stance on level ground the polytope is known by hand: the foot is at
/// `(a2, 0, d1 + a3)`, `Jᵀ F = (a2 F_y, a2 F_z − a3 F_x, −a3 F_x)` and `G = (0, G2, 0)`.
#[test]
fn polytope_at_the_nominal_stance_by_hand() {
    let leg = Leg::<f64>::paper_default();
    let (a2, a3) = (leg.params().a2, leg.params().a3);
    let q = Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2);
    let g2 = leg.gravity_torque(&q).y;
    let limit = Vector3::new(3.0, 9.0, 4.0);
    let poly = leg.force_polytope(&q, &limit).unwrap();
    // u = G − Jᵀ F at a corner τ: F_y = −τ1/a2, F_x = τ3/a3, F_z = (G2 − τ2 + a3 F_x)/a2.
    for (k, v) in poly.vertices().iter().enumerate() {
        let t = corner(k, &limit);
        let fx = t.z / a3;
        let expected = Vector3::new(fx, -t.x / a2, (g2 - t.y + a3 * fx) / a2);
        assert!(
            (v - expected).amax() < 1e-12,
            "vertex {k}: {v} vs {expected}"
        );
    }
    // Supporting the paper's 4.5 kg on one foot needs F_z = −44 N: u2 = G2 + 0.12 · 44.
    let support = Vector3::new(0.0, 0.0, -4.5 * 9.81);
    assert!(poly.contains(&support));
    let u2 = g2 - a2 * support.z;
    assert!((poly.margin(&support) - (1.0 - u2.abs() / 9.0)).abs() < 1e-12);
    assert!(!poly.contains(&(support * 2.0)));
}

fn cone() -> FrictionCone<f64> {
    FrictionCone::new(0.5, 1.0, 100.0).unwrap()
}

/// A unit normal tilted up to 60° from +z_H.
fn normals() -> impl Strategy<Value = Vector3<f64>> {
    (0.0f64..1.05, -3.2f64..3.2).prop_map(|(tilt, heading)| {
        Vector3::new(
            tilt.sin() * heading.cos(),
            tilt.sin() * heading.sin(),
            tilt.cos(),
        )
    })
}

/// An axis perpendicular to `n`, at angle `psi` about it.
fn perpendicular(n: &Vector3<f64>, psi: f64) -> Unit<Vector3<f64>> {
    let any = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = n.cross(&any).normalize();
    let e2 = n.cross(&e1);
    Unit::new_normalize(e1 * psi.cos() + e2 * psi.sin())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// A force of magnitude f pushing the foot out of the ground, turned by α off the
    /// normal: `f_n = f cos α`, `‖f_t‖ = f sin α`, and the cone holds it exactly when
    /// `tan α ≤ μ` and `f_min ≤ f cos α ≤ f_max`.
    #[test]
    fn cone_membership_of_a_force_turned_off_the_normal(
        n in normals(), psi in 0.0f64..TAU, alpha in 0.0f64..3.1, f in 0.0f64..200.0,
    ) {
        let cone = cone();
        let push = -n * f;
        let force = Rotation3::from_axis_angle(&perpendicular(&n, psi), alpha) * push;
        let (f_n, f_t) = (cone.normal_force(&force, &n), cone.tangential_force(&force, &n));
        prop_assert!((f_n - f * alpha.cos()).abs() <= 1e-12 * (1.0 + f));
        prop_assert!((f_t.norm() - f * alpha.sin()).abs() <= 1e-12 * (1.0 + f));
        prop_assert!(f_t.dot(&n).abs() <= 1e-12 * (1.0 + f));
        let m = cone.margin(&force, &n);
        prop_assert!((m.friction - (0.5 * f * alpha.cos() - f * alpha.sin())).abs() <= 1e-12 * (1.0 + f));
        prop_assert!((m.normal_min - (f * alpha.cos() - 1.0)).abs() <= 1e-12 * (1.0 + f));
        prop_assert!((m.normal_max - (100.0 - f * alpha.cos())).abs() <= 1e-12 * (1.0 + f));
        let friction_ok = alpha < core::f64::consts::FRAC_PI_2 && alpha.tan() <= 0.5;
        let bounds_ok = (1.0..=100.0).contains(&(f * alpha.cos()));
        prop_assume!((alpha - 0.5f64.atan()).abs() > 1e-9);
        prop_assume!((f * alpha.cos() - 1.0).abs() > 1e-9 && (f * alpha.cos() - 100.0).abs() > 1e-9);
        prop_assert_eq!(cone.contains(&force, &n), friction_ok && bounds_ok);
    }

    /// Every force the inscribed pyramid holds the cone holds (N = 3, 4, 8), with its normal
    /// bounds; forces are spread to 1.3 times the cone's radius so that both sides are hit.
    #[test]
    fn pyramid_lies_inside_the_cone(
        n in normals(), psi in 0.0f64..TAU, radius in 0.0f64..1.3, f_n in -10.0f64..120.0,
        mu in 0.0f64..1.5,
    ) {
        let cone = FrictionCone::new(mu, 1.0, 100.0).unwrap();
        let force = -n * f_n + perpendicular(&n, psi).into_inner() * (radius * mu * f_n.abs());
        let tol = 1e-12 * (1.0 + f_n.abs());
        let inside = |held: bool| !held || cone.margin(&force, &n).least() >= -tol;
        prop_assert!(inside(cone.pyramid::<3>(&n).contains(&force)));
        prop_assert!(inside(cone.pyramid::<4>(&n).contains(&force)));
        prop_assert!(inside(cone.pyramid::<8>(&n).contains(&force)));
        // Well inside the pyramid's inscribed circle, μ cos(π/N) f_n: the 3-face pyramid holds it.
        if radius < 0.99 * (core::f64::consts::PI / 3.0).cos() && (1.0..=100.0).contains(&f_n) {
            prop_assert!(cone.pyramid::<3>(&n).contains(&force));
        }
    }
}

/// On level ground (`n = +z_H`, tangent basis x_H, y_H) the pyramid's N edges, at
/// `θ = 2π (k + ½)/N`, lie on the cone: a force there on the cone's surface is on two
/// faces of the pyramid, a little further out is outside it; toward a face's centre
/// (`θ = 2π k/N`) the pyramid stops at `μ cos(π/N) f_n`.
fn pyramid_touches_the_cone<const N: usize>() {
    let cone = cone();
    let n = Vector3::z();
    let pyramid = cone.pyramid::<N>(&n);
    let f_n = 40.0;
    let at = |theta: f64, r: f64| {
        Vector3::new(
            r * 0.5 * f_n * theta.cos(),
            r * 0.5 * f_n * theta.sin(),
            -f_n,
        )
    };
    let mut touching = 0;
    for step in 0..(64 * N) {
        let theta = TAU * step as f64 / (64 * N) as f64;
        let on_cone = at(theta, 1.0);
        assert!(cone.margin(&on_cone, &n).friction.abs() < 1e-12);
        let worst = pyramid
            .face_rows()
            .iter()
            .map(|(a, b)| a.dot(&on_cone) - b)
            .fold(f64::NEG_INFINITY, f64::max);
        // Never strictly inside the cone's surface from outside: the pyramid is within.
        assert!(worst >= -1e-12, "θ = {theta}: {worst}");
        if worst.abs() <= 1e-12 {
            touching += 1;
            assert_eq!(step % 64, 32, "touches at θ = {theta}");
            let active = pyramid
                .face_rows()
                .iter()
                .filter(|(a, b)| (a.dot(&on_cone) - b).abs() <= 1e-12)
                .count();
            assert_eq!(active, 2);
            assert!(!pyramid.contains(&at(theta, 1.0 + 1e-6)));
            assert!(pyramid.contains(&at(theta, 1.0 - 1e-6)));
        }
        if step % 64 == 0 {
            let reach = (core::f64::consts::PI / N as f64).cos();
            assert!(pyramid.contains(&at(theta, reach * (1.0 - 1e-9))));
            assert!(!pyramid.contains(&at(theta, reach * (1.0 + 1e-9))));
        }
    }
    assert_eq!(touching, N);
    // The normal bounds are rows too.
    assert!(!pyramid.contains(&Vector3::new(0.0, 0.0, -0.5)));
    assert!(!pyramid.contains(&Vector3::new(0.0, 0.0, -100.5)));
    assert!(pyramid.contains(&Vector3::new(0.0, 0.0, -1.0)));
}

#[test]
fn pyramid_touches_the_cone_at_its_edges() {
    pyramid_touches_the_cone::<3>();
    pyramid_touches_the_cone::<4>();
    pyramid_touches_the_cone::<6>();
    pyramid_touches_the_cone::<16>();
}

#[test]
fn four_faced_pyramid_bounds_each_tangent_axis() {
    let pyramid = cone().pyramid::<4>(&Vector3::z());
    let f_n = 10.0;
    let edge = 0.5 * f_n / 2f64.sqrt();
    for (x, y) in [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)] {
        let f = |r: f64| Vector3::new(x * r * edge, y * r * edge, -f_n);
        assert!(pyramid.contains(&f(1.0 - 1e-9)) && !pyramid.contains(&f(1.0 + 1e-9)));
    }
}

#[test]
fn frictionless_contact_holds_only_normal_forces() {
    let cone = FrictionCone::new(0.0, 0.0, 10.0).unwrap();
    let n = Vector3::z();
    assert!(cone.contains(&Vector3::new(0.0, 0.0, -5.0), &n));
    assert!(!cone.contains(&Vector3::new(1e-9, 0.0, -5.0), &n));
    assert!(
        cone.pyramid::<4>(&n)
            .contains(&Vector3::new(0.0, 0.0, -5.0))
    );
    assert!(
        !cone
            .pyramid::<4>(&n)
            .contains(&Vector3::new(1e-9, 0.0, -5.0))
    );
    // A pulling ground is never held, nor a NaN.
    assert!(!cone.contains(&Vector3::new(0.0, 0.0, 1.0), &n));
    assert!(!cone.contains(&Vector3::new(f64::NAN, 0.0, -5.0), &n));
    assert!(
        cone.margin(&Vector3::new(f64::NAN, 0.0, -5.0), &n)
            .least()
            .is_nan()
    );
}

#[test]
fn cone_in_f32() {
    let cone = FrictionCone::<f32>::new(0.5, 1.0, 100.0).unwrap();
    let n = Vector3::<f32>::z();
    // 20° off the normal is inside (tan 20° = 0.36), 30° outside (0.58).
    for (deg, inside) in [(20.0f32, true), (30.0, false)] {
        let a = deg.to_radians();
        let f = Vector3::new(10.0 * a.sin(), 0.0, -10.0 * a.cos());
        assert_eq!(cone.contains(&f, &n), inside, "{deg}°");
        assert_eq!(cone.pyramid::<8>(&n).contains(&f), inside, "{deg}°");
    }
}

#[test]
fn cone_fields_are_validated() {
    for mu in [-0.1, f64::NAN, f64::INFINITY] {
        match FrictionCone::new(mu, 0.0, 1.0) {
            Err(e @ LegError::InvalidFrictionCoefficient { value }) => {
                assert_eq!(value.to_bits(), mu.to_bits());
                assert!(e.to_string().starts_with("mu "), "{e}");
            }
            other => panic!("{other:?}"),
        }
    }
    for (min, max, name) in [
        (-1.0, 10.0, "normal_min"),
        (f64::NAN, 10.0, "normal_min"),
        (f64::INFINITY, f64::INFINITY, "normal_min"),
        (5.0, 5.0, "normal_max"),
        (5.0, 4.0, "normal_max"),
        (5.0, f64::NAN, "normal_max"),
        (5.0, f64::INFINITY, "normal_max"),
    ] {
        match FrictionCone::new(0.5, min, max) {
            Err(e @ LegError::InvalidNormalForceBounds { name: n, .. }) => {
                assert_eq!(n, name, "[{min}, {max}]");
                assert!(e.to_string().starts_with(name), "{e}");
            }
            other => panic!("[{min}, {max}]: {other:?}"),
        }
    }
    let ok = FrictionCone::new(0.0, 0.0, 1e-3).unwrap();
    assert_eq!(
        (ok.mu(), ok.normal_min(), ok.normal_max()),
        (0.0, 0.0, 1e-3)
    );
}

/// Face k of a pyramid faces the tangent direction `t_k = cos θ_k e1 + sin θ_k e2`,
/// `θ_k = 2π k / N`, with `e1` the least-magnitude coordinate axis of the normal made
/// perpendicular to it (the first of equals) and `e2 = n × e1`: the order a solver's rows
/// and a binding face are named in.
#[test]
fn pyramid_faces_go_round_the_normal_from_its_least_axis() {
    let cone = cone();
    let unit = |v: Vector3<f64>| v.normalize();
    // Each normal with the coordinate axis it has least of.
    let cases = [
        (Vector3::z(), Vector3::x()),
        (unit(Vector3::new(0.6, 0.8, 0.0)), Vector3::z()),
        (unit(Vector3::new(0.8, 0.1, 0.59)), Vector3::y()),
        (unit(Vector3::new(-0.1, 0.6, -0.8)), Vector3::x()),
        (unit(Vector3::new(0.5, -0.5, 0.7)), Vector3::x()),
        (unit(Vector3::new(0.7, 0.4, -0.4)), Vector3::y()),
    ];
    for (n, least) in cases {
        for faces in [3usize, 4, 6] {
            let tangent = |k: usize| {
                cone.pyramid_face(&n, k, faces)
                    - n * (0.5 * (std::f64::consts::PI / faces as f64).cos())
            };
            let t0 = tangent(0);
            assert!(
                (t0.norm() - 1.0).abs() < 1e-12 && t0.dot(&n).abs() < 1e-12,
                "{t0}"
            );
            // In the plane of n and its least axis, on the axis's side.
            assert!(t0.dot(&n.cross(&least)).abs() < 1e-12, "{n} {t0}");
            assert!(t0.dot(&least) > 0.0, "{n} {t0}");
            let e2 = n.cross(&t0);
            for k in 0..faces {
                let theta = 2.0 * std::f64::consts::PI * k as f64 / faces as f64;
                let want = t0 * theta.cos() + e2 * theta.sin();
                assert!(
                    (tangent(k) - want).norm() < 1e-12,
                    "{n} face {k} of {faces}"
                );
            }
        }
    }
    // Level ground: e1 = x_H, e2 = y_H.
    let t1 = cone.pyramid_face(&Vector3::z(), 1, 4) - Vector3::z() * (0.5 * 0.5f64.sqrt());
    assert!((t1 - Vector3::y()).norm() < 1e-12, "{t1}");
}
