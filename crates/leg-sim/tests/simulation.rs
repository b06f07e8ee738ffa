//! The simulator against analytic solutions and the paper's study against its prediction.

use std::sync::OnceLock;

use leg_dynamics::control::{ControlOutput, Controller, JointReference, JointState, Pd, PdGains};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model};
use leg_sim::simulate::simulate_lanes;
use leg_sim::study::paper::{Timing, measure_forward_dynamics};
use leg_sim::timing::median_ns_per_call;
use leg_sim::{
    Integrator, LoopConfig, PAPER_MANOEUVRES, Plant, State, Study, paper_study, rest_point, settle,
    simulate,
};

/// The paper's study, run once for the tests that read it.
fn the_paper_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        paper_study(
            &Leg::paper_default(),
            &PdGains::paper_default(),
            LoopConfig::default(),
        )
    })
}

/// A leg with viscous friction on the yaw joint only.
fn viscous_yaw_leg(b: f64) -> Leg<f64> {
    Leg::new(LegParams {
        viscous: Vector3::new(b, 0.0, 0.0),
        ..LegParams::paper_default()
    })
    .unwrap()
}

#[test]
fn rk4_global_error_falls_as_h_to_the_fourth() {
    // Simplified plant, constant yaw torque τ, viscous b: D11 q̈1 = τ − b q̇1 with D11 fixed
    // (q2, q3 at rest), so q̇1(t) = τ/b + (q̇0 − τ/b) e^{−λt}, λ = b/D11.
    let (b, tau, qd0) = (0.05, 0.2, -3.0);
    let leg = viscous_yaw_leg(b);
    let q0 = Vector3::new(0.1, 0.3, 1.2);
    let d11 = leg.mass_matrix(&q0)[(0, 0)];
    let lambda = b / d11;
    let duration = 1.0;
    let exact_q1 =
        q0.x + tau / b * duration + (qd0 - tau / b) / lambda * (1.0 - (-lambda * duration).exp());
    let plant = Plant::unloaded(&leg, Model::Simplified);
    let torque = Vector3::new(tau, 0.0, 0.0);
    let errors: Vec<(f64, f64)> = [40u32, 80, 160, 320]
        .iter()
        .map(|&n| {
            let h = duration / f64::from(n);
            let mut s = State {
                q: q0,
                qd: Vector3::new(qd0, 0.0, 0.0),
            };
            for _ in 0..n {
                s = plant.rk4_step(&s, &torque, h);
            }
            (h, (s.q.x - exact_q1).abs())
        })
        .collect();
    // Least-squares slope of log(error) against log(h).
    let n = errors.len() as f64;
    let (sx, sy) = errors
        .iter()
        .fold((0.0, 0.0), |(a, b), (h, e)| (a + h.ln(), b + e.ln()));
    let (sxx, sxy) = errors.iter().fold((0.0, 0.0), |(a, b), (h, e)| {
        (a + h.ln() * h.ln(), b + h.ln() * e.ln())
    });
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    assert!(
        (slope - 4.0).abs() <= 0.3,
        "slope {slope}, errors {errors:?}"
    );
}

#[test]
fn dormand_prince_meets_its_tolerance() {
    // The same exponential-decay problem as the RK4 test, over one 1 s "period".
    let (b, tau, qd0) = (0.05, 0.2, -3.0);
    let leg = viscous_yaw_leg(b);
    let q0 = Vector3::new(0.1, 0.3, 1.2);
    let lambda = b / leg.mass_matrix(&q0)[(0, 0)];
    let exact =
        |t: f64| q0.x + tau / b * t + (qd0 - tau / b) / lambda * (1.0 - (-lambda * t).exp());
    let plant = Plant::unloaded(&leg, Model::Simplified);
    let start = State {
        q: q0,
        qd: Vector3::new(qd0, 0.0, 0.0),
    };
    for tol in [1e-6, 1e-9, 1e-12] {
        let end = plant.advance(
            &start,
            &Vector3::new(tau, 0.0, 0.0),
            0.0,
            1.0,
            Integrator::DormandPrince {
                rtol: tol,
                atol: tol,
            },
        );
        let err = (end.q.x - exact(1.0)).abs();
        // Local error control: the global error stays within a small multiple of the tolerance.
        assert!(
            err <= 10.0 * tol * exact(1.0).abs().max(1.0),
            "tol {tol}: error {err}"
        );
        assert!(end.q.y == q0.y && end.q.z == q0.z);
    }
}

