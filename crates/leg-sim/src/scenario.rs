//! Scenarios: a leg, a controller, a loop, a reference and an initial state, read from TOML.
//!
//! ```toml
//! duration = 2.0                 # s
//! plant = "full"                 # full | simplified
//!
//! [leg]                          # the paper's leg; any LegParams field overrides it
//! preset = "paper"
//! m2 = 0.95
//! torque_limit = [5.0, 5.0, 3.0]
//!
//! [controller]
//! kind = "pd"                    # pd | pd_gravity | feedforward | computed_torque
//! model = "full"                 # the controller's internal model: full | simplified
//! kp = [30.0, 30.0, 10.0]
//! kd = [0.7, 0.7, 0.12]
//!
//! [loop]
//! rate_hz = 1000.0
//! integrator = "rk4"             # rk4 | semi_implicit_euler | dormand_prince
//! substeps = 10                  # rk4 and semi_implicit_euler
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
//! ```
//!
//! An unknown key, a wrong type or an invalid value is an error that names it.

use std::path::{Path, PathBuf};

use leg_dynamics::control::{
    ComputedTorque, ComputedTorqueGains, Controller, Feedforward, Pd, PdGains, PdGravity,
};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams, Model};
use serde::Deserialize;

use crate::integrate::{Integrator, Plant, State};
use crate::reference::Reference;
use crate::simulate::{LoopConfig, Trajectory, simulate};
use crate::study::settle;

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
enum ModelName {
    #[default]
    Full,
    Simplified,
}

impl From<ModelName> for Model {
    fn from(m: ModelName) -> Self {
        match m {
            ModelName::Full => Model::Full,
            ModelName::Simplified => Model::Simplified,
        }
    }
}

/// The scenario file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    duration: f64,
    #[serde(default)]
    plant: ModelName,
    #[serde(default)]
    leg: LegOverrides,
    #[serde(default)]
    controller: ControllerSection,
    #[serde(default, rename = "loop")]
    loop_: LoopSection,
    #[serde(default)]
    initial: InitialSection,
    reference: ReferenceSection,
    #[serde(default)]
    foot_force: Vec<ForceSection>,
}

/// A leg given as changes to a preset: each `LegParams` field that is `Some` replaces the
/// preset's value. The `[leg]` section of a scenario, and the keywords of pyquadleg's
/// `LegParams`.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct LegOverrides {
    /// The preset changed (scenarios only): `"paper"`, the default.
    pub preset: Option<String>,
    pub d1: Option<f64>,
    pub a2: Option<f64>,
    pub a3: Option<f64>,
    pub r2: Option<f64>,
    pub r3: Option<f64>,
    pub m1: Option<f64>,
    pub m2: Option<f64>,
    pub m3: Option<f64>,
    pub inertia1: Option<[f64; 3]>,
    pub inertia2: Option<[f64; 3]>,
    pub inertia3: Option<[f64; 3]>,
    pub gravity: Option<[f64; 3]>,
    pub armature: Option<[f64; 3]>,
    pub viscous: Option<[f64; 3]>,
    pub coulomb: Option<[f64; 3]>,
    pub friction_smoothing: Option<f64>,
    pub torque_limit: Option<[f64; 3]>,
    pub joint_lower: Option<[f64; 3]>,
    pub joint_upper: Option<[f64; 3]>,
}

