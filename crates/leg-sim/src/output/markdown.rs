//! The Markdown tables: what the CLI prints and writes beside the JSON.

use std::fmt::Write as _;

use crate::study::controllers::{Comparison, ComparisonTiming};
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
         RMS of ‖q − q_d‖ and peak |qᵢ − q_d,i| in degrees{cost_note}. PD gains are the paper's; \
         computed torque uses Kp = {} s⁻², Kd = {} s⁻¹.\n\n\
         | task | controller | internal model | RMS error (deg) | peak error (deg) |{cost_header}\n\
         |---|---|---|---:|---:|{cost_rule}\n",
        per_joint(&ct.kp),
        per_joint(&ct.kd)
    );
    for (i, r) in comparison.results.iter().enumerate() {
        let model = r.internal_model.map_or("none", |m| m.name());
        let _ = write!(
            md,
            "| {} | {} | {model} | {:.3} | {:.3} |",
            r.task, r.controller, r.rms_error_deg, r.peak_error_deg
        );
        if let Some(cost) = timing.and_then(|t| t.results.get(i)) {
            let _ = write!(md, " {:.1} |", cost.cost_ns);
        }
        md.push('\n');
    }
    md
}
