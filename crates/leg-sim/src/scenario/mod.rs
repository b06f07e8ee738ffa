//! Scenarios: a leg, a controller, a loop, a reference and an initial state, read from TOML
//! into a checked, runnable [`Scenario`].
//!
//! ```toml
//! duration = 2.0                 # s
//! plant = "full"                 # full | simplified
//!
//! [leg]                          # LegParams' own schema: a missing key is the paper's leg
//! preset = "paper"               # optional; the one preset
//! m2 = 0.95
//! torque_limit = [5.0, 5.0, 3.0]
//!
//! [controller]
//! kind = "pd"                    # pd | pd_gravity | feedforward | computed_torque
//!                                # kp, kd default to ControllerKind::default_gains
//! model = "full"                 # the controller's internal model: full | simplified
//! kp = [30.0, 30.0, 10.0]
//! kd = [0.7, 0.7, 0.12]
//!
//! [loop]
//! rate_hz = 1000.0
//! integrator = "rk4"             # rk4 | semi_implicit_euler | dormand_prince
//! substeps = 10                  # rk4 and semi_implicit_euler
//! # rtol = 1e-10; atol = 1e-12   # dormand_prince: each at least f64::EPSILON
//!
//! [initial]
//! settled = true                 # at rest where the controller holds the first reference
//! # q_deg = [0.0, 0.0, 90.0]     # or explicitly, with qd (rad/s)
//!
//! [reference]
//! kind = "step"                  # step | minimum_jerk | waypoints
//! q_deg = [45.0, 0.0, 90.0]
//!
//! [[foot_force]]                 # piecewise constant, N in H
//! t = 0.5
//! force = [0.0, 0.0, -20.0]
//!
//! [ground]                       # optional: a plane the foot touches (docs/model.md §22)
//! depth = 0.16                   # m below the hip, along the normal (required)
//! # normal = [0.0, 0.0, 1.0]     # into the ground, in H
//! # stiffness = 1e5              # N/m;  damping = 400.0 N s/m
//! # friction = 0.5               # μ;    slip_speed = 0.01 m/s
//! ```
//!
//! Every section is a table (`ground = [1.0]` is refused, not read by position), every
//! array of three is exactly three numbers, and every angle, initial or reference (in the
//! file or a waypoint CSV), lies within ±[`MAX_ANGLE_DEG`], the state's envelope.
//!
//! An unknown key, a duplicate key, a wrong type or an invalid value is a [`ScenarioError`]
//! that names its key path (`loop.rate_hz`, `reference.q_deg[2]`, `foot_force[1].t`,
//! `leg.a2`); the schema's errors come with their line and column.

mod error;
mod schema;
mod waypoints;

use std::path::{Path, PathBuf};

use crate::control::Gains;
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, Model};
use toml::de::{DeTable, DeValue};

pub use self::error::ScenarioError;
use self::schema::{
    ForceSection, InitialSection, IntegratorName, LoopSection, ReferenceKind, ReferenceSection,
    ScenarioFile,
};
pub use self::waypoints::{WAYPOINT_HEADER, WaypointsError, waypoints_from_csv};
use crate::control::AnyController;
use crate::ground::Ground;
use crate::integrate::{FootForceError, Integrator, Plant, State, check_foot_force};
use crate::reference::{Reference, ReferenceError};
use crate::settle::MAX_SETTLE_DURATION;
use crate::settle::settle;
use crate::simulate::{LoopConfig, MAX_STATE, Stop, Trajectory, simulate};

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The plant's leg (also the controllers' internal model).
    pub leg: Leg<f64>,
    /// The plant's model.
    pub plant_model: Model,
    /// The controller.
    pub controller: AnyController,
    /// Rate and integrator.
    pub config: LoopConfig,
    /// The reference.
    pub reference: Reference,
    /// Initial state, or `None` for settled on the reference at t = 0.
    pub initial: Option<State>,
    /// Duration (s).
    pub duration: f64,
    /// Control ticks of the run, `round(duration · rate)`.
    pub ticks: usize,
    /// Piecewise-constant foot force: `(t, F)` pairs (s, N in H), times increasing.
    pub foot_force: Vec<(f64, Vector3<f64>)>,
    /// The ground the foot may touch, if any.
    pub ground: Option<Ground>,
}

