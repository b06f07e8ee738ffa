//! Writing the study: one CSV per manoeuvre and step, `summary.json`, `summary.md`.

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::Path;

use leg_dynamics::LegParams;
use serde_json::{Value, json};

use crate::montecarlo::{Distribution3, MonteCarlo, SampleMetrics, Spread};
use crate::study::{PAPER_MANOEUVRES, StepResult, Study};

/// The parameters as a JSON object with the `LegParams` field names.
pub fn params_json(p: &LegParams<f64>) -> Value {
    let v = |x: &leg_dynamics::nalgebra::Vector3<f64>| json!([x.x, x.y, x.z]);
    json!({
        "d1": p.d1, "a2": p.a2, "a3": p.a3, "r2": p.r2, "r3": p.r3,
        "m1": p.m1, "m2": p.m2, "m3": p.m3,
        "inertia1": v(&p.inertia1), "inertia2": v(&p.inertia2), "inertia3": v(&p.inertia3),
        "gravity": v(&p.gravity), "armature": v(&p.armature),
        "viscous": v(&p.viscous), "coulomb": v(&p.coulomb),
        "friction_smoothing": p.friction_smoothing,
        "torque_limit": p.torque_limit.iter().map(|t| if t.is_finite() { json!(t) } else { Value::Null }).collect::<Vec<_>>(),
        "joint_lower": v(&p.joint_lower), "joint_upper": v(&p.joint_upper),
    })
}

/// The `summary.json` document.
pub fn summary_json(study: &Study) -> Value {
    let g = &study.gains;
    json!({
        "params": params_json(study.leg.params()),
        "kp": [g.kp().x, g.kp().y, g.kp().z],
        "kd": [g.kd().x, g.kd().y, g.kd().z],
        "control_rate_hz": study.config.rate,
        "steps": study.steps.iter().map(|s| json!({
            "manoeuvre": s.manoeuvre,
            "step": s.step,
            "from_deg": s.from_deg,
            "to_deg": s.to_deg,
            "steady_state_diff_deg": s.steady_state_diff_deg,
            "predicted_steady_state_diff_deg": s.predicted_steady_state_diff_deg,
            "max_abs_diff_deg": s.max_abs_diff_deg,
            "lag_ms": s.lag_ms,
        })).collect::<Vec<_>>(),
        "timing": {
            "full_ns": study.timing.full_ns,
            "simplified_ns": study.timing.simplified_ns,
            "saving_percent": study.timing.saving_percent,
        },
    })
}

fn triple(x: &[f64; 3], digits: usize) -> String {
    format!("{:.digits$} / {:.digits$} / {:.digits$}", x[0], x[1], x[2])
}

/// The `summary.md` table.
pub fn summary_markdown(study: &Study) -> String {
    let mut md = String::from(
        "# The paper's study: full against simplified model under PD\n\n\
         Per joint (1 / 2 / 3). Steady state is `q_full − q_simplified` at the end of the 1 s step; \
         the prediction solves `Kp (q_d − q) = G(q)`; lag is the full model's delay in reaching 90 % \
         of the step (ms, – for a joint the step does not move).\n\n\
         | manoeuvre | step | command (deg) | steady-state diff (deg) | predicted (deg) | max diff (deg) | lag (ms) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for s in &study.steps {
        let lag: Vec<String> = s
            .lag_ms
            .iter()
            .map(|l| l.map_or("–".into(), |x| format!("{x:.1}")))
            .collect();
        let _ = writeln!(
            md,
            "| {} | {} | {:?} → {:?} | {} | {} | {} | {} |",
            s.manoeuvre,
            s.step,
            s.from_deg,
            s.to_deg,
            triple(&s.steady_state_diff_deg, 3),
            triple(&s.predicted_steady_state_diff_deg, 3),
            triple(&s.max_abs_diff_deg, 3),
            lag.join(" / ")
        );
    }
    let t = &study.timing;
    let _ = write!(
        md,
        "\nOne forward-dynamics evaluation, measured in this run: full {:.1} ns, simplified {:.1} ns, \
         saving {:.0} % (the paper: about 9 %).\n",
        t.full_ns, t.simplified_ns, t.saving_percent
    );
    md
}

