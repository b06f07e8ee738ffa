//! The Markdown tables: what the CLI prints and writes beside the JSON.

use std::fmt::Write as _;

use super::workspace::{KinematicSummary, WorkspaceSummary, describe_cone};
use crate::control::ControllerKind;
use crate::study::controllers::{Comparison, ComparisonTiming};
use crate::study::force::ForceStudy;
use crate::study::montecarlo::{Distribution3, MonteCarloSummary};
use crate::study::paper::{StudySummary, Timing};

fn triple(x: &[f64; 3], digits: usize) -> String {
    format!("{:.digits$} / {:.digits$} / {:.digits$}", x[0], x[1], x[2])
}

/// One value for three equal ones, else the three.
fn per_joint(x: &[f64; 3]) -> String {
    if x.iter().all(|v| *v == x[0]) {
        format!("{}", x[0])
    } else {
        format!("{} / {} / {}", x[0], x[1], x[2])
    }
}

/// The `summary.md` table of the paper's study, with the measured cost of forward dynamics
/// when `timing` is given.
pub fn summary(summary: &StudySummary, timing: Option<&Timing>) -> String {
    let mut md = String::from(
        "# The paper's study: full against simplified model under PD\n\n\
         Per joint (1 / 2 / 3). Steady state is `q_full − q_simplified` at the end of the 1 s step; \
         the prediction solves `Kp (q_d − q) = G(q)`; lag is the full model's delay in reaching 90 % \
         of the step (ms, – for a joint the step does not move).\n\n\
         | manoeuvre | step | command (deg) | steady-state diff (deg) | predicted (deg) | max diff (deg) | lag (ms) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for s in &summary.steps {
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
    if let Some(t) = timing {
        let _ = write!(
            md,
            "\nOne forward-dynamics evaluation, measured in this run: full {:.1} ns, simplified {:.1} ns, \
             saving {:.0} % (the paper: about 9 %).\n",
            t.full_ns, t.simplified_ns, t.saving_percent
        );
    }
    md
}

/// The `montecarlo.md` table: mean [p5, p95] per step and joint.
pub fn monte_carlo(mc: &MonteCarloSummary) -> String {
    let mut md = format!(
        "# Monte Carlo over Table 1's ± 10 % tolerances\n\n{} samples, seed {}, {:?} spread. \
         Each cell: mean [5th, 95th percentile], joints 1 / 2 / 3.\n\n\
         | manoeuvre | step | steady-state diff (deg) | max diff (deg) | lag (ms) |\n|---|---|---|---|---|\n",
        mc.samples, mc.seed, mc.spread
    );
    let cells = |d: &[Option<Distribution3>; 3]| {
        d.map(|d| {
            d.map_or("–".to_string(), |d| {
                format!("{:.2} [{:.2}, {:.2}]", d.mean, d.p5, d.p95)
            })
        })
        .join(" / ")
    };
    for s in &mc.steps {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            s.manoeuvre,
            s.step,
            cells(&s.steady_state_diff_deg),
            cells(&s.max_abs_diff_deg),
            cells(&s.lag_ms)
        );
    }
    md
}

/// The `controllers.md` table, with each controller step's measured cost when `timing` is
/// given.
pub fn controllers(comparison: &Comparison, timing: Option<&ComparisonTiming>) -> String {
    let ct = &comparison.computed_torque_gains;
    let pd = &comparison.pd_gains;
    let pd_note = if *pd == ControllerKind::Pd.default_gains() {
        "PD gains are the paper's".to_owned()
    } else {
        format!(
            "PD gains are Kp = {} N m/rad, Kd = {} N m s/rad",
            per_joint(&pd.kp),
            per_joint(&pd.kd)
        )
    };
    let (cost_note, cost_header, cost_rule) = match timing {
        Some(_) => (
            "; cost is one controller step, measured in this run",
            " cost (ns) |",
            "---:|",
        ),
        None => ("", "", ""),
    };
    let mut md = format!(
        "# Controllers on the full plant: full against simplified internal model\n\n\
         RMS of ‖q − q_d‖ and peak |qᵢ − q_d,i| in degrees, over the simulated time given \
         (less than the task's if the run stopped early){cost_note}. {pd_note}; \
         computed torque uses Kp = {} s⁻², Kd = {} s⁻¹.\n\n\
         | task | controller | internal model | RMS error (deg) | peak error (deg) | over (s) |{cost_header}\n\
         |---|---|---|---:|---:|---:|{cost_rule}\n",
        per_joint(&ct.kp),
        per_joint(&ct.kd)
    );
    for (i, r) in comparison.results.iter().enumerate() {
        let model = r.internal_model.map_or("none", |m| m.name());
        let _ = write!(
            md,
            "| {} | {} | {model} | {:.3} | {:.3} | {:.3} |",
            r.task, r.controller, r.rms_error_deg, r.peak_error_deg, r.duration_s
        );
        if let Some(cost) = timing.and_then(|t| t.results.get(i)) {
            let _ = write!(md, " {:.1} |", cost.cost_ns);
        }
        md.push('\n');
    }
    md
}

