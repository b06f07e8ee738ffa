//! `leg-sim`: the command line of the simulator.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use leg_dynamics::control::PdGains;
use leg_dynamics::{Leg, Quadruped};
use leg_sim::forces::ConeModel;
use leg_sim::output::workspace::{self as ws_out, Settings, WorkspaceRun, WorkspaceSummary};
use leg_sim::output::{self, markdown};
use leg_sim::scenario::Scenario;
use leg_sim::study::controllers::compare_controllers;
use leg_sim::study::force::{ForceSettings, force_study};
use leg_sim::study::montecarlo::{self, Spread};
use leg_sim::study::paper::measure_forward_dynamics;
use leg_sim::workspace::{self, kinematic, requirements, statics};
use leg_sim::{LoopConfig, paper_study};

/// Simulate a quadruped robot's 3-joint leg under joint control, and reproduce the study of
/// Silvino et al. (2007) on its simplified dynamics.
#[derive(Debug, Parser)]
#[command(
    name = "leg-sim",
    version,
    about,
    after_help = "Examples:\n  leg-sim reproduce --out out/study\n  leg-sim simulate scenarios/paper_manoeuvre2_step1.toml --out run.csv\n  leg-sim montecarlo --samples 1000 --seed 2007 --out out/mc\n  leg-sim workspace --out out/workspace\n  leg-sim workspace --points 61 --cone pyramid --faces 8 --out out/workspace-fine\n\nExit codes: 0 done, 1 a run that failed (diverged, or a file that could not be written), 2 bad input.\n\nAngles are in degrees in files people write (scenarios, waypoint CSVs, outputs) and radians in the library."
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
    /// Force control at the foot (docs/model.md §23): a Cartesian impedance controller with
    /// the full and the simplified internal model, in stance under Table 1's loads, in swing
    /// along the 0.10 m lift, and the simplified model's validity envelope over the leg's
    /// sagittal plane and joint speeds (5 % of 4.5 g N, 1 mm). Writes force.json,
    /// envelope.csv and force.md.
    Force {
        /// Output folder (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run one scenario file (TOML: leg, controller, loop, reference, initial state, foot
    /// force, ground; annotated examples in the repository's scenarios/ folder) and write its
    /// trajectory as CSV.
    Simulate {
        /// The scenario file.
        scenario: PathBuf,
        /// The CSV to write: t, angles (deg), velocities (rad/s), torques (N m), reference (deg),
        /// and with a `[ground]` the ground's force on the foot (N, in H).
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
    /// The preset quadruped's workspaces and Table 1 as requirements (docs/model.md §19): the
    /// robot's kinematic workspace (body positions in W, x, y in [-0.15, 0.15] m, z in
    /// [-0.26, 0.02] m, at yaws -15, 0 and 15 deg), leg FR's (foot positions within 0.25 m of
    /// the nominal foot in H), the static workspace (body x, y at the nominal height, feet at
    /// the nominal stance, all four feet and each tripod), and Table 1's requirements with a
    /// Monte Carlo over its ± 10 %. Writes workspace.json, robot_workspace.csv,
    /// leg_workspace.csv, static_workspace.csv, requirements.csv and summary.md.
    Workspace {
        /// Points per axis of the robot's and the leg's workspace grids (an analysis takes at
        /// most 10^7 samples: the robot's grid at 3 yaws has at most 149 per axis).
        #[arg(long, default_value_t = 41, value_parser = clap::value_parser!(u64).range(1..=MAX_AXIS_POINTS))]
        points: u64,
        /// Points per axis (x and y) of the static workspace's grid (at most 3162).
        #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u64).range(1..=MAX_AXIS_POINTS))]
        static_points: u64,
        /// Designs drawn for the Table 1 Monte Carlo (at most 100 000).
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=montecarlo::MAX_SAMPLES as u64))]
        samples: u64,
        /// Seed of the Monte Carlo: the same seed gives the same designs.
        #[arg(long, default_value_t = 2007)]
        seed: u64,
        /// The friction cone of the static workspace: the exact cone or an inscribed pyramid.
        #[arg(long, value_enum, default_value_t = Cone::Exact)]
        cone: Cone,
        /// Faces of the pyramid (with --cone pyramid; default 8).
        #[arg(long, value_parser = clap::value_parser!(u64).range(3..=MAX_FACES))]
        faces: Option<u64>,
        /// Folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The most points per axis `--points` and `--static-points` take; whether the grid they
/// make is small enough is `Grid::new`'s to say.
const MAX_AXIS_POINTS: u64 = workspace::MAX_GRID_POINTS as u64;

/// The most faces a friction pyramid may have.
const MAX_FACES: u64 = 1024;

/// The faces of the pyramid when `--faces` is not given.
const DEFAULT_FACES: usize = 8;

