//! The scenario file as written: serde structs, unknown keys rejected, missing ones
//! defaulted where a default makes sense. [`super::Scenario::from_toml`] checks the values.

use std::path::PathBuf;

use leg_dynamics::{LegParams, Model};
use serde::Deserialize;

use crate::control::ControllerKind;
use crate::ground::GroundParams;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    pub duration: f64,
    #[serde(default)]
    pub plant: Model,
    /// The paper's leg where a key is missing (`LegParams`' own serde schema).
    #[serde(default)]
    pub leg: LegParams<f64>,
    #[serde(default)]
    pub controller: ControllerSection,
    #[serde(default, rename = "loop")]
    pub loop_: LoopSection,
    #[serde(default)]
    pub initial: InitialSection,
    pub reference: ReferenceSection,
    #[serde(default)]
    pub foot_force: Vec<ForceSection>,
    /// The ground's own schema (`GroundParams`): `depth` required, the rest defaulted.
    pub ground: Option<GroundParams>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ControllerSection {
    #[serde(default)]
    pub kind: ControllerKind,
    #[serde(default)]
    pub model: Model,
    #[serde(default, deserialize_with = "three")]
    pub kp: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "three")]
    pub kd: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub(super) enum IntegratorName {
    #[default]
    Rk4,
    SemiImplicitEuler,
    DormandPrince,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LoopSection {
    pub rate_hz: Option<f64>,
    #[serde(default)]
    pub integrator: IntegratorName,
    pub substeps: Option<u32>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InitialSection {
    #[serde(default)]
    pub settled: bool,
    #[serde(default, deserialize_with = "three")]
    pub q_deg: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "three")]
    pub qd: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub(super) enum ReferenceKind {
    Step,
    MinimumJerk,
    Waypoints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ReferenceSection {
    pub kind: ReferenceKind,
    #[serde(default, deserialize_with = "three")]
    pub q_deg: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "three")]
    pub from_deg: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "three")]
    pub to_deg: Option<[f64; 3]>,
    pub start: Option<f64>,
    pub duration: Option<f64>,
    pub file: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ForceSection {
    pub t: f64,
    #[serde(deserialize_with = "leg_dynamics::serde_support::exactly_three")]
    pub force: [f64; 3],
}

/// An optional array of exactly three numbers (a fourth is an error, not ignored).
fn three<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
    leg_dynamics::serde_support::exactly_three(d).map(Some)
}
