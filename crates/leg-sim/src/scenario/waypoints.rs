//! Waypoints from a CSV file: the `reference.file` of a `waypoints` scenario.

use core::fmt;
use std::path::Path;

use leg_dynamics::nalgebra::Vector3;

use crate::Shown;
use crate::reference::{Reference, ReferenceError};

/// The header a waypoint file must have: time (s) and the three angles (deg).
pub const WAYPOINT_HEADER: [&str; 4] = ["t_s", "q1_deg", "q2_deg", "q3_deg"];

/// What is wrong with a waypoint file.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WaypointsError {
    /// The file cannot be read or is not CSV.
    Read {
        /// The reason.
        reason: String,
    },
    /// The header is not [`WAYPOINT_HEADER`].
    Header {
        /// The header found, comma-separated.
        found: String,
    },
    /// A row is not four finite numbers.
    Row {
        /// Line in the file (the header is line 1).
        line: usize,
    },
    /// A time does not increase.
    NotIncreasing {
        /// Line in the file.
        line: usize,
        /// The time (s).
        t: f64,
    },
    /// A time so far after the one before that their difference overflows.
    TimesTooFarApart {
        /// Line in the file.
        line: usize,
        /// The time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// An angle beyond ±[`super::MAX_ANGLE_DEG`], the state's envelope.
    AngleOutOfRange {
        /// Line in the file.
        line: usize,
        /// The joint, 0 to 2 (`q1_deg` to `q3_deg`).
        joint: usize,
        /// The angle (deg).
        value: f64,
        /// The largest magnitude allowed (deg).
        limit: f64,
    },
    /// No rows.
    Empty,
}

impl fmt::Display for WaypointsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { reason } => write!(f, "cannot read waypoints: {reason}"),
            Self::Header { found } => write!(
                f,
                "header must be {}, got {found}",
                WAYPOINT_HEADER.join(",")
            ),
            Self::Row { line } => write!(f, "line {line}: every value must be a finite number"),
            Self::NotIncreasing { line, t } => write!(f, "line {line}: time {t} does not increase"),
            Self::TimesTooFarApart { line, t, previous } => write!(
                f,
                "line {line}: time {} is too far after {}: their difference overflows",
                Shown(*t),
                Shown(*previous)
            ),
            Self::AngleOutOfRange {
                line,
                joint,
                value,
                limit,
            } => write!(
                f,
                "line {line}: q{}_deg = {} is beyond ±{limit}",
                joint + 1,
                Shown(*value)
            ),
            Self::Empty => f.write_str("no waypoints"),
        }
    }
}

impl std::error::Error for WaypointsError {}

/// A [`Reference::Waypoints`] from a CSV file with the header [`WAYPOINT_HEADER`]
/// (degrees, as the paper states angles), times strictly increasing.
///
/// # Errors
/// [`WaypointsError`], naming the line where it applies.
pub fn waypoints_from_csv(path: &Path) -> Result<Reference, WaypointsError> {
    let read = |e: csv::Error| WaypointsError::Read {
        reason: e.to_string(),
    };
    let mut reader = csv::Reader::from_path(path).map_err(read)?;
    let header = reader.headers().map_err(read)?.clone();
    if header.iter().map(str::trim).ne(WAYPOINT_HEADER) {
        return Err(WaypointsError::Header {
            found: header.iter().collect::<Vec<_>>().join(","),
        });
    }
    let (mut t, mut q) = (Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let values: Vec<f64> = record
            .map_err(read)?
            .iter()
            .map(|v| v.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .ok_or(WaypointsError::Row { line })?;
        if let Some(joint) = values[1..].iter().position(|&v| super::beyond_envelope(v)) {
            return Err(WaypointsError::AngleOutOfRange {
                line,
                joint,
                value: values[joint + 1],
                limit: super::MAX_ANGLE_DEG,
            });
        }
        t.push(values[0]);
        q.push(Vector3::new(
            values[1].to_radians(),
            values[2].to_radians(),
            values[3].to_radians(),
        ));
    }
    // The reference's own checks; the rows are finite already.
    Reference::waypoints(t, q).map_err(|e| match e {
        ReferenceError::NotIncreasing { index, t, .. } => {
            WaypointsError::NotIncreasing { line: index + 2, t }
        }
        ReferenceError::TimesTooFarApart { index, t, previous } => {
            WaypointsError::TimesTooFarApart {
                line: index + 2,
                t,
                previous,
            }
        }
        ReferenceError::NoWaypoints => WaypointsError::Empty,
        other => WaypointsError::Read {
            reason: other.to_string(),
        },
    })
}