#[test]
fn yaw_step_of_simplified_model_matches_exact_zero_order_hold_solution() {
    // Joints 2 and 3 held at rest: D is block-diagonal and the simplified model has no G, so
    // yaw obeys D11 q̈1 = u_k between ticks. Exact ZOH discretisation:
    // q1 += T q̇1 + T² u/(2 D11), q̇1 += T u / D11, u_k = Kp (q_d − q1) − Kd q̇1.
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let start = Vector3::new(0.0, 0.0, 90f64.to_radians());
    let target = Vector3::new(45f64.to_radians(), 0.0, 90f64.to_radians());
    let config = LoopConfig::default();
    let plant = Plant::unloaded(&leg, Model::Simplified);
    let run = simulate(
        &plant,
        &Pd::new(&leg, gains),
        |_, _| JointReference::hold(target),
        State::at_rest(start),
        1000,
        config,
    );
    let d11 = leg.mass_matrix(&start)[(0, 0)];
    let period = 1.0 / config.rate;
    let (kp, kd) = (gains.kp().x, gains.kd().x);
    let (mut q1, mut qd1) = (start.x, 0.0);
    let mut worst: f64 = 0.0;
    for (k, q) in run.q.iter().enumerate() {
        worst = worst
            .max((q.x - q1).abs())
            .max((q.y - start.y).abs())
            .max((q.z - start.z).abs());
        let u = kp * (target.x - q1) - kd * qd1;
        assert!(
            (run.tau[k].x - u).abs() < 1e-8,
            "tick {k}: torque {} vs {u}",
            run.tau[k].x
        );
        q1 += period * qd1 + period * period * u / (2.0 * d11);
        qd1 += period * u / d11;
    }
    assert!(worst < 1e-9, "worst deviation {worst} rad");
    assert!(
        (run.q.last().unwrap().x - target.x).abs() < 1e-6,
        "settles on the target"
    );
}

#[test]
fn paper_study_steady_state_matches_the_analytic_prediction() {
    let study = the_paper_study();
    assert_eq!(study.steps.len(), 2 * PAPER_MANOEUVRES.len());
    for s in study.steps.iter().map(|s| &s.metrics) {
        for j in 0..3 {
            let (sim, predicted) = (
                s.steady_state_diff_deg[j],
                s.predicted_steady_state_diff_deg[j],
            );
            assert!(
                (sim - predicted).abs() < 0.01,
                "manoeuvre {} step {} joint {}: {sim} vs {predicted}",
                s.manoeuvre,
                s.step,
                j + 1
            );
            assert!(s.max_abs_diff_deg[j] >= sim.abs() - 1e-12);
        }
        // The paper's headline: a steady-state difference of about 2° on the hip pitch.
        assert!(
            (1.0..3.0).contains(&s.steady_state_diff_deg[1].abs()),
            "{:?}",
            s.steady_state_diff_deg
        );
        for (j, lag) in s.lag_ms.iter().enumerate() {
            assert_eq!(
                lag.is_some(),
                s.from_deg[j] != s.to_deg[j],
                "lag only for moved joints"
            );
        }
    }
    // Which model is faster is a benchmark's question (benches/), not a test's: on a busy
    // machine the two costs can come out either way. The measurement gives two costs.
    let timing = measure_forward_dynamics(&Leg::paper_default());
    assert!(
        timing.full_ns > 0.0 && timing.simplified_ns > 0.0,
        "{timing:?}"
    );
    assert!(timing.saving_percent.is_finite());
}