/// The friction cone's representation on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Cone {
    /// The exact (second-order) cone.
    Exact,
    /// An inscribed pyramid of --faces faces.
    Pyramid,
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
        Command::Force { out } => {
            drop(output::Staging::new(&out).map_err(|e| Run(e.to_string()))?);
            eprintln!("force control at the foot: stance, swing and the validity envelope ...");
            let study = force_study(&leg, &ForceSettings::default(), config)
                .map_err(|e| Run(e.to_string()))?;
            output::write_force(&out, &study).map_err(|e| Run(e.to_string()))?;
            print!("{}", markdown::force(&study));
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
        Command::Workspace {
            points,
            static_points,
            samples,
            seed,
            cone,
            faces,
            out,
        } => {
            let settings = workspace_settings(points, static_points, samples, seed, cone, faces)?;
            let run = run_workspace(settings, &out)?;
            let summary = WorkspaceSummary::of(&run);
            output::write_workspace(&out, &run, &summary).map_err(|e| Run(e.to_string()))?;
            print!("{}", markdown::workspace(&summary));
            eprintln!("wrote {}", out.display());
        }
    }
    Ok(())
}

/// The checked settings of `workspace`.
fn workspace_settings(
    points: u64,
    static_points: u64,
    samples: u64,
    seed: u64,
    cone: Cone,
    faces: Option<u64>,
) -> Result<Settings, Failure> {
    let size = |name: &str, n: u64| {
        usize::try_from(n).map_err(|_| Failure::Input(format!("{name} {n} is too large")))
    };
    let cone = match (cone, faces) {
        (Cone::Exact, Some(_)) => {
            return Err(Failure::Input(
                "--faces applies to --cone pyramid only".into(),
            ));
        }
        (Cone::Exact, None) => ConeModel::Exact,
        (Cone::Pyramid, faces) => {
            ConeModel::Pyramid(faces.map_or(Ok(DEFAULT_FACES), |f| size("--faces", f))?)
        }
    };
    Ok(Settings {
        points: size("--points", points)?,
        static_points: size("--static-points", static_points)?,
        samples: size("--samples", samples)?,
        seed,
        cone,
    })
}

/// Runs `workspace`'s analyses on the preset quadruped, once its grids and `out` are known
/// to be good, with a progress bar for each.
fn run_workspace(settings: Settings, out: &std::path::Path) -> Result<WorkspaceRun, Failure> {
    use Failure::{Input, Run};
    let quad = Quadruped::<f64>::preset().map_err(|e| Run(format!("the preset quadruped: {e}")))?;
    let points = settings.points;
    let robot_grid =
        ws_out::robot_grid(points).map_err(|e| Input(format!("--points {points}: {e}")))?;
    let leg_grid =
        ws_out::leg_grid(&quad, points).map_err(|e| Input(format!("--points {points}: {e}")))?;
    let yaws = ws_out::yaws();
    // Every analysis's samples are counted against the one limit before any work.
    workspace::sample_count(&robot_grid, yaws.len())
        .map_err(|e| Input(format!("--points {points}: the robot's workspace: {e}")))?;
    let static_points = settings.static_points;
    let static_grid = ws_out::static_grid(&quad, static_points)
        .map_err(|e| Input(format!("--static-points {static_points}: {e}")))?;
    // A folder that cannot be written fails now, not after the analyses.
    drop(output::Staging::new(out).map_err(|e| Run(e.to_string()))?);

    // Each analysis sets its bar's length to its count of samples.
    let bar = |message: &'static str| {
        let bar = montecarlo::progress_bar(0);
        bar.set_message(message);
        bar
    };
    let feet = quad.nominal_feet(&workspace::nominal_pose(&quad));
    let failed =
        |what: &'static str| move |e: workspace::SamplesError| Run(format!("the {what}: {e}"));
    let progress = bar("robot workspace");
    let robot = kinematic::robot_workspace(&quad, &feet, &robot_grid, &yaws, &progress)
        .map_err(failed("robot's workspace"))?;
    progress.finish();
    let progress = bar("leg workspace");
    let leg = kinematic::leg_workspace(&quad, ws_out::LEG, &leg_grid, &progress)
        .map_err(failed("leg's workspace"))?;
    progress.finish();
    let progress = bar("static workspace");
    let statics = statics::static_workspace(&quad, &feet, &static_grid, settings.cone, &progress)
        .map_err(failed("static workspace"))?;
    progress.finish();
    let report = requirements::check(&quad, [1.0; 3]);
    let progress = bar("Table 1 Monte Carlo");
    let monte_carlo =
        requirements::monte_carlo(quad.params(), settings.samples, settings.seed, &progress)
            .map_err(|e| {
                Run(format!(
                    "the Table 1 Monte Carlo drew an invalid design: {e}"
                ))
            })?;
    progress.finish();
    Ok(WorkspaceRun {
        settings,
        params: *quad.params(),
        requirements: report,
        monte_carlo,
        robot,
        leg,
        static_grid,
        statics,
    })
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
