//! What `leg-sim workspace` samples and writes (`docs/model.md` §19): the grids it samples,
//! the JSON document that sums up its analyses, and the CSV files with one row per sample.
//!
//! Files, written all or nothing into one folder by [`write_workspace`]:
//!
//! - `workspace.json`: [`WorkspaceSummary`] (the settings, the preset's limits, Table 1's
//!   report and its Monte Carlo, each workspace's grid, volume, frontier and whether the grid
//!   encloses it, the static workspace's share inside per stance set);
//! - `robot_workspace.csv`, `leg_workspace.csv`: `x_m, y_m, z_m, yaw_deg, inside, bound,
//!   bound_kind, margin_rad` per sample (the body's position in W, or the foot's in H);
//! - `static_workspace.csv`: `x_m, y_m, z_m, reachable`, then per stance set of [`STANCES`] a
//!   `margin_<stance>` column (the largest factor on the weight held), a `binding_<stance>`
//!   column (constraints joined with `;`), a `held_<stance>` column (the actual weight held:
//!   inside), a `least_<stance>` column (the least factor held) and a
//!   `least_binding_<stance>` column;
//! - `requirements.csv`: `name, pass, margin, unit, detail` per requirement;
//! - `summary.md`: [`markdown::workspace`] of the summary.
//!
//! Numbers are written in Rust's shortest form that reads back to the same `f64`; a margin
//! that does not exist (outside a workspace, a failed requirement, no load held) is an empty
//! cell, an unbounded one `inf`.

use std::path::Path;

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{LegId, Quadruped, QuadrupedParams};
use serde::Serialize;

use super::{Staging, WriteError, markdown, write_atomically, write_json, write_text};
use crate::forces::ConeModel;
use crate::workspace::kinematic::{REQUIRED_ACCELERATION, REQUIRED_SPEED, Workspace};
use crate::workspace::requirements::{RequirementsMonteCarlo, Table1Report};
use crate::workspace::statics::{STANCES, StaticSample};
use crate::workspace::{Bound, Grid, GridError, nominal_pose};

/// The least corner of the body positions of the robot's workspace (m, in W): it encloses
/// the preset's workspace.
pub const BODY_LOWER: [f64; 3] = [-0.15, -0.15, -0.26];

/// The greatest corner of the body positions of the robot's workspace (m, in W).
pub const BODY_UPPER: [f64; 3] = [0.15, 0.15, 0.02];

/// The body yaws of the robot's workspace (deg).
pub const YAWS_DEG: [f64; 3] = [-15.0, 0.0, 15.0];

/// Half the side of the box of foot positions of a leg's workspace, around the nominal
/// stance's foot (m, in H).
pub const FOOT_HALF: f64 = 0.25;

/// The leg whose own workspace is sampled: the four are identical up to their mounting.
pub const LEG: LegId = LegId::FR;

/// The robot's workspace grid: `points` per axis over [`BODY_LOWER`]..[`BODY_UPPER`].
///
/// # Errors
/// [`GridError`] for no point or too many.
pub fn robot_grid(points: usize) -> Result<Grid, GridError> {
    Grid::new(BODY_LOWER, BODY_UPPER, [points; 3])
}

/// A leg's workspace grid: `points` per axis over ± [`FOOT_HALF`] around the nominal
/// stance's foot in H.
///
/// # Errors
/// [`GridError`] for no point or too many.
pub fn leg_grid(quad: &Quadruped<f64>, points: usize) -> Result<Grid, GridError> {
    let foot = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    Grid::around(foot, [FOOT_HALF; 3], [points; 3])
}

/// The static workspace's grid: `points` × `points` body positions over the robot grid's
/// x and y range, at the nominal pose's height ([`nominal_pose`]).
///
/// # Errors
/// [`GridError`] for no point or too many.
pub fn static_grid(quad: &Quadruped<f64>, points: usize) -> Result<Grid, GridError> {
    let z = nominal_pose(quad).position.z;
    Grid::new(
        [BODY_LOWER[0], BODY_LOWER[1], z],
        [BODY_UPPER[0], BODY_UPPER[1], z],
        [points, points, 1],
    )
}

/// The yaws of [`YAWS_DEG`] in radians.
pub fn yaws() -> Vec<f64> {
    YAWS_DEG.iter().map(|d| d.to_radians()).collect()
}

/// What the command was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settings {
    /// Points per axis of the robot's and the leg's workspace.
    pub points: usize,
    /// Points per axis (x and y) of the static workspace.
    pub static_points: usize,
    /// Designs of the Table 1 Monte Carlo.
    pub samples: usize,
    /// Its seed.
    pub seed: u64,
    /// The friction cone of the static workspace.
    #[serde(serialize_with = "serialize_cone")]
    pub cone: ConeModel,
}

