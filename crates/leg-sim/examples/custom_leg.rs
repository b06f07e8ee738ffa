//! A custom leg from a scenario file: reads it, runs it as written, then again with the
//! full internal model in place of the file's controller model, and prints how each tracks
//! the move and how hard the actuators work.
//!
//!     cargo run --release -p leg-sim --example custom_leg [-- scenarios/custom_leg_computed_torque.toml]

use std::path::PathBuf;
use std::process::ExitCode;

use leg_dynamics::Model;
use leg_sim::Trajectory;
use leg_sim::scenario::Scenario;

fn main() -> ExitCode {
    let path = std::env::args_os().nth(1).map_or_else(
        || {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../../scenarios/custom_leg_computed_torque.toml")
        },
        PathBuf::from,
    );
    let mut scenario = match Scenario::from_file(&path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let p = scenario.leg.params();
    println!(
        "{}: a2 = {} m, a3 = {} m, m = {:.2} kg, torque limit {:?} N m",
        path.display(),
        p.a2,
        p.a3,
        p.m1 + p.m2 + p.m3,
        p.torque_limit.as_slice()
    );
    let (kind, gains) = (scenario.controller.kind(), scenario.controller.gains());
    let written = scenario.controller.internal_model();
    // The file's controller, then the same law and gains on the other internal model (a PD
    // has none: it runs once).
    let mut models = vec![written];
    if let Some(m) = written {
        models.push(Some(match m {
            Model::Full => Model::Simplified,
            Model::Simplified => Model::Full,
        }));
    }
    for (i, model) in models.into_iter().enumerate() {
        if let (true, Some(model)) = (i > 0, model) {
            scenario.controller = match kind.build(&scenario.leg, model, &gains) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("{e}");
                    return ExitCode::FAILURE;
                }
            };
        }
        let label = match model {
            None => format!("{kind}"),
            Some(m) => format!(
                "{kind}, {} internal model{}",
                m.name(),
                if i == 0 { " (as written)" } else { "" }
            ),
        };
        match scenario.run() {
            Ok(run) => report(&label, &run),
            Err(stop) => {
                eprintln!("{label}: {stop}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}

/// RMS and largest tracking error (deg) per joint, and the largest torque (N m).
fn report(label: &str, run: &Trajectory) {
    let n = run.q.len() as f64;
    let mut rms = [0.0; 3];
    let mut worst = [0.0_f64; 3];
    let mut peak = [0.0_f64; 3];
    for ((q, q_des), tau) in run.q.iter().zip(&run.q_des).zip(&run.tau) {
        for j in 0..3 {
            let e = (q_des[j] - q[j]).to_degrees();
            rms[j] += e * e / n;
            worst[j] = worst[j].max(e.abs());
            peak[j] = peak[j].max(tau[j].abs());
        }
    }
    let rms = rms.map(f64::sqrt);
    println!(
        "{label}: tracking error RMS {rms:.3?} deg, largest {worst:.3?} deg; largest torque {peak:.2?} N m"
    );
}
