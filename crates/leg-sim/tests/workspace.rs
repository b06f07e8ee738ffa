//! The quadruped's workspaces and Table 1's requirements: volumes that converge as the grid
//! is refined, frontiers bounded by the joint limit they name (checked by inverse kinematics
//! without limits), the static workspace's margins against closed forms, and the actuator
//! sizing against inverse dynamics with a foot force.

use indicatif::ProgressBar;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, KneeBend, LegId, LegParams, Model, Quadruped, QuadrupedParams};
use leg_sim::forces::ConeModel;
use leg_sim::study::montecarlo::{Spread, TABLE1_TOLERANCE};
use leg_sim::workspace::kinematic::{Workspace, leg_workspace, robot_workspace};
use leg_sim::workspace::requirements::{self, BOX_HALF, LOAD_MASSES};
use leg_sim::workspace::statics::{STANCES, static_workspace};
use leg_sim::workspace::{Bound, Grid, nominal_pose};

fn preset() -> Quadruped<f64> {
    Quadruped::preset().unwrap()
}

/// Body positions enclosing the preset's kinematic workspace.
fn body_grid(n: usize) -> Grid {
    Grid::new([-0.15, -0.15, -0.26], [0.15, 0.15, 0.02], [n, n, n]).unwrap()
}

fn robot(n: usize) -> Workspace {
    let quad = preset();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    robot_workspace(&quad, &feet, &body_grid(n), &[0.0], &ProgressBar::hidden()).unwrap()
}

/// `|a − b| / b`.
fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn the_robot_workspace_volume_converges_as_the_grid_is_refined() {
    let volumes: Vec<f64> = [21, 41, 61].iter().map(|&n| robot(n).volume(0)).collect();
    println!("robot workspace volumes (m^3) for 21, 41, 61 points per axis: {volumes:?}");
    assert!(
        !robot(41).touches_boundary(0),
        "the grid must enclose the workspace"
    );
    // A lattice count's error is of the order of the frontier's area times the step.
    assert!(relative(volumes[1], volumes[2]) < 0.05, "{volumes:?}");
    assert!(relative(volumes[0], volumes[2]) < 0.1, "{volumes:?}");
    // The nominal pose is inside.
    let nominal = nominal_pose(&preset()).position;
    let quad = preset();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    let one = Grid::around(nominal, [0.0; 3], [1, 1, 1]).unwrap();
    let at_nominal = robot_workspace(&quad, &feet, &one, &[0.0], &ProgressBar::hidden()).unwrap();
    assert!(at_nominal.samples[0].inside);
}

/// Each analysis counts its own samples on the progress bar it is given: positions times
/// yaws, grid points, designs.
#[test]
fn every_analysis_shows_all_its_samples_as_progress() {
    let quad = preset();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    let grid = body_grid(3);
    let done = |bar: &ProgressBar| (bar.length(), bar.position());
    let bar = ProgressBar::hidden();
    robot_workspace(&quad, &feet, &grid, &[0.0, 0.1], &bar).unwrap();
    assert_eq!(done(&bar), (Some(54), 54));
    let bar = ProgressBar::hidden();
    leg_workspace(&quad, LegId::FR, &grid, &bar).unwrap();
    assert_eq!(done(&bar), (Some(27), 27));
    let bar = ProgressBar::hidden();
    static_workspace(&quad, &feet, &grid, ConeModel::Exact, &bar).unwrap();
    assert_eq!(done(&bar), (Some(27), 27));
    let bar = ProgressBar::hidden();
    requirements::monte_carlo(quad.params(), 2, 1, &bar).unwrap();
    assert_eq!(done(&bar), (Some(2), 2));
}