/// Each step of the study from its definition, on single runs: each manoeuvre settled and
/// run alone on each plant (not in the study's lockstep lanes), its commands, the largest
/// difference of the two plants over the step, and the difference of their 90 % times
/// (the first crossing of 90 % of the commanded change, between samples linearly).
#[test]
fn paper_study_steps_are_their_definitions_on_single_runs() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let config = LoopConfig::default();
    let study = the_paper_study();
    let pd = Pd::new(&leg, gains);
    let radians = |deg: [f64; 3]| Vector3::from(deg.map(f64::to_radians));
    let t90 = |t: &[f64], q: &[f64], start: f64, target: f64| {
        let progress: Vec<f64> = q.iter().map(|x| (x - start) / (target - start)).collect();
        let k = progress.iter().position(|p| *p >= 0.9)?;
        Some(if k == 0 {
            t[0]
        } else {
            let (p0, p1) = (progress[k - 1], progress[k]);
            t[k - 1] + (t[k] - t[k - 1]) * (0.9 - p0) / (p1 - p0)
        })
    };
    for (i, m) in PAPER_MANOEUVRES.iter().enumerate() {
        let (from, to) = (radians(m.from_deg), radians(m.to_deg));
        let mut runs = Vec::new();
        for model in [Model::Full, Model::Simplified] {
            let plant = Plant::unloaded(&leg, model);
            let start = settle(
                &plant,
                &pd,
                &from,
                &rest_point(&plant, &gains, &from),
                config,
            );
            let out = simulate(
                &plant,
                &pd,
                |_, _| JointReference::hold(to),
                start,
                1000,
                config,
            );
            let back_start = out.final_state().unwrap();
            let back = simulate(
                &plant,
                &pd,
                |_, _| JointReference::hold(from),
                back_start,
                1000,
                config,
            );
            runs.push([(start, out), (back_start, back)]);
        }
        for (step, (command_from, command_to)) in [(m.from_deg, m.to_deg), (m.to_deg, m.from_deg)]
            .into_iter()
            .enumerate()
        {
            let result = &study.steps[2 * i + step];
            let metrics = &result.metrics;
            assert_eq!(
                (metrics.manoeuvre, metrics.step),
                (m.number, step as u32 + 1)
            );
            assert_eq!(
                (metrics.from_deg, metrics.to_deg),
                (command_from, command_to)
            );
            let [(full_start, full), (simplified_start, simplified)] =
                [&runs[0][step], &runs[1][step]];
            assert_eq!(
                result.full.q,
                full.q,
                "manoeuvre {} step {}",
                m.number,
                step + 1
            );
            assert_eq!(result.simplified.q, simplified.q);
            let target = radians(command_to);
            for j in 0..3 {
                let largest = full
                    .q
                    .iter()
                    .zip(&simplified.q)
                    .map(|(a, b)| (a[j] - b[j]).to_degrees().abs())
                    .fold(0.0, f64::max);
                assert!((metrics.max_abs_diff_deg[j] - largest).abs() < 1e-12);
                let end =
                    (full.q.last().unwrap()[j] - simplified.q.last().unwrap()[j]).to_degrees();
                assert!((metrics.steady_state_diff_deg[j] - end).abs() < 1e-12);
                let joint = |run: &leg_sim::Trajectory, start: &State| {
                    let q: Vec<f64> = run.q.iter().map(|q| q[j]).collect();
                    t90(&run.t, &q, start.q[j], target[j]).unwrap()
                };
                let lag = metrics.lag_ms[j];
                if command_from[j] == command_to[j] {
                    assert_eq!(lag, None);
                } else {
                    let expected =
                        (joint(full, full_start) - joint(simplified, simplified_start)) * 1e3;
                    assert!(
                        (lag.unwrap() - expected).abs() < 1e-9,
                        "manoeuvre {} step {} joint {}: {lag:?} against {expected}",
                        m.number,
                        step + 1,
                        j + 1
                    );
                }
            }
        }
    }
}

