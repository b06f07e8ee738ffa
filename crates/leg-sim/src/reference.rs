//! Joint references: steps (the paper's), smooth point-to-point moves, waypoints, and
//! samples given per control tick; and the one minimum-jerk profile, which the moves, the
//! waypoints and the gait path of the controllers study share.

use core::fmt;

use leg_dynamics::control::JointReference;
use leg_dynamics::nalgebra::Vector3;

/// A desired joint trajectory over time.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Hold `q` (rad) from t = 0: the paper's steps.
    Step {
        /// The commanded angles (rad).
        q: Vector3<f64>,
    },
    /// Minimum-jerk (quintic) move from `from` to `to` (rad), starting at `start` (s) and
    /// lasting `duration` (s), at rest at both ends; holds `from` before and `to` after.
    MinimumJerk {
        /// Start angles (rad).
        from: Vector3<f64>,
        /// End angles (rad).
        to: Vector3<f64>,
        /// Start time (s).
        start: f64,
        /// Duration (s), positive.
        duration: f64,
    },
    /// Minimum-jerk moves between consecutive waypoints `(t, q)` (s, rad), at rest at each;
    /// holds the first before and the last after.
    Waypoints {
        /// Strictly increasing times (s).
        t: Vec<f64>,
        /// Angles at those times (rad), as many as times.
        q: Vec<Vector3<f64>>,
    },
    /// One sample per control tick: sample `k` is the reference at `t = k / rate`, with its
    /// velocity and acceleration, so that feed-forward and computed torque get all of it.
    /// At other times the nearest sample; after the last, the last angles held at rest.
    /// Build it with [`Reference::sampled`], which checks the samples and derives the
    /// derivatives that are not given.
    Sampled {
        /// Samples per second (Hz): the loop's control rate.
        rate: f64,
        /// `q_d` per tick (rad), `M ≥ 1` samples.
        q: Vec<Vector3<f64>>,
        /// `q̇_d` per tick (rad/s), `M` samples.
        qd: Vec<Vector3<f64>>,
        /// `q̈_d` per tick (rad/s²), `M` samples.
        qdd: Vec<Vector3<f64>>,
    },
}

/// `(s, ṡ, s̈)` of the minimum-jerk profile `s = 10τ³ − 15τ⁴ + 6τ⁵` at `τ`, clamped to
/// `[0, 1]`: the fraction of a move done, and its first and second derivatives per unit
/// duration (a move of duration `T` has velocity `ṡ / T` and acceleration `s̈ / T²`).
pub fn minimum_jerk(tau: f64) -> (f64, f64, f64) {
    let tau = tau.clamp(0.0, 1.0);
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - tau) * (1.0 - tau),
        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
    )
}

fn move_between(
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    start: f64,
    duration: f64,
    t: f64,
) -> JointReference<f64> {
    // Before and after the move τ is clamped to 0 or 1, where ṡ and s̈ vanish: the
    // reference holds `from`, then `to`, at rest.
    let (s, sd, sdd) = minimum_jerk((t - start) / duration);
    let delta = to - from;
    JointReference {
        q: from + delta * s,
        qd: delta * (sd / duration),
        qdd: delta * (sdd / (duration * duration)),
    }
}

/// Why samples do not make a [`Reference::Sampled`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampledError {
    /// The rate (Hz) is not positive and finite.
    Rate {
        /// The rate given (Hz).
        rate: f64,
    },
    /// No samples of `q_d`.
    Empty,
    /// `qd` or `qdd` has another number of samples than `q`.
    Length {
        /// `"qd"` or `"qdd"`.
        name: &'static str,
        /// Its number of samples.
        len: usize,
        /// The number of samples of `q`.
        expected: usize,
    },
    /// A sample is not finite.
    NotFinite {
        /// `"q"`, `"qd"` or `"qdd"`.
        name: &'static str,
        /// The sample (tick) index.
        tick: usize,
        /// The joint, 0 to 2.
        joint: usize,
        /// The value.
        value: f64,
    },
}

