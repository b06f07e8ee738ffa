//! Joint references: steps (the paper's), smooth point-to-point moves, and waypoints.

use std::path::Path;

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
        /// Angles at those times (rad).
        q: Vec<Vector3<f64>>,
    },
}

/// `(s, ṡ, s̈)` of the minimum-jerk profile `s = 10τ³ − 15τ⁴ + 6τ⁵` at `τ ∈ [0, 1]`, per unit
/// duration.
fn minimum_jerk(tau: f64) -> (f64, f64, f64) {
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
    let (s, sd, sdd) = minimum_jerk((t - start) / duration);
    let delta = to - from;
    let inside = t > start && t < start + duration;
    JointReference {
        q: from + delta * s,
        qd: if inside {
            delta * (sd / duration)
        } else {
            Vector3::zeros()
        },
        qdd: if inside {
            delta * (sdd / (duration * duration))
        } else {
            Vector3::zeros()
        },
    }
}

impl Reference {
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
        }
    }

    /// Waypoints from a CSV file with the header `t_s,q1_deg,q2_deg,q3_deg` (degrees, as the
    /// paper states angles), times strictly increasing.
    ///
    /// # Errors
    /// A message naming the file, the line and what is wrong with it.
    pub fn waypoints_from_csv(path: &Path) -> Result<Self, String> {
        let name = path.display();
        let mut reader = csv::Reader::from_path(path)
            .map_err(|e| format!("cannot read waypoints {name}: {e}"))?;
        let header = reader
            .headers()
            .map_err(|e| format!("{name}: {e}"))?
            .clone();
        let expected = ["t_s", "q1_deg", "q2_deg", "q3_deg"];
        if header.iter().map(str::trim).ne(expected) {
            return Err(format!(
                "{name}: header must be {}, got {}",
                expected.join(","),
                header.iter().collect::<Vec<_>>().join(",")
            ));
        }
        let (mut t, mut q) = (Vec::new(), Vec::new());
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| format!("{name}: line {line}: {e}"))?;
            let values: Vec<f64> = record
                .iter()
                .map(|v| v.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
                .collect::<Option<_>>()
                .ok_or_else(|| {
                    format!("{name}: line {line}: every value must be a finite number")
                })?;
            if let Some(&previous) = t.last() {
                if !(values[0] > previous) {
                    return Err(format!(
                        "{name}: line {line}: time {} does not increase",
                        values[0]
                    ));
                }
            }
            t.push(values[0]);
            q.push(Vector3::new(
                values[1].to_radians(),
                values[2].to_radians(),
                values[3].to_radians(),
            ));
        }
        if t.is_empty() {
            return Err(format!("{name}: no waypoints"));
        }
        Ok(Self::Waypoints { t, q })
    }
}
