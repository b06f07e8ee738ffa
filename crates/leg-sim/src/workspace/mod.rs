//! The quadruped's workspaces (`docs/model.md` §19): where a leg's foot can go and where the
//! body can stand ([`kinematic`], Eqs. 26–27, Fig. 3), where it can bear its weight
//! ([`statics`], Eqs. 28–29, Fig. 4), and Table 1's loads and displacements as requirements
//! ([`requirements`]).
//!
//! Each analysis samples a regular [`Grid`] and labels every sample with the constraint that
//! bounds it ([`Bound`]): the violated one outside the workspace, the nearest joint limit
//! inside it.

pub mod kinematic;
pub mod requirements;
pub mod statics;

use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ParallelProgressIterator, ProgressBar};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, Quadruped};
use rayon::prelude::*;
use serde::Serialize;

/// A regular grid of points: `counts[k]` points from `lower[k]` to `upper[k]` on each axis
/// (one point at the middle when `counts[k] = 1`), x fastest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// The least corner (m).
    pub lower: [f64; 3],
    /// The greatest corner (m).
    pub upper: [f64; 3],
    /// Points per axis (≥ 1).
    pub counts: [usize; 3],
}

/// The most points an analysis grid may have, and the most samples an analysis may take
/// (a robot's workspace takes its grid's points at each yaw): the one limit of the
/// workspace analyses, for the CLI and Python alike.
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// Why an analysis cannot take its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SamplesError {
    /// More samples than [`MAX_GRID_POINTS`]: grid points times yaws.
    TooMany {
        /// The grid's points.
        points: usize,
        /// The yaws.
        yaws: usize,
    },
    /// The memory of the samples could not be reserved.
    Memory {
        /// The samples.
        samples: usize,
        /// Their bytes.
        bytes: usize,
    },
}

impl std::fmt::Display for SamplesError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::TooMany { points, yaws } => write!(
                f,
                "{points} grid points at {yaws} yaws are {} samples, more than the limit of {MAX_GRID_POINTS}",
                points.saturating_mul(yaws)
            ),
            Self::Memory { samples, bytes } => write!(
                f,
                "cannot reserve the memory of {samples} samples ({bytes} bytes)"
            ),
        }
    }
}

impl std::error::Error for SamplesError {}

/// The samples of an analysis over `grid` at `yaws` yaws: their count, checked against
/// [`MAX_GRID_POINTS`] before any work or memory is spent on them.
///
/// # Errors
/// [`SamplesError::TooMany`].
pub fn sample_count(grid: &Grid, yaws: usize) -> Result<usize, SamplesError> {
    let points = grid.len();
    match points.checked_mul(yaws) {
        Some(samples) if samples <= MAX_GRID_POINTS => Ok(samples),
        _ => Err(SamplesError::TooMany { points, yaws }),
    }
}

/// `sample(i)` for every `i` in `0..total`, in order, computed in parallel into room
/// reserved fallibly up front (too little memory is an error before any work, not an abort),
/// with progress to `progress` (its length set to `total`); `Ok(None)` if `cancel` is set
/// (by another thread) before the last chunk of `chunk` samples starts: a chunk should last a
/// few milliseconds.
pub(crate) fn take_samples<T: Send>(
    total: usize,
    chunk: usize,
    progress: &ProgressBar,
    cancel: &AtomicBool,
    sample: impl Fn(usize) -> T + Sync + Send,
) -> Result<Option<Vec<T>>, SamplesError> {
    let mut samples = reserve_samples(total)?;
    progress.set_length(total as u64);
    let chunk = chunk.max(1);
    for start in (0..total).step_by(chunk) {
        if cancel.load(Ordering::Relaxed) {
            return Ok(None);
        }
        // An indexed iterator extends into the room reserved: no reallocation.
        samples.par_extend(
            (start..total.min(start.saturating_add(chunk)))
                .into_par_iter()
                .progress_with(progress.clone())
                .map(&sample),
        );
    }
    Ok(Some(samples))
}

/// An empty vector with room for `samples`, reserved fallibly: too little memory is an
/// error, not an abort.
fn reserve_samples<T>(samples: usize) -> Result<Vec<T>, SamplesError> {
    let mut out = Vec::new();
    out.try_reserve_exact(samples)
        .map_err(|_| SamplesError::Memory {
            samples,
            bytes: samples.saturating_mul(size_of::<T>()),
        })?;
    Ok(out)
}

/// Why a grid cannot be sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct GridError {
    /// What is wrong, naming the axis.
    pub message: String,
}

impl std::fmt::Display for GridError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for GridError {}