impl Scenario {
    /// Reads and validates a scenario file; relative waypoint files are found beside it.
    ///
    /// # Errors
    /// [`ScenarioError::Read`] if the file cannot be read, else as [`Scenario::from_toml`].
    /// The errors do not repeat the file's name.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            reason: e.to_string(),
        })?;
        Self::from_toml(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses and validates scenario text; `base` is the folder relative paths start from.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the key path of what is wrong (and for a syntax error its
    /// line and column).
    pub fn from_toml(text: &str, base: &Path) -> Result<Self, ScenarioError> {
        let syntax = |key: String, e: &toml::de::Error| ScenarioError::Syntax {
            key,
            reason: e.message().to_string(),
            position: e.span().map(|span| position(text, span.start)),
        };
        let (mut root, errors) = DeTable::parse_recoverable(text);
        if let Some(e) = errors.first() {
            // A duplicate key is named by its key path, which the parser does not give.
            let key = if e.message() == "duplicate key" {
                e.span()
                    .and_then(|span| duplicate_key_path(text, root.get_ref(), span))
                    .unwrap_or_default()
            } else {
                String::new()
            };
            return Err(syntax(key, e));
        }
        sections_are_tables(text, root.get_ref())?;
        take_preset(root.get_mut())?;
        let file: ScenarioFile =
            serde_path_to_error::deserialize(toml::de::Deserializer::from(root)).map_err(|e| {
                let key = e.path().to_string();
                syntax(if key == "." { String::new() } else { key }, e.inner())
            })?;
        build(file, base)
    }

    /// Runs the scenario: [`Scenario::ticks`] ticks, sampled at every tick including 0.
    ///
    /// # Errors
    /// The [`Stop`] of a run that diverged (its state leaving the envelope of
    /// [`crate::simulate::MAX_STATE`]) or could not reserve its memory, with when and why.
    pub fn run(&self) -> Result<Trajectory, Stop> {
        let plant = Plant {
            leg: &self.leg,
            model: self.plant_model,
            foot_force: &self.foot_force,
            ground: self.ground,
        };
        let initial = self.initial.unwrap_or_else(|| {
            let q0 = self.reference.at(0.0).q;
            // Settled on the ground, if there is one, before any scheduled force.
            let unloaded = Plant {
                foot_force: &[],
                ..plant
            };
            settle(&unloaded, &self.controller, &q0, &q0, self.config)
        });
        let run = simulate(
            &plant,
            &self.controller,
            |_, t| self.reference.at(t),
            initial,
            self.ticks,
            self.config,
        );
        match run.stopped {
            Some(stop) => Err(stop),
            None => Ok(run),
        }
    }
}

/// `(line, column)`, both from 1, of byte `offset` in `text`.
fn position(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

/// The sections: a table each (serde would read an array by position).
const SECTIONS: [&str; 6] = [
    "leg",
    "controller",
    "loop",
    "initial",
    "reference",
    "ground",
];

/// Every section of [`SECTIONS`] and every `[[foot_force]]` entry is a table, else a
/// [`ScenarioError::Syntax`] at its key: `ground = [1.0]` is not a `[ground]`.
fn sections_are_tables(text: &str, root: &DeTable<'_>) -> Result<(), ScenarioError> {
    let not_a_table = |key: String, value: &toml::Spanned<DeValue<'_>>| ScenarioError::Syntax {
        key,
        reason: format!("expected a table, got {}", value.get_ref().type_str()),
        position: Some(position(text, value.span().start)),
    };
    for name in SECTIONS {
        if let Some(value) = root.get(name)
            && !matches!(value.get_ref(), DeValue::Table(_))
        {
            return Err(not_a_table(name.to_string(), value));
        }
    }
    if let Some(DeValue::Array(entries)) = root.get("foot_force").map(toml::Spanned::get_ref) {
        for (index, entry) in entries.iter().enumerate() {
            if !matches!(entry.get_ref(), DeValue::Table(_)) {
                return Err(not_a_table(format!("foot_force[{index}]"), entry));
            }
        }
    }
    Ok(())
}

/// The key path of the duplicate key at `span` of `text`: of the keys parsed into `root`
/// (the first definition kept, or for a table's second header the table at that header)
/// the last up to it whose path ends in the dotted key as written there (`kind`, `leg.m2`,
/// `[reference]`'s `reference`). Both definitions are in one table, which no header can
/// return to: no other key of that path lies between them.
fn duplicate_key_path(
    text: &str,
    root: &DeTable<'_>,
    span: core::ops::Range<usize>,
) -> Option<String> {
    let before = text.get(..span.start)?;
    // The dotted key the duplicate ends: back over key characters, dots and blanks.
    let dotted_start = before
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || "_-.\"' \t".contains(c)))
        .map_or(0, |i| i + 1);
    let unquote = |part: &str| {
        let part = part.trim();
        let quoted = |q: char| part.strip_prefix(q).and_then(|p| p.strip_suffix(q));
        quoted('"')
            .or_else(|| quoted('\''))
            .unwrap_or(part)
            .to_string()
    };
    let written: Vec<String> = text
        .get(dotted_start..span.end)?
        .split('.')
        .map(unquote)
        .collect();
    let (name, written) = (written.last()?.clone(), written.join("."));
    let mut best: Option<(usize, String)> = None;
    visit_keys(root, "", &mut |path, key_start, key| {
        let ends_so = path == written || path.ends_with(&format!(".{written}"));
        if key == name
            && ends_so
            && key_start <= span.start
            && best.as_ref().is_none_or(|(at, _)| key_start > *at)
        {
            best = Some((key_start, path.to_string()));
        }
    });
    best.map(|(_, path)| path)
}

