//! Nothing a user writes can hang, abort or quietly produce NaN: every run's cost is checked
//! before it starts, a run that diverges stops with when and why, scenario keys are read
//! strictly, and output is all or nothing.

use std::path::Path;

use leg_sim::output::{Staging, write_text};
use leg_sim::scenario::{Scenario, ScenarioError};
use leg_sim::{Integrator, LoopConfig, LoopError, Stop};

const BASE: &str = r#"
duration = 0.05
[initial]
q_deg = [0.0, 0.0, 90.0]
[reference]
kind = "step"
q_deg = [10.0, 0.0, 90.0]
"#;

/// `BASE` with `replace` lines substituted (a `key = ` prefix replaces that line) and
/// `extra` appended.
fn scenario(replace: &[(&str, &str)], extra: &str) -> String {
    let mut text: String = BASE
        .lines()
        .map(|line| {
            replace
                .iter()
                .find(|(from, _)| line.starts_with(from))
                .map_or(line.to_string(), |(_, to)| (*to).to_string())
        })
        .collect::<Vec<_>>()
        .join("\n");
    text.push('\n');
    text.push_str(extra);
    text
}

fn key_of(text: &str) -> String {
    match Scenario::from_toml(text, Path::new(".")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            let line = e.to_string();
            assert_eq!(line.lines().count(), 1, "{line}");
            assert!(line.starts_with(e.key()) && !e.key().is_empty(), "{line}");
            e.key().to_string()
        }
    }
}

#[test]
fn arrays_must_have_exactly_three_numbers() {
    for (section, key) in [
        ("[controller]\nkp = [30, 30, 10, \"junk\"]", "controller.kp"),
        ("[controller]\nkd = [1, 1, 1, 1]", "controller.kd"),
        ("[leg]\ngravity = [0, 0, 9.81, 5]", "leg.gravity"),
        ("[leg]\ninertia1 = [1e-4, 1e-4]", "leg.inertia1"),
        ("[leg]\ntorque_limit = [1, 1, 1, 1]", "leg.torque_limit"),
        (
            "[[foot_force]]\nt = 0.0\nforce = [0, 0, -1, 0]",
            "foot_force[0].force",
        ),
    ] {
        assert_eq!(key_of(&scenario(&[], section)), key, "{section}");
    }
    let text = scenario(&[("q_deg = [10.0", "q_deg = [10.0, 0.0, 90.0, 1.0]")], "");
    assert_eq!(key_of(&text), "reference.q_deg");
}

#[test]
fn keys_that_do_not_apply_are_refused() {
    let settled = "[initial]\nsettled = true\nqd = [1.0, 0.0, 0.0]";
    let text = BASE.replace("[initial]\nq_deg = [0.0, 0.0, 90.0]", settled);
    assert_eq!(key_of(&text), "initial.qd");
    assert_eq!(key_of(&scenario(&[], "[loop]\nrtol = 1e-3")), "loop.rtol");
    assert_eq!(key_of(&scenario(&[], "[loop]\natol = 1e-3")), "loop.atol");
    assert_eq!(
        key_of(&scenario(
            &[],
            "[loop]\nintegrator = \"dormand_prince\"\nsubsteps = 4"
        )),
        "loop.substeps"
    );
    let step_with_from = scenario(
        &[("kind = \"step\"", "kind = \"step\"\nfrom_deg = [0, 0, 0]")],
        "",
    );
    assert_eq!(key_of(&step_with_from), "reference.from_deg");
    let jerk_with_q = scenario(
        &[(
            "kind = \"step\"",
            "kind = \"minimum_jerk\"\nfrom_deg = [0, 0, 0]\nto_deg = [1, 1, 1]\nduration = 0.1",
        )],
        "",
    );
    assert_eq!(key_of(&jerk_with_q), "reference.q_deg");
}