#[test]
fn every_frontier_sample_bounded_by_a_joint_is_within_a_grid_step_of_its_limit() {
    let quad = preset();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    let mut wide = QuadrupedParams::preset();
    wide.leg.joint_lower = Vector3::repeat(-10.0);
    wide.leg.joint_upper = Vector3::repeat(10.0);
    let unlimited = Quadruped::new(wide).unwrap();
    let ws = robot(31);
    let samples = ws.at_yaw(0);
    let frontier = ws.frontier(0);
    let mut checked = 0;
    for &i in &frontier {
        let s = samples[i];
        assert!(s.margin >= 0.0);
        for j in ws.grid.neighbours(i) {
            let Bound::JointLimit { leg, joint, .. } = samples[j].bound else {
                continue;
            };
            if samples[j].inside {
                continue;
            }
            let id = LegId::ALL.into_iter().find(|l| l.name() == leg).unwrap();
            let angles = |k: usize| {
                let pose = BodyPose::level(ws.grid.point(k));
                let foot_h = unlimited.foot_in_hip(id, &pose, &feet[id.index()]);
                unlimited
                    .leg()
                    .inverse_kinematics(&foot_h, KneeBend::Positive)
                    .unwrap()
            };
            // The joint crosses its limit between the two samples: its slack inside, and so
            // the least margin, is at most its change over one step.
            let change = (angles(i)[joint] - angles(j)[joint]).abs();
            assert!(
                s.margin <= change + 1e-12,
                "margin {} > change {change}",
                s.margin
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn the_leg_workspace_converges_and_names_what_bounds_it() {
    let quad = preset();
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let run = |n: usize| {
        let grid = Grid::around(nominal, [0.25; 3], [n; 3]).unwrap();
        leg_workspace(&quad, LegId::FR, &grid, &ProgressBar::hidden()).unwrap()
    };
    let volumes: Vec<f64> = [11, 21, 41].iter().map(|&n| run(n).volume(0)).collect();
    assert!(relative(volumes[2], volumes[1]) < 0.05, "{volumes:?}");
    let ws = run(21);
    assert!(!ws.touches_boundary(0));
    let kinds = |f: fn(&Bound) -> bool| {
        ws.samples
            .iter()
            .filter(|s| !s.inside && f(&s.bound))
            .count()
    };
    assert!(kinds(|b| matches!(b, Bound::Unreachable { .. })) > 0);
    assert!(kinds(|b| matches!(b, Bound::JointLimit { joint: 0, .. })) > 0);
    // A point beyond a2 + a3 from joint 2 is out of reach.
    let far = Grid::around(Vector3::new(0.0, 0.0, 0.03 + 0.21), [0.0; 3], [1; 3]).unwrap();
    let far = leg_workspace(&quad, LegId::FR, &far, &ProgressBar::hidden()).unwrap();
    assert!(matches!(
        far.samples[0].bound,
        Bound::Unreachable { leg: "FR" }
    ));
}

#[test]
fn standing_level_the_four_feet_can_carry_the_weight_until_each_reaches_f_max() {
    let quad = preset();
    let pose = nominal_pose(&quad);
    let feet = quad.nominal_feet(&pose);
    let grid = Grid::around(pose.position, [0.04, 0.04, 0.0], [3, 3, 1]).unwrap();
    let st = static_workspace(
        &quad,
        &feet,
        &grid,
        ConeModel::Exact,
        &ProgressBar::hidden(),
    )
    .unwrap();
    let weight = 13.0 * 9.81;
    let centre = &st[4];
    assert!(centre.reachable);
    let four = centre.margins[0].unwrap();
    assert!(relative(four, 4.0 * 100.0 / weight) < 1e-6, "{four}");
    // Centred, each tripod's support triangle has the centre of mass on its edge.
    assert!(
        centre.margins[1..]
            .iter()
            .all(|m| m.is_none_or(|m| m < 1.0))
    );
    // Shifted toward FR (+x, +y), the tripod without HL stands; the one without FR cannot.
    let toward_fr = &st[8];
    assert_eq!(toward_fr.position[..2], [0.04, 0.04]);
    let (no_fr, no_hl) = (
        STANCES.iter().position(|(n, _)| *n == "no FR").unwrap(),
        STANCES.iter().position(|(n, _)| *n == "no HL").unwrap(),
    );
    assert!(
        toward_fr.margins[no_hl].is_some_and(|m| m >= 1.0),
        "{toward_fr:?}"
    );
    assert!(
        toward_fr.margins[no_fr].is_none_or(|m| m < 1.0),
        "{toward_fr:?}"
    );
}

/// On Fig. 4's 49 × 49 grid (± 0.1 m around the nominal pose) a pose is inside the static workspace exactly where
/// `distribute_forces` finds forces for the actual weight. A margin of at least 1 is not
/// enough: with the preset's 1 N least normal force, near a tripod's edge one foot would
/// carry less than 1 N unless the load were larger, so the factors held start above 1.
#[test]
fn a_pose_is_statically_inside_exactly_where_its_feet_hold_the_actual_weight() {
    use leg_sim::forces::{Infeasibility, Load, distribute_forces};
    let quad = preset();
    let pose = nominal_pose(&quad);
    let feet = quad.nominal_feet(&pose);
    // Fig. 4's grid (pyquadleg's `fig04_static_workspace`).
    let grid = Grid::around(pose.position, [0.1, 0.1, 0.0], [49, 49, 1]).unwrap();
    let st = static_workspace(
        &quad,
        &feet,
        &grid,
        ConeModel::Exact,
        &ProgressBar::hidden(),
    )
    .unwrap();
    let near_one = |x: Option<f64>| x.is_some_and(|x| (x - 1.0).abs() < 1e-6);
    let mut too_light = [0usize; 5];
    let mut held = [0usize; 5];
    for s in st.iter().filter(|s| s.reachable) {
        let pose = BodyPose::level(Vector3::from(s.position));
        for (k, (name, stance)) in STANCES.iter().enumerate() {
            if near_one(s.least_loads[k]) || near_one(s.margins[k]) {
                continue;
            }
            let d = distribute_forces(&quad, &pose, &feet, *stance, Load::NONE, ConeModel::Exact)
                .unwrap()
                .distribution;
            let at = format!("{name} at {:?}: {s:?}", s.position);
            assert_eq!(s.held[k], d.feasible, "{at}");
            assert_eq!(s.least_loads[k].is_some(), s.margins[k].is_some(), "{at}");
            held[k] += usize::from(s.held[k]);
            if let (Some(lo), Some(hi)) = (s.least_loads[k], s.margins[k]) {
                assert!(lo <= hi, "{at}");
                assert_eq!(s.held[k], lo <= 1.0 && 1.0 <= hi, "{at}");
                if hi >= 1.0 && lo > 1.0 {
                    too_light[k] += 1;
                    assert!(
                        matches!(d.infeasibility, Some(Infeasibility::TooSmall { least })
                            if (least - lo).abs() < 1e-6 * lo),
                        "{at}: {d:?}"
                    );
                    assert!(
                        s.least_binding[k]
                            .iter()
                            .any(|b| b.ends_with("normal force min")),
                        "{at}"
                    );
                }
            }
        }
    }
    println!("held per stance set: {held:?}; margin >= 1 but too light: {too_light:?}");
    assert!(held.iter().all(|&n| n > 0), "{held:?}");
    assert!(too_light[1..].iter().all(|&n| n > 0), "{too_light:?}");
}

/// Table 1's displacement box around the foot `nominal` (m, in H): 9 × 7 × 7 points over
/// ±[`BOX_HALF`], laid out here rather than by the library's grid.
fn box_feet(nominal: Vector3<f64>) -> Vec<Vector3<f64>> {
    let mut feet = Vec::new();
    for i in 0..9 {
        for j in 0..7 {
            for k in 0..7 {
                feet.push(
                    nominal
                        + Vector3::new(
                            BOX_HALF[0] * (f64::from(i) / 4.0 - 1.0),
                            BOX_HALF[1] * (f64::from(j) / 3.0 - 1.0),
                            BOX_HALF[2] * (f64::from(k) / 3.0 - 1.0),
                        ),
                );
            }
        }
    }
    feet
}

#[test]
fn actuator_sizing_is_the_largest_torque_of_inverse_dynamics_over_the_box_and_loads() {
    let quad = preset();
    let report = requirements::check(&quad, [1.0; 3]);
    let leg = quad.leg();
    let nominal = leg.forward_kinematics(&quad.params().nominal_stance);
    let g = 9.81;
    let mut worst = [0.0f64; 3];
    for foot in box_feet(nominal) {
        let q = leg.inverse_kinematics(&foot, KneeBend::Positive).unwrap();
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let f = Vector3::new(
                sx * LOAD_MASSES[0] * g,
                sy * LOAD_MASSES[1] * g,
                -LOAD_MASSES[2] * g,
            );
            let zero = Vector3::zeros();
            let u = leg.inverse_dynamics(&q, &zero, &zero, Some(&f), Model::Full);
            for (w, x) in worst.iter_mut().zip(u.iter()) {
                *w = w.max(x.abs());
            }
        }
    }
    for j in 0..3 {
        assert!(
            (report.sizing[j] - worst[j]).abs() < 1e-9,
            "{:?} vs {worst:?}",
            report.sizing
        );
    }
    // The design's own reading of it: (1.0, 7.2, 2.8) N m, to its one decimal.
    for (s, spec) in report.sizing.iter().zip([1.0, 7.2, 2.8]) {
        assert!((s - spec).abs() <= 0.05, "{:?}", report.sizing);
    }
    let torque = &report.requirements[4];
    assert!(
        torque.pass && relative(torque.margin, 4.0 - worst[2]) < 1e-9,
        "{torque:?}"
    );
    // The preset's one shortfall is its foot speed (the Table 1 check of docs/quadruped.md);
    // with joints three times as fast it meets every requirement.
    let failing = |report: &requirements::Table1Report| {
        let names = report
            .requirements
            .iter()
            .filter(|r| !r.pass)
            .map(|r| r.name);
        names.collect::<Vec<_>>()
    };
    assert!(!report.pass() && failing(&report) == [report.requirements[1].name]);
    let mut fast = QuadrupedParams::preset();
    fast.joint_speed_limit *= 3.0;
    let fast = requirements::check(&Quadruped::new(fast).unwrap(), [1.0; 3]);
    assert!(fast.pass(), "{:?}", failing(&fast));
    // A hip-pitch actuator of 7 N m no longer carries the loads, by 0.15 N m.
    let mut weak = QuadrupedParams::preset();
    weak.leg.torque_limit.y = 7.0;
    let report = requirements::check(&Quadruped::new(weak).unwrap(), [1.0; 3]);
    let torque = &report.requirements[4];
    assert!(
        !torque.pass && (torque.margin - (7.0 - worst[1])).abs() < 1e-9,
        "{torque:?}"
    );
    assert_eq!(failing(&report).len(), 2, "speed and torque");
}

/// The lift requirement: the foot raised 0.10 m above its nominal stance, in eleven
/// steps, is within the joint limits all the way, with the least margin of those stances.
#[test]
fn the_lift_requirement_is_the_least_margin_up_the_lift() {
    use leg_sim::workspace::kinematic::leg_stance;
    let quad = preset();
    let pose = nominal_pose(&quad);
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let least = (0..=10)
        .map(|k| {
            // z_H points down: up is −z.
            let foot = nominal - Vector3::new(0.0, 0.0, 0.01 * f64::from(k));
            leg_stance(&quad, LegId::FR, &pose, &foot).unwrap().margin
        })
        .fold(f64::INFINITY, f64::min);
    let lift = &requirements::check(&quad, [1.0; 3]).requirements[3];
    assert!(lift.name.contains("0.10 m lift") && lift.pass, "{lift:?}");
    assert!(
        (lift.margin - least).abs() < 1e-12,
        "{} against {least}",
        lift.margin
    );
    let report = requirements::check(&quad, [1.0; 3]);
    assert_eq!(report.points, 9 * 7 * 7 + 11);
}

/// The speed and acceleration requirements: the least capability over the displacement box
/// less what Table 1 asks, each found again here at the box's 9 × 7 × 7 points.
#[test]
fn speed_and_acceleration_margins_are_the_least_capability_over_the_box() {
    use leg_sim::workspace::kinematic::{REQUIRED_ACCELERATION, REQUIRED_SPEED, leg_stance};
    let quad = preset();
    let pose = nominal_pose(&quad);
    let under = quad.leg_under(LegId::FR, &pose).unwrap();
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let (mut speed, mut acceleration) = (f64::INFINITY, f64::INFINITY);
    for foot in box_feet(nominal) {
        let q = leg_stance(&quad, LegId::FR, &pose, &foot).unwrap().q;
        let at = under.at(&q);
        speed = speed.min(at.velocity_capability(&quad.params().joint_speed_limit));
        acceleration =
            acceleration.min(at.acceleration_capability(&quad.leg().params().torque_limit));
    }
    let report = requirements::check(&quad, [1.0; 3]);
    let (v, a) = (&report.requirements[1], &report.requirements[2]);
    assert!((v.margin - (speed - REQUIRED_SPEED)).abs() < 1e-12, "{v:?}");
    assert!(
        (a.margin - (acceleration - REQUIRED_ACCELERATION)).abs() < 1e-12,
        "{a:?}"
    );
    assert!(
        v.detail.starts_with(&format!("{speed:.3} m/s at foot")),
        "{v:?}"
    );
    assert!(
        a.detail
            .starts_with(&format!("{acceleration:.2} m/s^2 at foot")),
        "{a:?}"
    );
    let torque = &report.requirements[4];
    assert!(torque.detail.starts_with("q3 needs"), "{torque:?}");
}

/// A box that leaves the workspace fails the reach requirement, naming the bound it meets,
/// and the torque requirement with it, as not computed over the whole box.
#[test]
fn a_box_out_of_reach_fails_reach_and_torque() {
    let mut tight = QuadrupedParams::preset();
    tight.leg.joint_lower.x = -0.05;
    tight.leg.joint_upper.x = 0.05;
    let report = requirements::check(&Quadruped::new(tight).unwrap(), [1.0; 3]);
    let (reach, torque) = (&report.requirements[0], &report.requirements[4]);
    assert!(!reach.pass && reach.margin.is_nan(), "{reach:?}");
    assert!(reach.detail.starts_with("FR q1"), "{reach:?}");
    assert!(!torque.pass && torque.margin.is_nan(), "{torque:?}");
    assert_eq!(torque.detail, "part of the box is out of the workspace");
    let lift = &report.requirements[3];
    assert!(lift.pass, "the lift keeps q1 at zero: {lift:?}");
}

#[test]
fn the_friction_requirement_is_mu_times_the_supporting_load_less_the_horizontal_one() {
    let report = requirements::check(&preset(), [1.0; 3]);
    let friction = &report.requirements[5];
    let expected = 9.81 * (0.5 * 4.5 - (1.0f64 + 0.25).sqrt());
    assert!(
        friction.pass && (friction.margin - expected).abs() < 1e-9,
        "{friction:?}"
    );
    // Loads 10 % heavier sideways and 10 % lighter downward: still inside.
    let report = requirements::check(&preset(), [1.1, 1.1, 0.9]);
    let expected = 9.81 * (0.5 * 4.5 * 0.9 - (1.21f64 + 0.25 * 1.21).sqrt());
    assert!((report.requirements[5].margin - expected).abs() < 1e-9);
}

#[test]
fn table1_foot_loads_are_each_horizontal_load_either_way_with_the_support() {
    let loads = requirements::foot_loads(10.0, [1.0, 2.0, 0.5]);
    let expected = [(10.0, 10.0), (10.0, -10.0), (-10.0, 10.0), (-10.0, -10.0)]
        .map(|(x, y)| Vector3::new(x, y, -22.5));
    assert_eq!(loads, expected);
    assert_eq!(LOAD_MASSES, [1.0, 0.5, 4.5]);
}

/// A design of the Monte Carlo is the drawn leg with the robot's limits and gravity, and a
/// load scale of its own within ±10 %, drawn apart from the leg (even for the seed that
/// the loads' stream is derived with).
#[test]
fn a_monte_carlo_design_keeps_the_robots_limits_and_draws_its_loads_apart() {
    use leg_sim::study::montecarlo::sample_around;
    let mut params = QuadrupedParams::preset();
    params.leg.gravity = Vector3::new(0.5, 0.0, 9.8);
    params.leg.torque_limit = Vector3::new(2.0, 8.0, 3.5);
    let mut scales = Vec::new();
    for seed in [7, 0x7ab1e1] {
        for index in 0..20 {
            let (quad, scale) = requirements::design(&params, seed, index).unwrap();
            let drawn = sample_around(&params.leg, seed, index, Spread::Uniform).unwrap();
            let leg = quad.leg().params();
            assert_eq!(
                (leg.a2, leg.m3, leg.inertia2),
                (drawn.a2, drawn.m3, drawn.inertia2)
            );
            assert_eq!(
                (
                    leg.torque_limit,
                    leg.joint_lower,
                    leg.joint_upper,
                    leg.gravity
                ),
                (
                    params.leg.torque_limit,
                    params.leg.joint_lower,
                    params.leg.joint_upper,
                    params.leg.gravity
                )
            );
            assert_eq!(
                (quad.params().side, quad.params().mu),
                (params.side, params.mu)
            );
            assert!(
                scale.iter().all(|f| (f - 1.0).abs() <= TABLE1_TOLERANCE),
                "{scale:?}"
            );
            // Not the leg's own first three factors (d1, a2, a3).
            let nominal = params.leg;
            let leg_factors = [
                leg.d1 / nominal.d1,
                leg.a2 / nominal.a2,
                leg.a3 / nominal.a3,
            ];
            assert!(
                scale
                    .iter()
                    .zip(leg_factors)
                    .all(|(a, b)| (a - b).abs() > 1e-12)
            );
            scales.push(scale);
        }
    }
    let mean = scales.iter().map(|s| s[0] + s[1] + s[2]).sum::<f64>() / (3.0 * scales.len() as f64);
    let spread = scales
        .iter()
        .flatten()
        .fold(0.0f64, |m, f| m.max((f - 1.0).abs()));
    assert!(
        (mean - 1.0).abs() < 0.02 && spread > 0.08,
        "mean {mean}, spread {spread}"
    );
}

/// The Monte Carlo draws around the quadruped's own leg, not the paper's: a 0.16 m shank's
/// designs centre on 0.16 m (their mean within the ± 10 % uniform draw's standard error),
/// keep its other dimensions' centres, and fare otherwise than a 0.08 m shank's.
#[test]
fn the_requirements_monte_carlo_draws_around_the_given_leg() {
    let short = QuadrupedParams::preset();
    let mut long = short;
    long.leg.a3 = 0.16;
    long.leg.r3 = 0.08;
    long.leg.inertia3 = leg_dynamics::bar_inertia(long.leg.m3, 0.16, 0.02);
    let samples = 200u64;
    let designs: Vec<LegParams<f64>> = (0..samples)
        .map(|i| *requirements::design(&long, 3, i).unwrap().0.leg().params())
        .collect();
    let mean =
        |f: &dyn Fn(&LegParams<f64>) -> f64| designs.iter().map(f).sum::<f64>() / samples as f64;
    // Uniform on ±10 %: standard deviation 0.1/√3 of the nominal; 4 standard errors.
    let within = |drawn: f64, nominal: f64| {
        (drawn / nominal - 1.0).abs() < 4.0 * 0.1 / 3f64.sqrt() / (samples as f64).sqrt()
    };
    for (name, drawn, nominal) in [
        ("a3", mean(&|p| p.a3), long.leg.a3),
        ("r3", mean(&|p| p.r3), long.leg.r3),
        ("a2", mean(&|p| p.a2), long.leg.a2),
        ("m3", mean(&|p| p.m3), long.leg.m3),
        ("inertia3.y", mean(&|p| p.inertia3.y), long.leg.inertia3.y),
    ] {
        assert!(within(drawn, nominal), "{name}: mean {drawn} vs {nominal}");
    }
    let run = |p: &QuadrupedParams<f64>| {
        requirements::monte_carlo(p, 40, 3, &ProgressBar::hidden()).unwrap()
    };
    let (a, b) = (run(&short), run(&long));
    assert_ne!(a.sizing_p95, b.sizing_p95);
    // A longer shank needs more knee torque for the same foot loads.
    assert!(b.sizing_p95[2] > a.sizing_p95[2], "{a:?} {b:?}");
}

/// The Monte Carlo's summary against the designs it is made of: the share passing all and
/// each requirement, and the 95th percentile (nearest rank) of each joint's sizing.
#[test]
fn the_requirements_monte_carlo_summarises_its_designs() {
    let mut params = QuadrupedParams::preset();
    // Joints fast enough that the speed requirement is met by some designs and not others.
    params.joint_speed_limit *= 0.3 / 0.126;
    let samples = 12;
    let run = requirements::monte_carlo(&params, samples, 5, &ProgressBar::hidden()).unwrap();
    let reports: Vec<_> = (0..samples as u64)
        .map(|i| {
            let (quad, scale) = requirements::design(&params, 5, i).unwrap();
            requirements::check(&quad, scale)
        })
        .collect();
    let share = |pass: &dyn Fn(&requirements::Table1Report) -> bool| {
        reports.iter().filter(|r| pass(r)).count() as f64 / samples as f64
    };
    assert_eq!((run.samples, run.seed), (samples, 5));
    assert_eq!(run.pass_share, share(&|r| r.pass()));
    for (k, (name, passing)) in run.per_requirement.iter().enumerate() {
        assert_eq!(*name, reports[0].requirements[k].name);
        assert_eq!(*passing, share(&|r| r.requirements[k].pass), "{name}");
    }
    let speed = run.per_requirement[1].1;
    assert!(
        speed > 0.0 && speed < 1.0,
        "the speed requirement splits the designs: {speed}"
    );
    for j in 0..3 {
        let mut sizing: Vec<f64> = reports.iter().map(|r| r.sizing[j]).collect();
        sizing.sort_by(f64::total_cmp);
        // Nearest rank of 95 % among 12: the 11th of 12 (index round(11 × 0.95) = 10).
        assert_eq!(run.sizing_p95[j], sizing[10], "joint {}", j + 1);
    }
}

#[test]
fn the_requirements_monte_carlo_is_reproducible_and_consistent() {
    let params = QuadrupedParams::preset();
    let run = || requirements::monte_carlo(&params, 40, 7, &ProgressBar::hidden()).unwrap();
    let (a, b) = (run(), run());
    assert_eq!(a, b);
    assert_eq!(a.samples, 40);
    let least = a
        .per_requirement
        .iter()
        .map(|(_, s)| *s)
        .fold(1.0, f64::min);
    assert!(a.pass_share <= least + 1e-12, "{a:?}");
    // Table 1's loads are inside the cone for every draw within ± 10 %.
    assert_eq!(a.per_requirement[5].1, 1.0);
}

/// The neighbours `grid` gives point `index`, in increasing order.
fn neighbours_of(grid: &Grid, index: usize) -> Vec<usize> {
    let mut found: Vec<usize> = grid.neighbours(index).collect();
    found.sort_unstable();
    found
}

/// The points one grid step from point `index` along one axis, found by their positions.
fn by_distance(grid: &Grid, index: usize) -> Vec<usize> {
    let (p, h) = (grid.point(index), grid.spacing());
    (0..grid.len())
        .filter(|&n| {
            let d = grid.point(n) - p;
            let moved: Vec<usize> = (0..3).filter(|&a| d[a] != 0.0).collect();
            moved.len() == 1 && (d[moved[0]].abs() - h[moved[0]]).abs() < 1e-12
        })
        .collect()
}

/// The grid against its definition: points from `lower` to `upper`, x fastest, one point at
/// the middle of a one-point axis, each point's neighbours the points one step away along
/// an axis, and its errors naming what is wrong.
#[test]
fn grid_points_neighbours_and_errors_are_its_definition() {
    let grid = Grid::new([-1.0, 0.0, 2.0], [1.0, 3.0, 2.5], [5, 4, 1]).unwrap();
    assert_eq!((grid.len(), grid.is_empty()), (20, false));
    assert_eq!(grid.spacing(), [0.5, 1.0, 0.0]);
    assert_eq!(grid.cell_volume(), 0.5);
    let mut seen = Vec::new();
    for index in 0..grid.len() {
        let [i, j, k] = grid.indices(index);
        assert_eq!((i + 5 * j, k), (index, 0));
        // z has one point, so no face: only x's and y's ends are on the boundary.
        assert_eq!(
            grid.on_boundary(index),
            i == 0 || i == 4 || j == 0 || j == 3
        );
        let p = grid.point(index);
        let expected = Vector3::new(-1.0 + 0.5 * i as f64, j as f64, 2.25);
        assert!((p - expected).norm() < 1e-15, "{index}: {p}");
        seen.push([i, j]);
        assert_eq!(
            neighbours_of(&grid, index),
            by_distance(&grid, index),
            "of {index}"
        );
    }
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen.len(), 20, "every (i, j) once");
    // A grid around a centre spans centre ± half; a three-axis cell is a box.
    let around = Grid::around(Vector3::new(1.0, 2.0, 3.0), [0.5, 1.0, 1.5], [3, 3, 4]).unwrap();
    assert_eq!(
        (around.lower, around.upper),
        ([0.5, 1.0, 1.5], [1.5, 3.0, 4.5])
    );
    assert_eq!(around.cell_volume(), 0.5 * 1.0 * 1.0);
    assert_eq!(around.point(around.len() - 1), Vector3::new(1.5, 3.0, 4.5));
    assert_eq!(around.neighbours(13).count(), 6, "an inner point has six");
    for index in 0..around.len() {
        let [i, j, k] = around.indices(index);
        assert!(
            i < 3 && j < 3 && k < 4 && i + 3 * j + 9 * k == index,
            "{index}"
        );
        let p = around.point(index);
        assert_eq!(
            around.on_boundary(index),
            on_a_face(&around, &p.into()),
            "{index}"
        );
        assert_eq!(
            neighbours_of(&around, index),
            by_distance(&around, index),
            "of {index}"
        );
    }
    // What is wrong is named: the axis, the bounds, the count.
    let error = |lower, upper, counts| {
        let e = Grid::new(lower, upper, counts).unwrap_err();
        assert_eq!(e.to_string(), e.message, "the error prints its message");
        e.message
    };
    let e = error([0.0, 1.0, 0.0], [1.0, 0.5, 1.0], [2, 2, 2]);
    assert!(e.contains("axis y") && e.contains("[1, 0.5]"), "{e}");
    let e = error([0.0, 0.0, f64::NAN], [1.0; 3], [2, 2, 2]);
    assert!(e.contains("axis z"), "{e}");
    let e = error([0.0; 3], [f64::INFINITY, 1.0, 1.0], [2, 2, 2]);
    assert!(e.contains("axis x"), "{e}");
    let e = error([0.0; 3], [1.0; 3], [2, 0, 2]);
    assert!(
        e.contains("axis y") && e.contains("at least one point"),
        "{e}"
    );
    let limit = leg_sim::workspace::MAX_GRID_POINTS;
    assert!(Grid::new([0.0; 3], [1.0; 3], [limit, 1, 1]).is_ok());
    let e = error([0.0; 3], [1.0; 3], [limit, 2, 1]);
    assert!(e.contains("exceeds the limit"), "{e}");
    let e = error([0.0; 3], [1.0; 3], [usize::MAX, 2, 1]);
    assert!(e.contains("exceeds the limit"), "an overflowing count: {e}");
    assert!(
        Grid::new([1.0; 3], [1.0; 3], [1, 1, 1]).is_ok(),
        "a point is a grid"
    );
}

/// Every sample of a leg's workspace against the bound it names, each found again here:
/// `leg_stance` first, then the feet's separation, the speed and the acceleration, in the
/// documented order; inside, the margin is the least slack of the angles to their limits.
/// Three robots between them meet every kind of bound: the preset, one whose joints turn
/// freely (so that a foot reaches its neighbour's) and one with weak actuators.
#[test]
fn every_sample_of_a_leg_workspace_is_where_its_bound_says() {
    let mut free = QuadrupedParams::preset();
    free.leg.joint_lower = Vector3::repeat(-10.0);
    free.leg.joint_upper = Vector3::repeat(10.0);
    let mut weak = QuadrupedParams::preset();
    weak.leg.torque_limit *= 0.05;
    let mut kinds = std::collections::BTreeMap::new();
    for params in [QuadrupedParams::preset(), free, weak] {
        let quad = Quadruped::new(params).unwrap();
        let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
        check_leg_workspace(
            &quad,
            &Grid::around(nominal, [0.25; 3], [17; 3]).unwrap(),
            &mut kinds,
        );
    }
    // Around a neighbour's foot, on a narrow robot whose legs all point ahead and turn
    // freely.
    let narrow = QuadrupedParams {
        side: 0.06,
        mounting_yaw: [0.0; 4],
        ..free
    };
    let quad = Quadruped::new(narrow).unwrap();
    let pose = nominal_pose(&quad);
    let feet = quad.nominal_feet(&pose);
    for other in [LegId::FL, LegId::HR] {
        let there = quad.foot_in_hip(LegId::FR, &pose, &other.of(&feet));
        check_leg_workspace(
            &quad,
            &Grid::around(there, [0.03; 3], [7; 3]).unwrap(),
            &mut kinds,
        );
    }
    for kind in [
        "Feet",
        "Speed",
        "Acceleration",
        "JointLimit",
        "Unreachable",
        "Ground",
    ] {
        assert!(
            kinds.contains_key(&(kind.to_string(), false)),
            "no {kind}: {kinds:?}"
        );
    }
}

/// One robot's leg workspace sample by sample (see above), counting the kinds of bound.
fn check_leg_workspace(
    quad: &Quadruped<f64>,
    grid: &Grid,
    kinds: &mut std::collections::BTreeMap<(String, bool), usize>,
) {
    use leg_dynamics::MIN_FOOT_SEPARATION;
    use leg_sim::workspace::kinematic::{REQUIRED_ACCELERATION, REQUIRED_SPEED, leg_stance};
    let pose = nominal_pose(quad);
    let ws = leg_workspace(quad, LegId::FR, grid, &ProgressBar::hidden()).unwrap();
    let under = quad.leg_under(LegId::FR, &pose).unwrap();
    let p = quad.leg().params();
    for (index, sample) in ws.samples.iter().enumerate() {
        let foot = grid.point(index);
        assert_eq!(sample.position, [foot.x, foot.y, foot.z]);
        let kind = format!("{:?}", sample.bound);
        let kind = kind.split([' ', '{']).next().unwrap().to_string();
        *kinds.entry((kind, sample.inside)).or_insert(0) += 1;
        let stance = match leg_stance(quad, LegId::FR, &pose, &foot) {
            Err(bound) => {
                assert!(
                    !sample.inside && sample.bound == bound,
                    "{index}: {sample:?}"
                );
                continue;
            }
            Ok(stance) => stance,
        };
        let mut feet = quad.nominal_feet(&pose);
        feet[LegId::FR.index()] = quad.foot_in_world(LegId::FR, &pose, &stance.q);
        let separation = quad.adjacent_feet_distance(&feet).0;
        let at = under.at(&stance.q);
        let speed = at.velocity_capability(&quad.params().joint_speed_limit);
        let acceleration = at.acceleration_capability(&under.params().torque_limit);
        let expected = if separation < MIN_FOOT_SEPARATION {
            Some("Feet")
        } else if speed < REQUIRED_SPEED {
            Some("Speed")
        } else if acceleration < REQUIRED_ACCELERATION {
            Some("Acceleration")
        } else {
            None
        };
        match expected {
            Some(kind) => {
                assert!(!sample.inside, "{index}: {sample:?}");
                assert!(
                    format!("{:?}", sample.bound).starts_with(kind),
                    "{index}: {sample:?}"
                );
                assert!(sample.margin.is_nan());
            }
            None => {
                assert!(sample.inside, "{index}: {sample:?}");
                let least = (0..3)
                    .flat_map(|j| {
                        [
                            p.joint_upper[j] - stance.q[j],
                            stance.q[j] - p.joint_lower[j],
                        ]
                    })
                    .fold(f64::INFINITY, f64::min);
                assert_eq!((sample.margin, sample.bound), (least, stance.nearest));
            }
        }
    }
}

/// FR's hip-yaw limit, the upper one or the lower.
fn fr_q1_limit(upper: bool) -> Bound {
    Bound::JointLimit {
        leg: "FR",
        joint: 0,
        upper,
    }
}

/// `leg_stance` names the side of the joint limit the inverse kinematics crossed, finds
/// the knee below the ground, and gives the least slack to a limit as the margin.
#[test]
fn a_leg_stance_names_the_limit_side_and_the_ground() {
    use leg_sim::workspace::kinematic::leg_stance;
    let mut tight = QuadrupedParams::preset();
    let nominal_q = tight.nominal_stance;
    tight.leg.joint_lower.x = nominal_q.x - 0.1;
    tight.leg.joint_upper.x = nominal_q.x + 0.1;
    let quad = Quadruped::new(tight).unwrap();
    let pose = nominal_pose(&quad);
    let foot = |dq1: f64| {
        quad.leg()
            .forward_kinematics(&(nominal_q + Vector3::new(dq1, 0.0, 0.0)))
    };
    for (dq1, upper) in [(0.3, true), (-0.3, false)] {
        assert_eq!(
            leg_stance(&quad, LegId::FR, &pose, &foot(dq1)),
            Err(fr_q1_limit(upper)),
            "q1 moved by {dq1}"
        );
    }
    // 0.04 rad inside the upper limit of q1, the least slack of all.
    let stance = leg_stance(&quad, LegId::FR, &pose, &foot(0.06)).unwrap();
    assert!((stance.margin - 0.04).abs() < 1e-9, "{stance:?}");
    assert_eq!(stance.nearest, fr_q1_limit(true));
    let stance = leg_stance(&quad, LegId::FR, &pose, &foot(-0.07)).unwrap();
    assert!((stance.margin - 0.03).abs() < 1e-9, "{stance:?}");
    assert_eq!(stance.nearest, fr_q1_limit(false));
    // A foot the leg reaches with its knee below the ground (and clear of the platform).
    let quad = preset();
    let pose = nominal_pose(&quad);
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let grid = Grid::around(nominal, [0.2; 3], [17; 3]).unwrap();
    let mut grounded = 0;
    for index in 0..grid.len() {
        let foot = grid.point(index);
        let Ok(q) = quad.leg().inverse_kinematics(&foot, KneeBend::Positive) else {
            continue;
        };
        let interference = quad.interference(LegId::FR, &pose, &q);
        let stance = leg_stance(&quad, LegId::FR, &pose, &foot);
        if interference.platform {
            assert_eq!(stance, Err(Bound::Platform { leg: "FR" }));
        } else if interference.knee_clearance < 0.0 {
            assert_eq!(stance, Err(Bound::Ground { leg: "FR" }));
            grounded += 1;
        } else {
            assert!(stance.is_ok());
        }
    }
    assert!(grounded > 0, "no knee below the ground on this grid");
}

/// Whether `position` lies on a face of `grid`'s box, by its coordinates: at a bound of an
/// axis with more than one point.
fn on_a_face(grid: &Grid, position: &[f64; 3]) -> bool {
    (0..3).any(|k| {
        grid.counts[k] > 1 && (position[k] == grid.lower[k] || position[k] == grid.upper[k])
    })
}

/// Whether a workspace touches its grid's boundary, found from the positions: an inside
/// sample on a face of the grid's box (an axis with one point has no faces).
#[test]
fn a_workspace_touches_its_boundary_where_an_inside_sample_is_on_a_face() {
    let quad = preset();
    let nominal = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    for (half, counts) in [
        ([0.25; 3], [11; 3]),
        ([0.05; 3], [5; 3]),
        ([0.05, 0.3, 0.0], [5, 9, 1]),
    ] {
        let grid = Grid::around(nominal, half, counts).unwrap();
        let ws = leg_workspace(&quad, LegId::FR, &grid, &ProgressBar::hidden()).unwrap();
        let touches = ws
            .samples
            .iter()
            .any(|s| s.inside && on_a_face(&grid, &s.position));
        assert_eq!(ws.touches_boundary(0), touches, "{half:?} {counts:?}");
        // The frontier: inside samples with an outside neighbour.
        let frontier: Vec<usize> = (0..grid.len())
            .filter(|&i| ws.samples[i].inside && grid.neighbours(i).any(|j| !ws.samples[j].inside))
            .collect();
        assert_eq!(ws.frontier(0), frontier);
    }
    let small = Grid::around(nominal, [0.05; 3], [5; 3]).unwrap();
    assert!(
        leg_workspace(&quad, LegId::FR, &small, &ProgressBar::hidden())
            .unwrap()
            .touches_boundary(0)
    );
}

/// Standing on the nominal feet in the nominal pose, the four legs of the symmetric preset
/// have the same least margin, to the bit; the sample names the first of them in
/// `LegId::ALL` order, FR. The same goes within a leg: with q1 at the middle of its range,
/// its upper limit is named before its lower.
#[test]
fn a_tie_names_the_first_leg_and_the_first_limit() {
    use leg_sim::workspace::kinematic::leg_stance;
    let quad = preset();
    let pose = nominal_pose(&quad);
    let feet = quad.nominal_feet(&pose);
    let margins = LegId::ALL.map(|leg| {
        let foot = quad.foot_in_hip(leg, &pose, &leg.of(&feet));
        leg_stance(&quad, leg, &pose, &foot).unwrap().margin
    });
    assert!(margins.iter().all(|m| *m == margins[0]), "{margins:?}");
    let one = Grid::around(pose.position, [0.0; 3], [1; 3]).unwrap();
    let sample = robot_workspace(&quad, &feet, &one, &[0.0], &ProgressBar::hidden())
        .unwrap()
        .samples[0];
    assert!(sample.inside && sample.margin == margins[0]);
    assert!(
        matches!(sample.bound, Bound::JointLimit { leg: "FR", .. }),
        "{sample:?}"
    );
    let mut centred = QuadrupedParams::preset();
    centred.leg.joint_lower = Vector3::new(-0.05, -3.0, -1.0);
    centred.leg.joint_upper = Vector3::new(0.05, 3.0, 3.0);
    let quad = Quadruped::new(centred).unwrap();
    let foot = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    let stance = leg_stance(&quad, LegId::FR, &nominal_pose(&quad), &foot).unwrap();
    assert_eq!(stance.margin, 0.05);
    assert_eq!(stance.nearest, fr_q1_limit(true));
}

/// An analysis's samples are counted against the one limit (grid points times yaws, at
/// most [`MAX_GRID_POINTS`]) before any work: a robot's workspace of too many is refused at
/// once (taking them would take hours), its progress bar never started.
#[test]
fn an_analysis_takes_at_most_the_limit_of_samples() {
    use leg_sim::workspace::{MAX_GRID_POINTS, SamplesError, sample_count};
    let grid = |n: usize| Grid::new([0.0; 3], [1.0; 3], [n, n, n]).unwrap();
    // 215³ = 9 938 375 points: one grid; at 3 yaws, too many.
    assert_eq!(sample_count(&grid(215), 1), Ok(9_938_375));
    assert_eq!(sample_count(&grid(149), 3), Ok(9_923_847));
    let too_many = sample_count(&grid(150), 3).unwrap_err();
    assert_eq!(
        too_many,
        SamplesError::TooMany {
            points: 3_375_000,
            yaws: 3
        }
    );
    let text = too_many.to_string();
    assert!(
        text.contains("10125000 samples") && text.contains(&MAX_GRID_POINTS.to_string()),
        "{text}"
    );
    // A product that overflows is too many, not a small number.
    let line = Grid::new([0.0; 3], [1.0; 3], [MAX_GRID_POINTS, 1, 1]).unwrap();
    assert!(matches!(
        sample_count(&line, usize::MAX),
        Err(SamplesError::TooMany { .. })
    ));
    let quad = Quadruped::<f64>::preset().unwrap();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    let bar = ProgressBar::hidden();
    let yaws = [0.0, 0.1, 0.2];
    let refused = robot_workspace(&quad, &feet, &grid(150), &yaws, &bar);
    assert_eq!(refused, Err(too_many));
    assert_eq!(bar.length(), None, "no work started");
}