/// Where PD holds the full plant: the rest point balances the spring against gravity, and a
/// leg settled from elsewhere is at rest on it; the simplified plant rests on its reference.
/// Lanes settle as each would alone, bit for bit, a lane that starts still among them.
#[test]
fn settling_brings_the_leg_to_rest_where_pd_balances_gravity() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let pd = Pd::new(&leg, gains);
    let config = LoopConfig::default();
    let q_d = Vector3::new(0.3, 0.4, 1.2);
    let full = Plant::unloaded(&leg, Model::Full);
    let simplified = Plant::unloaded(&leg, Model::Simplified);
    let rest = leg_sim::pd_equilibrium(&leg, &gains, &q_d).unwrap();
    let balance = gains.kp().component_mul(&(q_d - rest)) - leg.gravity_torque(&rest);
    assert!(balance.amax() < 1e-10, "K_p (q_d − q) − G(q) = {balance}");
    assert!((rest - q_d).amax() > 1e-2, "gravity moves the rest point");
    assert_eq!(rest_point(&full, &gains, &q_d), rest);
    assert_eq!(rest_point(&simplified, &gains, &q_d), q_d);
    let start = Vector3::new(0.0, 0.0, 1.5);
    let alone = [
        settle(&full, &pd, &q_d, &start, config),
        settle(&simplified, &pd, &q_d, &start, config),
        settle(&full, &pd, &q_d, &rest, config),
    ];
    for (state, at) in alone.iter().zip([rest, q_d, rest]) {
        assert!(state.qd.amax() < 1e-9, "still: {}", state.qd);
        assert!((state.q - at).amax() < 1e-8, "at {at}: {}", state.q);
    }
    // Settling is its definition: 0.1 s chunks from rest at the start, until the first
    // chunk that ends with every speed below 1e-10 rad/s and no angle moved by 1e-12 rad
    // over it; bit for bit.
    let mut state = State::at_rest(start);
    let hold = JointReference::hold(q_d);
    let mut chunks = 0;
    loop {
        let run = simulate(&full, &pd, |_, _| hold, state, 100, config);
        let end = run.final_state().unwrap();
        let still = end.qd.amax() < 1e-10 && (end.q - state.q).amax() < 1e-12;
        state = end;
        chunks += 1;
        if still {
            break;
        }
    }
    assert_eq!(state, alone[0], "after {chunks} chunks");
    assert!(chunks > 3 && chunks < 300, "{chunks} chunks");
    let together = leg_sim::settle_lanes(
        [full, simplified, full],
        &pd,
        [q_d; 3],
        [start, start, rest],
        config,
    );
    assert_eq!(together, alone);
}

/// The timer's median and per-call division on batches of known length: sleeps, which last
/// at least what they are asked (the bounds above them are loose, for a busy machine).
#[test]
fn the_timer_gives_the_median_batch_per_call() {
    use std::time::Duration;
    let sleeps = |lengths_ms: &'static [u64], calls: usize| {
        let mut next = lengths_ms.iter().cycle();
        median_ns_per_call(lengths_ms.len(), calls, move || {
            std::thread::sleep(Duration::from_millis(*next.next().unwrap()));
        })
    };
    let ms = 1e6;
    // The middle of five batches is 20 ms, whatever their order (here neither the third
    // nor the second batch).
    let median = sleeps(&[60, 2, 1, 40, 20], 1);
    assert!((20.0 * ms..40.0 * ms).contains(&median), "{median} ns");
    let median = sleeps(&[40, 1, 20, 2, 60], 4);
    assert!(
        (5.0 * ms..20.0 * ms).contains(&median),
        "{median} ns per call"
    );
    // No call counts as one; no batch has no median.
    let median = sleeps(&[20], 0);
    assert!((20.0 * ms..40.0 * ms).contains(&median), "{median} ns");
    assert!(median_ns_per_call(0, 1, || {}).is_nan());
    let timing = Timing::of(10.0, 4.0);
    assert_eq!(
        (timing.full_ns, timing.simplified_ns, timing.saving_percent),
        (10.0, 4.0, 60.0)
    );
}

