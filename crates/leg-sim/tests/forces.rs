//! Force distribution against closed-form answers: the symmetric stance, the least-norm
//! solution of the equilibrium equations (nalgebra's pseudo-inverse), the friction limit of
//! the exact cone and of the inscribed pyramid, the normal-force and torque limits, and the
//! load margin they give.

use leg_dynamics::FrictionCone;
use leg_dynamics::nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use leg_sim::forces::{
    ConeModel, Constraint, Distribution, ForceError, ForceProblem, Load, StanceFoot, distribute,
    load_margin,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WEIGHT: f64 = 13.0 * 9.81;
const NAMES: [&str; 4] = ["FR", "FL", "HR", "HL"];

fn foot(i: usize, position: Vector3<f64>) -> StanceFoot {
    StanceFoot {
        name: NAMES[i % 4],
        position,
        torque_bias: Vector3::zeros(),
        torque_map: Matrix3::identity(),
        torque_limit: Vector3::repeat(f64::INFINITY),
    }
}

fn contact(mu: f64, normal_max: f64) -> FrictionCone<f64> {
    FrictionCone::new(mu, 1.0, normal_max).unwrap()
}

/// Four feet at the corners of a square, at depth `depth` below the centre of mass.
fn square(depth: f64) -> Vec<StanceFoot> {
    [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| foot(i, Vector3::new(0.2 * x, 0.2 * y, depth)))
        .collect()
}

fn problem(feet: Vec<StanceFoot>, contact: FrictionCone<f64>, force: Vector3<f64>) -> ForceProblem {
    ForceProblem {
        feet,
        contact,
        force,
        moment: Vector3::zeros(),
    }
}

/// `|Σ F + f|` and `|Σ r × F + m|`.
fn residual(p: &ForceProblem, forces: &[Vector3<f64>]) -> (f64, f64) {
    let f: Vector3<f64> = forces.iter().sum::<Vector3<f64>>() + p.force;
    let m: Vector3<f64> = p
        .feet
        .iter()
        .zip(forces)
        .map(|(foot, f)| foot.position.cross(f))
        .sum::<Vector3<f64>>()
        + p.moment;
    (f.norm(), m.norm())
}

fn both() -> [ConeModel; 2] {
    [ConeModel::Exact, ConeModel::Pyramid(4)]
}

#[test]
fn a_symmetric_stance_shares_the_weight_equally() {
    let p = problem(
        square(0.11),
        contact(0.5, 100.0),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    for cone in both() {
        let d = distribute(&p, cone).unwrap();
        assert!(d.feasible);
        for f in &d.forces {
            assert!(
                (f - Vector3::new(0.0, 0.0, -WEIGHT / 4.0)).norm() < 1e-6,
                "{f}"
            );
        }
        let (rf, rm) = residual(&p, &d.forces);
        assert!(rf <= 1e-9 && rm <= 1e-9, "{rf} {rm}");
        let expected = 4.0 * (WEIGHT / 4.0).powi(2);
        assert!((d.objective - expected).abs() <= 1e-6 * expected);
        assert!(d.binding.is_empty(), "{:?}", d.binding);
    }
}

#[test]
fn with_no_limit_active_the_solution_is_the_least_norm_one_of_equilibrium() {
    // Three feet around the centre of mass, a load with a moment: F = −E⁺ w, E = [I I I; [r1]× [r2]× [r3]×].
    let feet = vec![
        foot(0, Vector3::new(0.25, 0.05, 0.12)),
        foot(2, Vector3::new(-0.1, 0.2, 0.10)),
        foot(3, Vector3::new(-0.12, -0.19, 0.11)),
    ];
    let mut e = DMatrix::zeros(6, 9);
    for (i, f) in feet.iter().enumerate() {
        e.fixed_view_mut::<3, 3>(0, 3 * i)
            .copy_from(&Matrix3::identity());
        e.fixed_view_mut::<3, 3>(3, 3 * i)
            .copy_from(&f.position.cross_matrix());
    }
    let p = ForceProblem {
        feet,
        contact: contact(2.0, 1e6),
        force: Vector3::new(3.0, -2.0, WEIGHT),
        moment: Vector3::new(0.5, -0.8, 0.3),
    };
    let w = DVector::from_iterator(6, p.force.iter().chain(p.moment.iter()).copied());
    let expected = -e.pseudo_inverse(1e-12).unwrap() * w;
    let d = distribute(&p, ConeModel::Exact).unwrap();
    assert!(d.feasible && d.binding.is_empty(), "{d:?} vs {expected}");
    assert_eq!(
        d.iterations, 0,
        "no inequality binds: the closed form, unsolved"
    );
    for (i, f) in d.forces.iter().enumerate() {
        let want = expected.fixed_rows::<3>(3 * i);
        assert!((f - want).norm() <= 1e-6 * want.norm(), "{f} vs {want}");
    }
    let (rf, rm) = residual(&p, &d.forces);
    assert!(rf <= 1e-9 && rm <= 1e-9, "{rf} {rm}");
}

#[test]
fn friction_limits_a_side_load_at_mu_for_the_cone_and_mu_cos_pi_over_n_for_the_pyramid() {
    // Feet level with the centre of mass: equal forces balance the moments, so the side load
    // F can be held iff F ≤ μ' W summed over the feet.
    let mu = 0.5;
    for (cone, limit) in [
        (ConeModel::Exact, mu),
        (
            ConeModel::Pyramid(4),
            mu * (core::f64::consts::PI / 4.0).cos(),
        ),
        (
            ConeModel::Pyramid(8),
            mu * (core::f64::consts::PI / 8.0).cos(),
        ),
    ] {
        for (factor, feasible) in [(0.99, true), (1.01, false)] {
            let side = factor * limit * WEIGHT;
            let p = problem(
                square(0.0),
                contact(mu, 100.0),
                Vector3::new(side, 0.0, WEIGHT),
            );
            let d = distribute(&p, cone).unwrap();
            assert_eq!(d.feasible, feasible, "{cone:?} at {factor}");
            if feasible {
                for f in &d.forces {
                    assert!(f.xy().norm() <= mu * -f.z + 1e-9, "{cone:?}: {f}");
                }
            }
        }
    }
}

#[test]
fn too_heavy_a_load_is_infeasible_and_names_the_normal_force_limit() {
    let f_max = 20.0;
    let p = problem(
        square(0.11),
        contact(0.5, f_max),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    for cone in both() {
        let d = distribute(&p, cone).unwrap();
        assert!(!d.feasible);
        assert!(d.objective.is_nan());
        let mut feet: Vec<_> = d
            .binding
            .iter()
            .filter(|b| b.constraint == Constraint::NormalMax)
            .map(|b| b.name)
            .collect();
        feet.sort_unstable();
        assert_eq!(feet, ["FL", "FR", "HL", "HR"], "{:?}", d.binding);
        let margin = load_margin(&p, cone).unwrap().factor.unwrap();
        let expected = 4.0 * f_max / WEIGHT;
        assert!((margin - expected).abs() <= 1e-6 * expected, "{margin}");
    }
    // At exactly the limit the forces are held, with every normal force binding.
    let p = problem(
        square(0.11),
        contact(0.5, WEIGHT / 4.0 * (1.0 + 1e-9)),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    let d = distribute(&p, ConeModel::Exact).unwrap();
    assert!(d.feasible);
    assert_eq!(
        d.binding
            .iter()
            .filter(|b| b.constraint == Constraint::NormalMax)
            .count(),
        4
    );
}

#[test]
fn a_joint_torque_limit_binds_and_its_joint_is_named() {
    // One foot under the centre of mass, u = b − M F with a shear-free M: joint 1 carries
    // the weight's share 0.05 m × F_z.
    let mut f = foot(0, Vector3::new(0.0, 0.0, 0.11));
    f.torque_map = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0);
    f.torque_bias = Vector3::new(0.0, 0.4, 0.0);
    let load = 50.0;
    // u2 = 0.4 − 0.05 F_z = 0.4 + 0.05 · 50 = 2.9 N m.
    let needed = 0.4 + 0.05 * load;
    for (limit, feasible) in [(needed * 1.001, true), (needed * 0.999, false)] {
        f.torque_limit = Vector3::new(10.0, limit, 10.0);
        let p = problem(
            vec![f.clone()],
            contact(0.5, 100.0),
            Vector3::new(0.0, 0.0, load),
        );
        let d = distribute(&p, ConeModel::Exact).unwrap();
        assert_eq!(d.feasible, feasible);
        if feasible {
            assert!((d.torques[0].y - needed).abs() < 1e-6, "{}", d.torques[0]);
        } else {
            assert!(
                d.binding.iter().any(|b| b.constraint
                    == Constraint::Torque {
                        joint: 1,
                        upper: true
                    }),
                "{:?}",
                d.binding
            );
            let margin = load_margin(&p, ConeModel::Exact).unwrap().factor.unwrap();
            let expected = (limit - 0.4) / (0.05 * load);
            assert!((margin - expected).abs() < 1e-6 * expected, "{margin}");
        }
    }
}

#[test]
fn bad_problems_are_errors_that_name_what_is_wrong() {
    let good = problem(
        square(0.11),
        contact(0.5, 100.0),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    let mut p = good.clone();
    p.feet.clear();
    assert_eq!(
        distribute(&p, ConeModel::Exact),
        Err(ForceError::NoStanceFeet)
    );
    let mut p = good.clone();
    p.feet[2].position.y = f64::NAN;
    let err = distribute(&p, ConeModel::Exact).unwrap_err();
    assert!(err.to_string().contains("feet[2].position"), "{err}");
    assert_eq!(
        distribute(&good, ConeModel::Pyramid(2)),
        Err(ForceError::TooFewFaces { faces: 2 })
    );
}

/// The preset quadruped: stance IK of feet fixed at the nominal stance of the level body
/// 0.11 m above the ground, seen from the body at `pose`.
fn stance(pose: &leg_dynamics::BodyPose<f64>) -> (leg_dynamics::Quadruped<f64>, [Vector3<f64>; 4]) {
    use leg_dynamics::{BodyPose, KneeBend, Quadruped};
    let quad = Quadruped::preset().unwrap();
    let feet = quad.nominal_feet(&BodyPose::level(Vector3::new(0.0, 0.0, -0.11)));
    let q = quad.stance_ik(pose, &feet, KneeBend::Positive).unwrap();
    (quad, q)
}

#[test]
fn the_preset_standing_level_carries_its_13_kg_equally_on_four_vertical_feet() {
    use leg_dynamics::BodyPose;
    use leg_sim::forces::stance_problem;
    let pose = BodyPose::level(Vector3::new(0.0, 0.0, -0.11));
    let (quad, q) = stance(&pose);
    let p = stance_problem(&quad, &pose, &q, [true; 4], Load::NONE).unwrap();
    assert!((p.force.z - WEIGHT).abs() < 1e-9, "{}", p.force);
    let d = distribute(&p, ConeModel::Exact).unwrap();
    assert!(d.feasible);
    for (i, f) in d.forces.iter().enumerate() {
        assert!(
            (f - Vector3::new(0.0, 0.0, -WEIGHT / 4.0)).norm() < 1e-6,
            "{f}"
        );
        // Level: the vertical force is the same in every hip frame.
        let leg = quad.leg();
        let expected = leg.gravity_torque(&q[i])
            - leg.foot_force_torque(&q[i], &Vector3::new(0.0, 0.0, -WEIGHT / 4.0));
        assert!((d.torques[i] - expected).norm() < 1e-6, "{}", d.torques[i]);
    }
}

#[test]
fn a_yaw_moment_on_the_level_stance_turns_into_a_ring_of_tangential_forces() {
    use leg_dynamics::BodyPose;
    use leg_sim::forces::{StanceError, distribute_forces};
    // Level and centred, the feet sit at the corners of a square about the centre of mass's
    // vertical. A moment M about z_W is held by four equal tangential forces, each at right
    // angles to its foot's radius r in the ground's plane, |F| = M / (4 r): the least Σ‖F‖²
    // of all sets with that moment. The normal forces stay a quarter of the weight each.
    let pose = BodyPose::level(Vector3::new(0.0, 0.0, -0.11));
    let quad = leg_dynamics::Quadruped::preset().unwrap();
    let feet = quad.nominal_feet(&pose);
    let moment = 2.0;
    let load = Load {
        force: Vector3::zeros(),
        moment: Vector3::new(0.0, 0.0, moment),
    };
    let s = distribute_forces(&quad, &pose, &feet, [true; 4], load, ConeModel::Exact).unwrap();
    assert!(s.distribution.feasible);
    for (foot, f) in feet.iter().zip(s.forces()) {
        let r = (foot - pose.position).xy();
        let tangent = Vector3::new(-r.y, r.x, 0.0) / r.norm();
        // Ground on foot opposes the load: its moment about z_W is −M.
        let expected = -tangent * moment / (4.0 * r.norm()) + Vector3::z() * (-WEIGHT / 4.0);
        assert!((f - expected).norm() < 1e-6, "{f} against {expected}");
    }
    // The same moment with the force of a body controller beside it still balances.
    let both = Load {
        force: Vector3::new(3.0, -1.0, 0.5),
        moment: Vector3::new(0.4, -0.3, moment),
    };
    let s = distribute_forces(&quad, &pose, &feet, [true; 4], both, ConeModel::Exact).unwrap();
    let (rf, rm) = residual(&s.problem, &s.distribution.forces);
    assert!(rf <= 1e-9 && rm <= 1e-9, "{rf} {rm}");
    assert_eq!(s.problem.moment, both.moment);
    // The load's force adds to the weight: the ground carries both.
    let carried: Vector3<f64> = s.forces().iter().sum();
    let expected = -(Vector3::z() * WEIGHT + both.force);
    assert!(
        (carried - expected).norm() < 1e-6,
        "{carried} against {expected}"
    );
    // A moment that is not finite is named.
    let bad = Load {
        force: Vector3::zeros(),
        moment: Vector3::new(0.0, f64::NAN, 0.0),
    };
    let err = distribute_forces(&quad, &pose, &feet, [true; 4], bad, ConeModel::Exact).unwrap_err();
    assert!(
        matches!(&err, StanceError::Force(ForceError::NotFinite { what }) if what == "moment"),
        "{err}"
    );
}

#[test]
fn a_load_up_to_the_bound_is_solved_and_one_beyond_it_is_named() {
    use leg_dynamics::BodyPose;
    use leg_sim::forces::{
        MAX_LOAD, MAX_WRENCH, StanceError, distribute_forces, margin_stance, stance_problem,
    };
    let pose = BodyPose::level(Vector3::new(0.0, 0.0, -0.11));
    let quad = leg_dynamics::Quadruped::preset().unwrap();
    let feet = quad.nominal_feet(&pose);
    // At the bound, along each axis and either sign, in force and in moment, the solver
    // concludes: the load is far beyond what the feet hold, and both calls say so.
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut big = Vector3::zeros();
            big[axis] = sign * MAX_LOAD;
            for load in [
                Load {
                    force: big,
                    moment: Vector3::zeros(),
                },
                Load {
                    force: Vector3::zeros(),
                    moment: big,
                },
            ] {
                for cone in both() {
                    let s = distribute_forces(&quad, &pose, &feet, [true; 4], load, cone)
                        .unwrap_or_else(|e| panic!("{load:?} {cone:?}: {e}"));
                    assert!(!s.distribution.feasible, "{load:?} {cone:?}");
                    let m = margin_stance(&quad, &pose, &feet, [true; 4], load, cone)
                        .unwrap_or_else(|e| panic!("{load:?} {cone:?}: {e}"));
                    assert!(
                        m.factor.is_none_or(|f| f < 1e-6),
                        "{load:?} {cone:?}: {m:?}"
                    );
                }
            }
        }
    }
    // One ulp beyond, in the load or the moment, is an error naming which, with the value.
    let beyond = MAX_LOAD.next_up();
    for (what, load) in [
        (
            "load",
            Load {
                force: Vector3::new(0.0, 0.0, -beyond),
                moment: Vector3::zeros(),
            },
        ),
        (
            "moment",
            Load {
                force: Vector3::zeros(),
                moment: Vector3::new(beyond, 0.0, 0.0),
            },
        ),
    ] {
        let err =
            distribute_forces(&quad, &pose, &feet, [true; 4], load, ConeModel::Exact).unwrap_err();
        assert!(
            matches!(&err, StanceError::Force(ForceError::TooLarge { what: w, value, limit })
                if w == what && value.abs() == beyond && *limit == MAX_LOAD),
            "{err}"
        );
        assert!(err.to_string().starts_with(what), "{err}");
        let err =
            margin_stance(&quad, &pose, &feet, [true; 4], load, ConeModel::Exact).unwrap_err();
        assert!(
            matches!(&err, StanceError::Force(ForceError::TooLarge { .. })),
            "{err}"
        );
    }
    // A bare problem's wrench is bounded too, with room for the weight beside the load.
    let q = quad
        .stance_ik(&pose, &feet, leg_dynamics::KneeBend::Positive)
        .unwrap();
    let problem = stance_problem(&quad, &pose, &q, [true; 4], Load::NONE).unwrap();
    for what in ["force", "moment"] {
        let mut p = problem.clone();
        if what == "force" {
            p.force.x = MAX_WRENCH.next_up();
        } else {
            p.moment.z = -MAX_WRENCH.next_up();
        }
        let errors = [
            distribute(&p, ConeModel::Exact).map(drop).unwrap_err(),
            load_margin(&p, ConeModel::Exact).map(drop).unwrap_err(),
        ];
        for err in errors {
            assert!(
                matches!(&err, ForceError::TooLarge { what: w, limit, .. }
                    if w == what && *limit == MAX_WRENCH),
                "{err}"
            );
        }
    }
}

#[test]
fn a_tripod_needs_the_body_over_its_support_triangle() {
    use leg_dynamics::BodyPose;
    use leg_sim::forces::stance_problem;
    let tripod = [true, true, true, false];
    // Centred, the centre of mass lies on the FL–HR diagonal: FR would carry nothing,
    // below its 1 N floor.
    let centred = BodyPose::level(Vector3::new(0.0, 0.0, -0.11));
    let (quad, q) = stance(&centred);
    let p = stance_problem(&quad, &centred, &q, tripod, Load::NONE).unwrap();
    assert!(!distribute(&p, ConeModel::Exact).unwrap().feasible);
    // Shifted 3 cm toward FR, it stands, in equilibrium to 1e-9, within every limit.
    let shifted = BodyPose::level(Vector3::new(0.03, 0.03, -0.11));
    let (quad, q) = stance(&shifted);
    let p = stance_problem(&quad, &shifted, &q, tripod, Load::NONE).unwrap();
    let d = distribute(&p, ConeModel::Exact).unwrap();
    assert!(d.feasible);
    let (rf, rm) = residual(&p, &d.forces);
    assert!(rf <= 1e-9 && rm <= 1e-9, "{rf} {rm}");
    for (f, u) in d.forces.iter().zip(&d.torques) {
        let normal = -f.z;
        assert!((1.0 - 1e-9..=100.0 + 1e-9).contains(&normal));
        assert!(f.xy().norm() <= 0.5 * normal + 1e-9);
        let limit = quad.leg().params().torque_limit;
        assert!((0..3).all(|j| u[j].abs() <= limit[j] + 1e-9), "{u}");
    }
}

#[test]
fn a_stance_reports_its_forces_per_leg_with_zero_for_the_swing_foot() {
    use leg_dynamics::{BodyPose, Quadruped};
    use leg_sim::forces::{StanceError, distribute_forces};
    let quad = Quadruped::preset().unwrap();
    let feet = quad.nominal_feet(&BodyPose::level(Vector3::new(0.0, 0.0, -0.11)));
    let pose = BodyPose::level(Vector3::new(0.03, 0.03, -0.11));
    let stance = [true, true, true, false];
    let s = distribute_forces(&quad, &pose, &feet, stance, Load::NONE, ConeModel::Exact).unwrap();
    assert!(s.distribution.feasible);
    let per_leg = s.forces();
    assert_eq!(per_leg[3], Vector3::zeros());
    assert_eq!(&per_leg[..3], &s.distribution.forces[..]);
    assert_eq!(
        s.problem.feet.iter().map(|f| f.name).collect::<Vec<_>>(),
        ["FR", "FL", "HR"]
    );
    assert_eq!(&s.torques()[..3], &s.distribution.torques[..]);
    // The swing leg's torques hold it against gravity at its pose: the slope of its
    // potential energy, by central differences.
    let swing = quad.leg_under(leg_dynamics::LegId::HL, &pose).unwrap();
    let h = 1e-6;
    for j in 0..3 {
        let energy = |dq: f64| {
            let mut q = s.q[3];
            q[j] += dq;
            swing.at(&q).potential_energy()
        };
        let slope = (energy(h) - energy(-h)) / (2.0 * h);
        assert!(
            (s.torques()[3][j] - slope).abs() < 1e-6 * (1.0 + slope.abs()),
            "q{}: {} vs {slope}",
            j + 1,
            s.torques()[3][j]
        );
    }
    assert!(
        s.torques()[3].norm() > 0.1,
        "a swing leg needs torque to be held"
    );
    // A foot out of reach names its leg.
    let mut far = feet;
    far[1].y -= 0.5;
    let err =
        distribute_forces(&quad, &pose, &far, stance, Load::NONE, ConeModel::Exact).unwrap_err();
    assert!(
        matches!(
            err,
            StanceError::Leg(leg_dynamics::LegError::StanceIk { leg: "FL", .. })
        ),
        "{err}"
    );
    assert!(err.to_string().contains("FL"), "{err}");
}

#[test]
fn the_support_polygon_shortcut_agrees_with_the_solver() {
    // A vanishing moment makes the solver decide; without it, a centre of mass outside the
    // support polygon is answered without solving. Both must agree, on tripods and squares
    // shifted every way.
    let mut outside = 0;
    for shift_x in [-0.3, -0.15, -0.05, 0.0, 0.07, 0.16, 0.25] {
        for shift_y in [-0.25, -0.1, 0.03, 0.12, 0.3] {
            for lifted in [None, Some(0), Some(3)] {
                let mut feet = square(0.11);
                for f in &mut feet {
                    f.position.x += shift_x;
                    f.position.y += shift_y;
                }
                if let Some(i) = lifted {
                    feet.remove(i);
                }
                let p = problem(feet, contact(0.5, 100.0), Vector3::new(0.0, 0.0, WEIGHT));
                let what = format!("shift ({shift_x}, {shift_y}), lifted {lifted:?}");
                let (margin, _) = answered_as_by_the_solver(&p, &what);
                outside += usize::from(margin.is_none());
            }
        }
    }
    assert!(outside > 20, "{outside}");
}

/// `p`'s load margin and distribution, checked against those of `p` with a vanishing moment,
/// which keeps the support-polygon shortcut out and makes the solver decide: the same margin
/// (to 1e-6) and the same feasibility.
fn answered_as_by_the_solver(p: &ForceProblem, what: &str) -> (Option<f64>, Distribution) {
    let mut solved = p.clone();
    solved.moment.z += 1e-200;
    let (fast, slow) = (
        load_margin(p, ConeModel::Exact).unwrap().factor,
        load_margin(&solved, ConeModel::Exact).unwrap().factor,
    );
    match (fast, slow) {
        (None, None) => {}
        (Some(a), Some(b)) => assert!(a == b || relative_eq(a, b), "{what}: {a} against {b}"),
        _ => panic!("{what}: {fast:?} against {slow:?}"),
    }
    let d = distribute(p, ConeModel::Exact).unwrap();
    assert_eq!(
        d.feasible,
        distribute(&solved, ConeModel::Exact).unwrap().feasible,
        "{what}"
    );
    (fast, d)
}

#[test]
fn a_reused_solver_answers_as_a_fresh_one_whatever_was_solved_before() {
    // Solvers are kept per thread and per program shape; a new thread starts with none. A
    // sequence of problems of the same shape and of others, solved on one thread, must give
    // what each gives alone on a fresh thread, to the last bit.
    let problems: Vec<ForceProblem> = (0..12)
        .map(|i| {
            let t = f64::from(i);
            let mut feet = square(0.11 + 0.004 * t);
            if i % 4 == 3 {
                feet.pop(); // a tripod: another shape
            }
            for f in &mut feet {
                f.torque_map = Matrix3::new(0.1, 0.02 * t, 0.0, 0.0, 0.2, 0.01, 0.03, 0.0, 0.15);
                if i % 4 == 1 {
                    // The same count of entries per column in other rows: a program of the
                    // same column pointers as the one before, another pattern.
                    f.torque_map.swap_rows(0, 1);
                }
                f.torque_limit = Vector3::new(2.0, 9.0 + t, 4.9);
            }
            // Side loads that make friction and torques bind, so that the solver is used.
            problem(
                feet,
                contact(0.5, 100.0),
                Vector3::new(5.0 + 2.0 * t, -4.0, WEIGHT),
            )
        })
        .collect();
    // Debug text, so that NaN equals NaN; it prints every float to the last bit.
    let answer = |p: &ForceProblem, cone| {
        format!(
            "{:?}",
            (distribute(p, cone).unwrap(), load_margin(p, cone).unwrap())
        )
    };
    let fresh = |p: &ForceProblem, cone| {
        let p = p.clone();
        std::thread::spawn(move || answer(&p, cone)).join().unwrap()
    };
    let mut solved = 0;
    for cone in both() {
        for p in &problems {
            let d = distribute(p, cone).unwrap();
            solved += usize::from(d.feasible && d.iterations > 0);
            assert_eq!(answer(p, cone), fresh(p, cone));
        }
    }
    assert!(solved >= 6, "{solved}");
}

#[test]
fn a_closed_form_candidate_beyond_a_limit_is_not_the_answer() {
    // The least-norm forces of equilibrium are returned unsolved only if they keep every
    // limit. Per limit, a problem whose least-norm forces break it, by a little: the answer
    // must keep it (and bind it), or the problem be infeasible.
    let side = Vector3::new(6.0, -4.0, WEIGHT);
    let free = problem(square(0.11), contact(0.6, 100.0), side);
    let least = distribute(&free, ConeModel::Exact).unwrap();
    assert!(
        least.iterations == 0 && least.binding.is_empty(),
        "{least:?}"
    );
    let tangential = |f: &Vector3<f64>| f.xy().norm() / -f.z;
    let ratio = least.forces.iter().map(tangential).fold(0.0, f64::max);
    let normal = least.forces.iter().map(|f| -f.z).fold(0.0, f64::max);
    let mut friction = free.clone();
    friction.contact = contact(0.98 * ratio, 100.0);
    let mut normal_max = free.clone();
    normal_max.contact = contact(0.6, 0.98 * normal);
    let mut torque = free.clone();
    let u = least.torques[0].abs();
    for f in &mut torque.feet {
        f.torque_limit = Vector3::new(0.98 * u.x, f64::INFINITY, f64::INFINITY);
    }
    for (name, p) in [
        ("friction", friction),
        ("normal", normal_max),
        ("torque", torque),
    ] {
        for cone in [ConeModel::Exact, ConeModel::Pyramid(64)] {
            let d = distribute(&p, cone).unwrap();
            assert!(d.iterations > 0 && !d.binding.is_empty(), "{name}: {d:?}");
            if !d.feasible {
                continue;
            }
            for (foot, f) in p.feet.iter().zip(&d.forces) {
                let u = foot.torque_bias - foot.torque_map * f;
                assert!(
                    u.x.abs() <= foot.torque_limit.x * (1.0 + 1e-9),
                    "{name}: {u}"
                );
                let m = p.contact.margin(f, &Vector3::z());
                assert!(m.least() >= -1e-7, "{name}: {m:?}");
            }
        }
    }
}

fn relative_eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs().max(1.0)
}

/// A foot alone under a load `f` must carry `−f`, so its torques `u = b + M f` are known:
/// a torque limit binds at its upper end when `u > 0` and at its lower end when `u < 0`, by
/// the bias and every column of the torque map, at any scale of the problem.
#[test]
fn a_torque_limit_binds_at_either_end_by_its_bias_and_every_column_of_its_map() {
    for scale in [1.0, 1e3] {
        for sign in [1.0, -1.0] {
            let load = Vector3::new(4.0, 10.0, 50.0) * scale;
            // On the load's line of action, so that the foot's force makes no moment.
            let mut f = foot(0, Vector3::new(4.0, 10.0, 50.0) * (0.11 / 50.0));
            // Only joint 2's row (index 1) turns with `sign`; the others stay far from their
            // limits.
            let [a, b, c] = [0.02, 0.03, 0.05].map(|m| m * sign);
            f.torque_map = Matrix3::new(0.002, -0.001, 0.0001, a, b, c, -0.003, 0.001, -0.0002);
            f.torque_bias = Vector3::new(0.3, 0.4, -0.2) * (sign * scale);
            // u1 = sign (0.4 + 0.02·4 + 0.03·10 + 0.05·50) = sign · 3.28 (times the scale).
            let needed = 3.28 * scale;
            let u = f.torque_bias + f.torque_map * load;
            assert!((u.y - sign * needed).abs() < 1e-9 * needed, "{u}");
            let contact = FrictionCone::new(0.5, 1.0, 100.0 * scale).unwrap();
            for (limit, feasible) in [(needed * 1.001, true), (needed * 0.999, false)] {
                f.torque_limit = Vector3::new(10.0 * scale, limit, 10.0 * scale);
                let p = problem(vec![f.clone()], contact, load);
                let d = distribute(&p, ConeModel::Exact).unwrap();
                let what = format!("scale {scale}, sign {sign}, limit {limit}");
                assert_eq!(d.feasible, feasible, "{what}");
                let expected = if feasible {
                    assert!(
                        (d.torques[0] - u).norm() < 1e-6 * needed,
                        "{what}: {}",
                        d.torques[0]
                    );
                    vec![]
                } else {
                    vec![Constraint::Torque {
                        joint: 1,
                        upper: sign > 0.0,
                    }]
                };
                let binding: Vec<_> = d.binding.iter().map(|b| b.constraint).collect();
                assert_eq!(binding, expected, "{what}");
                if !feasible {
                    // Named as the force study's tables name it.
                    let end = if sign > 0.0 { "+" } else { "-" };
                    assert_eq!(d.binding[0].to_string(), format!("FR torque q2 {end}"));
                    // u1(λ) = b1 + λ (M f)1 = sign (0.4 + 2.88 λ) · scale reaches the limit.
                    let margin = load_margin(&p, ConeModel::Exact).unwrap();
                    let lambda = (limit / scale - 0.4) / 2.88;
                    let factor = margin.factor.unwrap();
                    assert!((factor - lambda).abs() < 1e-6 * lambda, "{what}: {factor}");
                    let binding: Vec<_> = margin.binding.iter().map(|b| b.constraint).collect();
                    assert_eq!(binding, expected, "{what}");
                }
            }
        }
    }
}

#[test]
fn a_zero_torque_limit_is_refused_and_a_three_sided_pyramid_is_enough() {
    let mut p = problem(
        square(0.11),
        contact(0.5, 100.0),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    let d = distribute(&p, ConeModel::Pyramid(3)).unwrap();
    assert!(d.feasible);
    assert!(residual(&p, &d.forces).0 < 1e-6 * WEIGHT);
    p.feet[1].torque_limit.z = 0.0;
    let err = distribute(&p, ConeModel::Exact).unwrap_err();
    assert!(err.to_string().contains("feet[1].torque_limit"), "{err}");
}

/// A tripod with the centre of mass on one of its edges: the third foot carries nothing,
/// and with no least normal force, that is its bound reached (and the friction cone's apex).
#[test]
fn a_foot_that_carries_nothing_is_at_its_least_normal_force_of_zero() {
    let feet = [(0.2, 0.0), (-0.2, 0.0), (0.0, 0.2)]
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| foot(i, Vector3::new(x, y, 0.11)))
        .collect();
    let p = problem(
        feet,
        FrictionCone::new(0.5, 0.0, 1e4).unwrap(),
        Vector3::new(0.0, 0.0, WEIGHT),
    );
    for cone in both() {
        let d = distribute(&p, cone).unwrap();
        assert!(d.feasible);
        assert!(d.forces[2].norm() < 1e-6 * WEIGHT, "{:?}", d.forces);
        let binding: Vec<_> = d.binding.iter().map(|b| (b.foot, b.constraint)).collect();
        assert!(
            binding.contains(&(2, Constraint::NormalMin)),
            "{cone:?}: {binding:?}"
        );
        assert!(binding.iter().all(|b| b.0 == 2), "{cone:?}: {binding:?}");
        let names: Vec<_> = d.binding.iter().map(ToString::to_string).collect();
        assert!(
            names.contains(&"HR normal force min".to_string()),
            "{names:?}"
        );
    }
}

/// The feet's positions projected on the ground, `(x, y)`.
fn footprint(p: &ForceProblem) -> Vec<(f64, f64)> {
    p.feet
        .iter()
        .map(|f| (f.position.x, f.position.y))
        .collect()
}

/// Whether `p` is inside the convex hull of `points` (2-D): `Some(true)` if every angular
/// gap between the points seen from `p` is under π by `slack`, `Some(false)` if one exceeds
/// π by it, `None` near the boundary. An independent test of the solver's geometry.
fn inside_hull(points: &[(f64, f64)], p: (f64, f64), slack: f64) -> Option<bool> {
    let mut angles: Vec<f64> = points
        .iter()
        .map(|q| (q.1 - p.1).atan2(q.0 - p.0))
        .collect();
    angles.sort_by(f64::total_cmp);
    let wrap = angles[0] + std::f64::consts::TAU - angles[angles.len() - 1];
    let gap = angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
    if gap < std::f64::consts::PI - slack {
        Some(true)
    } else if gap > std::f64::consts::PI + slack {
        Some(false)
    } else {
        None
    }
}

/// The support-polygon shortcut (a vertical load, no moment, level feet: the centre of
/// pressure is the centre of mass's projection) against the solver on random stances of
/// three to five feet, level or not, under vertical, tilted and zero loads, with and
/// without a moment; and, on level feet under a vertical load, against the centre of
/// pressure `(−m_y, m_x) / f_z` in the feet's hull, computed here.
#[test]
fn the_support_polygon_shortcut_answers_as_the_solver_and_the_centre_of_pressure() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut uniform = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let (mut shortcut, mut by_cop) = (0, 0);
    // Loads held with the centre of mass outside the feet's polygon: by a moment, by a
    // tilt, on feet at different heights.
    let mut held_off_centre = [0; 3];
    for case in 0..400 {
        let k = 3 + case % 3;
        let level = case % 2 == 0;
        let kind = (case / 4) % 4;
        let normal_min = if case % 8 < 4 { 1.0 } else { 0.0 };
        let shift = (uniform(-0.15, 0.15), uniform(-0.15, 0.15));
        let feet: Vec<StanceFoot> = (0..k)
            .map(|i| {
                let z = if level {
                    0.11
                } else {
                    0.11 + uniform(-0.1, 0.1)
                };
                let (x, y) = (
                    uniform(-0.25, 0.25) + shift.0,
                    uniform(-0.25, 0.25) + shift.1,
                );
                foot(i, Vector3::new(x, y, z))
            })
            .collect();
        let (force, moment) = match kind {
            0 => (Vector3::new(0.0, 0.0, WEIGHT), Vector3::zeros()),
            1 => (
                Vector3::new(0.0, 0.0, WEIGHT),
                Vector3::new(uniform(-0.08, 0.08), uniform(-0.08, 0.08), 0.0) * WEIGHT,
            ),
            2 => (
                Vector3::new(uniform(-0.3, 0.3), uniform(-0.3, 0.3), 1.0) * WEIGHT,
                Vector3::zeros(),
            ),
            _ => (Vector3::zeros(), Vector3::zeros()),
        };
        let p = ForceProblem {
            feet,
            contact: FrictionCone::new(0.8, normal_min, 1e4).unwrap(),
            force,
            moment,
        };
        let what = format!("case {case}: {p:?}");
        let (_, d) = answered_as_by_the_solver(&p, &what);
        if d.feasible {
            let (f, m) = residual(&p, &d.forces);
            assert!(
                f < 1e-6 * WEIGHT && m < 1e-6 * WEIGHT,
                "{what}: residual {f}, {m}"
            );
        }
        let points = footprint(&p);
        let com_inside = inside_hull(&points, (0.0, 0.0), 1e-3);
        shortcut += usize::from(level && kind == 0 && com_inside == Some(false));
        if d.feasible && com_inside == Some(false) {
            match (kind, level) {
                (1, true) => held_off_centre[0] += 1,
                (2, true) => held_off_centre[1] += 1,
                (0, false) => held_off_centre[2] += 1,
                _ => {}
            }
        }
        if level && kind < 2 && normal_min == 0.0 {
            let cop = (-moment.y / force.z, moment.x / force.z);
            if let Some(inside) = inside_hull(&points, cop, 0.05) {
                assert_eq!(d.feasible, inside, "{what}: centre of pressure {cop:?}");
                by_cop += 1;
            }
        }
    }
    // What the stances covered.
    assert!(
        shortcut > 15 && held_off_centre.iter().all(|n| *n > 0) && by_cop > 30,
        "{shortcut} {held_off_centre:?} {by_cop}"
    );
}

