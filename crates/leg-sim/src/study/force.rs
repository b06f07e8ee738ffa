//! The paper's question carried to force control at the foot (`docs/model.md` §23): what
//! does a Cartesian impedance controller lose with the simplified internal model (no C, no
//! G)? In stance, pressing Table 1's loads; in swing, along Table 1's 0.10 m lift; and over
//! the leg's workspace and joint speeds, where the simplification stays within tolerance.
//!
//! - **Stance**: the foot on the reference at rest, the law asked for a ground force `F_d`
//!   (`F_ff = −F_d`, gravity compensation from the internal model). The ground force that
//!   holds the leg there is the statics `F = J⁻ᵀ (G − u)`; with the full model it is `F_d`,
//!   with the simplified one `F_d + J⁻ᵀ G`.
//! - **Swing**: the impedance law with inverse-dynamics feed-forward along the gait path of
//!   the controllers study (its swing lifts the foot 0.10 m), simulated on the full plant;
//!   the foot's distance from its reference over the swing.
//! - **Validity envelope**: at each foot position of the leg's sagittal plane and joint
//!   speed `s` (along 13 directions), the simplified model misses `b = C(q, q̇) q̇ + G(q)`. Its
//!   foot-force error is `|J⁻ᵀ b|` (against Table 1's 4.5 g N) and, resisted by the
//!   impedance spring, its position error `|K_c⁻¹ J⁻ᵀ b|`. The envelope is the largest speed
//!   up to which both stay within tolerance (5 %, 1 mm); the same for a model that keeps G
//!   and drops only C (`b = C q̇`).

use leg_dynamics::control::{
    Controller, Impedance, ImpedanceFeedforward, ImpedanceGains, JointReference, JointState,
};
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{KneeBend, Leg, LegError, Model};
use serde::Serialize;

use crate::integrate::{Plant, State};
use crate::simulate::{LoopConfig, simulate};
use crate::study::controllers::{GaitPath, STANCE_SHARE};

/// Standard gravity for Table 1's loads, given in g N (m/s²).
pub const G_N: f64 = 9.81;

/// Table 1's loads on one foot as ground forces `F_d` on the foot (N, in H, z down): the
/// supporting 4.5 g N alone, and with 1.0 g N longitudinal or 0.5 g N lateral, either sign.
pub fn table1_loads() -> [(&'static str, Vector3<f64>); 5] {
    let support = -4.5 * G_N;
    [
        ("supporting", Vector3::new(0.0, 0.0, support)),
        ("supporting + longitudinal", Vector3::new(G_N, 0.0, support)),
        (
            "supporting − longitudinal",
            Vector3::new(-G_N, 0.0, support),
        ),
        (
            "supporting + lateral",
            Vector3::new(0.0, 0.5 * G_N, support),
        ),
        (
            "supporting − lateral",
            Vector3::new(0.0, -0.5 * G_N, support),
        ),
    ]
}

/// What the study runs with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceSettings {
    /// Foot stiffness `K_c` (N/m, diagonal in H).
    pub stiffness: [f64; 3],
    /// Foot damping `B_c` (N s/m, diagonal in H).
    pub damping: [f64; 3],
    /// The stance pose (rad): the preset's nominal stance, `q = (0, 0, 90°)`.
    pub stance_q: [f64; 3],
    /// The envelope's force tolerance, as a share of 4.5 g N.
    pub force_tolerance: f64,
    /// The envelope's position tolerance (m).
    pub position_tolerance: f64,
    /// The largest joint speed of the envelope (rad/s): the preset's 60 rpm.
    pub max_speed: f64,
    /// Joint speeds sampled from 0 to `max_speed`.
    pub speeds: usize,
    /// Grid step of the envelope's foot positions (m).
    pub grid_step: f64,
}

impl Default for ForceSettings {
    /// `K_c` = 2000 N/m and `B_c` = 50 N s/m on every axis (about critical for a 0.4 kg
    /// foot), 5 % and 1 mm, speeds 0 to 2π rad/s in 17 steps, a 1 cm grid.
    fn default() -> Self {
        Self {
            stiffness: [2000.0; 3],
            damping: [50.0; 3],
            stance_q: [0.0, 0.0, core::f64::consts::FRAC_PI_2],
            force_tolerance: 0.05,
            position_tolerance: 1e-3,
            max_speed: 2.0 * core::f64::consts::PI,
            speeds: 17,
            grid_step: 0.01,
        }
    }
}

/// One stance load: the ground force asked for and the one that holds the leg at rest
/// under each internal model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StanceResult {
    /// The load case.
    pub load: String,
    /// `F_d` (N, in H).
    pub demand_n: [f64; 3],
    /// The ground force with the full internal model (N).
    pub full_n: [f64; 3],
    /// The ground force with the simplified internal model (N).
    pub simplified_n: [f64; 3],
    /// `|F − F_d| / |F_d|` with the full model (%).
    pub full_error_pct: f64,
    /// `|F − F_d| / |F_d|` with the simplified model (%).
    pub simplified_error_pct: f64,
    /// The predicted error of the simplified model, `J⁻ᵀ G` (N).
    pub predicted_error_n: [f64; 3],
}