/// Calls `found(path, start, key)` for every key under `table` (at `prefix`), with the byte
/// offset its definition starts at.
fn visit_keys(table: &DeTable<'_>, prefix: &str, found: &mut dyn FnMut(&str, usize, &str)) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        found(&path, key.span().start, key.get_ref());
        visit_value(value.get_ref(), &path, found);
    }
}

fn visit_value(value: &DeValue<'_>, path: &str, found: &mut dyn FnMut(&str, usize, &str)) {
    match value {
        DeValue::Table(table) => visit_keys(table, path, found),
        DeValue::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                visit_value(item.get_ref(), &format!("{path}[{index}]"), found);
            }
        }
        _ => {}
    }
}

/// Removes `leg.preset` so that `[leg]` is `LegParams`' own schema; `"paper"`, the only
/// preset, is the schema's default anyway.
fn take_preset(root: &mut DeTable<'_>) -> Result<(), ScenarioError> {
    let Some(leg) = root.get_mut("leg") else {
        return Ok(());
    };
    let DeValue::Table(leg) = leg.get_mut() else {
        return Ok(());
    };
    match leg.remove("preset").map(|v| v.into_inner()) {
        None => Ok(()),
        Some(DeValue::String(name)) if name == "paper" => Ok(()),
        Some(DeValue::String(name)) => Err(ScenarioError::UnknownPreset {
            value: format!("{name:?}"),
        }),
        Some(other) => Err(ScenarioError::UnknownPreset {
            value: format!("of type {}", other.type_str()),
        }),
    }
}

/// `v` as a vector, every component finite, else the error at `key[j]`.
fn finite(key: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(j) => Err(ScenarioError::NotFinite {
            key: format!("{key}[{j}]"),
            value: v[j],
        }),
        None => Ok(Vector3::from(v)),
    }
}

/// Speeds (rad/s) at `key`, finite and within ±[`MAX_STATE`], else the error at `key[j]`.
fn speeds(key: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    let v = finite(key, v)?;
    match v.iter().position(|x| x.abs() > MAX_STATE) {
        Some(j) => Err(ScenarioError::OutOfRange {
            key: format!("{key}[{j}]"),
            value: v[j],
            limit: MAX_STATE,
        }),
        None => Ok(v),
    }
}

/// The largest magnitude of an angle a scenario gives (deg), initial or reference, in a
/// file or a waypoint CSV: the state's envelope, [`MAX_STATE`] rad (about 572 958°), the
/// largest number of degrees whose radians lie within it (`MAX_STATE` in degrees rounds
/// up, one ulp beyond). An initial angle beyond it would stop the run at once, a reference
/// beyond it drive the state out of it.
pub const MAX_ANGLE_DEG: f64 = (MAX_STATE * (180.0 / core::f64::consts::PI)).next_down();

