//! Scenario files: the committed examples run, and bad input is a one-line error naming the
//! key, with exit code 2 from the CLI.

use std::path::{Path, PathBuf};
use std::process::Command;

use leg_sim::scenario::{Scenario, ScenarioError};

const MINIMAL: &str = r#"
duration = 0.05
[initial]
q_deg = [0.0, 0.0, 90.0]
[reference]
kind = "step"
q_deg = [10.0, 0.0, 90.0]
"#;

fn parse(text: &str) -> Result<Scenario, String> {
    Scenario::from_toml(text, Path::new(".")).map_err(|e| e.to_string())
}

/// The key path of the error `text` gives.
fn error_key(text: &str) -> (String, ScenarioError) {
    let err = Scenario::from_toml(text, Path::new(".")).unwrap_err();
    let line = err.to_string();
    assert_eq!(line.lines().count(), 1, "one line: {line}");
    assert!(line.starts_with(err.key()), "{line}");
    (err.key().to_string(), err)
}

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
}

#[test]
fn committed_scenarios_run_with_one_sample_per_tick() {
    let files = examples();
    assert!(files.len() >= 2);
    for file in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "toml"))
    {
        let scenario = Scenario::from_file(file).unwrap();
        let run = scenario.run().expect("the scenario runs");
        assert_eq!(
            run.t.len(),
            (scenario.duration * scenario.config.rate).round() as usize + 1,
            "{}",
            file.display()
        );
        assert!(run.q.iter().all(|q| q.iter().all(|x| x.is_finite())));
    }
}

#[test]
fn minimal_scenario_uses_the_defaults() {
    let s = parse(MINIMAL).unwrap();
    assert_eq!(s.config.rate, 1000.0);
    assert_eq!(s.run().unwrap().t.len(), 51);
}

/// Each integrator's name, in a scenario file and through `Integrator::named` (Python's
/// reading of it), is the same integrator with the same defaults: 10 substeps, tolerances
/// 1e-10 and 1e-12 for Dormand–Prince; an unknown name is none.
#[test]
fn integrator_names_give_the_same_integrator_in_a_file_and_by_name() {
    use leg_sim::Integrator;
    for name in Integrator::NAMES {
        let s = parse(&format!(
            "{MINIMAL}
[loop]
integrator = \"{name}\"\n"
        ))
        .unwrap();
        assert_eq!(
            Some(s.config.integrator),
            Integrator::named(name, 10),
            "{name}"
        );
    }
    assert_eq!(
        Integrator::named("dormand_prince", 3),
        Some(Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12
        })
    );
    assert_eq!(
        Integrator::named("semi_implicit_euler", 3),
        Some(Integrator::SemiImplicitEuler { substeps: 3 })
    );
    assert_eq!(
        Integrator::named("rk4", 7),
        Some(Integrator::Rk4 { substeps: 7 })
    );
    assert_eq!(Integrator::named("euler", 3), None);
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let err =
        parse(&MINIMAL.replace("duration = 0.05", "duration = 0.05\nduraton = 1.0")).unwrap_err();
    assert!(err.contains("duraton") && err.contains("line 3"), "{err}");
    let err = parse(&format!(
        "{MINIMAL}\n[controller]\nkp = [1.0, 1.0, 1.0]\nki = [1.0, 1.0, 1.0]\n"
    ))
    .unwrap_err();
    assert!(err.contains("ki"), "{err}");
}

#[test]
fn wrong_type_is_named() {
    let err = parse(&MINIMAL.replace("duration = 0.05", "duration = \"long\"")).unwrap_err();
    assert!(err.contains("duration") || err.contains("line 2"), "{err}");
    let err = parse(&format!("{MINIMAL}\n[controller]\nkind = \"pid\"\n")).unwrap_err();
    assert!(err.contains("pid"), "{err}");
}