/// Tripods around the centre of mass, each turned and stretched its own way, with the centre
/// of mass at their centroid or near one of their feet, hold the weight on level ground; so
/// does a stance with nothing to carry, wherever its feet.
#[test]
fn a_tripod_around_the_centre_of_mass_holds_it_and_no_load_needs_no_force() {
    let contact = FrictionCone::new(0.8, 1.0, 1e4).unwrap();
    for t in 0..30 {
        let t = f64::from(t);
        let corners: Vec<Vector3<f64>> = (0..3)
            .map(|i| {
                let i = f64::from(i);
                let angle =
                    0.37 * t + 2.0 * std::f64::consts::PI / 3.0 * i + 0.3 * (1.7 * t + i).sin();
                let radius = 0.12 + 0.1 * (0.9 * t + 2.0 * i).cos().abs();
                Vector3::new(radius * angle.cos(), radius * angle.sin(), 0.0)
            })
            .collect();
        // The centre of mass at barycentric weights `w` of the three feet.
        for w in [
            [1.0 / 3.0; 3],
            [0.7, 0.15, 0.15],
            [0.15, 0.7, 0.15],
            [0.15, 0.15, 0.7],
        ] {
            let com: Vector3<f64> = (0..3).map(|i| corners[i] * w[i]).sum();
            let feet = (0..3)
                .map(|i| foot(i, corners[i] - com + Vector3::new(0.0, 0.0, 0.11)))
                .collect();
            let p = problem(feet, contact, Vector3::new(0.0, 0.0, WEIGHT));
            let points = footprint(&p);
            assert_eq!(
                inside_hull(&points, (0.0, 0.0), 0.05),
                Some(true),
                "{points:?}"
            );
            for cone in both() {
                let d = distribute(&p, cone).unwrap();
                assert!(d.feasible, "{cone:?}: {points:?}");
                let (f, m) = residual(&p, &d.forces);
                assert!(
                    f < 1e-6 * WEIGHT && m < 1e-6 * WEIGHT,
                    "{points:?}: {f}, {m}"
                );
                assert!(load_margin(&p, cone).unwrap().factor.unwrap() > 1.0);
            }
        }
    }
    // Feet all on one side of the centre of mass, with nothing to carry and no least
    // normal force: zero forces hold it, at any scale of the (zero) load.
    let mut feet = square(0.11);
    for f in &mut feet {
        f.position.x += 0.5;
    }
    let p = problem(
        feet,
        FrictionCone::new(0.8, 0.0, 1e4).unwrap(),
        Vector3::zeros(),
    );
    let d = distribute(&p, ConeModel::Exact).unwrap();
    assert!(d.feasible);
    assert!(d.forces.iter().all(|f| f.norm() < 1e-9), "{:?}", d.forces);
    assert_eq!(
        load_margin(&p, ConeModel::Exact).unwrap().factor,
        Some(f64::INFINITY)
    );
    // A load pulling the body up: the ground cannot pull, so only its zero scale is held,
    // with every foot at its least normal force of zero.
    let mut up = p.clone();
    up.force = Vector3::new(0.0, 0.0, -100.0);
    assert!(!distribute(&up, ConeModel::Exact).unwrap().feasible);
    let margin = load_margin(&up, ConeModel::Exact).unwrap();
    assert!(margin.factor.unwrap().abs() < 1e-9, "{margin:?}");
    assert!(
        (0..4).all(|i| margin
            .binding
            .iter()
            .any(|b| b.foot == i && b.constraint == Constraint::NormalMin)),
        "{margin:?}"
    );
}