/// Whether an angle of `deg` degrees is, in radians, beyond the state's envelope: checked
/// after the conversion, so that an angle at [`MAX_ANGLE_DEG`] is a state the run takes.
fn beyond_envelope(deg: f64) -> bool {
    deg.to_radians().abs() > MAX_STATE
}

/// Angles in degrees at `key`, finite and within the state's envelope (±[`MAX_ANGLE_DEG`]),
/// in radians; else the error at `key[j]`.
fn angles(key: &str, deg: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    let deg = finite(key, deg)?;
    match deg.iter().position(|&x| beyond_envelope(x)) {
        Some(j) => Err(ScenarioError::OutOfRange {
            key: format!("{key}[{j}]"),
            value: deg[j],
            limit: MAX_ANGLE_DEG,
        }),
        None => Ok(deg.map(f64::to_radians)),
    }
}

/// [`ScenarioError::NotApplicable`] for each key of `keys` that is given.
fn not_applicable(keys: &[(&str, bool)], context: &'static str) -> Result<(), ScenarioError> {
    match keys.iter().find(|(_, given)| *given) {
        Some((key, _)) => Err(ScenarioError::NotApplicable {
            key: (*key).to_string(),
            context,
        }),
        None => Ok(()),
    }
}

/// `value`, or [`ScenarioError::Missing`] at `key`.
fn require<T>(value: Option<T>, key: &str, needed_by: &'static str) -> Result<T, ScenarioError> {
    value.ok_or_else(|| ScenarioError::Missing {
        key: key.to_string(),
        needed_by,
    })
}

/// The scenario the file describes, every value checked.
fn build(file: ScenarioFile, base: &Path) -> Result<Scenario, ScenarioError> {
    let leg = Leg::new(file.leg).map_err(ScenarioError::leg)?;
    let c = &file.controller;
    let defaults = c.kind.default_gains();
    let gains = Gains {
        kp: c.kp.unwrap_or(defaults.kp),
        kd: c.kd.unwrap_or(defaults.kd),
    };
    let controller = c
        .kind
        .build(&leg, c.model, &gains)
        .map_err(ScenarioError::gains)?;
    let config = loop_config(&file.loop_)?;
    let ticks = config
        .ticks(file.duration)
        .map_err(ScenarioError::in_loop)?;
    if file.initial.settled {
        // Settling may run for up to MAX_SETTLE_DURATION: its cost is checked as a run's.
        config
            .ticks(MAX_SETTLE_DURATION)
            .map_err(|error| ScenarioError::Loop {
                key: "initial.settled".into(),
                error,
            })?;
    }
    Ok(Scenario {
        leg,
        plant_model: file.plant,
        controller,
        config,
        reference: reference(&file.reference, base)?,
        initial: initial_state(&file.initial)?,
        duration: file.duration,
        ticks,
        foot_force: foot_force(&file.foot_force)?,
        ground: file
            .ground
            .map(Ground::new)
            .transpose()
            .map_err(ScenarioError::ground)?,
    })
}

fn loop_config(l: &LoopSection) -> Result<LoopConfig, ScenarioError> {
    match l.integrator {
        IntegratorName::DormandPrince => not_applicable(
            &[("loop.substeps", l.substeps.is_some())],
            "integrator = \"dormand_prince\" (adaptive)",
        )?,
        _ => not_applicable(
            &[
                ("loop.rtol", l.rtol.is_some()),
                ("loop.atol", l.atol.is_some()),
            ],
            "a fixed-step integrator (rtol and atol are for \"dormand_prince\")",
        )?,
    }
    let substeps = l.substeps.unwrap_or(10);
    let (rtol, atol) = Integrator::DORMAND_PRINCE_TOLERANCES;
    let integrator = match l.integrator {
        IntegratorName::Rk4 => Integrator::Rk4 { substeps },
        IntegratorName::SemiImplicitEuler => Integrator::SemiImplicitEuler { substeps },
        IntegratorName::DormandPrince => Integrator::DormandPrince {
            rtol: l.rtol.unwrap_or(rtol),
            atol: l.atol.unwrap_or(atol),
        },
    };
    LoopConfig::new(l.rate_hz.unwrap_or(1000.0), integrator).map_err(ScenarioError::in_loop)
}