fn serialize_cone<S: serde::Serializer>(cone: &ConeModel, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Cone {
        model: &'static str,
        faces: Option<usize>,
    }
    match *cone {
        ConeModel::Exact => Cone {
            model: "exact",
            faces: None,
        },
        ConeModel::Pyramid(faces) => Cone {
            model: "pyramid",
            faces: Some(faces),
        },
    }
    .serialize(s)
}

/// `"exact"` or `"pyramid of N faces"`.
pub fn describe_cone(cone: ConeModel) -> String {
    match cone {
        ConeModel::Exact => "exact".into(),
        ConeModel::Pyramid(faces) => format!("pyramid of {faces} faces"),
    }
}

/// Everything `leg-sim workspace` computes.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceRun {
    /// What it was asked for.
    pub settings: Settings,
    /// The quadruped analysed.
    pub params: QuadrupedParams<f64>,
    /// Table 1's requirements on it.
    pub requirements: Table1Report,
    /// The Table 1 Monte Carlo around it.
    pub monte_carlo: RequirementsMonteCarlo,
    /// The robot's kinematic workspace (body positions in W, per yaw).
    pub robot: Workspace,
    /// [`LEG`]'s kinematic workspace (foot positions in H).
    pub leg: Workspace,
    /// The static workspace's grid.
    pub static_grid: Grid,
    /// The static workspace, one sample per point of `static_grid`.
    pub statics: Vec<StaticSample>,
}

/// The preset's parameters that bound the workspaces and the requirements.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Torque limit per joint (N m).
    pub torque_limit_nm: [f64; 3],
    /// Lower joint limits (deg).
    pub joint_lower_deg: [f64; 3],
    /// Upper joint limits (deg).
    pub joint_upper_deg: [f64; 3],
    /// Joint speed limits (rad/s).
    pub joint_speed_limit_rad_s: [f64; 3],
    /// Foot–ground friction coefficient.
    pub mu: f64,
    /// Least normal force of a stance foot (N).
    pub normal_min_n: f64,
    /// Largest normal force of a stance foot (N; `null` for none).
    pub normal_max_n: f64,
    /// The foot speed a leg's workspace requires in every direction (m/s).
    pub required_speed_m_s: f64,
    /// The foot acceleration a leg's workspace requires in every direction (m/s²).
    pub required_acceleration_m_s2: f64,
}

impl Limits {
    /// The limits of `params`.
    pub fn of(params: &QuadrupedParams<f64>) -> Self {
        let array = |v: &Vector3<f64>| [v.x, v.y, v.z];
        let deg = |v: &Vector3<f64>| [v.x, v.y, v.z].map(degrees);
        Self {
            torque_limit_nm: array(&params.leg.torque_limit),
            joint_lower_deg: deg(&params.leg.joint_lower),
            joint_upper_deg: deg(&params.leg.joint_upper),
            joint_speed_limit_rad_s: array(&params.joint_speed_limit),
            mu: params.mu,
            normal_min_n: params.normal_min,
            normal_max_n: params.normal_max,
            required_speed_m_s: REQUIRED_SPEED,
            required_acceleration_m_s2: REQUIRED_ACCELERATION,
        }
    }
}

/// One yaw of a kinematic workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YawSummary {
    /// The body's yaw (deg).
    pub yaw_deg: f64,
    /// Samples inside.
    pub inside: usize,
    /// The volume (m³): inside samples times the grid's cell volume.
    pub volume_m3: f64,
    /// Inside samples with a neighbour outside.
    pub frontier: usize,
    /// An inside sample lies on the grid's boundary: the grid does not enclose the
    /// workspace, whose volume is then a lower bound.
    pub touches_boundary: bool,
}

/// A kinematic workspace in short.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicSummary {
    /// What is sampled: `"body position in W"` or `"FR foot position in H"`.
    pub sampled: String,
    /// The grid.
    pub grid: Grid,
    /// Per yaw.
    pub yaws: Vec<YawSummary>,
}

impl KinematicSummary {
    /// The summary of `workspace`, whose samples are `sampled`.
    pub fn of(workspace: &Workspace, sampled: impl Into<String>) -> Self {
        Self {
            sampled: sampled.into(),
            grid: workspace.grid,
            yaws: (0..workspace.yaws.len())
                .map(|k| YawSummary {
                    yaw_deg: degrees(workspace.yaws[k]),
                    inside: workspace.at_yaw(k).iter().filter(|s| s.inside).count(),
                    volume_m3: workspace.volume(k),
                    frontier: workspace.frontier(k).len(),
                    touches_boundary: workspace.touches_boundary(k),
                })
                .collect(),
        }
    }
}