impl fmt::Display for SampledError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Rate { rate } => write!(
                f,
                "the sample rate must be a positive, finite number of Hz, got {rate}"
            ),
            Self::Empty => f.write_str("a sampled reference needs at least one sample"),
            Self::Length {
                name,
                len,
                expected,
            } => write!(f, "{name} has {len} samples, q_d has {expected}"),
            Self::NotFinite {
                name,
                tick,
                joint,
                value,
            } => write!(f, "{name}[{tick}][{joint}] must be finite, got {value}"),
        }
    }
}

impl std::error::Error for SampledError {}

/// The derivative of `x` sampled every `period` (s): second-order central differences
/// inside, second-order one-sided differences at the two ends; with two samples the one
/// difference at both, with one sample zero.
fn derivative(x: &[Vector3<f64>], period: f64) -> Vec<Vector3<f64>> {
    let n = x.len();
    (0..n)
        .map(|k| match n {
            0 | 1 => Vector3::zeros(),
            2 => (x[1] - x[0]) / period,
            _ if k == 0 => (x[1] * 4.0 - x[0] * 3.0 - x[2]) / (2.0 * period),
            _ if k == n - 1 => (x[k] * 3.0 - x[k - 1] * 4.0 + x[k - 2]) / (2.0 * period),
            _ => (x[k + 1] - x[k - 1]) / (2.0 * period),
        })
        .collect()
}

/// The second derivative of `x` sampled every `period` (s): `(x₊ − 2x + x₋) / T²` inside,
/// the nearest inside value at the two ends; zero with fewer than three samples.
fn second_derivative(x: &[Vector3<f64>], period: f64) -> Vec<Vector3<f64>> {
    let n = x.len();
    (0..n)
        .map(|k| {
            if n < 3 {
                return Vector3::zeros();
            }
            let k = k.clamp(1, n - 2);
            (x[k + 1] - x[k] * 2.0 + x[k - 1]) / (period * period)
        })
        .collect()
}

/// A reference that cannot be built: what is wrong, with the offending numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ReferenceError {
    /// `what[joint]` (an angle, rad) is NaN or infinite.
    NotFiniteAngle {
        /// The argument: `q`, `from` or `to`.
        what: &'static str,
        /// The waypoint, for waypoints.
        waypoint: Option<usize>,
        /// Joint, 0 to 2.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A time (s) that is NaN or infinite: `start`, or waypoint `index`'s.
    NotFiniteTime {
        /// `start` or `t`.
        what: &'static str,
        /// The waypoint, for waypoints.
        waypoint: Option<usize>,
        /// The value.
        value: f64,
    },
    /// A move's duration (s) that is not positive and finite.
    Duration {
        /// The value.
        value: f64,
    },
    /// Waypoint times that do not increase strictly: `t[index] ≤ t[index − 1]`.
    NotIncreasing {
        /// The waypoint.
        index: usize,
        /// Its time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// Waypoint times so far apart that the segment's duration `t[index] − t[index − 1]`
    /// overflows: the move between them could not be interpolated.
    TimesTooFarApart {
        /// The waypoint.
        index: usize,
        /// Its time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// No waypoints.
    NoWaypoints,
    /// Unequal numbers of waypoint times and angles.
    WaypointCounts {
        /// Times.
        times: usize,
        /// Angle triples.
        angles: usize,
    },
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFiniteAngle {
                what,
                waypoint: Some(k),
                joint,
                value,
            } => write!(f, "{what}[{k}][{joint}] must be finite (rad), got {value}"),
            Self::NotFiniteAngle {
                what,
                waypoint: None,
                joint,
                value,
            } => write!(f, "{what}[{joint}] must be finite (rad), got {value}"),
            Self::NotFiniteTime {
                what,
                waypoint: Some(k),
                value,
            } => write!(f, "{what}[{k}] must be finite (s), got {value}"),
            Self::NotFiniteTime {
                what,
                waypoint: None,
                value,
            } => write!(f, "{what} must be finite (s), got {value}"),
            Self::Duration { value } => {
                write!(f, "duration must be positive and finite (s), got {value}")
            }
            Self::NotIncreasing { index, t, previous } => write!(
                f,
                "t[{index}] = {t} must be after t[{}] = {previous}: waypoint times increase strictly",
                index - 1
            ),
            Self::TimesTooFarApart { index, t, previous } => write!(
                f,
                "t[{index}] = {} is too far after t[{}] = {}: their difference overflows",
                crate::Shown(t),
                index - 1,
                crate::Shown(previous)
            ),
            Self::NoWaypoints => f.write_str("waypoints need at least one (t, q)"),
            Self::WaypointCounts { times, angles } => write!(
                f,
                "waypoints need as many angle triples as times, got {angles} and {times}"
            ),
        }
    }
}

