//! The cancellable loops: a cancel flag already set stops every study and workspace before
//! its first tick, sample or point (`None`), one never set gives what the plain function
//! gives; and the up-front checks of an initial state and a load scale.

use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::{Duration, Instant};

use indicatif::ProgressBar;
use leg_dynamics::control::PdGains;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegId, Quadruped, QuadrupedParams};
use leg_sim::forces::ConeModel;
use leg_sim::simulate::MAX_STATE;
use leg_sim::study::controllers::{ComparisonGains, compare_controllers_until};
use leg_sim::study::montecarlo::{self, Spread};
use leg_sim::study::paper::{paper_study, paper_study_until};
use leg_sim::workspace::kinematic::{leg_workspace, leg_workspace_until, robot_workspace_until};
use leg_sim::workspace::requirements::{self, LoadScaleError, MAX_LOAD_SCALE};
use leg_sim::workspace::statics::static_workspace_until;
use leg_sim::workspace::{Grid, nominal_pose};
use leg_sim::{LoopConfig, OutOfEnvelope, State, check_initial};

fn cancelled() -> AtomicBool {
    AtomicBool::new(true)
}

#[test]
fn a_set_flag_stops_every_study_and_workspace_before_it_starts() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let config = LoopConfig::default();
    let quad = Quadruped::new(QuadrupedParams::preset()).unwrap();
    let feet = quad.nominal_feet(&nominal_pose(&quad));
    let grid = Grid::new([-0.1; 3], [0.1; 3], [4, 4, 4]).unwrap();
    let hidden = ProgressBar::hidden();
    let stop = cancelled();
    assert!(paper_study_until(&leg, &gains, config, &stop).is_none());
    assert!(
        compare_controllers_until(&leg, &ComparisonGains::default(), config, &stop)
            .unwrap()
            .is_none()
    );
    assert!(
        montecarlo::run_until(3, 1, Spread::Uniform, &gains, config, hidden.clone(), &stop)
            .unwrap()
            .is_none()
    );
    assert!(
        robot_workspace_until(&quad, &feet, &grid, &[0.0], &hidden, &stop)
            .unwrap()
            .is_none()
    );
    assert!(
        leg_workspace_until(&quad, LegId::FR, &grid, &hidden, &stop)
            .unwrap()
            .is_none()
    );
    assert!(
        static_workspace_until(&quad, &feet, &grid, ConeModel::Exact, &hidden, &stop)
            .unwrap()
            .is_none()
    );
    assert!(
        requirements::monte_carlo_until(quad.params(), 5, 1, &hidden, &stop)
            .unwrap()
            .is_none()
    );
}

#[test]
fn a_flag_never_set_gives_the_plain_result() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let config = LoopConfig::default();
    let never = AtomicBool::new(false);
    assert_eq!(
        paper_study_until(&leg, &gains, config, &never),
        Some(paper_study(&leg, &gains, config))
    );
    let quad = Quadruped::new(QuadrupedParams::preset()).unwrap();
    let grid = Grid::new([-0.2; 3], [0.2; 3], [6, 5, 4]).unwrap();
    let hidden = ProgressBar::hidden();
    // NaN margins outside: compared as printed, which tells NaN from a number.
    let until = leg_workspace_until(&quad, LegId::HL, &grid, &hidden, &never)
        .unwrap()
        .unwrap();
    assert_eq!(
        format!("{until:?}"),
        format!(
            "{:?}",
            leg_workspace(&quad, LegId::HL, &grid, &hidden).unwrap()
        )
    );
    assert!(until.samples.iter().any(|s| s.inside) && until.samples.iter().any(|s| !s.inside));
}

/// A flag set from another thread while the paper's study runs stops it at the next tick:
/// far sooner than the whole study takes.
#[test]
fn a_flag_set_mid_run_stops_the_study_at_its_next_tick() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let config = LoopConfig::default();
    let start = Instant::now();
    let whole = paper_study(&leg, &gains, config);
    let full = start.elapsed();
    assert_eq!(whole.steps.len(), 6);
    let stop = AtomicBool::new(false);
    let (stopped, took) = thread::scope(|s| {
        s.spawn(|| {
            thread::sleep(full / 5);
            stop.store(true, Ordering::Relaxed);
        });
        let start = Instant::now();
        let run = paper_study_until(&leg, &gains, config, &stop);
        (run, start.elapsed())
    });
    assert!(stopped.is_none());
    assert!(
        took < full.mul_f64(0.6) + Duration::from_millis(5),
        "{took:?} against {full:?}"
    );
}

#[test]
fn an_initial_state_must_be_within_the_envelope_the_loop_keeps() {
    let at = |q: [f64; 3], qd: [f64; 3]| {
        check_initial(&State {
            q: Vector3::from(q),
            qd: Vector3::from(qd),
        })
    };
    assert_eq!(
        at([MAX_STATE, -MAX_STATE, 0.0], [0.0, MAX_STATE, -MAX_STATE]),
        Ok(())
    );
    let beyond = MAX_STATE * (1.0 + f64::EPSILON);
    for (q, qd, what, joint, value) in [
        ([1e308, 0.0, 0.0], [0.0; 3], "q", 0, 1e308),
        ([0.0, 0.0, -beyond], [0.0; 3], "q", 2, -beyond),
        ([0.0; 3], [0.0, f64::INFINITY, 0.0], "qd", 1, f64::INFINITY),
        // Angles are named before speeds.
        ([0.0, 2e4, 0.0], [3e4, 0.0, 0.0], "q", 1, 2e4),
    ] {
        assert_eq!(at(q, qd), Err(OutOfEnvelope { what, joint, value }));
    }
    let nan = at([0.0, f64::NAN, 0.0], [0.0; 3]).unwrap_err();
    assert_eq!((nan.what, nan.joint), ("q", 1));
    assert_eq!(
        at([1e308, 0.0, 0.0], [0.0; 3]).unwrap_err().to_string(),
        "q[0] must be finite and within ±1e4 rad, got 1e308"
    );
}

#[test]
fn a_load_scale_is_a_factor_up_to_its_limit_and_keeps_the_sizing_finite() {
    let quad = Quadruped::new(QuadrupedParams::preset()).unwrap();
    assert_eq!(
        requirements::check_load_scale([0.0, 1.0, MAX_LOAD_SCALE]),
        Ok(())
    );
    let largest = requirements::check(&quad, [MAX_LOAD_SCALE; 3]);
    assert!(largest.sizing.iter().all(|t| t.is_finite()), "{largest:?}");
    // The sizing grows with the load: a million times Table 1's needs more than Table 1's.
    let table1 = requirements::check(&quad, [1.0; 3]);
    assert!((0..3).any(|j| largest.sizing[j] > 1e3 * table1.sizing[j]));
    for (scale, axis, value) in [
        ([1e308, 1.0, 1.0], 0, 1e308),
        ([1.0, -1.0, 1.0], 1, -1.0),
        ([1.0, 1.0, f64::NAN], 2, f64::NAN),
        ([1.0, MAX_LOAD_SCALE * 1.5, 1.0], 1, MAX_LOAD_SCALE * 1.5),
    ] {
        let e: LoadScaleError = requirements::check_load_scale(scale).unwrap_err();
        assert_eq!(e.axis, axis);
        assert_eq!(e.value.to_bits(), value.to_bits());
    }
}