impl LegOverrides {
    /// `base` with the given fields replaced (not validated: see [`LegParams::validate`]).
    pub fn apply(&self, base: &LegParams<f64>) -> LegParams<f64> {
        let v = |x: Option<[f64; 3]>, default: Vector3<f64>| x.map_or(default, vector);
        LegParams {
            d1: self.d1.unwrap_or(base.d1),
            a2: self.a2.unwrap_or(base.a2),
            a3: self.a3.unwrap_or(base.a3),
            r2: self.r2.unwrap_or(base.r2),
            r3: self.r3.unwrap_or(base.r3),
            m1: self.m1.unwrap_or(base.m1),
            m2: self.m2.unwrap_or(base.m2),
            m3: self.m3.unwrap_or(base.m3),
            inertia1: v(self.inertia1, base.inertia1),
            inertia2: v(self.inertia2, base.inertia2),
            inertia3: v(self.inertia3, base.inertia3),
            gravity: v(self.gravity, base.gravity),
            armature: v(self.armature, base.armature),
            viscous: v(self.viscous, base.viscous),
            coulomb: v(self.coulomb, base.coulomb),
            friction_smoothing: self.friction_smoothing.unwrap_or(base.friction_smoothing),
            torque_limit: v(self.torque_limit, base.torque_limit),
            joint_lower: v(self.joint_lower, base.joint_lower),
            joint_upper: v(self.joint_upper, base.joint_upper),
        }
    }
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
enum ControllerKind {
    #[default]
    Pd,
    PdGravity,
    Feedforward,
    ComputedTorque,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerSection {
    #[serde(default)]
    kind: ControllerKind,
    #[serde(default)]
    model: ModelName,
    kp: Option<[f64; 3]>,
    kd: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
enum IntegratorName {
    #[default]
    Rk4,
    SemiImplicitEuler,
    DormandPrince,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoopSection {
    rate_hz: Option<f64>,
    #[serde(default)]
    integrator: IntegratorName,
    substeps: Option<u32>,
    rtol: Option<f64>,
    atol: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialSection {
    #[serde(default)]
    settled: bool,
    q_deg: Option<[f64; 3]>,
    qd: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
enum ReferenceKind {
    Step,
    MinimumJerk,
    Waypoints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceSection {
    kind: ReferenceKind,
    q_deg: Option<[f64; 3]>,
    from_deg: Option<[f64; 3]>,
    to_deg: Option<[f64; 3]>,
    start: Option<f64>,
    duration: Option<f64>,
    file: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ForceSection {
    t: f64,
    force: [f64; 3],
}

/// The controller a scenario runs.
#[derive(Debug, Clone, Copy)]
pub enum AnyController {
    /// [`Pd`].
    Pd(Pd<f64>),
    /// [`PdGravity`].
    PdGravity(PdGravity<f64>),
    /// [`Feedforward`].
    Feedforward(Feedforward<f64>),
    /// [`ComputedTorque`].
    ComputedTorque(ComputedTorque<f64>),
}

impl Controller<f64> for AnyController {
    fn torque(
        &self,
        state: &leg_dynamics::control::JointState<f64>,
        reference: &leg_dynamics::control::JointReference<f64>,
    ) -> leg_dynamics::control::ControlOutput<f64> {
        match self {
            Self::Pd(c) => c.torque(state, reference),
            Self::PdGravity(c) => c.torque(state, reference),
            Self::Feedforward(c) => c.torque(state, reference),
            Self::ComputedTorque(c) => c.torque(state, reference),
        }
    }
}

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
    /// Piecewise-constant foot force.
    pub foot_force: Vec<(f64, Vector3<f64>)>,
}

fn vector(v: [f64; 3]) -> Vector3<f64> {
    Vector3::from(v)
}

fn radians(v: [f64; 3]) -> Vector3<f64> {
    Vector3::from(v.map(f64::to_radians))
}

fn require<T>(value: Option<T>, key: &str) -> Result<T, String> {
    value.ok_or_else(|| format!("missing key `{key}`"))
}

fn positive(value: f64, key: &str) -> Result<f64, String> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(format!(
            "`{key}` must be a positive, finite number, got {value}"
        ))
    }
}

impl Scenario {
    /// Reads and validates a scenario file; relative waypoint files are found beside it.
    ///
    /// # Errors
    /// One line naming the file and the offending key or value.
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml(&text, base).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses and validates scenario text; `base` is the folder relative paths start from.
    ///
    /// # Errors
    /// A message naming the offending key or value.
    pub fn from_toml(text: &str, base: &Path) -> Result<Self, String> {
        let file: ScenarioFile =
            toml::from_str(text).map_err(|e| e.message().to_string() + &location(text, &e))?;
        let leg = leg_from(&file.leg)?;
        let defaults = PdGains::<f64>::paper_default();
        let gains = PdGains::new(
            file.controller.kp.map_or(*defaults.kp(), vector),
            file.controller.kd.map_or(*defaults.kd(), vector),
        )
        .map_err(|e| format!("[controller] {e}"))?;
        let model = Model::from(file.controller.model);
        let controller = match file.controller.kind {
            ControllerKind::Pd => AnyController::Pd(Pd::new(&leg, gains)),
            ControllerKind::PdGravity => {
                AnyController::PdGravity(PdGravity::new(&leg, model, gains))
            }
            ControllerKind::Feedforward => {
                AnyController::Feedforward(Feedforward::new(&leg, model, gains))
            }
            ControllerKind::ComputedTorque => {
                let gains = ComputedTorqueGains::new(*gains.kp(), *gains.kd())
                    .map_err(|e| format!("[controller] {e}"))?;
                AnyController::ComputedTorque(ComputedTorque::new(&leg, model, gains))
            }
        };
        let rate = positive(file.loop_.rate_hz.unwrap_or(1000.0), "loop.rate_hz")?;
        let substeps = file.loop_.substeps.unwrap_or(10);
        if substeps == 0 {
            return Err("`loop.substeps` must be at least 1".into());
        }
        let integrator = match file.loop_.integrator {
            IntegratorName::Rk4 => Integrator::Rk4 { substeps },
            IntegratorName::SemiImplicitEuler => Integrator::SemiImplicitEuler { substeps },
            IntegratorName::DormandPrince => Integrator::DormandPrince {
                rtol: positive(file.loop_.rtol.unwrap_or(1e-10), "loop.rtol")?,
                atol: positive(file.loop_.atol.unwrap_or(1e-12), "loop.atol")?,
            },
        };
        let r = &file.reference;
        let reference = match r.kind {
            ReferenceKind::Step => Reference::Step {
                q: radians(require(r.q_deg, "reference.q_deg")?),
            },
            ReferenceKind::MinimumJerk => Reference::MinimumJerk {
                from: radians(require(r.from_deg, "reference.from_deg")?),
                to: radians(require(r.to_deg, "reference.to_deg")?),
                start: r.start.unwrap_or(0.0),
                duration: positive(
                    require(r.duration, "reference.duration")?,
                    "reference.duration",
                )?,
            },
            ReferenceKind::Waypoints => Reference::waypoints_from_csv(
                &base.join(require(r.file.clone(), "reference.file")?),
            )?,
        };
        if let Some(bad) = [r.q_deg, r.from_deg, r.to_deg]
            .iter()
            .flatten()
            .flatten()
            .find(|x| !x.is_finite())
        {
            return Err(format!("reference angles must be finite, got {bad}"));
        }
        let initial = match (file.initial.settled, file.initial.q_deg) {
            (true, None) => None,
            (true, Some(_)) => {
                return Err(
                    "`initial.settled = true` and `initial.q_deg` exclude each other".into(),
                );
            }
            (false, Some(q)) => Some(State {
                q: radians(q),
                qd: file.initial.qd.map_or(Vector3::zeros(), vector),
            }),
            (false, None) => return Err("`[initial]` needs `settled = true` or `q_deg`".into()),
        };
        if let Some(s) = &initial {
            if !(s.q.iter().chain(s.qd.iter()).all(|x| x.is_finite())) {
                return Err("initial state must be finite".into());
            }
        }
        let mut foot_force = Vec::new();
        for (i, f) in file.foot_force.iter().enumerate() {
            if !(f.t.is_finite() && f.force.iter().all(|x| x.is_finite())) {
                return Err(format!("foot_force[{i}] must be finite"));
            }
            if foot_force
                .last()
                .is_some_and(|(t, _): &(f64, Vector3<f64>)| f.t <= *t)
            {
                return Err(format!("foot_force[{i}].t = {} does not increase", f.t));
            }
            foot_force.push((f.t, vector(f.force)));
        }
        let duration = positive(file.duration, "duration")?;
        if duration * rate > crate::simulate::MAX_TICKS as f64 {
            return Err(format!(
                "`duration` × `loop.rate_hz` = {} ticks is more than the {} a run may have",
                duration * rate,
                crate::simulate::MAX_TICKS
            ));
        }
        Ok(Self {
            leg,
            plant_model: file.plant.into(),
            controller,
            config: LoopConfig { rate, integrator },
            reference,
            initial,
            duration,
            foot_force,
        })
    }

    /// Runs the scenario: `round(duration · rate)` ticks, sampled at every tick including 0.
    pub fn run(&self) -> Trajectory {
        let plant = Plant {
            leg: &self.leg,
            model: self.plant_model,
            foot_force: &self.foot_force,
        };
        let initial = self.initial.unwrap_or_else(|| {
            let q0 = self.reference.at(0.0).q;
            let unloaded = Plant::unloaded(&self.leg, self.plant_model);
            settle(&unloaded, &self.controller, &q0, &q0, self.config)
        });
        let ticks = (self.duration * self.config.rate).round() as usize;
        simulate(
            &plant,
            &self.controller,
            |_, t| self.reference.at(t),
            initial,
            ticks,
            self.config,
        )
    }
}

/// ` at line L, column C` of a TOML error, if it has a position.
fn location(text: &str, e: &toml::de::Error) -> String {
    e.span().map_or(String::new(), |span| {
        let before = &text[..span.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        format!(" (line {line}, column {column})")
    })
}

fn leg_from(s: &LegOverrides) -> Result<Leg<f64>, String> {
    match s.preset.as_deref() {
        None | Some("paper") => {}
        Some(other) => {
            return Err(format!(
                "unknown `leg.preset` \"{other}\": the presets are \"paper\""
            ));
        }
    }
    Leg::new(s.apply(&LegParams::paper_default())).map_err(|e| format!("[leg] {e}"))
}
