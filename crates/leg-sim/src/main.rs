//! `leg-sim`: the command line of the simulator.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use leg_dynamics::Leg;
use leg_dynamics::control::PdGains;
use leg_sim::{LoopConfig, paper_study, report};

/// Simulate a quadruped robot's 3-joint leg under joint control, and reproduce the study of
/// Silvino et al. (2007) on its simplified dynamics.
#[derive(Debug, Parser)]
#[command(name = "leg-sim", version, about, long_about = None)]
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