/// `text` fit for a table cell: its pipes (`|f_t|`) escaped, so that they do not split it.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// A margin with its unit, or `–` for none (a requirement that could not be evaluated).
fn margin(value: f64, unit: &str) -> String {
    if value.is_nan() {
        "–".into()
    } else {
        format!("{value:.4} {unit}")
    }
}

/// `a × b × c points over x [lo, hi], y [lo, hi], z [lo, hi] m`, one-point axes as their value.
fn grid(g: &crate::workspace::Grid) -> String {
    let counts: Vec<String> = g
        .counts
        .iter()
        .filter(|n| **n > 1)
        .map(ToString::to_string)
        .collect();
    let counts = if counts.is_empty() {
        "1".to_string()
    } else {
        counts.join(" × ")
    };
    let axes: Vec<String> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            if g.counts[k] > 1 {
                format!("{name} ∈ [{:.3}, {:.3}]", g.lower[k], g.upper[k])
            } else {
                format!("{name} = {:.3}", 0.5 * (g.lower[k] + g.upper[k]))
            }
        })
        .collect();
    format!("{counts} points, {} m", axes.join(", "))
}

fn percent(share: f64) -> String {
    format!("{:.1} %", 100.0 * share)
}

/// One row per yaw of `w`, named `name` (with the yaw when `with_yaw`).
fn kinematic_rows(md: &mut String, name: &str, with_yaw: bool, w: &KinematicSummary) {
    for y in &w.yaws {
        let name = if with_yaw {
            format!("{name}, yaw {}°", y.yaw_deg)
        } else {
            name.to_string()
        };
        let encloses = if y.touches_boundary {
            "no: a lower bound"
        } else {
            "yes"
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {:.3e} | {} | {} | {encloses} |",
            w.sampled, y.volume_m3, y.inside, y.frontier,
        );
    }
}

/// The `summary.md` of `leg-sim workspace`: Table 1's requirements, the actuator sizing, the
/// Monte Carlo's pass shares, the workspaces' volumes and the static workspace's shares.
pub fn workspace(s: &WorkspaceSummary) -> String {
    let l = &s.limits;
    let mut md = format!(
        "# The quadruped's workspaces and Table 1's requirements\n\n\
         The preset quadruped: torque limits {} N m, joint limits q1 ∈ [{:.0}°, {:.0}°], \
         q2 ∈ [{:.0}°, {:.0}°], q3 ∈ [{:.0}°, {:.0}°], joint speeds up to {:.2} rad/s, μ = {}, \
         normal force in [{}, {}] N.\n\n\
         ## Table 1 as requirements (leg FR; the four are identical)\n\n\
         | requirement | result | margin | where |\n|---|---|---:|---|\n",
        per_joint(&l.torque_limit_nm),
        l.joint_lower_deg[0],
        l.joint_upper_deg[0],
        l.joint_lower_deg[1],
        l.joint_upper_deg[1],
        l.joint_lower_deg[2],
        l.joint_upper_deg[2],
        l.joint_speed_limit_rad_s[0],
        l.mu,
        l.normal_min_n,
        l.normal_max_n,
    );
    let report = &s.requirements;
    for r in &report.requirements {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            cell(r.name),
            if r.pass { "pass" } else { "fail" },
            margin(r.margin, r.unit),
            cell(&r.detail)
        );
    }
    let _ = write!(
        md,
        "\nAll requirements: {} ({} foot positions checked).\n\n\
         ## Actuator sizing\n\n\
         The largest torque each joint needs over the displacement box under Table 1's loads, \
         against its limit; the 95th percentile over the Monte Carlo's designs.\n\n\
         | joint | needed (N m) | limit (N m) | share of the limit | Monte Carlo p95 (N m) |\n\
         |---|---:|---:|---:|---:|\n",
        if report.pass() { "pass" } else { "fail" },
        report.points
    );
    for j in 0..3 {
        let _ = writeln!(
            md,
            "| q{} | {:.2} | {} | {} | {:.2} |",
            j + 1,
            report.sizing[j],
            report.torque_limit[j],
            percent(report.sizing[j] / report.torque_limit[j]),
            s.monte_carlo.sizing_p95[j]
        );
    }
    let mc = &s.monte_carlo;
    let _ = write!(
        md,
        "\n## Monte Carlo over Table 1's ± 10 %\n\n\
         {} designs (seed {}) within ± 10 % of the leg's lengths, thickness and masses and of \
         each load: {} pass every requirement.\n\n\
         | requirement | designs passing |\n|---|---:|\n",
        mc.samples,
        mc.seed,
        percent(mc.pass_share)
    );
    for (name, share) in &mc.per_requirement {
        let _ = writeln!(md, "| {} | {} |", cell(name), percent(*share));
    }
    let _ = write!(
        md,
        "\n## Kinematic workspaces\n\n\
         Robot: {}; leg: {}.\n\n\
         | workspace | sampled | volume (m³) | samples inside | frontier samples | grid encloses it |\n\
         |---|---|---:|---:|---:|---|\n",
        grid(&s.robot.grid),
        grid(&s.leg.grid)
    );
    kinematic_rows(&mut md, "robot", true, &s.robot);
    kinematic_rows(&mut md, "leg FR", false, &s.leg);
    let st = &s.statics;
    let _ = write!(
        md,
        "\n## Static workspace\n\n\
         Level body over {}, feet fixed at the nominal stance, {} friction cone: {} of the \
         positions are reachable. Inside: the stance holds the robot's actual weight (the \
         factor 1 between the least factor on the weight it holds and its load margin).\n\n\
         | stance | inside | grid encloses it |\n|---|---:|---|\n",
        grid(&st.grid),
        describe_cone(s.settings.cone),
        percent(st.reachable_share)
    );
    for stance in &st.stances {
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            stance.stance,
            percent(stance.inside_share),
            if stance.touches_boundary {
                "no: a lower bound"
            } else {
                "yes"
            }
        );
    }
    md
}