#[test]
fn every_run_has_a_bounded_cost_checked_before_it_starts() {
    // The issue's cases: each an error naming its key, at once.
    for (replace, extra, key) in [
        (vec![], "[loop]\nrate_hz = 5e-324", "loop.rate_hz"),
        (vec![], "[loop]\nrate_hz = 1e11", "loop.rate_hz"),
        (vec![], "[loop]\nsubsteps = 1000000000", "loop.substeps"),
        (
            vec![("duration", "duration = 1.0")],
            "[loop]\nrate_hz = 1e7",
            "duration",
        ),
        (vec![("duration", "duration = 1e9")], "", "duration"),
    ] {
        assert_eq!(key_of(&scenario(&replace, extra)), key, "{extra}");
    }
    // Settling runs for up to 30 s: its cost is checked too.
    let settled = BASE.replace(
        "[initial]\nq_deg = [0.0, 0.0, 90.0]",
        "[initial]\nsettled = true",
    );
    let fast = settled.replace("duration = 0.05", "duration = 1e-9")
        + "[loop]\nrate_hz = 1e7\nsubsteps = 100";
    assert_eq!(key_of(&fast), "initial.settled");
    // The library's own checks behind them.
    let rk4 = |substeps| Integrator::Rk4 { substeps };
    assert!(matches!(
        LoopConfig::new(1e8, rk4(1)),
        Err(LoopError::Rate { .. })
    ));
    assert!(matches!(
        LoopConfig::new(1e3, rk4(0)),
        Err(LoopError::Substeps { .. })
    ));
    let config = LoopConfig::new(1e6, rk4(1000)).unwrap();
    assert!(matches!(
        config.ticks(1.0),
        Err(LoopError::TooMuchWork { .. })
    ));
    assert_eq!(config.ticks(0.1), Ok(100_000));
}