/// The swing under one internal model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwingResult {
    /// The internal model.
    pub model: Model,
    /// RMS over the swing of the foot's distance from its reference (mm).
    pub rms_error_mm: f64,
    /// Its largest value (mm).
    pub peak_error_mm: f64,
}

/// One foot position of the envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnvelopePoint {
    /// Foot position `x_H` (m).
    pub x: f64,
    /// Foot position `z_H` (m, down).
    pub z: f64,
    /// The simplified model's force error at rest, `|J⁻ᵀ G| / 4.5 g N` (%).
    pub force_error_at_rest_pct: f64,
    /// Its position error at rest, `|K_c⁻¹ J⁻ᵀ G|` (mm).
    pub position_error_at_rest_mm: f64,
    /// The largest sampled joint speed (rad/s) up to which both errors stay within
    /// tolerance in every direction; `None` if they do not even at rest.
    pub max_speed_rad_s: Option<f64>,
    /// The same for a model that keeps G and drops only C (missed torque `C q̇`): valid at
    /// rest everywhere, so this is where speed alone breaks it.
    pub max_speed_without_coriolis_rad_s: Option<f64>,
}

/// The study: the `force.json` document. Deterministic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceStudy {
    /// What it ran with.
    pub settings: ForceSettings,
    /// Table 1's loads in stance.
    pub stance: Vec<StanceResult>,
    /// The 0.10 m swing, full then simplified.
    pub swing: Vec<SwingResult>,
    /// The reachable foot positions of the sagittal plane (`y_H = 0`, knee bent positive,
    /// within the joint limits), row by row.
    pub envelope: Vec<EnvelopePoint>,
}

impl ForceStudy {
    /// The share of the envelope's positions where the simplified model is within both
    /// tolerances at rest.
    pub fn share_valid_at_rest(&self) -> f64 {
        let valid = self
            .envelope
            .iter()
            .filter(|p| p.max_speed_rad_s.is_some())
            .count();
        valid as f64 / self.envelope.len().max(1) as f64
    }
}

/// The thirteen joint-speed directions of the envelope: the axes and their diagonals, one
/// of each `±` pair (the error is even in `q̇`).
fn directions() -> [Vector3<f64>; 13] {
    let mut out = [Vector3::zeros(); 13];
    let mut i = 0;
    for x in [-1.0, 0.0, 1.0] {
        for y in [-1.0, 0.0, 1.0] {
            for z in [-1.0, 0.0, 1.0] {
                let v = Vector3::new(x, y, z);
                // One of each ± pair: the first non-zero component positive.
                let first = v.iter().copied().find(|c| *c != 0.0);
                if first == Some(1.0) {
                    out[i] = v.normalize();
                    i += 1;
                }
            }
        }
    }
    out
}

/// The study's impedance gains with `feedforward`, and the paper's PD damping as the guard's
/// fallback.
fn gains(
    settings: &ForceSettings,
    feedforward: ImpedanceFeedforward,
) -> Result<ImpedanceGains<f64>, LegError> {
    ImpedanceGains::new(
        Vector3::from(settings.stiffness),
        Vector3::from(settings.damping),
        feedforward,
        Vector3::new(0.7, 0.7, 0.12),
    )
}

/// The stance part: each of Table 1's loads at the stance pose.
///
/// # Errors
/// A [`LegError`] for gains that are not valid or a stance pose where `J` is singular.
pub fn stance(leg: &Leg<f64>, settings: &ForceSettings) -> Result<Vec<StanceResult>, LegError> {
    let q = Vector3::from(settings.stance_q);
    let at = leg.at(&q);
    let rest = JointState {
        q,
        qd: Vector3::zeros(),
    };
    let hold = JointReference::hold(q);
    let predicted = at.static_foot_force(&Vector3::zeros())?; // J⁻ᵀ G
    let base = gains(settings, ImpedanceFeedforward::Gravity)?;
    let mut out = Vec::new();
    for (name, demand) in table1_loads() {
        let stance_gains = base.with_foot_force(-demand)?;
        let ground = |model| {
            let u = Impedance::new(leg, model, stance_gains)
                .torque(&rest, &hold)
                .torque;
            at.static_foot_force(&u)
        };
        let (full, simplified) = (ground(Model::Full)?, ground(Model::Simplified)?);
        let pct = |f: &Vector3<f64>| 100.0 * (f - demand).norm() / demand.norm();
        out.push(StanceResult {
            load: name.to_string(),
            demand_n: demand.into(),
            full_n: full.into(),
            simplified_n: simplified.into(),
            full_error_pct: pct(&full),
            simplified_error_pct: pct(&simplified),
            predicted_error_n: predicted.into(),
        });
    }
    Ok(out)
}