#[test]
fn invalid_values_are_named() {
    let err = parse(&format!("{MINIMAL}\n[leg]\nm2 = -0.9\n")).unwrap_err();
    assert!(err.contains("m2") && err.contains("-0.9"), "{err}");
    let err = parse(&format!(
        "{MINIMAL}\n[controller]\nkp = [30.0, nan, 10.0]\n"
    ))
    .unwrap_err();
    assert!(err.contains("kp[1]") && err.contains("NaN"), "{err}");
    let err = parse(&MINIMAL.replace("duration = 0.05", "duration = -1.0")).unwrap_err();
    assert!(err.contains("duration"), "{err}");
    let err = parse(&MINIMAL.replace("duration = 0.05", "duration = 1e12")).unwrap_err();
    assert!(err.contains("ticks"), "{err}");
    let err = parse(&format!("{MINIMAL}\n[loop]\nsubsteps = 0\n")).unwrap_err();
    assert!(err.contains("substeps"), "{err}");
}

fn leg_sim(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_leg-sim"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_errors_are_one_line_and_exit_code_2() {
    let dir = std::env::temp_dir().join(format!("leg-sim-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, format!("{MINIMAL}\n[leg]\nm3 = -1.0\n")).unwrap();
    let out = dir.join("out.csv");
    for (args, needle) in [
        (
            vec![
                "simulate",
                bad.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            "m3",
        ),
        (
            vec![
                "simulate",
                "no/such/scenario.toml",
                "--out",
                out.to_str().unwrap(),
            ],
            "no/such/scenario.toml",
        ),
    ] {
        let (code, stderr) = leg_sim(&args);
        assert_eq!(code, Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
        assert!(
            stderr.contains(needle) && !stderr.contains("panicked"),
            "{stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn waypoints_from_csv_and_their_errors() {
    let dir = std::env::temp_dir().join(format!("leg-sim-waypoints-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("w.csv"),
        "t_s,q1_deg,q2_deg,q3_deg\n0.0,0,0,90\n0.02,10,5,80\n0.04,0,0,90\n",
    )
    .unwrap();
    let text = "duration = 0.05\n[initial]\nsettled = true\n[reference]\nkind = \"waypoints\"\nfile = \"w.csv\"\n";
    let s = Scenario::from_toml(text, &dir).unwrap();
    let r = s.reference.at(0.02);
    assert!((r.q.x - 10f64.to_radians()).abs() < 1e-12 && r.qd.norm() < 1e-12);
    std::fs::write(
        dir.join("w.csv"),
        "t_s,q1_deg,q2_deg,q3_deg\n0.0,0,0,90\n0.0,1,1,1\n",
    )
    .unwrap();
    let err = Scenario::from_toml(text, &dir).unwrap_err();
    assert_eq!(err.key(), "reference.file");
    let err = err.to_string();
    assert!(
        err.contains("line 3") && err.contains("does not increase"),
        "{err}"
    );
    // A row that is not four numbers, named by its line in the file (the header is line 1).
    std::fs::write(
        dir.join("w.csv"),
        "t_s,q1_deg,q2_deg,q3_deg\n0.0,0,0,90\n0.02,1,x,1\n",
    )
    .unwrap();
    match Scenario::from_toml(text, &dir).unwrap_err() {
        ScenarioError::Waypoints { error, .. } => {
            assert_eq!(error, leg_sim::scenario::WaypointsError::Row { line: 3 });
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_invalid_value_names_its_key_path() {
    let with = |section: &str| format!("{MINIMAL}\n{section}\n");
    let cases = [
        (with("[loop]\nrate_hz = 0.0"), "loop.rate_hz"),
        (with("[loop]\nrate_hz = inf"), "loop.rate_hz"),
        (with("[loop]\nsubsteps = 0"), "loop.substeps"),
        (
            with("[loop]\nintegrator = \"dormand_prince\"\nrtol = -1.0"),
            "loop.rtol",
        ),
        (
            with("[loop]\nintegrator = \"dormand_prince\"\natol = nan"),
            "loop.atol",
        ),
        (MINIMAL.replace("duration = 0.05", "duration = -1.0"), "duration"),
        (MINIMAL.replace("duration = 0.05", "duration = 1e12"), "duration"),
        (
            MINIMAL.replace("q_deg = [10.0, 0.0, 90.0]", "q_deg = [10.0, 0.0, nan]"),
            "reference.q_deg[2]",
        ),
        (
            MINIMAL.replace("kind = \"step\"\nq_deg = [10.0, 0.0, 90.0]", "kind = \"step\""),
            "reference.q_deg",
        ),
        (
            MINIMAL.replace(
                "kind = \"step\"\nq_deg = [10.0, 0.0, 90.0]",
                "kind = \"minimum_jerk\"\nfrom_deg = [0.0, 0.0, 90.0]\nto_deg = [1.0, 0.0, 90.0]\nduration = 0.0",
            ),
            "reference.duration",
        ),
        (
            MINIMAL.replace("q_deg = [0.0, 0.0, 90.0]", "q_deg = [0.0, inf, 90.0]"),
            "initial.q_deg[1]",
        ),
        (
            MINIMAL.replace("[initial]\n", "[initial]\nsettled = true\n"),
            "initial.q_deg",
        ),
        (
            with("[[foot_force]]\nt = 0.1\nforce = [0.0, 0.0, 1.0]\n[[foot_force]]\nt = 0.1\nforce = [0.0, 0.0, 2.0]"),
            "foot_force[1].t",
        ),
        (
            with("[[foot_force]]\nt = 0.1\nforce = [0.0, nan, 1.0]"),
            "foot_force[0].force[1]",
        ),
        (with("[leg]\na2 = 0.0"), "leg.a2"),
        (with("[leg]\ninertia3 = [1.0, 0.1, 0.1]"), "leg.inertia3[0]"),
        (with("[leg]\nviscous = [0.0, -1.0, 0.0]"), "leg.viscous[1]"),
        (with("[leg]\ngravity = [0.0, nan, -9.81]"), "leg.gravity[1]"),
        (with("[leg]\nfriction_smoothing = 0.0"), "leg.friction_smoothing"),
        (with("[leg]\ntorque_limit = [5.0, 0.0, 3.0]"), "leg.torque_limit[1]"),
        (
            with("[leg]\njoint_lower = [-1.0, -1.0, 2.0]\njoint_upper = [1.0, 1.0, 1.0]"),
            "leg.joint_lower[2]",
        ),
        (with("[leg]\nm3 = 1e9"), "leg.m3"),
        (with("[leg]\npreset = \"dog\""), "leg.preset"),
        (with("[leg]\nm4 = 1.0"), "leg.m4"),
        (with("[leg]\nm2 = \"heavy\""), "leg.m2"),
        (with("[controller]\nkd = [0.7, -0.7, 0.1]"), "controller.kd[1]"),
        (with("[controller]\nkind = \"pid\""), "controller.kind"),
        (with("[controller]\nmodel = \"approx\""), "controller.model"),
        (MINIMAL.replace("duration = 0.05", "duration = \"long\""), "duration"),
        (with("[ground]\ndepth = 0.1\nstiffness = -1.0"), "ground.stiffness"),
        (with("[ground]\ndepth = nan"), "ground.depth"),
        (with("[ground]\ndepth = 0.1\nnormal = [0.0, 0.0, 0.0]"), "ground.normal"),
        (with("[ground]\ndepth = 0.1\nslip_speed = 0.0"), "ground.slip_speed"),
        (with("[ground]\ndepth = 0.1\nmu = 0.5"), "ground.mu"),
        (with("[ground]\nstiffness = 1e5"), "ground"),
    ];
    for (text, key) in cases {
        let (found, err) = error_key(&text);
        assert!(found == key, "expected {key}, got {found}: {err}");
    }
    // The heavy foot is refused by the dynamics' bounds, not by a parameter's own check.
    let (_, err) = error_key(&with("[leg]\nm3 = 1e9"));
    assert!(
        matches!(
            err,
            ScenarioError::Leg {
                error: leg_dynamics::LegError::DynamicsOutOfRange { .. },
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn leg_section_is_leg_params_with_an_optional_preset() {
    let s = parse(&format!(
        "{MINIMAL}\n[leg]\npreset = \"paper\"\nm2 = 0.95\n"
    ))
    .unwrap();
    assert_eq!(s.leg.params().m2, 0.95);
    assert_eq!(
        s.leg.params().a2,
        leg_dynamics::LegParams::<f64>::paper_default().a2
    );
    let s = parse(&format!(
        "{MINIMAL}\n[leg]\ntorque_limit = [5.0, 5.0, 3.0]\n"
    ))
    .unwrap();
    assert_eq!(s.leg.params().torque_limit.z, 3.0);
}

#[test]
fn syntax_errors_give_line_and_column() {
    let err = Scenario::from_toml(
        &MINIMAL.replace("duration = 0.05", "duration = 0.05\nduraton = 1.0"),
        Path::new("."),
    )
    .unwrap_err();
    match &err {
        ScenarioError::Syntax { position, .. } => assert_eq!(*position, Some((3, 1))),
        other => panic!("{other:?}"),
    }
    // A value of the wrong type, mid-line and several lines down: its own line and column
    // (the value starts at column 11 of line 5, counted from 1).
    let text = "duration = 0.05\n[initial]\nq_deg = [0.0, 0.0, 90.0]\n[loop]\nrate_hz = \"fast\"\n\
                [reference]\nkind = \"step\"\nq_deg = [10.0, 0.0, 90.0]\n";
    match Scenario::from_toml(text, Path::new(".")) {
        Err(ScenarioError::Syntax { position, .. }) => assert_eq!(position, Some((5, 11))),
        other => panic!("{other:?}"),
    }
}

/// A settled scenario starts at rest where the controller holds its first reference with no
/// foot force, even when a force is scheduled from the start.
#[test]
fn settling_leaves_the_scheduled_foot_force_out() {
    let text = format!("{MINIMAL}\n[[foot_force]]\nt = 0.0\nforce = [0.0, 0.0, -20.0]\n")
        .replace("q_deg = [0.0, 0.0, 90.0]", "settled = true");
    let s = parse(&text).unwrap();
    let run = s.run().unwrap();
    let q_d = s.reference.at(0.0).q;
    let gains = leg_dynamics::control::PdGains::paper_default();
    let rest = leg_sim::pd_equilibrium(&s.leg, &gains, &q_d).unwrap();
    assert!(
        (run.q[0] - rest).amax() < 1e-8,
        "{} against {rest}",
        run.q[0]
    );
    assert!(run.qd[0].amax() < 1e-8);
    // The force then moves it.
    assert!((run.q.last().unwrap() - rest).amax() > 1e-3);
}

#[test]
fn computed_torque_defaults_to_its_own_gains() {
    let s = parse(&format!(
        "{MINIMAL}\n[controller]\nkind = \"computed_torque\"\n"
    ))
    .unwrap();
    assert_eq!(s.controller.kind(), leg_sim::ControllerKind::ComputedTorque);
    assert_eq!(s.run().unwrap().t.len(), 51);
}

/// A `[ground]` section puts a plane under the foot: the run records its contact force, and
/// a leg stepped down onto it ends pressing on it with the spring's force.
#[test]
fn ground_section_puts_a_plane_under_the_foot() {
    let text = r#"
duration = 1.0
[controller]
kind = "pd_gravity"
[initial]
q_deg = [0.0, 20.0, 90.0]
[reference]
kind = "step"
q_deg = [0.0, 30.0, 60.0]
[ground]
depth = 0.165
stiffness = 5e4
"#;
    let s = parse(text).unwrap();
    let ground = s.ground.expect("a ground");
    assert_eq!(ground.params().stiffness, 5e4);
    assert_eq!(ground.params().damping, leg_sim::Ground::DEFAULT_DAMPING);
    let run = s.run().unwrap();
    assert_eq!(run.contact_force.len(), run.t.len());
    // In the air at first, pressing at the end.
    assert_eq!(
        run.contact_force[0],
        leg_dynamics::nalgebra::Vector3::zeros()
    );
    let last = *run.contact_force.last().unwrap();
    let foot = s.leg.forward_kinematics(run.q.last().unwrap());
    let sink = ground.penetration(&foot);
    assert!(
        sink > 0.0 && (-last.z - 5e4 * sink).abs() < 1e-2 * -last.z,
        "{last} at {sink} m"
    );
    // A section with the depth alone takes every documented default.
    let defaults = parse(&format!("{MINIMAL}\n[ground]\ndepth = 0.2\n")).unwrap();
    assert_eq!(
        *defaults.ground.unwrap().params(),
        leg_sim::GroundParams {
            depth: 0.2,
            normal: [0.0, 0.0, 1.0],
            stiffness: leg_sim::Ground::DEFAULT_STIFFNESS,
            damping: leg_sim::Ground::DEFAULT_DAMPING,
            friction: leg_sim::Ground::DEFAULT_FRICTION,
            slip_speed: leg_sim::Ground::DEFAULT_SLIP_SPEED,
        }
    );
    assert_eq!(
        (
            leg_sim::Ground::DEFAULT_STIFFNESS,
            leg_sim::Ground::DEFAULT_DAMPING
        ),
        (1e5, 400.0)
    );
    assert_eq!(
        (
            leg_sim::Ground::DEFAULT_FRICTION,
            leg_sim::Ground::DEFAULT_SLIP_SPEED
        ),
        (0.5, 0.01)
    );
    // Without the section, no ground and no contact column.
    let air = parse(MINIMAL).unwrap();
    assert!(air.ground.is_none() && air.run().unwrap().contact_force.is_empty());
}

/// The envelope a state must stay in (±10⁴ rad) in degrees: the largest number of degrees
/// whose radians lie within it, the bound of every angle a scenario gives, the initial
/// state's and the reference's alike.
fn envelope_deg() -> f64 {
    let max = leg_sim::simulate::MAX_STATE;
    let mut deg = max.to_degrees();
    while deg.to_radians() > max {
        deg = deg.next_down();
    }
    assert!(deg.next_up().to_radians() > max);
    deg
}

#[test]
fn every_reference_angle_is_bounded_like_the_initial_state() {
    let limit = envelope_deg();
    let step = |q: &str| MINIMAL.replace("q_deg = [10.0, 0.0, 90.0]", &format!("q_deg = {q}"));
    let moving = |from: &str, to: &str| {
        MINIMAL.replace(
            "kind = \"step\"\nq_deg = [10.0, 0.0, 90.0]",
            &format!("kind = \"minimum_jerk\"\nfrom_deg = {from}\nto_deg = {to}\nduration = 0.01"),
        )
    };
    let initial = MINIMAL.replace("q_deg = [0.0, 0.0, 90.0]", "q_deg = [1e308, 1.0, 1.0]");
    for (text, key, value) in [
        (initial, "initial.q_deg[0]", 1e308),
        (step("[1e308, 1.0, 1.0]"), "reference.q_deg[0]", 1e308),
        (step("[0.0, 0.0, -6e5]"), "reference.q_deg[2]", -6e5),
        (
            moving("[0.0, 0.0, 0.0]", "[0.0, 1e308, 0.0]"),
            "reference.to_deg[1]",
            1e308,
        ),
        (
            moving("[-1e6, 0.0, 0.0]", "[0.0, 0.0, 0.0]"),
            "reference.from_deg[0]",
            -1e6,
        ),
    ] {
        let (found, err) = error_key(&text);
        assert_eq!(found, key, "{err}");
        match err {
            ScenarioError::OutOfRange {
                value: v, limit: l, ..
            } => assert_eq!((v, l), (value, limit)),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(limit, leg_sim::scenario::MAX_ANGLE_DEG);
    // At the bound itself, accepted, a state the run may take; one ulp beyond, refused.
    let edge = format!("[{limit}, 0.0, 90.0]");
    let s = parse(&step(&edge)).unwrap();
    assert_eq!(s.reference.at(0.0).q.x, limit.to_radians());
    assert!(parse(&moving(&edge, "[0.0, 0.0, 0.0]")).is_ok());
    // A run of no ticks starts there (its one sample within the envelope; a tick on, PD
    // drives 10⁴ rad back at speeds beyond it).
    let start = MINIMAL
        .replace("q_deg = [0.0, 0.0, 90.0]", &format!("q_deg = {edge}"))
        .replace("duration = 0.05", "duration = 0.0");
    let run = parse(&start).unwrap().run().unwrap();
    assert_eq!((run.t.len(), run.q[0].x), (1, limit.to_radians()));
    let beyond = format!("[{}, 0.0, 90.0]", limit.next_up());
    assert_eq!(error_key(&step(&beyond)).0, "reference.q_deg[0]");
}

/// Waypoint angles are bounded as the scenario's own angles, and waypoint times so that
/// every segment's duration is a number: `±1.7e308` s apart is an overflow, not a move
/// that never starts; the widest times that do not overflow interpolate exactly.
#[test]
fn waypoint_angles_are_bounded_and_their_times_do_not_overflow() {
    use leg_sim::scenario::WaypointsError;
    let dir = std::env::temp_dir().join(format!("leg-sim-wp-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = "duration = 0.05\n[initial]\nsettled = true\n[reference]\nkind = \"waypoints\"\nfile = \"w.csv\"\n";
    let with_rows = |rows: &str| {
        std::fs::write(
            dir.join("w.csv"),
            format!("t_s,q1_deg,q2_deg,q3_deg\n{rows}"),
        )
        .unwrap();
        Scenario::from_toml(text, &dir)
    };
    let waypoints_error = |rows: &str| match with_rows(rows) {
        Err(ScenarioError::Waypoints { error, .. }) => error,
        other => panic!("{rows}: {other:?}"),
    };
    let limit = envelope_deg();
    assert_eq!(
        waypoints_error("0.0,0,0,90\n0.02,0,1e308,80\n"),
        WaypointsError::AngleOutOfRange {
            line: 3,
            joint: 1,
            value: 1e308,
            limit
        }
    );
    let err = waypoints_error("-1.7e308,0,0,90\n1.7e308,30,0,90\n");
    assert_eq!(
        err,
        WaypointsError::TimesTooFarApart {
            line: 3,
            t: 1.7e308,
            previous: -1.7e308
        }
    );
    let message = with_rows("-1.7e308,0,0,90\n1.7e308,30,0,90\n")
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("reference.file: ") && message.contains("line 3"),
        "{message}"
    );
    // Half of f64::MAX either side: the segment's duration is f64::MAX, and t = 0 is its
    // middle, where the minimum-jerk move is halfway.
    let s = with_rows(&format!(
        "{:e},0,0,90\n{:e},30,0,90\n",
        -f64::MAX / 2.0,
        f64::MAX / 2.0
    ))
    .unwrap();
    let r = s.reference.at(0.0);
    assert_eq!(r.q.x, 15f64.to_radians());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `[ground] normal` is exactly three numbers, as every fixed-size array of a scenario.
#[test]
fn the_ground_normal_is_exactly_three_numbers() {
    for normal in ["[0.0, 0.0, 1.0, 5.0]", "[0.0, 1.0]"] {
        let text = format!("{MINIMAL}\n[ground]\ndepth = 0.1\nnormal = {normal}\n");
        let (key, err) = error_key(&text);
        assert_eq!(key, "ground.normal", "{err}");
    }
}

/// A section is a table: written as an array it is refused at its key, not read by
/// position into its fields.
#[test]
fn sections_written_as_arrays_are_refused() {
    for (section, key) in [
        ("ground = [1.0]", "ground"),
        ("leg = [0.05]", "leg"),
        (
            "controller = [\"pd\", \"full\", [1.0, 1.0, 1.0], [0.1, 0.1, 0.1]]",
            "controller",
        ),
        ("loop = [1000.0]", "loop"),
        ("foot_force = [[0.1, [0.0, 0.0, -1.0]]]", "foot_force[0]"),
        (
            "foot_force = [{ t = 0.1, force = [0.0, 0.0, -1.0] }, [0.2]]",
            "foot_force[1]",
        ),
    ] {
        // At the top, before the first header.
        let text = format!("{section}\n{MINIMAL}");
        let (found, err) = error_key(&text);
        assert_eq!(found, key, "{section}: {err}");
        assert!(
            err.to_string()
                .starts_with(&format!("{key}: expected a table")),
            "{err}"
        );
        assert!(
            matches!(
                err,
                ScenarioError::Syntax {
                    position: Some((1, _)),
                    ..
                }
            ),
            "{err:?}"
        );
    }
    let initial = "duration = 0.05\ninitial = [true]\n[reference]\nkind = \"step\"\nq_deg = [1.0, 0.0, 90.0]\n";
    assert_eq!(error_key(initial).0, "initial");
    let reference = "duration = 0.05\nreference = [\"step\", [1.0, 0.0, 90.0]]\n";
    assert_eq!(error_key(reference).0, "reference");
}

/// A key defined twice is named by its key path, with the duplicate's line.
#[test]
fn a_duplicate_key_is_named_by_its_key_path() {
    let minimal = MINIMAL.trim_start();
    for (text, key, line) in [
        (
            format!("duration = 1.0\n{minimal}"),
            "duration".to_string(),
            2,
        ),
        (
            minimal.replace("kind = \"step\"", "kind = \"step\"\nkind = \"step\""),
            "reference.kind".to_string(),
            6,
        ),
        (
            format!("{minimal}[reference]\n"),
            "reference".to_string(),
            7,
        ),
        (
            format!("{minimal}[leg]\nm2 = 1.0\nm2 = 2.0\n"),
            "leg.m2".to_string(),
            9,
        ),
        (
            format!(
                "{minimal}[[foot_force]]\nt = 0.1\nforce = [0.0, 0.0, 1.0]\n[[foot_force]]\nt = 0.2\nt = 0.3\n"
            ),
            "foot_force[1].t".to_string(),
            12,
        ),
        (
            format!("ground = {{ depth = 0.1, depth = 0.2 }}\n{minimal}"),
            "ground.depth".to_string(),
            1,
        ),
        // After a header, an inline table is that table's.
        (
            format!("{minimal}ground = {{ depth = 0.1, depth = 0.2 }}\n"),
            "reference.ground.depth".to_string(),
            7,
        ),
        // Dotted keys of two tables, interleaved: the path as written decides.
        (
            format!("leg.m2 = 1.0\ncontroller.m2 = 1.0\nleg.m2 = 2.0\n{minimal}"),
            "leg.m2".to_string(),
            3,
        ),
    ] {
        let (found, err) = error_key(&text);
        assert_eq!(found, key, "{text}\n{err}");
        match &err {
            ScenarioError::Syntax {
                reason,
                position: Some((l, _)),
                ..
            } => {
                assert!(reason.contains("duplicate key"), "{err}");
                assert_eq!(*l, line, "{err}");
            }
            other => panic!("{other:?}"),
        }
    }
    // From the CLI: one line, the key first, exit code 2.
    let dir = std::env::temp_dir().join(format!("leg-sim-dup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("dup.toml");
    std::fs::write(&file, format!("duration = 1.0\n{minimal}")).unwrap();
    let out = dir.join("out.csv");
    let (code, stderr) = leg_sim(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(&format!(
            "leg-sim: {}: duration: duplicate key (line 2",
            file.display()
        )),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A leg the dynamics' bounds refuse is named by the fields the bound implicates: one
/// field where the bound names one, every field of the block for an ill-conditioned mass
/// matrix.
#[test]
fn a_leg_refused_by_the_dynamics_bounds_names_its_fields() {
    let with = |section: &str| format!("{MINIMAL}\n{section}\n");
    let yaw = with(
        "[leg]\ninertia1 = [0.0, 0.0, 0.0]\ninertia2 = [0.0, 1e-3, 1e-3]\ninertia3 = [0.0, 1e-4, 1e-4]",
    );
    let (key, err) = error_key(&yaw);
    assert_eq!(
        key, "leg.inertia1, leg.inertia2, leg.inertia3, leg.armature[0]",
        "{err}"
    );
    assert!(
        matches!(
            err,
            ScenarioError::Leg {
                error: leg_dynamics::LegError::IllConditionedMassMatrix { block: "yaw", .. },
                ..
            }
        ),
        "{err:?}"
    );
    let pitch = with("[leg]\ninertia3 = [0.0, 0.0, 0.0]\nm3 = 5e-324");
    let (key, err) = error_key(&pitch);
    assert!(
        key.starts_with("leg.inertia2, leg.inertia3, leg.m2, leg.m3"),
        "{err}"
    );
    assert!(key.split(", ").all(|k| k.starts_with("leg.")), "{key}");
    for (section, key) in [
        ("[leg]\nm3 = 1e9", "leg.m3"),
        ("[leg]\ngravity = [0.0, 0.0, -1e9]", "leg.gravity"),
        ("[leg]\nviscous = [1e9, 0.0, 0.0]", "leg.viscous"),
    ] {
        assert_eq!(error_key(&with(section)).0, key, "{section}");
    }
}

/// Dormand–Prince's tolerances are checked against the range it can run in: below the
/// spacing of doubles at 1 (rad, rad/s), f64::EPSILON, the error estimate is rounding
/// noise and the step shrinks until the period runs out of steps, which was a run that
/// failed at its first tick; at that bound the run completes.
#[test]
fn dormand_prince_tolerances_are_ones_it_can_meet() {
    let dp = |tolerances: &str| {
        MINIMAL.replace(
            "[initial]\nq_deg = [0.0, 0.0, 90.0]",
            "[initial]\nsettled = true",
        ) + &format!("[loop]\nintegrator = \"dormand_prince\"\n{tolerances}\n")
    };
    for (tolerances, key, value) in [
        ("atol = 1e-200", "loop.atol", 1e-200),
        ("atol = 1e-30", "loop.atol", 1e-30),
        ("rtol = 1e-17", "loop.rtol", 1e-17),
        ("atol = 5e-324", "loop.atol", 5e-324),
    ] {
        let (found, err) = error_key(&dp(tolerances));
        assert_eq!(found, key, "{err}");
        match err {
            ScenarioError::Loop {
                error: leg_sim::LoopError::Tolerance { value: v, .. },
                ..
            } => assert_eq!(v, value),
            other => panic!("{other:?}"),
        }
        assert!(err_text(&dp(tolerances)).contains(&format!("{:e}", f64::EPSILON)));
    }
    let at_bound = format!("rtol = {:e}\natol = {:e}", f64::EPSILON, f64::EPSILON);
    let run = parse(&dp(&at_bound)).unwrap().run().unwrap();
    assert_eq!(run.t.len(), 51);
    assert!(run.q.iter().all(|q| q.iter().all(|x| x.is_finite())));
}

fn err_text(text: &str) -> String {
    parse(text).unwrap_err()
}