/// A stance problem is the body's: moving the body carries the centre of mass with it (the
/// feet's positions from it stay), and each foot's torque map is the transpose of its world
/// Jacobian `∂p_W/∂q`, here by central differences of the quadruped's forward kinematics.
#[test]
fn a_stance_problem_moves_with_the_body_and_maps_forces_by_the_world_jacobian() {
    use leg_dynamics::{BodyPose, LegId, Quadruped};
    use leg_sim::forces::stance_problem;
    let quad = Quadruped::<f64>::preset().unwrap();
    let q = [
        Vector3::new(0.1, -0.2, 1.4),
        Vector3::new(-0.1, 0.1, 1.6),
        Vector3::new(0.05, 0.3, 1.2),
        Vector3::new(0.0, -0.1, 1.5),
    ];
    let pose = BodyPose::new(
        Vector3::new(0.01, -0.02, -0.2),
        Vector3::new(0.05, -0.08, 0.3),
    );
    let moved = BodyPose::new(pose.position + Vector3::new(0.3, -0.2, 0.1), pose.rpy);
    let here = stance_problem(&quad, &pose, &q, [true; 4], Load::default()).unwrap();
    let there = stance_problem(&quad, &moved, &q, [true; 4], Load::default()).unwrap();
    for (a, b) in here.feet.iter().zip(&there.feet) {
        assert!(
            (a.position - b.position).norm() < 1e-12,
            "{} against {}",
            a.position,
            b.position
        );
    }
    let h = 1e-6;
    for (k, leg) in LegId::ALL.iter().enumerate() {
        let mut jacobian = Matrix3::zeros();
        for j in 0..3 {
            let (mut plus, mut minus) = (q[k], q[k]);
            plus[j] += h;
            minus[j] -= h;
            let d =
                quad.foot_in_world(*leg, &pose, &plus) - quad.foot_in_world(*leg, &pose, &minus);
            jacobian.set_column(j, &(d / (2.0 * h)));
        }
        let map = here.feet[k].torque_map;
        assert!(
            (map - jacobian.transpose()).norm() < 1e-8,
            "{}: {map} against {jacobian}",
            leg.name()
        );
    }
}