impl Grid {
    /// A grid, checked: finite corners with `lower ≤ upper`, at least one point per axis and
    /// at most [`MAX_GRID_POINTS`] in all.
    ///
    /// # Errors
    /// [`GridError`] naming the axis at fault.
    pub fn new(lower: [f64; 3], upper: [f64; 3], counts: [usize; 3]) -> Result<Self, GridError> {
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            let (lo, hi, n) = (lower[axis], upper[axis], counts[axis]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(GridError {
                    message: format!(
                        "grid axis {name}: bounds must be finite with lower <= upper, got [{lo}, {hi}]"
                    ),
                });
            }
            if n == 0 {
                return Err(GridError {
                    message: format!("grid axis {name}: needs at least one point"),
                });
            }
        }
        let total = counts.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n));
        if total.is_none_or(|t| t > MAX_GRID_POINTS) {
            return Err(GridError {
                message: format!(
                    "grid of {counts:?} points exceeds the limit of {MAX_GRID_POINTS} points"
                ),
            });
        }
        Ok(Self {
            lower,
            upper,
            counts,
        })
    }

    /// A grid centred on `centre` with half-widths `half` and `counts` points per axis.
    ///
    /// # Errors
    /// As [`Grid::new`].
    pub fn around(
        centre: Vector3<f64>,
        half: [f64; 3],
        counts: [usize; 3],
    ) -> Result<Self, GridError> {
        Self::new(
            [0, 1, 2].map(|k| centre[k] - half[k]),
            [0, 1, 2].map(|k| centre[k] + half[k]),
            counts,
        )
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.counts.iter().product()
    }

    /// Whether the grid has no points (never, once built by [`Grid::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The spacing per axis (m; 0 for a one-point axis).
    pub fn spacing(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| {
            if self.counts[k] > 1 {
                (self.upper[k] - self.lower[k]) / (self.counts[k] - 1) as f64
            } else {
                0.0
            }
        })
    }

    /// The volume each point stands for (m³; the product of the spacings of the axes with
    /// more than one point).
    pub fn cell_volume(&self) -> f64 {
        self.spacing()
            .iter()
            .zip(self.counts)
            .filter(|(_, n)| *n > 1)
            .map(|(h, _)| h)
            .product()
    }

    /// The grid indices `(i, j, k)` of point `index` (x fastest).
    pub fn indices(&self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.counts;
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// Point `index` (x fastest).
    pub fn point(&self, index: usize) -> Vector3<f64> {
        let ijk = self.indices(index);
        let h = self.spacing();
        Vector3::from([0, 1, 2].map(|k| {
            if self.counts[k] > 1 {
                self.lower[k] + h[k] * ijk[k] as f64
            } else {
                0.5 * (self.lower[k] + self.upper[k])
            }
        }))
    }

    /// Whether point `index` lies on a face of the grid's box: first or last along an axis
    /// with more than one point (a one-point axis has no faces).
    pub fn on_boundary(&self, index: usize) -> bool {
        let ijk = self.indices(index);
        (0..3).any(|k| self.counts[k] > 1 && (ijk[k] == 0 || ijk[k] + 1 == self.counts[k]))
    }

    /// The indices of the up to six neighbours of point `index` along the axes.
    pub fn neighbours(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        let ijk = self.indices(index);
        let [nx, ny, _] = self.counts;
        let stride = [1, nx, nx * ny];
        (0..3).flat_map(move |k| {
            let down = (ijk[k] > 0).then(|| index - stride[k]);
            let up = (ijk[k] + 1 < self.counts[k]).then(|| index + stride[k]);
            down.into_iter().chain(up)
        })
    }
}

/// The constraint that bounds a sample: the one it violates if it is outside the
/// workspace, the nearest joint limit (Eq. 27's least margin) if inside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Bound {
    /// A joint at (inside) or beyond (outside) its limit: `upper` or lower.
    JointLimit {
        /// The leg's name.
        leg: &'static str,
        /// Joint index, 0 to 2.
        joint: usize,
        /// The upper limit.
        upper: bool,
    },
    /// The foot is out of the leg's reach.
    Unreachable {
        /// The leg's name.
        leg: &'static str,
    },
    /// Link 2 or 3 passes through the platform.
    Platform {
        /// The leg's name.
        leg: &'static str,
    },
    /// The knee is below the ground.
    Ground {
        /// The leg's name.
        leg: &'static str,
    },
    /// The platform is below the ground.
    Body,
    /// Two adjacent feet are too close.
    Feet {
        /// One leg's name.
        leg: &'static str,
        /// The other's.
        other: &'static str,
    },
    /// The foot's speed capability is below the requirement.
    Speed {
        /// The leg's name.
        leg: &'static str,
    },
    /// The foot's acceleration capability is below the requirement.
    Acceleration {
        /// The leg's name.
        leg: &'static str,
    },
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::JointLimit { leg, joint, upper } => {
                let side = if upper { "upper" } else { "lower" };
                write!(f, "{leg} q{} {side} limit", joint + 1)
            }
            Self::Unreachable { leg } => write!(f, "{leg} out of reach"),
            Self::Platform { leg } => write!(f, "{leg} hits the platform"),
            Self::Ground { leg } => write!(f, "{leg} knee below the ground"),
            Self::Body => write!(f, "platform below the ground"),
            Self::Feet { leg, other } => write!(f, "{leg} and {other} feet too close"),
            Self::Speed { leg } => write!(f, "{leg} foot speed"),
            Self::Acceleration { leg } => write!(f, "{leg} foot acceleration"),
        }
    }
}

/// The body pose of the quadruped's nominal stance: level, centred over the origin of W,
/// at the height where the nominal stance's feet touch the ground (`z_W = 0`).
pub fn nominal_pose(quad: &Quadruped<f64>) -> BodyPose<f64> {
    let foot = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    BodyPose::level(Vector3::new(0.0, 0.0, -foot.z))
}