/// The swing part: one gait cycle of the controllers study's path on the full plant, the
/// foot's error over its swing (the last 40 % of the cycle).
///
/// # Errors
/// A [`LegError`] if the path leaves the leg's reach or the gains are not valid.
pub fn swing(
    leg: &Leg<f64>,
    settings: &ForceSettings,
    config: LoopConfig,
) -> Result<Vec<SwingResult>, LegError> {
    let path = GaitPath::table1(leg);
    let ticks = path.cycle_ticks(config.rate);
    let period = config.period();
    let references = (0..=ticks)
        .map(|k| path.joint_reference(leg, k as f64 * period))
        .collect::<Result<Vec<_>, _>>()?;
    let law_gains = gains(settings, ImpedanceFeedforward::InverseDynamics)?;
    let plant = Plant::unloaded(leg, Model::Full);
    let mut out = Vec::new();
    for model in [Model::Full, Model::Simplified] {
        let controller = Impedance::new(leg, model, law_gains);
        let run = simulate(
            &plant,
            &controller,
            |k, _| references[k],
            State::at_rest(references[0].q),
            ticks,
            config,
        );
        let errors: Vec<f64> = run
            .t
            .iter()
            .zip(&run.q)
            .filter(|(t, _)| path.phase(**t) >= STANCE_SHARE)
            .map(|(t, q)| (leg.forward_kinematics(q) - path.foot(*t)).norm() * 1e3)
            .collect();
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len().max(1) as f64).sqrt();
        out.push(SwingResult {
            model,
            rms_error_mm: rms,
            peak_error_mm: errors.iter().copied().fold(0.0, f64::max),
        });
    }
    Ok(out)
}

/// The envelope part over the sagittal plane `y_H = 0`, `x_H` and `z_H` from 0 to the leg's
/// reach below hip pitch.
pub fn envelope(leg: &Leg<f64>, settings: &ForceSettings) -> Vec<EnvelopePoint> {
    let p = leg.params();
    let reach = p.a2 + p.a3;
    let step = settings.grid_step;
    let n = (reach / step).floor() as usize;
    let load = 4.5 * G_N;
    let stiffness_inv = Matrix3::from_diagonal(&Vector3::from(settings.stiffness).map(|k| 1.0 / k));
    let speeds: Vec<f64> = (0..settings.speeds)
        .map(|i| settings.max_speed * i as f64 / (settings.speeds.max(2) - 1) as f64)
        .collect();
    let dirs = directions();
    let mut out = Vec::new();
    for iz in 0..=n {
        for ix in 0..=n {
            let (x, z) = (ix as f64 * step, p.d1 + iz as f64 * step);
            let Ok(q) = leg.inverse_kinematics(&Vector3::new(x, 0.0, z), KneeBend::Positive) else {
                continue;
            };
            let at = leg.at(&q);
            // Near a singular J the foot force is not controllable: left out, as statics does.
            if at.static_foot_force(&Vector3::zeros()).is_err() {
                continue;
            }
            let Some(jt_inv) = at.jacobian().transpose().try_inverse() else {
                continue;
            };
            let g = at.gravity_torque();
            // (force error share, position error m) for the missed torque b.
            let errors = |b: &Vector3<f64>| {
                let f = jt_inv * b;
                ((f.norm() / load), (stiffness_inv * f).norm())
            };
            let within = |(force, position): (f64, f64)| {
                force <= settings.force_tolerance && position <= settings.position_tolerance
            };
            let at_rest = errors(&g);
            // The largest sampled speed up to which the missed torque (`C q̇`, plus `G` if
            // `with_gravity`) keeps both errors within tolerance in every direction.
            let max_speed = |with_gravity: bool| {
                let mut max = None;
                for &s in &speeds {
                    let ok = dirs.iter().all(|u| {
                        let missed = at.coriolis_torque(&(u * s));
                        within(errors(&if with_gravity { missed + g } else { missed }))
                    });
                    if !ok {
                        break;
                    }
                    max = Some(s);
                }
                max
            };
            out.push(EnvelopePoint {
                x,
                z,
                force_error_at_rest_pct: 100.0 * at_rest.0,
                position_error_at_rest_mm: 1e3 * at_rest.1,
                max_speed_rad_s: max_speed(true),
                max_speed_without_coriolis_rad_s: max_speed(false),
            });
        }
    }
    out
}

/// The whole study with `settings`, the plant at `config`'s rate and integrator.
///
/// # Errors
/// A [`LegError`] as [`stance`] and [`swing`].
pub fn force_study(
    leg: &Leg<f64>,
    settings: &ForceSettings,
    config: LoopConfig,
) -> Result<ForceStudy, LegError> {
    Ok(ForceStudy {
        settings: *settings,
        stance: stance(leg, settings)?,
        swing: swing(leg, settings, config)?,
        envelope: envelope(leg, settings),
    })
}