fn reference(r: &ReferenceSection, base: &Path) -> Result<Reference, ScenarioError> {
    let q_deg = ("reference.q_deg", r.q_deg.is_some());
    let from = ("reference.from_deg", r.from_deg.is_some());
    let to = ("reference.to_deg", r.to_deg.is_some());
    let start = ("reference.start", r.start.is_some());
    let duration = ("reference.duration", r.duration.is_some());
    let file = ("reference.file", r.file.is_some());
    match r.kind {
        ReferenceKind::Step => {
            not_applicable(&[from, to, start, duration, file], "kind = \"step\"")?;
        }
        ReferenceKind::MinimumJerk => {
            not_applicable(&[q_deg, file], "kind = \"minimum_jerk\"")?;
        }
        ReferenceKind::Waypoints => {
            not_applicable(&[q_deg, from, to, start, duration], "kind = \"waypoints\"")?;
        }
    }
    Ok(match r.kind {
        ReferenceKind::Step => Reference::Step {
            q: angles(
                "reference.q_deg",
                require(r.q_deg, "reference.q_deg", "kind = \"step\"")?,
            )?,
        },
        ReferenceKind::MinimumJerk => {
            let needed_by = "kind = \"minimum_jerk\"";
            let duration = require(r.duration, "reference.duration", needed_by)?;
            let from = angles(
                "reference.from_deg",
                require(r.from_deg, "reference.from_deg", needed_by)?,
            )?;
            let to = angles(
                "reference.to_deg",
                require(r.to_deg, "reference.to_deg", needed_by)?,
            )?;
            // The angles are checked by `angles`; the times by the reference, whose errors
            // are named here by their keys.
            Reference::minimum_jerk_move(from, to, r.start.unwrap_or(0.0), duration).map_err(
                |e| match e {
                    ReferenceError::Duration { value } => ScenarioError::NotPositive {
                        key: "reference.duration".into(),
                        value,
                    },
                    ReferenceError::NotFiniteTime { value, .. } => ScenarioError::NotFinite {
                        key: "reference.start".into(),
                        value,
                    },
                    // The angles' errors, which `angles` has already returned (degrees
                    // become radians by a factor below one, so a finite angle stays
                    // finite), and the waypoints', which a move does not have.
                    _ => ScenarioError::NotFinite {
                        key: "reference".into(),
                        value: f64::NAN,
                    },
                },
            )?
        }
        ReferenceKind::Waypoints => {
            let file: PathBuf = base.join(require(
                r.file.as_ref(),
                "reference.file",
                "kind = \"waypoints\"",
            )?);
            waypoints_from_csv(&file).map_err(|error| ScenarioError::Waypoints { file, error })?
        }
    })
}

fn initial_state(i: &InitialSection) -> Result<Option<State>, ScenarioError> {
    match (i.settled, i.q_deg) {
        (true, None) if i.qd.is_some() => Err(ScenarioError::NotApplicable {
            key: "initial.qd".into(),
            context: "initial.settled = true (settled is at rest)",
        }),
        (true, None) => Ok(None),
        (true, Some(_)) => Err(ScenarioError::Conflict {
            key: "initial.q_deg".into(),
            other: "initial.settled = true",
        }),
        (false, Some(q)) => Ok(Some(State {
            q: angles("initial.q_deg", q)?,
            qd: speeds("initial.qd", i.qd.unwrap_or_default())?,
        })),
        (false, None) => Err(ScenarioError::Missing {
            key: "initial.q_deg".into(),
            needed_by: "an initial state that is not settled",
        }),
    }
}

fn foot_force(forces: &[ForceSection]) -> Result<Vec<(f64, Vector3<f64>)>, ScenarioError> {
    let schedule: Vec<(f64, Vector3<f64>)> = forces
        .iter()
        .map(|f| (f.t, Vector3::from(f.force)))
        .collect();
    // The plant's own check, its errors at their key paths.
    check_foot_force(&schedule).map_err(|e| match e {
        FootForceError::NotFiniteTime { index, value } => ScenarioError::NotFinite {
            key: format!("foot_force[{index}].t"),
            value,
        },
        FootForceError::NotIncreasing { index, t, previous } => ScenarioError::NotIncreasing {
            key: format!("foot_force[{index}].t"),
            value: t,
            previous,
        },
        FootForceError::NotFiniteForce { index, axis, value } => ScenarioError::NotFinite {
            key: format!("foot_force[{index}].force[{axis}]"),
            value,
        },
    })?;
    Ok(schedule)
}