/// The `force.md` summary of the force-control study.
pub fn force(study: &ForceStudy) -> String {
    let st = &study.settings;
    let mut md = format!(
        "# Force control at the foot: full against simplified internal model\n\n\
         Cartesian impedance, K_c = {} N/m, B_c = {} N s/m.\n\n\
         ## Stance: Table 1's loads at q = ({:.0}, {:.0}, {:.0}) deg, gravity compensation\n\n\
         The ground force that holds the leg at rest on its reference, against the one asked for.\n\n\
         | load | F_d (N) | full: error (%) | simplified: F (N) | simplified: error (%) | predicted J⁻ᵀG (N) |\n\
         |---|---|---:|---|---:|---|\n",
        per_joint(&st.stiffness),
        per_joint(&st.damping),
        st.stance_q[0].to_degrees(),
        st.stance_q[1].to_degrees(),
        st.stance_q[2].to_degrees(),
    );
    // Rounded to the table's 0.01 N, with no "-0.00" for a rounding residue.
    let n = |x: f64| if x.abs() < 0.005 { 0.0 } else { x };
    let v = |f: &[f64; 3]| format!("({:.2}, {:.2}, {:.2})", n(f[0]), n(f[1]), n(f[2]));
    for r in &study.stance {
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} | {} | {:.1} | {} |",
            r.load,
            v(&r.demand_n),
            r.full_error_pct,
            v(&r.simplified_n),
            r.simplified_error_pct,
            v(&r.predicted_error_n)
        );
    }
    md.push_str(
        "\n## Swing: the gait path's 0.10 m lift, inverse-dynamics feed-forward\n\n\
         | internal model | RMS foot error (mm) | peak foot error (mm) |\n|---|---:|---:|\n",
    );
    for r in &study.swing {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.3} |",
            r.model, r.rms_error_mm, r.peak_error_mm
        );
    }
    let n = study.envelope.len();
    let valid_without_c: Vec<f64> = study
        .envelope
        .iter()
        .filter_map(|p| p.max_speed_without_coriolis_rad_s)
        .collect();
    let mut force: Vec<f64> = study
        .envelope
        .iter()
        .map(|p| p.force_error_at_rest_pct)
        .collect();
    force.sort_by(f64::total_cmp);
    let median = |v: &[f64]| v.get(v.len() / 2).copied().unwrap_or(f64::NAN);
    let mut speeds = valid_without_c.clone();
    speeds.sort_by(f64::total_cmp);
    let _ = write!(
        md,
        "\n## Validity envelope: {n} foot positions of the sagittal plane, joint speeds to {:.2} rad/s\n\n\
         Within {:.0} % of 4.5 g N in force and {:.1} mm in position, in every direction of q̇:\n\n\
         - the simplified model (no C, no G): at {:.1} % of the positions even at rest; its force error at rest is \
         {:.1} % at the median position (from {:.1} % to {:.1} %);\n\
         - a model without C only: at rest everywhere, and up to a median of {:.2} rad/s (from {:.2} to {:.2}).\n",
        st.max_speed,
        100.0 * st.force_tolerance,
        1e3 * st.position_tolerance,
        100.0 * study.share_valid_at_rest(),
        median(&force),
        force.first().copied().unwrap_or(f64::NAN),
        force.last().copied().unwrap_or(f64::NAN),
        median(&speeds),
        speeds.first().copied().unwrap_or(f64::NAN),
        speeds.last().copied().unwrap_or(f64::NAN),
    );
    md
}