/// One stance set of the static workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StanceSummary {
    /// The stance set (`"all"`, `"no FR"`, …).
    pub stance: &'static str,
    /// Positions inside: the actual weight held (the factor 1 between the least factor held
    /// and the load margin).
    pub inside: usize,
    /// Their share of all the grid's positions (0 to 1).
    pub inside_share: f64,
    /// A position inside lies on the grid's boundary (the share is then a lower bound).
    pub touches_boundary: bool,
}

/// The static workspace in short.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticSummary {
    /// The grid of body positions (level body, in W).
    pub grid: Grid,
    /// Positions inside the robot's kinematic workspace.
    pub reachable: usize,
    /// Their share of all positions (0 to 1).
    pub reachable_share: f64,
    /// Per stance set of [`STANCES`].
    pub stances: Vec<StanceSummary>,
}

impl StaticSummary {
    /// The summary of `samples`, one per point of `grid`.
    pub fn of(grid: &Grid, samples: &[StaticSample]) -> Self {
        let share = |count: usize| count as f64 / samples.len().max(1) as f64;
        let reachable = samples.iter().filter(|s| s.reachable).count();
        let stances = STANCES
            .iter()
            .enumerate()
            .map(|(k, (stance, _))| {
                let inside: Vec<usize> = (0..samples.len())
                    .filter(|&i| is_statically_inside(&samples[i], k))
                    .collect();
                StanceSummary {
                    stance,
                    inside: inside.len(),
                    inside_share: share(inside.len()),
                    touches_boundary: inside.iter().any(|&i| grid.on_boundary(i)),
                }
            })
            .collect();
        Self {
            grid: *grid,
            reachable,
            reachable_share: share(reachable),
            stances,
        }
    }
}

/// Sample `sample` is inside the static workspace of stance set `stance`: its feet hold the
/// actual weight (not merely some load at least as large: a least normal force can make a
/// lighter one infeasible).
pub fn is_statically_inside(sample: &StaticSample, stance: usize) -> bool {
    sample.held.get(stance).copied().unwrap_or(false)
}

/// `workspace.json`: the analyses of `leg-sim workspace` in short.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorkspaceSummary {
    /// What the command was asked for.
    pub settings: Settings,
    /// The preset's limits.
    pub limits: Limits,
    /// Table 1's requirements (FR; the four legs are identical).
    pub requirements: Table1Report,
    /// The Table 1 Monte Carlo.
    pub monte_carlo: RequirementsMonteCarlo,
    /// The robot's kinematic workspace.
    pub robot: KinematicSummary,
    /// [`LEG`]'s kinematic workspace.
    pub leg: KinematicSummary,
    /// The static workspace.
    pub statics: StaticSummary,
}

impl WorkspaceSummary {
    /// The summary of `run`.
    pub fn of(run: &WorkspaceRun) -> Self {
        Self {
            settings: run.settings,
            limits: Limits::of(&run.params),
            requirements: run.requirements.clone(),
            monte_carlo: run.monte_carlo.clone(),
            robot: KinematicSummary::of(&run.robot, "body position in W"),
            leg: KinematicSummary::of(&run.leg, format!("{} foot position in H", LEG.name())),
            statics: StaticSummary::of(&run.static_grid, &run.statics),
        }
    }
}

/// `rad` in degrees, rounded to 10⁻⁹ so that whole degrees (the yaws of [`YAWS_DEG`], the
/// preset's joint limits) read back as written.
fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// A number in its shortest exact form; NaN (no value) as an empty cell.
fn number(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        x.to_string()
    }
}

/// The `kind` that `workspace.json` gives `bound` (its serde tag).
pub fn bound_kind(bound: &Bound) -> &'static str {
    match bound {
        Bound::JointLimit { .. } => "joint_limit",
        Bound::Unreachable { .. } => "unreachable",
        Bound::Platform { .. } => "platform",
        Bound::Ground { .. } => "ground",
        Bound::Body => "body",
        Bound::Feet { .. } => "feet",
        Bound::Speed { .. } => "speed",
        Bound::Acceleration { .. } => "acceleration",
    }
}

/// The column name of stance set `name`: `"no FR"` → `"no_FR"`.
pub fn stance_column(name: &str) -> String {
    name.replace(' ', "_")
}