/// Writes one step's CSV: time, both models' angles (deg), the command (deg), both torques.
pub fn write_step_csv(path: &Path, step: &StepResult) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "t_s",
        "q1_full_deg",
        "q2_full_deg",
        "q3_full_deg",
        "q1_simplified_deg",
        "q2_simplified_deg",
        "q3_simplified_deg",
        "q1_des_deg",
        "q2_des_deg",
        "q3_des_deg",
        "tau1_full_nm",
        "tau2_full_nm",
        "tau3_full_nm",
        "tau1_simplified_nm",
        "tau2_simplified_nm",
        "tau3_simplified_nm",
    ])?;
    let (f, s) = (&step.full, &step.simplified);
    for i in 0..f.t.len().min(s.t.len()) {
        let mut row = vec![f.t[i]];
        row.extend(f.q[i].iter().map(|x| x.to_degrees()));
        row.extend(s.q[i].iter().map(|x| x.to_degrees()));
        row.extend(f.q_des[i].iter().map(|x| x.to_degrees()));
        row.extend(f.tau[i].iter());
        row.extend(s.tau[i].iter());
        w.write_record(row.iter().map(|x| format!("{x:.9e}")))?;
    }
    w.flush()?;
    Ok(())
}

/// Writes a trajectory: time (s), angles (deg), velocities (rad/s), torques (N m) and the
/// reference angles (deg), one row per control tick.
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_trajectory_csv(path: &Path, run: &crate::simulate::Trajectory) -> Result<(), String> {
    let fail = |e: csv::Error| format!("cannot write {}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    w.write_record([
        "t_s",
        "q1_deg",
        "q2_deg",
        "q3_deg",
        "qd1_rad_s",
        "qd2_rad_s",
        "qd3_rad_s",
        "tau1_nm",
        "tau2_nm",
        "tau3_nm",
        "q1_des_deg",
        "q2_des_deg",
        "q3_des_deg",
    ])
    .map_err(fail)?;
    for i in 0..run.t.len() {
        let mut row = vec![run.t[i]];
        row.extend(run.q[i].iter().map(|x| x.to_degrees()));
        row.extend(run.qd[i].iter());
        row.extend(run.tau[i].iter());
        row.extend(run.q_des[i].iter().map(|x| x.to_degrees()));
        w.write_record(row.iter().map(|x| format!("{x:.9e}")))
            .map_err(fail)?;
    }
    w.flush()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Writes the whole study into `dir` (created if missing).