impl std::error::Error for ReferenceError {}

fn finite_angles(
    what: &'static str,
    waypoint: Option<usize>,
    q: &Vector3<f64>,
) -> Result<(), ReferenceError> {
    match q.iter().position(|v| !v.is_finite()) {
        Some(joint) => Err(ReferenceError::NotFiniteAngle {
            what,
            waypoint,
            joint,
            value: q[joint],
        }),
        None => Ok(()),
    }
}

impl Reference {
    /// Hold `q` (rad) from t = 0, checked finite.
    ///
    /// # Errors
    /// [`ReferenceError::NotFiniteAngle`].
    pub fn step(q: Vector3<f64>) -> Result<Self, ReferenceError> {
        finite_angles("q", None, &q)?;
        Ok(Self::Step { q })
    }

    /// The minimum-jerk move from `from` to `to` (rad) starting at `start` (s) and lasting
    /// `duration` (s), checked: finite angles and start, a positive finite duration.
    ///
    /// # Errors
    /// [`ReferenceError::NotFiniteAngle`], [`ReferenceError::NotFiniteTime`],
    /// [`ReferenceError::Duration`].
    pub fn minimum_jerk_move(
        from: Vector3<f64>,
        to: Vector3<f64>,
        start: f64,
        duration: f64,
    ) -> Result<Self, ReferenceError> {
        finite_angles("from", None, &from)?;
        finite_angles("to", None, &to)?;
        if !start.is_finite() {
            return Err(ReferenceError::NotFiniteTime {
                what: "start",
                waypoint: None,
                value: start,
            });
        }
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(ReferenceError::Duration { value: duration });
        }
        Ok(Self::MinimumJerk {
            from,
            to,
            start,
            duration,
        })
    }

    /// Minimum-jerk moves through the waypoints `(t[k], q[k])` (s, rad), checked: at least
    /// one, as many angles as times, finite, times strictly increasing and each segment's
    /// duration finite.
    ///
    /// # Errors
    /// [`ReferenceError::NoWaypoints`], [`ReferenceError::WaypointCounts`],
    /// [`ReferenceError::NotFiniteTime`], [`ReferenceError::NotFiniteAngle`],
    /// [`ReferenceError::NotIncreasing`], [`ReferenceError::TimesTooFarApart`].
    pub fn waypoints(t: Vec<f64>, q: Vec<Vector3<f64>>) -> Result<Self, ReferenceError> {
        if t.len() != q.len() {
            return Err(ReferenceError::WaypointCounts {
                times: t.len(),
                angles: q.len(),
            });
        }
        if t.is_empty() {
            return Err(ReferenceError::NoWaypoints);
        }
        for (index, (&time, angles)) in t.iter().zip(&q).enumerate() {
            if !time.is_finite() {
                return Err(ReferenceError::NotFiniteTime {
                    what: "t",
                    waypoint: Some(index),
                    value: time,
                });
            }
            finite_angles("q", Some(index), angles)?;
            if index > 0 && !(time > t[index - 1]) {
                return Err(ReferenceError::NotIncreasing {
                    index,
                    t: time,
                    previous: t[index - 1],
                });
            }
            // An infinite duration would hold the earlier angles for the whole segment.
            if index > 0 && !(time - t[index - 1]).is_finite() {
                return Err(ReferenceError::TimesTooFarApart {
                    index,
                    t: time,
                    previous: t[index - 1],
                });
            }
        }
        Ok(Self::Waypoints { t, q })
    }

    /// A reference sampled at every control tick of a loop at `rate` (Hz): `q` (rad) per
    /// tick, and optionally `qd` (rad/s) and `qdd` (rad/s²), as many samples each.
    ///
    /// What is not given is derived from the samples by finite differences of step
    /// `T = 1 / rate`: `q̇_d` from `q_d` by second-order central differences
    /// `(q_{k+1} − q_{k−1}) / 2T`, second-order one-sided ones at the ends; `q̈_d` from the
    /// given `q̇_d` by the same rule, or else from `q_d` by `(q_{k+1} − 2q_k + q_{k−1}) / T²`,
    /// the ends taking their neighbour's value. Both errors are `O(T²)` inside for a smooth
    /// trajectory (`O(T)` for `q̈_d` at the ends); a step in the samples becomes a spike of
    /// velocity and acceleration, so give a smooth trajectory, or `qd` and `qdd` as zeros
    /// for a held one.
    ///
    /// # Errors
    /// [`SampledError`] for a rate that is not positive and finite, no samples, lengths that
    /// differ, or a value that is not finite.
    pub fn sampled(
        rate: f64,
        q: Vec<Vector3<f64>>,
        qd: Option<Vec<Vector3<f64>>>,
        qdd: Option<Vec<Vector3<f64>>>,
    ) -> Result<Self, SampledError> {
        if !(rate > 0.0 && rate.is_finite()) {
            return Err(SampledError::Rate { rate });
        }
        if q.is_empty() {
            return Err(SampledError::Empty);
        }
        let period = 1.0 / rate;
        let check = |name: &'static str, x: &[Vector3<f64>]| {
            if x.len() != q.len() {
                return Err(SampledError::Length {
                    name,
                    len: x.len(),
                    expected: q.len(),
                });
            }
            for (tick, v) in x.iter().enumerate() {
                if let Some(joint) = v.iter().position(|x| !x.is_finite()) {
                    let value = v[joint];
                    return Err(SampledError::NotFinite {
                        name,
                        tick,
                        joint,
                        value,
                    });
                }
            }
            Ok(())
        };
        check("q", &q)?;
        let qdd = match (qdd, &qd) {
            (Some(qdd), _) => qdd,
            (None, Some(qd)) => derivative(qd, period),
            (None, None) => second_derivative(&q, period),
        };
        let qd = qd.unwrap_or_else(|| derivative(&q, period));
        check("qd", &qd)?;
        check("qdd", &qdd)?;
        Ok(Self::Sampled { rate, q, qd, qdd })
    }

    /// The reference at time `t` (s).
    pub fn at(&self, t: f64) -> JointReference<f64> {
        match self {
            Self::Step { q } => JointReference::hold(*q),
            Self::MinimumJerk {
                from,
                to,
                start,
                duration,
            } => move_between(from, to, *start, *duration, t),
            Self::Waypoints { t: times, q } => {
                let segment = times.windows(2).position(|w| t < w[1]);
                match (segment, q.first(), q.last()) {
                    (_, None, _) | (_, _, None) => JointReference::hold(Vector3::zeros()),
                    (Some(i), _, _) => {
                        move_between(&q[i], &q[i + 1], times[i], times[i + 1] - times[i], t)
                    }
                    (None, _, Some(last)) => JointReference::hold(*last),
                }
            }
            Self::Sampled { rate, q, qd, qdd } => {
                // A float-to-integer cast saturates: NaN and negative times give sample 0.
                let k = (t * rate).round() as usize;
                match (q.get(k), qd.get(k), qdd.get(k)) {
                    (Some(&q), Some(&qd), Some(&qdd)) => JointReference { q, qd, qdd },
                    _ => JointReference::hold(q.last().copied().unwrap_or_else(Vector3::zeros)),
                }
            }
        }
    }
}