/// Three feet on level ground under a vertical load `W`: the vertical forces are fixed by
/// equilibrium (the centre of mass's barycentric weights `w_i` times the load), the
/// horizontal ones free to vanish, so with no torque limit the factors held are
/// `[max f_min / (W w_i), min f_max / (W w_i)]`.
fn tripod(weights: [f64; 3], normal_min: f64, normal_max: f64) -> ForceProblem {
    let corners = [
        Vector3::new(0.3, 0.0, 0.1),
        Vector3::new(-0.1, 0.25, 0.1),
        Vector3::new(-0.15, -0.2, 0.1),
    ];
    // The centre of mass at Σ w_i c_i: positions relative to it.
    let centre: Vector3<f64> = corners.iter().zip(weights).map(|(c, w)| c * w).sum();
    let feet = corners
        .iter()
        .enumerate()
        .map(|(i, c)| foot(i, c - Vector3::new(centre.x, centre.y, 0.0)))
        .collect();
    problem(
        feet,
        FrictionCone::new(0.5, normal_min, normal_max).unwrap(),
        Vector3::new(0.0, 0.0, 100.0),
    )
}

#[test]
fn the_factors_held_are_an_interval_above_the_normal_force_floor() {
    use leg_sim::forces::{Infeasibility, load_interval};
    let weights = [0.6, 0.3, 0.1];
    for cone in both() {
        // f_min = 20 N: the 10 % foot needs twice the load; f_max = 500 N: the 60 % foot
        // allows 500 / 60 of it.
        let p = tripod(weights, 20.0, 500.0);
        let i = load_interval(&p, cone).unwrap();
        let (lo, hi) = (i.least.unwrap(), i.greatest.unwrap());
        assert!(
            relative_eq(lo, 2.0) && relative_eq(hi, 500.0 / 60.0),
            "{i:?}"
        );
        assert!(!i.holds(1.0) && i.holds(3.0) && !i.holds(9.0));
        assert!(
            i.least_binding
                .iter()
                .any(|b| b.foot == 2 && b.constraint == Constraint::NormalMin),
            "{i:?}"
        );
        assert!(
            i.greatest_binding
                .iter()
                .any(|b| b.foot == 0 && b.constraint == Constraint::NormalMax),
            "{i:?}"
        );
        // The weight itself is too light, and the distribution says so and why.
        let d = distribute(&p, cone).unwrap();
        assert!(!d.feasible);
        assert!(
            matches!(d.infeasibility, Some(Infeasibility::TooSmall { least }) if relative_eq(least, 2.0)),
            "{d:?}"
        );
        assert_eq!(d.binding, i.least_binding);
        // Scaled into the interval, it stands; beyond it, too large.
        for (scale, feasible) in [(2.1, true), (8.3, true), (8.4, false), (1.9, false)] {
            let scaled = ForceProblem {
                force: p.force * scale,
                ..p.clone()
            };
            let d = distribute(&scaled, cone).unwrap();
            assert_eq!(d.feasible, feasible, "scale {scale}");
            assert_eq!(d.infeasibility.is_none(), feasible, "scale {scale}");
            if scale > 8.0 && !feasible {
                assert!(
                    matches!(d.infeasibility, Some(Infeasibility::TooLarge { greatest })
                        if relative_eq(greatest * scale, 500.0 / 60.0)),
                    "{d:?}"
                );
            }
        }
        // With no floor, zero forces hold a zero load: the interval starts at 0.
        let free = tripod(weights, 0.0, 500.0);
        let i = load_interval(&free, cone).unwrap();
        assert_eq!(i.least, Some(0.0));
        assert!(i.holds(1.0));
    }
}

