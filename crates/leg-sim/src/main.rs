//! `leg-sim`: the command line of the simulator.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use leg_dynamics::Leg;
use leg_dynamics::control::PdGains;
use leg_sim::controllers::compare_controllers;
use leg_sim::montecarlo::{self, Spread};
use leg_sim::scenario::Scenario;
use leg_sim::{LoopConfig, paper_study, report};

/// Simulate a quadruped robot's 3-joint leg under joint control, and reproduce the study of
/// Silvino et al. (2007) on its simplified dynamics.
#[derive(Debug, Parser)]
#[command(
    name = "leg-sim",
    version,
    about,
    after_help = "Examples:\n  leg-sim reproduce --out out/study\n  leg-sim simulate scenarios/paper_manoeuvre2_step1.toml --out run.csv\n  leg-sim montecarlo --samples 1000 --seed 2007 --out out/mc\n\nAngles are in degrees in files people write (scenarios, waypoint CSVs, outputs) and radians in the library."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Reproduce the paper's study (Sect. 4): three manoeuvres, full against simplified model
    /// under PD. Writes one CSV per manoeuvre and step, summary.json and summary.md.
    Reproduce {
        /// Folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run one scenario file (TOML: leg, controller, loop, reference, initial state, foot
    /// force; annotated examples in the repository's scenarios/ folder) and write its
    /// trajectory as CSV.
    Simulate {
        /// The scenario file.
        scenario: PathBuf,
        /// The CSV to write: t, angles (deg), velocities (rad/s), torques (N m), reference (deg).
        #[arg(long)]
        out: PathBuf,
    },
    /// Compare every controller (PD, PD + gravity, feed-forward, computed torque), each with
    /// the full and the simplified internal model, on the full plant: the paper's steps and a
    /// gait-like foot path (Table 1's 0.10 m lift, 0.08 m stride). Writes controllers.json and
    /// controllers.md.
    Controllers {
        /// Folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run the paper's study on legs drawn within Table 1's ± 10 % tolerances (lengths,
    /// link thickness, masses) and report the mean and 5th/95th percentiles of each result.
    /// Writes montecarlo.json and montecarlo.md.
    Montecarlo {
        /// Number of sampled legs.
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..))]
        samples: u64,
        /// Seed: the same seed gives the same results, bit for bit, on any number of threads.
        #[arg(long, default_value_t = 2007)]
        seed: u64,
        /// Draw from a normal distribution (± 10 % as its 95 % range) instead of uniform.
        #[arg(long)]
        normal: bool,
        /// Folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Reproduce { out } => {
            eprintln!("running the paper's study: 3 manoeuvres x 2 steps x 2 models ...");
            let study = paper_study(
                &Leg::paper_default(),
                &PdGains::paper_default(),
                LoopConfig::default(),
            );
            report::write_study(&out, &study)?;
            print!("{}", report::summary_markdown(&study));
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Controllers { out } => {
            eprintln!("comparing 7 controllers on 4 tasks ...");
            let results = compare_controllers(&Leg::paper_default(), LoopConfig::default())
                .map_err(|e| e.to_string())?;
            report::write_controllers(&out, &results)?;
            print!("{}", report::controllers_markdown(&results));
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Simulate { scenario, out } => {
            let scenario = Scenario::from_file(&scenario)?;
            let run = scenario.run();
            report::write_trajectory_csv(&out, &run)?;
            eprintln!("wrote {} ({} samples)", out.display(), run.t.len());
            Ok(())
        }
        Command::Montecarlo {
            samples,
            seed,
            normal,
            out,
        } => {
            let spread = if normal {
                Spread::Normal
            } else {
                Spread::Uniform
            };
            let samples = usize::try_from(samples)
                .map_err(|_| format!("--samples {samples} is too large"))?;
            let mc = montecarlo::run(
                samples,
                seed,
                spread,
                &PdGains::paper_default(),
                LoopConfig::default(),
                montecarlo::progress_bar(samples),
            )
            .map_err(|(i, e)| format!("sample {i} drew an invalid leg: {e}"))?;
            report::write_monte_carlo(&out, &mc)?;
            print!("{}", report::monte_carlo_markdown(&mc));
            eprintln!("wrote {}", out.display());
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("leg-sim: {message}");
            ExitCode::from(2)
        }
    }
}