/// Zero torque: the leg left to itself.
struct Unactuated;

impl Controller<f64> for Unactuated {
    fn torque(&self, _: &JointState<f64>, _: &JointReference<f64>) -> ControlOutput<f64> {
        ControlOutput {
            torque: Vector3::zeros(),
            fault: None,
            saturated: false,
            reference_clamped: false,
        }
    }
}

#[test]
fn unactuated_frictionless_leg_conserves_energy_in_the_loop() {
    let leg = Leg::paper_default();
    let plant = Plant::unloaded(&leg, Model::Full);
    let start = State {
        q: Vector3::new(0.2, 0.4, 0.9),
        qd: Vector3::new(1.5, -0.5, 2.0),
    };
    let run = simulate(
        &plant,
        &Unactuated,
        |_, _| JointReference::hold(Vector3::zeros()),
        start,
        2000,
        LoopConfig::default(),
    );
    let energy = |q: &Vector3<f64>, qd: &Vector3<f64>| {
        let (k, v) = leg.energy(q, qd);
        (k + v, k.abs() + v.abs())
    };
    let (e0, scale) = energy(&start.q, &start.qd);
    let drift = run
        .q
        .iter()
        .zip(&run.qd)
        .map(|(q, qd)| (energy(q, qd).0 - e0).abs())
        .fold(0.0, f64::max);
    assert!(drift / scale < 1e-9, "relative drift {}", drift / scale);
}

#[test]
fn semi_implicit_euler_is_first_order_but_close() {
    let leg = Leg::paper_default();
    let gains = PdGains::paper_default();
    let target = Vector3::new(0.5, 0.3, 1.2);
    let run = |integrator| {
        let plant = Plant::unloaded(&leg, Model::Full);
        let config = LoopConfig {
            rate: 1000.0,
            integrator,
        };
        simulate(
            &plant,
            &Pd::new(&leg, gains),
            |_, _| JointReference::hold(target),
            State::at_rest(Vector3::new(0.0, 0.0, 1.5)),
            500,
            config,
        )
    };
    let reference = run(Integrator::Rk4 { substeps: 20 });
    let coarse = run(Integrator::SemiImplicitEuler { substeps: 10 });
    let fine = run(Integrator::SemiImplicitEuler { substeps: 40 });
    let err = |r: &leg_sim::Trajectory| (r.q.last().unwrap() - reference.q.last().unwrap()).amax();
    let (e_coarse, e_fine) = (err(&coarse), err(&fine));
    assert!(e_coarse < 1e-3, "semi-implicit Euler error {e_coarse}");
    let order = (e_coarse / e_fine).log2() / 2.0;
    assert!(
        (0.7..1.3).contains(&order),
        "observed order {order} ({e_coarse} → {e_fine})"
    );
}