///
/// # Errors
/// The I/O or CSV error, with the file it concerns.
pub fn write_study(dir: &Path, study: &Study) -> Result<(), String> {
    create_dir(dir)?;
    for step in &study.steps {
        let path = dir.join(format!("manoeuvre{}_step{}.csv", step.manoeuvre, step.step));
        write_step_csv(&path, step).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    write_json_and_markdown(
        dir,
        "summary",
        &summary_json(study),
        &summary_markdown(study),
    )
}

/// Creates `dir` and its parents if missing.
fn create_dir(dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Writes `dir/STEM.json` (pretty) and `dir/STEM.md`, creating `dir` if missing.
fn write_json_and_markdown(
    dir: &Path,
    stem: &str,
    document: &Value,
    markdown: &str,
) -> Result<(), String> {
    create_dir(dir)?;
    let write = |path: std::path::PathBuf, text: String| {
        fs::write(&path, text)
            .map_err(|e: io::Error| format!("cannot write {}: {e}", path.display()))
    };
    let json = serde_json::to_string_pretty(document).map_err(|e| e.to_string())?;
    write(dir.join(format!("{stem}.json")), json + "\n")?;
    write(dir.join(format!("{stem}.md")), markdown.to_string())
}

/// One metric of a sample at `(step, joint)`.
type Metric = fn(&SampleMetrics, usize, usize) -> Option<f64>;

/// The metrics a Monte Carlo run summarises, with their JSON names.
const MONTE_CARLO_METRICS: [(&str, Metric); 3] = [
    ("steady_state_diff_deg", |s, i, j| {
        Some(s.steady_state_diff_deg[i][j])
    }),
    ("max_abs_diff_deg", |s, i, j| Some(s.max_abs_diff_deg[i][j])),
    ("lag_ms", |s, i, j| s.lag_ms[i][j]),
];

fn distribution_json(d: Option<Distribution3>) -> Value {
    d.map_or(
        Value::Null,
        |d| json!({"mean": d.mean, "p5": d.p5, "p95": d.p95}),
    )
}

/// `(manoeuvre, step)` of each of the study's six steps, in order.
fn step_labels() -> Vec<(u32, u32)> {
    PAPER_MANOEUVRES
        .iter()
        .flat_map(|m| [(m.number, 1), (m.number, 2)])
        .collect()
}

/// The `montecarlo.json` document: per step and metric, the distribution per joint.
pub fn monte_carlo_json(mc: &MonteCarlo) -> Value {
    let steps: Vec<Value> = step_labels()
        .iter()
        .enumerate()
        .map(|(i, (manoeuvre, step))| {
            let mut entry = json!({"manoeuvre": manoeuvre, "step": step});
            for (name, metric) in MONTE_CARLO_METRICS {
                entry[name] = Value::Array(
                    (0..3)
                        .map(|j| distribution_json(mc.distribution_of(i, j, metric)))
                        .collect(),
                );
            }
            entry
        })
        .collect();
    json!({
        "samples": mc.samples.len(),
        "seed": mc.seed,
        "spread": match mc.spread { Spread::Uniform => "uniform", Spread::Normal => "normal" },
        "tolerance": crate::montecarlo::TABLE1_TOLERANCE,
        "steps": steps,
    })
}

/// The `montecarlo.md` table: mean [p5, p95] per step and joint.
pub fn monte_carlo_markdown(mc: &MonteCarlo) -> String {
    let mut md = format!(
        "# Monte Carlo over Table 1's ± 10 % tolerances\n\n{} samples, seed {}, {:?} spread. \
         Each cell: mean [5th, 95th percentile], joints 1 / 2 / 3.\n\n\
         | manoeuvre | step | steady-state diff (deg) | max diff (deg) | lag (ms) |\n|---|---|---|---|---|\n",
        mc.samples.len(),
        mc.seed,
        mc.spread
    );
    let cell = |d: Option<Distribution3>| {
        d.map_or("–".to_string(), |d| {
            format!("{:.2} [{:.2}, {:.2}]", d.mean, d.p5, d.p95)
        })
    };
    for (i, (manoeuvre, step)) in step_labels().iter().enumerate() {
        let columns: Vec<String> = MONTE_CARLO_METRICS
            .iter()
            .map(|(_, metric)| {
                (0..3)
                    .map(|j| cell(mc.distribution_of(i, j, metric)))
                    .collect::<Vec<_>>()
                    .join(" / ")
            })
            .collect();
        let _ = writeln!(md, "| {manoeuvre} | {step} | {} |", columns.join(" | "));
    }
    md
}

/// Writes `montecarlo.json` and `montecarlo.md` into `dir` (created if missing).
///
/// # Errors
/// The I/O error, with the file it concerns.
pub fn write_monte_carlo(dir: &Path, mc: &MonteCarlo) -> Result<(), String> {
    write_json_and_markdown(
        dir,
        "montecarlo",
        &monte_carlo_json(mc),
        &monte_carlo_markdown(mc),
    )
}

fn model_name(m: Option<leg_dynamics::Model>) -> &'static str {
    match m {
        None => "none",
        Some(leg_dynamics::Model::Full) => "full",
        Some(leg_dynamics::Model::Simplified) => "simplified",
    }
}

/// The `controllers.json` document.
pub fn controllers_json(results: &[crate::controllers::TrackingResult]) -> Value {
    json!({
        "plant": "full",
        "computed_torque_gains": {"kp": 900.0, "kd": 60.0},
        "results": results.iter().map(|r| json!({
            "task": r.task,
            "controller": r.controller,
            "internal_model": model_name(r.internal_model),
            "rms_error_deg": r.rms_error_deg,
            "peak_error_deg": r.peak_error_deg,
            "cost_ns": r.cost_ns,
        })).collect::<Vec<_>>(),
    })
}

/// The `controllers.md` table.
pub fn controllers_markdown(results: &[crate::controllers::TrackingResult]) -> String {
    let mut md = String::from(
        "# Controllers on the full plant: full against simplified internal model\n\n\
         RMS of ‖q − q_d‖ and peak |qᵢ − q_d,i| in degrees; cost is one controller step, measured \
         in this run. PD gains are the paper's; computed torque uses Kp = 900 s⁻², Kd = 60 s⁻¹.\n\n\
         | task | controller | internal model | RMS error (deg) | peak error (deg) | cost (ns) |\n|---|---|---|---:|---:|---:|\n",
    );
    for r in results {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.3} | {:.3} | {:.1} |",
            r.task,
            r.controller,
            model_name(r.internal_model),
            r.rms_error_deg,
            r.peak_error_deg,
            r.cost_ns
        );
    }
    md
}

/// Writes `controllers.json` and `controllers.md` into `dir` (created if missing).
///
/// # Errors
/// The I/O error, with the file it concerns.
pub fn write_controllers(
    dir: &Path,
    results: &[crate::controllers::TrackingResult],
) -> Result<(), String> {
    write_json_and_markdown(
        dir,
        "controllers",
        &controllers_json(results),
        &controllers_markdown(results),
    )
}