/// Writes `header` and then `rows` as CSV to `path` (all or nothing).
fn write_records(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = Vec<String>>,
) -> Result<(), WriteError> {
    write_atomically(path, |file| {
        let fail = |e: ::csv::Error| WriteError::new(path, e);
        let mut w = ::csv::Writer::from_writer(file);
        w.write_record(header).map_err(fail)?;
        for row in rows {
            w.write_record(&row).map_err(fail)?;
        }
        w.flush().map_err(|e| WriteError::new(path, e))
    })
}

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(ToString::to_string).collect()
}

/// Writes a kinematic workspace: `x_m, y_m, z_m, yaw_deg, inside, bound, bound_kind,
/// margin_rad`, one row per sample, yaw by yaw, x fastest.
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_kinematic_csv(path: &Path, workspace: &Workspace) -> Result<(), WriteError> {
    let header = strings(&[
        "x_m",
        "y_m",
        "z_m",
        "yaw_deg",
        "inside",
        "bound",
        "bound_kind",
        "margin_rad",
    ]);
    let rows = workspace.samples.iter().map(|s| {
        let [x, y, z] = s.position;
        vec![
            number(x),
            number(y),
            number(z),
            number(degrees(s.yaw)),
            s.inside.to_string(),
            s.bound.to_string(),
            bound_kind(&s.bound).to_string(),
            number(s.margin),
        ]
    });
    write_records(path, &header, rows)
}

/// Writes the static workspace: `x_m, y_m, z_m, reachable`, then `margin_<stance>` per
/// stance set (the load margin; empty where none can be held), `binding_<stance>` per
/// stance set (the binding constraints joined with `;`), `held_<stance>` (the actual weight
/// held), `least_<stance>` (the least factor held; empty where none) and
/// `least_binding_<stance>` (the constraints binding there).
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_static_csv(path: &Path, samples: &[StaticSample]) -> Result<(), WriteError> {
    let mut header = strings(&["x_m", "y_m", "z_m", "reachable"]);
    header.extend(
        STANCES
            .iter()
            .map(|(name, _)| format!("margin_{}", stance_column(name))),
    );
    for prefix in ["binding", "held", "least", "least_binding"] {
        header.extend(
            STANCES
                .iter()
                .map(|(name, _)| format!("{prefix}_{}", stance_column(name))),
        );
    }
    let joined = |b: &[Vec<String>], k: usize| b.get(k).map_or(String::new(), |b| b.join(";"));
    let rows = samples.iter().map(move |s| {
        let [x, y, z] = s.position;
        let mut row = vec![number(x), number(y), number(z), s.reachable.to_string()];
        row.extend(
            (0..STANCES.len())
                .map(|k| number(s.margins.get(k).copied().flatten().unwrap_or(f64::NAN))),
        );
        row.extend((0..STANCES.len()).map(|k| joined(&s.binding, k)));
        row.extend((0..STANCES.len()).map(|k| is_statically_inside(s, k).to_string()));
        row.extend(
            (0..STANCES.len())
                .map(|k| number(s.least_loads.get(k).copied().flatten().unwrap_or(f64::NAN))),
        );
        row.extend((0..STANCES.len()).map(|k| joined(&s.least_binding, k)));
        row
    });
    write_records(path, &header, rows)
}

/// Writes Table 1's report: `name, pass, margin, unit, detail`, one row per requirement
/// (an empty margin where the requirement could not be evaluated).
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_requirements_csv(path: &Path, report: &Table1Report) -> Result<(), WriteError> {
    let header = strings(&["name", "pass", "margin", "unit", "detail"]);
    let rows = report.requirements.iter().map(|r| {
        vec![
            r.name.to_string(),
            r.pass.to_string(),
            number(r.margin),
            r.unit.to_string(),
            r.detail.clone(),
        ]
    });
    write_records(path, &header, rows)
}

/// Writes every file of `leg-sim workspace` (module docs) into `dir` (created if missing),
/// all or nothing.
///
/// # Errors
/// The first file that could not be written.
pub fn write_workspace(
    dir: &Path,
    run: &WorkspaceRun,
    summary: &WorkspaceSummary,
) -> Result<(), WriteError> {
    let out = Staging::new(dir)?;
    write_json(&out.path("workspace.json"), summary)?;
    write_kinematic_csv(&out.path("robot_workspace.csv"), &run.robot)?;
    write_kinematic_csv(&out.path("leg_workspace.csv"), &run.leg)?;
    write_static_csv(&out.path("static_workspace.csv"), &run.statics)?;
    write_requirements_csv(&out.path("requirements.csv"), &run.requirements)?;
    write_text(&out.path("summary.md"), &markdown::workspace(summary))?;
    out.commit()
}
