//! `leg-sim`: the command line of the simulator.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use leg_dynamics::Leg;
use leg_dynamics::control::PdGains;
use leg_sim::output::{self, markdown};
use leg_sim::scenario::Scenario;
use leg_sim::study::controllers::compare_controllers;
use leg_sim::study::montecarlo::{self, Spread};
use leg_sim::study::paper::measure_forward_dynamics;
use leg_sim::{LoopConfig, paper_study};

/// Simulate a quadruped robot's 3-joint leg under joint control, and reproduce the study of
/// Silvino et al. (2007) on its simplified dynamics.
#[derive(Debug, Parser)]
#[command(
    name = "leg-sim",
    version,
    about,
    after_help = "Examples:\n  leg-sim reproduce --out out/study\n  leg-sim simulate scenarios/paper_manoeuvre2_step1.toml --out run.csv\n  leg-sim montecarlo --samples 1000 --seed 2007 --out out/mc\n\nExit codes: 0 done, 1 a run that failed (diverged, or a file that could not be written), 2 bad input.\n\nAngles are in degrees in files people write (scenarios, waypoint CSVs, outputs) and radians in the library."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Reproduce the paper's study (Sect. 4): three manoeuvres, full against simplified model
    /// under PD. Writes one CSV per manoeuvre and step, summary.json and summary.md, and the
    /// measured cost of forward dynamics in timing.json.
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
    /// controllers.md, and the measured cost of each controller step in
    /// controllers_timing.json.
    Controllers {
        /// Folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run the paper's study on legs drawn within Table 1's ± 10 % tolerances (lengths,
    /// link thickness, masses) and report the mean and 5th/95th percentiles of each result.
    /// Writes montecarlo.json and montecarlo.md.
    Montecarlo {
        /// Number of sampled legs (at most 100 000: each runs the whole study).
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=montecarlo::MAX_SAMPLES as u64))]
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

/// Why a command failed: bad input (exit 2) or a failure while running it (exit 1).
enum Failure {
    /// A scenario, argument or parameter that is wrong: exit code 2.
    Input(String),
    /// A run that diverged, or a file that could not be written: exit code 1.
    Run(String),
}

fn run(cli: Cli) -> Result<(), Failure> {
    use Failure::{Input, Run};
    let config = LoopConfig::default();
    let gains = PdGains::paper_default();
    let leg = Leg::paper_default();
    match cli.command {
        Command::Reproduce { out } => {
            // A folder that cannot be written fails now, not after the study.
            drop(output::Staging::new(&out).map_err(|e| Run(e.to_string()))?);
            eprintln!("running the paper's study: 3 manoeuvres x 2 steps x 2 models ...");
            let study = paper_study(&leg, &gains, config);
            let timing = measure_forward_dynamics(&leg);
            output::write_study(&out, &study, Some(&timing)).map_err(|e| Run(e.to_string()))?;
            print!("{}", markdown::summary(&study.summary(), Some(&timing)));
            eprintln!("wrote {}", out.display());
        }
        Command::Controllers { out } => {
            drop(output::Staging::new(&out).map_err(|e| Run(e.to_string()))?);
            eprintln!("comparing 7 controllers on 4 tasks ...");
            let (comparison, timing) =
                compare_controllers(&leg, config).map_err(|e| Run(e.to_string()))?;
            output::write_controllers(&out, &comparison, Some(&timing))
                .map_err(|e| Run(e.to_string()))?;
            print!("{}", markdown::controllers(&comparison, Some(&timing)));
            eprintln!("wrote {}", out.display());
        }
        Command::Simulate { scenario, out } => {
            let run = Scenario::from_file(&scenario)
                .map_err(|e| Input(format!("{}: {e}", scenario.display())))?
                .run()
                .map_err(|e| Run(format!("{}: {e}", scenario.display())))?;
            output::write_trajectory_csv(&out, &run).map_err(|e| Run(e.to_string()))?;
            eprintln!("wrote {} ({} samples)", out.display(), run.t.len());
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
                .map_err(|_| Input(format!("--samples {samples} is too large")))?;
            drop(output::Staging::new(&out).map_err(|e| Run(e.to_string()))?);
            let bar = montecarlo::progress_bar(samples);
            let mc = montecarlo::run(samples, seed, spread, &gains, config, bar)
                .map_err(|(i, e)| Run(format!("sample {i} drew an invalid leg: {e}")))?;
            output::write_monte_carlo(&out, &mc).map_err(|e| Run(e.to_string()))?;
            print!("{}", markdown::monte_carlo(&mc.summary()));
            eprintln!("wrote {}", out.display());
        }
    }
    Ok(())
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
        Err(Failure::Input(message)) => {
            eprintln!("leg-sim: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            eprintln!("leg-sim: {message}");
            ExitCode::from(1)
        }
    }
}