#[test]
fn lockstep_simulation_is_bit_for_bit_the_single_one() {
    let leg = Leg::new(LegParams {
        viscous: Vector3::new(0.01, 0.02, 0.005),
        ..LegParams::paper_default()
    })
    .unwrap();
    let pd = Pd::new(&leg, PdGains::paper_default());
    let plants = [
        Plant::unloaded(&leg, Model::Full),
        Plant::unloaded(&leg, Model::Simplified),
    ];
    let starts = [
        State::at_rest(Vector3::new(0.0, 0.1, 1.4)),
        State::at_rest(Vector3::new(0.2, 0.0, 1.5)),
    ];
    let targets = [Vector3::new(0.7, 0.4, 1.0), Vector3::new(-0.3, 0.6, 0.8)];
    let references = targets.map(JointReference::hold);
    let config = LoopConfig::default();
    let together = simulate_lanes(plants, &pd, |_, _| references, starts, 300, config);
    // The reference: the loop written out with the scalar controller and integrator.
    for i in 0..2 {
        let period = 1.0 / config.rate;
        let mut state = starts[i];
        for k in 0..=300 {
            let t = k as f64 * period;
            let tau = pd
                .torque(
                    &JointState {
                        q: state.q,
                        qd: state.qd,
                    },
                    &references[i],
                )
                .torque;
            assert_eq!(together[i].q[k], state.q, "plant {i}, tick {k}");
            assert_eq!(together[i].tau[k], tau, "plant {i}, tick {k}");
            state = plants[i].advance(&state, &tau, t, period, config.integrator);
        }
    }
}

/// The files a run is written to, read back: a trajectory's columns (angles in degrees,
/// speeds and torques as they are, the ground's force only for a run with a ground) at ten
/// significant digits, and the paper's summary table with each step's numbers.
#[test]
fn written_trajectories_and_the_summary_read_back() {
    use leg_sim::output::{csv, markdown};
    let leg = Leg::paper_default();
    let pd = Pd::new(&leg, PdGains::paper_default());
    let ground = leg_sim::Ground::level(0.16).unwrap();
    let dir = std::env::temp_dir().join(format!("leg-sim-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for with_ground in [false, true] {
        let plant = Plant {
            ground: with_ground.then_some(ground),
            ..Plant::unloaded(&leg, Model::Full)
        };
        let start = State::at_rest(Vector3::new(0.1, 0.2, 1.4));
        let target = JointReference::hold(Vector3::new(0.3, 0.5, 1.2));
        let run = simulate(&plant, &pd, |_, _| target, start, 20, LoopConfig::default());
        let path = dir.join("run.csv");
        csv::write_trajectory_csv(&path, &run).unwrap();
        let mut reader = ::csv::Reader::from_path(&path).unwrap();
        let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(header.len(), if with_ground { 16 } else { 13 });
        let last = if with_ground {
            "fz_contact_n"
        } else {
            "q3_des_deg"
        };
        assert_eq!(header.last().map(String::as_str), Some(last));
        let rows: Vec<Vec<f64>> = reader
            .records()
            .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 21);
        for (i, row) in rows.iter().enumerate() {
            let mut expected = vec![run.t[i]];
            expected.extend(run.q[i].iter().map(|x| x.to_degrees()));
            expected.extend(run.qd[i].iter());
            expected.extend(run.tau[i].iter());
            expected.extend(run.q_des[i].iter().map(|x| x.to_degrees()));
            if with_ground {
                expected.extend(run.contact_force[i].iter());
            }
            for (got, want) in row.iter().zip(&expected) {
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs(),
                    "row {i}: {got} against {want}"
                );
            }
            assert_eq!(row.len(), expected.len());
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    let summary = the_paper_study().summary();
    let md = markdown::summary(&summary, None);
    for s in &summary.steps {
        let three = |x: &[f64; 3]| format!("{:.3} / {:.3} / {:.3}", x[0], x[1], x[2]);
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {} | {} |", s.manoeuvre, s.step)))
            .unwrap();
        for x in [
            &s.steady_state_diff_deg,
            &s.predicted_steady_state_diff_deg,
            &s.max_abs_diff_deg,
        ] {
            assert!(row.contains(&three(x)), "{row}");
        }
        assert!(row.contains("–"), "{row}");
    }
    assert!(!md.contains("measured in this run"));
    let timed = markdown::summary(&summary, Some(&Timing::of(10.0, 9.0)));
    assert!(
        timed.contains("full 10.0 ns, simplified 9.0 ns, saving 10 %"),
        "{timed}"
    );
}
