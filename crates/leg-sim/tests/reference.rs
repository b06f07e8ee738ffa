//! References: the sampled kind's derivatives against an analytic trajectory, and the one
//! minimum-jerk profile.

use leg_dynamics::nalgebra::Vector3;
use leg_sim::reference::{Reference, SampledError, minimum_jerk};

/// `q(t) = (sin ωt, cos 2ωt, t²)` and its derivatives.
fn analytic(t: f64) -> [Vector3<f64>; 3] {
    let w = 3.0;
    [
        Vector3::new((w * t).sin(), (2.0 * w * t).cos(), t * t),
        Vector3::new(w * (w * t).cos(), -2.0 * w * (2.0 * w * t).sin(), 2.0 * t),
        Vector3::new(
            -w * w * (w * t).sin(),
            -4.0 * w * w * (2.0 * w * t).cos(),
            2.0,
        ),
    ]
}

fn worst(reference: &Reference, rate: f64, ticks: usize, inside: bool) -> (f64, f64, f64) {
    let (mut q, mut qd, mut qdd) = (0.0f64, 0.0f64, 0.0f64);
    let range = if inside { 1..ticks } else { 0..ticks + 1 };
    for k in range {
        let t = k as f64 / rate;
        let r = reference.at(t);
        let [a, ad, add] = analytic(t);
        q = q.max((r.q - a).amax());
        qd = qd.max((r.qd - ad).amax());
        qdd = qdd.max((r.qdd - add).amax());
    }
    (q, qd, qdd)
}

#[test]
fn sampled_derivatives_converge_at_second_order() {
    let errors: Vec<(f64, f64, f64)> = [500.0, 1000.0]
        .iter()
        .map(|&rate| {
            let ticks = rate as usize;
            let q = (0..=ticks).map(|k| analytic(k as f64 / rate)[0]).collect();
            let r = Reference::sampled(rate, q, None, None).unwrap();
            let inside = worst(&r, rate, ticks, true);
            let all = worst(&r, rate, ticks, false);
            assert_eq!(inside.0, 0.0, "the samples themselves at the ticks");
            // Second order everywhere for q̇, inside for q̈ (first order at the two ends).
            assert!(
                all.1 < 500.0 / (rate * rate),
                "q̇ error {} at {rate} Hz",
                all.1
            );
            assert!(
                inside.2 < 500.0 / (rate * rate),
                "q̈ error {} at {rate} Hz",
                inside.2
            );
            assert!(all.2 < 200.0 / rate, "q̈ end error {} at {rate} Hz", all.2);
            (inside.0, all.1, inside.2)
        })
        .collect();
    // Halving the step divides the errors by about four.
    for (coarse, fine) in [(errors[0].1, errors[1].1), (errors[0].2, errors[1].2)] {
        let ratio = coarse / fine;
        assert!((3.5..4.5).contains(&ratio), "ratio {ratio}");
    }
}

#[test]
fn given_derivatives_are_used_and_q_dd_follows_a_given_q_d() {
    let rate = 1000.0;
    let ticks = 1000;
    let samples: Vec<[Vector3<f64>; 3]> = (0..=ticks).map(|k| analytic(k as f64 / rate)).collect();
    let q: Vec<_> = samples.iter().map(|s| s[0]).collect();
    let qd: Vec<_> = samples.iter().map(|s| s[1]).collect();
    let qdd: Vec<_> = samples.iter().map(|s| s[2]).collect();
    let exact = Reference::sampled(rate, q.clone(), Some(qd.clone()), Some(qdd)).unwrap();
    let e = worst(&exact, rate, ticks, false);
    assert_eq!((e.0, e.1, e.2), (0.0, 0.0, 0.0));
    let from_qd = Reference::sampled(rate, q, Some(qd), None).unwrap();
    let e = worst(&from_qd, rate, ticks, false);
    assert_eq!(e.1, 0.0);
    assert!(e.2 < 500.0 / (rate * rate), "q̈ from q̇: {}", e.2);
}