#[test]
fn an_infeasible_stance_says_why() {
    use leg_sim::forces::{Infeasibility, load_interval};
    // The centre of mass beyond the triangle (a negative barycentric weight).
    let outside = tripod([0.7, 0.5, -0.2], 1.0, 500.0);
    let d = distribute(&outside, ConeModel::Exact).unwrap();
    assert!(!d.feasible);
    assert_eq!(d.infeasibility, Some(Infeasibility::OutsideSupport));
    assert!(
        d.infeasibility
            .unwrap()
            .to_string()
            .contains("support polygon")
    );
    let i = load_interval(&outside, ConeModel::Exact).unwrap();
    assert_eq!((i.least, i.greatest), (None, None));
    assert!(!i.holds(1.0));
    // A torque limit below what a foot's own leg weight needs: no load at all.
    let mut weak = tripod([0.4, 0.3, 0.3], 1.0, 500.0);
    weak.feet[0].torque_bias = Vector3::new(0.0, 3.0, 0.0);
    weak.feet[0].torque_map = Matrix3::zeros();
    weak.feet[0].torque_limit = Vector3::repeat(2.0);
    let d = distribute(&weak, ConeModel::Exact).unwrap();
    assert_eq!(d.infeasibility, Some(Infeasibility::NoLoad), "{d:?}");
}