/// Each loop limit holds at its edge and refuses the next value, with the value in the
/// error and the limit in its message.
#[test]
fn loop_limits_are_inclusive_at_their_edges() {
    use leg_sim::simulate::{MAX_STEPS, MAX_SUBSTEPS, MAX_TICKS, RATE_RANGE};
    let rk4 = |substeps| Integrator::Rk4 { substeps };
    let (low, high) = RATE_RANGE;
    assert!(LoopConfig::new(low, rk4(1)).is_ok() && LoopConfig::new(high, rk4(1)).is_ok());
    for rate in [low * (1.0 - 1e-12), high * (1.0 + 1e-12), f64::NAN] {
        match LoopConfig::new(rate, rk4(1)) {
            Err(e @ LoopError::Rate { rate: r }) => {
                assert!(
                    r.to_bits() == rate.to_bits() && e.to_string().contains("[0.001, 10000000]"),
                    "{e}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(LoopConfig::new(1.0, rk4(MAX_SUBSTEPS)).is_ok());
    let euler = Integrator::SemiImplicitEuler {
        substeps: MAX_SUBSTEPS + 1,
    };
    match LoopConfig::new(1.0, euler) {
        Err(e @ LoopError::Substeps { substeps }) => {
            assert_eq!(substeps, MAX_SUBSTEPS + 1);
            assert!(e.to_string().contains("1 to 10000"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let dp = |rtol, atol| LoopConfig::new(1.0, Integrator::DormandPrince { rtol, atol });
    // The least tolerance is the spacing of doubles at 1, inclusive; there is no most.
    let least = leg_sim::simulate::MIN_TOLERANCE;
    assert_eq!(least, f64::EPSILON);
    assert!(dp(least, f64::MAX).is_ok() && dp(f64::MAX, least).is_ok());
    let below = least - least * f64::EPSILON;
    assert!(below < least);
    for (rtol, atol, name) in [
        (0.0, 1.0, "rtol"),
        (below, 1.0, "rtol"),
        (1e-300, f64::MAX, "rtol"),
        (1.0, -1.0, "atol"),
        (1.0, below, "atol"),
        (1.0, f64::INFINITY, "atol"),
    ] {
        match dp(rtol, atol) {
            Err(LoopError::Tolerance { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    // A run of exactly MAX_TICKS ticks, and of exactly MAX_STEPS steps, may run.
    let one_step = LoopConfig::new(1.0, rk4(1)).unwrap();
    assert_eq!(one_step.ticks(MAX_TICKS as f64), Ok(MAX_TICKS));
    assert_eq!(one_step.ticks(0.0), Ok(0));
    match one_step.ticks(MAX_TICKS as f64 + 1.0) {
        Err(e @ LoopError::TooLong { ticks }) => {
            assert_eq!(ticks, MAX_TICKS as f64 + 1.0);
            assert!(e.to_string().contains("1000000 a run may have"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let hundred = LoopConfig::new(1.0, rk4(100)).unwrap();
    assert_eq!(hundred.steps_per_tick(), 100);
    assert_eq!(hundred.ticks(MAX_STEPS / 100.0), Ok(1_000_000));
    let dormand_prince = dp(1e-6, 1e-9).unwrap();
    // An adaptive tick may take up to DORMAND_PRINCE_MAX_STEPS steps: that is its cost.
    assert_eq!(
        dormand_prince.steps_per_tick(),
        leg_sim::simulate::DORMAND_PRINCE_MAX_STEPS
    );
    assert_eq!(dormand_prince.ticks(1e5), Ok(100_000));
    match dormand_prince.ticks(1e5 + 1.0) {
        Err(e @ LoopError::TooMuchWork { steps }) => {
            assert_eq!(steps, (1e5 + 1.0) * 1000.0);
            assert!(e.to_string().contains("100000000 a run may take"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    for duration in [-1e-300, f64::NAN, f64::INFINITY] {
        match one_step.ticks(duration) {
            Err(LoopError::Duration { duration: d }) => assert_eq!(d.to_bits(), duration.to_bits()),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(one_step.period(), 1.0);
    assert_eq!(
        LoopConfig::new(400.0, rk4(1)).unwrap().period(),
        1.0 / 400.0
    );
}

/// A state on the envelope's edge is recorded; one beyond it stops the run at that tick,
/// saying which bound it crossed.
#[test]
fn the_state_envelope_holds_at_its_edge() {
    use leg_dynamics::control::{JointReference, Pd, PdGains};
    use leg_dynamics::nalgebra::Vector3;
    use leg_dynamics::{Leg, Model};
    use leg_sim::simulate::MAX_STATE;
    use leg_sim::{Plant, State, simulate};
    let leg = Leg::paper_default();
    let plant = Plant::unloaded(&leg, Model::Full);
    let pd = Pd::new(&leg, PdGains::paper_default());
    let first = |q: Vector3<f64>, qd: Vector3<f64>| {
        simulate(
            &plant,
            &pd,
            |_, _| JointReference::hold(Vector3::zeros()),
            State { q, qd },
            0,
            LoopConfig::default(),
        )
    };
    let zero = Vector3::zeros();
    let edge = first(
        Vector3::new(0.0, -MAX_STATE, 0.0),
        Vector3::new(0.0, 0.0, MAX_STATE),
    );
    assert_eq!((edge.t.len(), edge.stopped), (1, None));
    let beyond = MAX_STATE * (1.0 + 1e-12);
    for (q, qd, why) in [
        (
            Vector3::new(0.0, 0.0, -beyond),
            zero,
            "an angle beyond 1e4 rad",
        ),
        (
            zero,
            Vector3::new(beyond, 0.0, 0.0),
            "a joint speed beyond 1e4 rad/s",
        ),
        (Vector3::new(f64::NAN, 0.0, 0.0), zero, "a non-finite state"),
        (
            zero,
            Vector3::new(0.0, f64::INFINITY, 0.0),
            "a non-finite state",
        ),
    ] {
        let run = first(q, qd);
        assert_eq!(run.t.len(), 0, "{why}");
        assert_eq!(
            run.stopped,
            Some(Stop::Diverged {
                tick: 0,
                t: 0.0,
                what: why
            })
        );
    }
}

/// A run whose samples cannot be reserved stops before its first tick with the memory it
/// asked for, whatever its state, with a ground or without.
#[test]
fn a_run_too_long_for_memory_stops_before_it_starts() {
    use leg_dynamics::control::{JointReference, Pd, PdGains};
    use leg_dynamics::nalgebra::Vector3;
    use leg_dynamics::{Leg, Model};
    use leg_sim::{Ground, Plant, State, simulate};
    let leg = Leg::paper_default();
    let pd = Pd::new(&leg, PdGains::paper_default());
    let ground = Ground::level(0.16).unwrap();
    let bare = Plant::unloaded(&leg, Model::Full);
    let grounded = Plant {
        ground: Some(ground),
        ..bare
    };
    for plant in [bare, grounded] {
        // Diverged at tick 0, if it were let start.
        let nan = State::at_rest(Vector3::new(f64::NAN, 0.0, 1.5));
        let run = simulate(
            &plant,
            &pd,
            |_, _| JointReference::hold(Vector3::zeros()),
            nan,
            usize::MAX,
            LoopConfig::default(),
        );
        assert_eq!(
            run.stopped,
            Some(Stop::Memory {
                samples: usize::MAX
            })
        );
        assert!(run.t.is_empty() && run.q.is_empty() && run.contact_force.is_empty());
    }
}

#[test]
fn angles_and_speeds_beyond_the_envelope_are_refused() {
    let text = scenario(
        &[("q_deg = [0.0, 0.0, 90.0]", "q_deg = [1e308, 0.0, 0.0]")],
        "",
    );
    assert_eq!(key_of(&text), "initial.q_deg[0]");
    let text = scenario(
        &[(
            "q_deg = [0.0, 0.0, 90.0]",
            "q_deg = [0.0, 0.0, 90.0]\nqd = [0.0, 2e4, 0.0]",
        )],
        "",
    );
    assert_eq!(key_of(&text), "initial.qd[1]");
    // At the envelope's edge (10⁴ rad/s, 10⁴ rad = 572 958° to the degree) and just beyond:
    // a refusal reports the value as written and the limit in its unit.
    let initial = |q_deg: &str, qd: &str| {
        let text = scenario(
            &[(
                "q_deg = [0.0, 0.0, 90.0]",
                &format!("q_deg = [0.0, 0.0, {q_deg}]\nqd = [0.0, {qd}, 0.0]"),
            )],
            "",
        );
        Scenario::from_toml(&text, Path::new("."))
    };
    let edge_deg = leg_sim::simulate::MAX_STATE.to_degrees();
    assert!((edge_deg - 572_957.795).abs() < 1e-3, "{edge_deg}");
    assert!(initial("572957.7", "1e4").is_ok());
    match initial("572958.0", "0.0") {
        Err(ScenarioError::OutOfRange { key, value, limit }) => {
            assert_eq!((key.as_str(), value), ("initial.q_deg[2]", 572_958.0));
            assert!((limit - edge_deg).abs() < 1e-6 * edge_deg, "{limit}");
        }
        other => panic!("{other:?}"),
    }
    match initial("90.0", "10000.000001") {
        Err(ScenarioError::OutOfRange { key, value, limit }) => {
            assert_eq!(
                (key.as_str(), value, limit),
                ("initial.qd[1]", 10_000.000_001, 1e4)
            );
        }
        other => panic!("{other:?}"),
    }
    let text = scenario(
        &[("kind = \"step\"", "kind = \"step\"")],
        "[loop]\nrate_hz = 1000.0",
    );
    assert!(Scenario::from_toml(&text, Path::new(".")).is_ok());
    let start_nan = scenario(
        &[(
            "kind = \"step\"",
            "kind = \"minimum_jerk\"\nfrom_deg = [0, 0, 0]\nto_deg = [1, 1, 1]\nduration = 0.1\nstart = nan",
        )],
        "",
    )
    .replace("q_deg = [10.0, 0.0, 90.0]\n", "");
    assert_eq!(key_of(&start_nan), "reference.start");
}

#[test]
fn a_run_that_diverges_stops_with_when_and_why() {
    // A stiff PD at 10 Hz with one Euler substep: unstable, the state grows without bound.
    let text = scenario(
        &[("duration", "duration = 20.0")],
        "[controller]\nkp = [1e4, 1e4, 1e4]\nkd = [0, 0, 0]\n[loop]\nrate_hz = 10.0\nintegrator = \"semi_implicit_euler\"\nsubsteps = 1",
    );
    let s = Scenario::from_toml(&text, Path::new(".")).unwrap();
    match s.run() {
        Err(Stop::Diverged { tick, t, what }) => {
            assert!(tick > 0 && tick < s.ticks && (t - tick as f64 * 0.1).abs() < 1e-9);
            assert!(
                what.contains("beyond") || what.contains("non-finite"),
                "{what}"
            );
        }
        other => panic!("expected a divergence, got {:?}", other.map(|r| r.t.len())),
    }
    // From the CLI: a one-line message and exit code 1, no file written.
    let dir = std::env::temp_dir().join(format!("leg-sim-diverge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(&file, &text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_leg-sim"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("run.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("diverged at t ="), "{stderr}");
    assert!(!dir.join("run.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn output_is_all_or_nothing() {
    let root = std::env::temp_dir().join(format!("leg-sim-staging-{}", std::process::id()));
    let dir = root.join("out");
    std::fs::create_dir_all(dir.join("b.json")).unwrap(); // a folder where a file goes
    std::fs::write(dir.join("keep.txt"), "mine").unwrap();
    let staging = Staging::new(&dir).unwrap();
    write_text(&staging.path("a.csv"), "a").unwrap();
    write_text(&staging.path("b.json"), "b").unwrap();
    let err = staging.commit().unwrap_err();
    assert!(err.to_string().contains("b.json"), "{err}");
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["b.json", "keep.txt"], "nothing moved in");
    // Nor is anything left beside it.
    let beside: Vec<_> = std::fs::read_dir(&root).unwrap().collect();
    assert_eq!(beside.len(), 1, "{beside:?}");
    // A good commit moves every file in and keeps the others.
    std::fs::remove_dir(dir.join("b.json")).unwrap();
    let staging = Staging::new(&dir).unwrap();
    write_text(&staging.path("a.csv"), "a").unwrap();
    staging.commit().unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "a");
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// A file is written beside where it goes, so that the rename cannot cross file systems,
/// and a result folder is staged beside its folder; a bare file name is written in the
/// working folder.
#[test]
fn temporaries_are_written_beside_their_destination() {
    let root = std::env::temp_dir().join(format!("leg-sim-beside-{}", std::process::id()));
    std::fs::create_dir_all(&root).unwrap();
    let partial = |folder: &Path| {
        std::fs::read_dir(folder)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with(".leg-sim-partial-")
            })
            .count()
    };
    leg_sim::output::write_atomically(&root.join("a.txt"), |file| {
        assert_eq!(partial(&root), 1, "the temporary file is beside a.txt");
        std::io::Write::write_all(file, b"a").unwrap();
        Ok(())
    })
    .unwrap();
    assert_eq!(
        (
            std::fs::read_to_string(root.join("a.txt")).unwrap(),
            partial(&root)
        ),
        ("a".into(), 0)
    );
    let staging = Staging::new(&root.join("out")).unwrap();
    assert_eq!(
        staging.path("x.csv").parent().unwrap().parent().unwrap(),
        root
    );
    drop(staging);
    std::fs::remove_dir_all(&root).unwrap();
    let bare = format!("leg-sim-bare-{}.txt", std::process::id());
    write_text(Path::new(&bare), "here").unwrap();
    assert_eq!(std::fs::read_to_string(&bare).unwrap(), "here");
    std::fs::remove_file(&bare).unwrap();
    let bare_folder = format!("leg-sim-bare-{}", std::process::id());
    let staging = Staging::new(Path::new(&bare_folder)).unwrap();
    write_text(&staging.path("b.txt"), "b").unwrap();
    staging.commit().unwrap();
    assert_eq!(
        std::fs::read_to_string(Path::new(&bare_folder).join("b.txt")).unwrap(),
        "b"
    );
    std::fs::remove_dir_all(&bare_folder).unwrap();
}

#[test]
fn scenario_errors_are_typed() {
    let err =
        Scenario::from_toml(&scenario(&[], "[loop]\nrtol = 1e-3"), Path::new(".")).unwrap_err();
    assert!(
        matches!(err, ScenarioError::NotApplicable { .. }),
        "{err:?}"
    );
}

#[test]
fn a_cancelled_run_stops_at_a_tick() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let s = Scenario::from_toml(
        &scenario(&[("duration", "duration = 500.0")], ""),
        Path::new("."),
    )
    .unwrap();
    let plant = leg_sim::Plant::unloaded(&s.leg, s.plant_model);
    let start = s.initial.unwrap();
    let cancel = AtomicBool::new(true);
    let run = leg_sim::simulate_until(
        &plant,
        &s.controller,
        |_, t| s.reference.at(t),
        start,
        s.ticks,
        s.config,
        &cancel,
    );
    assert_eq!(run.stopped, Some(Stop::Cancelled { tick: 0 }));
    assert!(run.t.is_empty());
    // Set from another thread while the run goes: it stops early, its samples all finite.
    let cancel = AtomicBool::new(false);
    let run = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            leg_sim::simulate_until(
                &plant,
                &s.controller,
                |_, t| s.reference.at(t),
                start,
                s.ticks,
                s.config,
                &cancel,
            )
        });
        std::thread::sleep(std::time::Duration::from_millis(100));
        cancel.store(true, Ordering::Relaxed);
        worker.join().unwrap()
    });
    match run.stopped {
        Some(Stop::Cancelled { tick }) => {
            assert!(tick > 0 && tick < s.ticks && run.t.len() == tick)
        }
        other => panic!("{other:?}"),
    }
}

/// A foot-force schedule is checked entry by entry, and each error names the entry, what is
/// wrong with it and the value.
#[test]
fn a_bad_foot_force_schedule_is_named_by_its_entry() {
    use leg_dynamics::nalgebra::Vector3;
    use leg_sim::{FootForceError, check_foot_force};
    let f = Vector3::new(0.0, 0.0, -20.0);
    assert_eq!(check_foot_force(&[(0.0, f), (0.1, f), (0.2, f)]), Ok(()));
    assert_eq!(check_foot_force(&[]), Ok(()));
    // A schedule, its error, and words its message must hold.
    type Case = (
        Vec<(f64, Vector3<f64>)>,
        FootForceError,
        &'static [&'static str],
    );
    let cases: [Case; 3] = [
        (
            vec![(0.0, f), (f64::NAN, f)],
            FootForceError::NotFiniteTime {
                index: 1,
                value: f64::NAN,
            },
            &["entry 1", "time must be finite", "NaN"],
        ),
        (
            vec![(0.0, f), (0.2, f), (0.2, f)],
            FootForceError::NotIncreasing {
                index: 2,
                t: 0.2,
                previous: 0.2,
            },
            &["entry 2", "0.2 s must be after the one before"],
        ),
        (
            vec![(0.0, f), (0.1, Vector3::new(0.0, f64::INFINITY, 1.0))],
            FootForceError::NotFiniteForce {
                index: 1,
                axis: 1,
                value: f64::INFINITY,
            },
            &["entry 1", "force[1] must be finite (N), got inf"],
        ),
    ];
    for (schedule, expected, words) in cases {
        let err = check_foot_force(&schedule).unwrap_err();
        // NaN is unequal to itself: compare the variants through their text and fields.
        assert_eq!(format!("{err:?}"), format!("{expected:?}"));
        let text = err.to_string();
        for word in words {
            assert!(text.contains(word), "{text:?} lacks {word:?}");
        }
    }
}

/// A fresh, empty folder for one test.
fn temporary_folder(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("leg-sim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A symbolic link stays a link: the file it points to is replaced, staged beside that
/// file (not beside the link), through a chain of links and for a link to no file yet.
#[cfg(unix)]
#[test]
fn output_through_a_symbolic_link_keeps_the_link() {
    use std::os::unix::fs::symlink;
    let root = temporary_folder("symlink");
    let (data, links) = (root.join("data"), root.join("links"));
    std::fs::create_dir_all(&data).unwrap();
    std::fs::create_dir_all(&links).unwrap();
    std::fs::write(data.join("run.csv"), "old").unwrap();
    // A relative target, taken from the link's folder; and a link to that link.
    symlink("../data/run.csv", links.join("run.csv")).unwrap();
    symlink("run.csv", links.join("again.csv")).unwrap();
    for (link, text) in [("run.csv", "new"), ("again.csv", "newer")] {
        let path = links.join(link);
        write_text(&path, text).unwrap();
        assert!(
            std::fs::symlink_metadata(&path)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(data.join("run.csv")).unwrap(), text);
    }
    assert_eq!(
        std::fs::read_link(links.join("run.csv")).unwrap(),
        Path::new("../data/run.csv")
    );
    // Only the link's target changed: nothing was left or made in either folder.
    let names = |dir: &Path| {
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    };
    assert_eq!(names(&data), ["run.csv"]);
    assert_eq!(names(&links), ["again.csv", "run.csv"]);
    // A link to a file not there yet: the file is made where the link points.
    symlink(data.join("later.csv"), links.join("later.csv")).unwrap();
    write_text(&links.join("later.csv"), "first").unwrap();
    assert!(
        std::fs::symlink_metadata(links.join("later.csv"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(data.join("later.csv")).unwrap(),
        "first"
    );
    // A link to itself has no end: an error, not a loop.
    symlink("loop.csv", links.join("loop.csv")).unwrap();
    let err = write_text(&links.join("loop.csv"), "x").unwrap_err();
    assert!(err.to_string().contains("symbolic links"), "{err}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// A FIFO is written through, to whoever reads it, and stays a FIFO.
#[cfg(unix)]
#[test]
fn output_to_a_fifo_is_written_through() {
    use std::os::unix::fs::FileTypeExt;
    let root = temporary_folder("fifo");
    let fifo = root.join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    // The reader's text comes back through a channel, waited for a bounded time: a writer
    // that replaced the FIFO, or never opened it, would leave the reader waiting forever.
    let (sent, read) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || sent.send(std::fs::read_to_string(fifo).unwrap()));
    }
    write_text(&fifo, "t,q\n0,1\n").unwrap();
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "{kind:?}");
    let text = read.recv_timeout(std::time::Duration::from_secs(30));
    assert_eq!(text.as_deref(), Ok("t,q\n0,1\n"), "what the reader got");
    std::fs::remove_dir_all(&root).unwrap();
}

/// A character device to write to that no one else needs: as root (who could replace
/// /dev/null had the writer a bug) a private node of /dev/null's kind in `dir`, made with
/// mknod; otherwise /dev/null itself, which only root could replace. `None` if neither.
#[cfg(unix)]
fn character_device(dir: &Path) -> Option<std::path::PathBuf> {
    let root = std::process::Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    match root {
        Ok(false) => Some(std::path::PathBuf::from("/dev/null")),
        Ok(true) => {
            let node = dir.join("null");
            let made = std::process::Command::new("mknod")
                .args(["-m", "666"])
                .arg(&node)
                .args(["c", "1", "3"])
                .status();
            made.is_ok_and(|s| s.success()).then_some(node)
        }
        Err(_) => None,
    }
}

/// `--out` a character device (`/dev/null`: a run checked for its cost and its errors, its
/// output thrown away) writes into the device: the node stays, and nothing is made beside
/// it.
#[cfg(unix)]
#[test]
fn output_to_a_character_device_keeps_the_device() {
    use std::os::unix::fs::FileTypeExt;
    let dir = temporary_folder("char-device");
    let Some(device) = character_device(&dir) else {
        eprintln!("skipped: no character device to write to");
        return;
    };
    let is_device = || {
        std::fs::metadata(&device)
            .unwrap()
            .file_type()
            .is_char_device()
    };
    assert!(is_device());
    write_text(&device, "anything").unwrap();
    assert!(is_device());
    let file = dir.join("s.toml");
    std::fs::write(&file, BASE).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_leg-sim"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(&device)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(is_device());
    let partial = std::fs::read_dir(device.parent().unwrap())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.file_name().to_string_lossy().starts_with(".leg-sim-"))
        })
        .count();
    assert_eq!(partial, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// What is neither a file, a link, a FIFO nor a character device is refused by name.
#[cfg(unix)]
#[test]
fn output_onto_a_folder_is_refused() {
    let root = temporary_folder("onto-folder");
    let err = write_text(&root, "x").unwrap_err();
    assert_eq!(err.path, root);
    assert!(err.to_string().contains("is a folder"), "{err}");
    assert!(root.is_dir());
    // Below a file, where nothing can be: an error naming the path, nothing made.
    std::fs::write(root.join("file"), "mine").unwrap();
    let under = root.join("file").join("run.csv");
    let err = write_text(&under, "x").unwrap_err();
    assert_eq!(err.path, under);
    assert_eq!(std::fs::read_to_string(root.join("file")).unwrap(), "mine");
    std::fs::remove_dir_all(&root).unwrap();
}