#[test]
fn sampled_reference_holds_its_last_sample_and_rejects_bad_samples() {
    let q = vec![Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.1, 0.0, 1.0)];
    let r = Reference::sampled(100.0, q.clone(), None, None).unwrap();
    let after = r.at(1.0);
    assert_eq!(after.q, q[1]);
    assert_eq!((after.qd, after.qdd), (Vector3::zeros(), Vector3::zeros()));
    assert!(
        (r.at(0.0).qd.x - 10.0).abs() < 1e-12,
        "one difference at both ends"
    );
    assert_eq!(
        Reference::sampled(0.0, q.clone(), None, None),
        Err(SampledError::Rate { rate: 0.0 })
    );
    assert_eq!(
        Reference::sampled(100.0, vec![], None, None),
        Err(SampledError::Empty)
    );
    assert!(matches!(
        Reference::sampled(100.0, q.clone(), Some(vec![Vector3::zeros()]), None),
        Err(SampledError::Length { name: "qd", .. })
    ));
    let mut bad = q;
    bad[1].y = f64::NAN;
    let err = Reference::sampled(100.0, bad, None, None).unwrap_err();
    assert!(matches!(
        err,
        SampledError::NotFinite {
            name: "q",
            tick: 1,
            joint: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("q[1][1]"), "{err}");
}

#[test]
fn minimum_jerk_profile_is_at_rest_at_both_ends() {
    assert_eq!(minimum_jerk(0.0), (0.0, 0.0, 0.0));
    assert_eq!(minimum_jerk(1.0), (1.0, 0.0, 0.0));
    assert_eq!(minimum_jerk(0.5).0, 0.5);
    assert_eq!(minimum_jerk(-1.0), minimum_jerk(0.0));
    // ṡ by central differences.
    let h = 1e-6;
    for tau in [0.2, 0.4, 0.7] {
        let numeric = (minimum_jerk(tau + h).0 - minimum_jerk(tau - h).0) / (2.0 * h);
        assert!((numeric - minimum_jerk(tau).1).abs() < 1e-8);
    }
}

#[test]
fn checked_constructors_name_what_is_wrong_and_build_what_is_right() {
    use leg_sim::ReferenceError;
    let q = Vector3::new(0.1, -0.2, 1.4);
    assert_eq!(Reference::step(q), Ok(Reference::Step { q }));
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert!(matches!(
        Reference::step(nan),
        Err(ReferenceError::NotFiniteAngle {
            what: "q",
            waypoint: None,
            joint: 1,
            ..
        })
    ));
    // A move: the ends held at rest, the middle half way.
    let to = Vector3::new(0.5, 0.3, 1.0);
    let m = Reference::minimum_jerk_move(q, to, 0.5, 2.0).unwrap();
    assert_eq!(m.at(0.0).q, q);
    assert_eq!(m.at(3.0).q, to);
    assert!((m.at(1.5).q - (q + to) / 2.0).norm() < 1e-12);
    for duration in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = Reference::minimum_jerk_move(q, to, 0.0, duration).unwrap_err();
        assert!(matches!(err, ReferenceError::Duration { .. }), "{err}");
        assert!(err.to_string().contains("duration"), "{err}");
    }
    let err = Reference::minimum_jerk_move(q, to, f64::NAN, 1.0).unwrap_err();
    assert_eq!(err.to_string(), "start must be finite (s), got NaN");
    let err = Reference::minimum_jerk_move(q, nan, 0.0, 1.0).unwrap_err();
    assert_eq!(err.to_string(), "to[1] must be finite (rad), got NaN");
    // Waypoints: through each at its time.
    let w = Reference::waypoints(vec![0.0, 1.0, 1.5], vec![q, to, q]).unwrap();
    assert_eq!(w.at(1.0).q, to);
    assert_eq!(w.at(9.0).q, q);
    let err = Reference::waypoints(vec![0.0, 1.0, 1.0], vec![q, to, q]).unwrap_err();
    assert_eq!(
        err,
        ReferenceError::NotIncreasing {
            index: 2,
            t: 1.0,
            previous: 1.0
        }
    );
    assert!(
        err.to_string()
            .starts_with("t[2] = 1 must be after t[1] = 1"),
        "{err}"
    );
    // Going back in time names both times, the earlier entry's as the one before.
    let err = Reference::waypoints(vec![0.0, 1.0, 0.5], vec![q, to, q]).unwrap_err();
    assert_eq!(
        err,
        ReferenceError::NotIncreasing {
            index: 2,
            t: 0.5,
            previous: 1.0
        }
    );
    assert_eq!(
        Reference::waypoints(vec![0.0], vec![q, to]),
        Err(ReferenceError::WaypointCounts {
            times: 1,
            angles: 2
        })
    );
    assert_eq!(
        Reference::waypoints(vec![], vec![]),
        Err(ReferenceError::NoWaypoints)
    );
    let err = Reference::waypoints(vec![0.0, f64::INFINITY], vec![q, to]).unwrap_err();
    assert_eq!(err.to_string(), "t[1] must be finite (s), got inf");
    let err = Reference::waypoints(vec![0.0, 1.0], vec![q, nan]).unwrap_err();
    assert_eq!(err.to_string(), "q[1][1] must be finite (rad), got NaN");
    // Times whose difference overflows: an infinite segment would hold its first angles
    // throughout (τ = 0), so they are refused; the widest that do not are exact.
    let err = Reference::waypoints(vec![-1.7e308, 1.7e308], vec![q, to]).unwrap_err();
    assert_eq!(
        err,
        ReferenceError::TimesTooFarApart {
            index: 1,
            t: 1.7e308,
            previous: -1.7e308
        }
    );
    assert_eq!(
        err.to_string(),
        "t[1] = 1.7e308 is too far after t[0] = -1.7e308: their difference overflows"
    );
    let half = f64::MAX / 2.0;
    let wide = Reference::waypoints(vec![-half, half], vec![q, to]).unwrap();
    // t = 0 is the middle of the move, where the minimum-jerk profile is at one half.
    assert_eq!(wide.at(0.0).q, q + (to - q) * 0.5);
}

/// The profile's second derivative by central differences of its first, and its known
/// values: `s̈ = 0` at both ends and at the middle, `ṡ(½) = 15/8`.
#[test]
fn minimum_jerk_acceleration_is_the_derivative_of_its_velocity() {
    let h = 1e-6;
    for tau in [0.1, 0.3, 0.45, 0.6, 0.85] {
        let numeric = (minimum_jerk(tau + h).1 - minimum_jerk(tau - h).1) / (2.0 * h);
        assert!((numeric - minimum_jerk(tau).2).abs() < 1e-6, "τ = {tau}");
    }
    assert_eq!(minimum_jerk(0.5).1, 15.0 / 8.0);
    for tau in [0.0, 0.5, 1.0] {
        assert_eq!(minimum_jerk(tau).2, 0.0, "τ = {tau}");
    }
}

/// A move's velocity and acceleration are the time derivatives of its angles (central
/// differences), zero before and after it, where it holds its ends.
#[test]
fn a_minimum_jerk_move_is_differentiated_in_time_and_at_rest_outside() {
    let (from, to) = (Vector3::new(0.1, -0.4, 1.2), Vector3::new(-0.3, 0.5, 0.7));
    let (start, duration) = (0.3, 0.8);
    let m = Reference::minimum_jerk_move(from, to, start, duration).unwrap();
    let h = 1e-6;
    for t in [0.35, 0.5, 0.7, 0.9, 1.05] {
        let r = m.at(t);
        let qd = (m.at(t + h).q - m.at(t - h).q) / (2.0 * h);
        let qdd = (m.at(t + h).qd - m.at(t - h).qd) / (2.0 * h);
        assert!((r.qd - qd).amax() < 1e-6, "t = {t}: {} against {qd}", r.qd);
        assert!(
            (r.qdd - qdd).amax() < 1e-5,
            "t = {t}: {} against {qdd}",
            r.qdd
        );
    }
    for (t, q) in [
        (0.0, from),
        (start, from),
        (start + duration, to),
        (2.0, to),
    ] {
        let r = m.at(t);
        assert!((r.q - q).amax() < 1e-15, "t = {t}");
        assert!(r.qd.amax() == 0.0 && r.qdd.amax() == 0.0, "t = {t}: {r:?}");
    }
}

/// Sampled references of two and three samples: the one difference for the velocity, and
/// with three samples of a parabola its exact second derivative at every sample.
#[test]
fn few_samples_are_differentiated_as_documented() {
    let rate = 50.0;
    let two = Reference::sampled(
        rate,
        vec![Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.3, 0.1, 0.3)],
        None,
        None,
    )
    .unwrap();
    for t in [0.0, 0.02] {
        let r = two.at(t);
        assert!(
            (r.qd - Vector3::new(10.0, -5.0, 0.0)).amax() < 1e-12,
            "{}",
            r.qd
        );
        assert_eq!(r.qdd, Vector3::zeros());
    }
    // x(t) = 1 + 2t + 3t² per joint, scaled: ẍ = 6 (and 12, −6).
    let x = |t: f64| Vector3::new(1.0, 2.0, -1.0) * (1.0 + 2.0 * t + 3.0 * t * t);
    let three = Reference::sampled(
        rate,
        (0..3).map(|k| x(f64::from(k) / rate)).collect(),
        None,
        None,
    )
    .unwrap();
    for k in 0..3 {
        let r = three.at(f64::from(k) / rate);
        assert!(
            (r.qdd - Vector3::new(6.0, 12.0, -6.0)).amax() < 1e-8,
            "tick {k}: {}",
            r.qdd
        );
    }
}

/// Waypoints are minimum-jerk moves one after the other: between two waypoints the
/// reference is the move from one to the other over their interval, it passes each waypoint
/// at rest at its time, stays between the two (the profile is monotone), and holds the
/// first before the first time and the last after the last.
#[test]
fn waypoints_are_moves_from_one_to_the_next() {
    let times = vec![0.2, 0.5, 1.1, 1.4];
    let q = vec![
        Vector3::new(0.1, -0.4, 1.2),
        Vector3::new(-0.3, 0.5, 0.7),
        Vector3::new(0.2, 0.1, 1.5),
        Vector3::new(0.0, -0.2, 0.9),
    ];
    let w = Reference::waypoints(times.clone(), q.clone()).unwrap();
    for i in 0..3 {
        let (t0, t1) = (times[i], times[i + 1]);
        let single = Reference::minimum_jerk_move(q[i], q[i + 1], t0, t1 - t0).unwrap();
        for f in [0.1, 0.3, 0.5, 0.8, 0.95] {
            let t = t0 + f * (t1 - t0);
            let r = w.at(t);
            assert_eq!(r, single.at(t), "segment {i}, t = {t}");
            let (lo, hi) = (q[i].inf(&q[i + 1]), q[i].sup(&q[i + 1]));
            assert!(
                r.q.iter()
                    .zip(lo.iter().zip(&hi))
                    .all(|(x, (l, h))| x > l && x < h),
                "segment {i}, t = {t}: {} not between {lo} and {hi}",
                r.q
            );
        }
    }
    for (k, t) in times.iter().enumerate() {
        let r = w.at(*t);
        assert!((r.q - q[k]).amax() < 1e-15, "waypoint {k}: {}", r.q);
        assert_eq!(r.qd.amax(), 0.0, "waypoint {k}");
    }
    for (t, held) in [(0.0, q[0]), (2.0, q[3])] {
        let r = w.at(t);
        assert!((r.q - held).amax() < 1e-15 && r.qd.amax() == 0.0 && r.qdd.amax() == 0.0);
    }
}
