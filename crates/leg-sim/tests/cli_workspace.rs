//! `leg-sim workspace`: every file written, with the rows its grids give and the numbers the
//! library gives; bad arguments refused with exit code 2 before anything is written; an
//! output folder that cannot be written refused with exit code 1.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use leg_dynamics::Quadruped;
use leg_sim::forces::ConeModel;
use leg_sim::output::markdown;
use leg_sim::output::workspace::{
    self as ws_out, KinematicSummary, Limits, Settings, StaticSummary, WorkspaceSummary, YAWS_DEG,
    bound_kind,
};
use leg_sim::workspace::requirements::{self, RequirementsMonteCarlo};
use leg_sim::workspace::statics::STANCES;
use leg_sim::workspace::{Bound, Grid};

const FILES: [&str; 6] = [
    "workspace.json",
    "robot_workspace.csv",
    "leg_workspace.csv",
    "static_workspace.csv",
    "requirements.csv",
    "summary.md",
];

fn leg_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_leg-sim"))
}

/// A fresh folder under the system's temporary folder (not created).
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("leg-sim-ws-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn workspace(args: &[&str], out: &Path) -> Output {
    leg_sim()
        .arg("workspace")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// Every record of a CSV file, the header checked.
fn records(path: &Path, header: &[&str]) -> Vec<csv::StringRecord> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let found: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(found, header, "{}", path.display());
    reader.records().map(Result::unwrap).collect()
}

/// A CSV number: empty for none (NaN).
fn number(cell: &str) -> f64 {
    if cell.is_empty() {
        f64::NAN
    } else {
        cell.parse().unwrap()
    }
}

const KINEMATIC_HEADER: [&str; 8] = [
    "x_m",
    "y_m",
    "z_m",
    "yaw_deg",
    "inside",
    "bound",
    "bound_kind",
    "margin_rad",
];

/// Checks a kinematic workspace's rows: `yaws` blocks of `points³` rows, a margin exactly
/// where inside, and its inside count against the JSON's.
fn check_kinematic(
    rows: &[csv::StringRecord],
    points: usize,
    yaws: &[f64],
    json: &serde_json::Value,
) {
    let n = points.pow(3);
    assert_eq!(rows.len(), n * yaws.len());
    let kinds = [
        "joint_limit",
        "unreachable",
        "platform",
        "ground",
        "body",
        "feet",
        "speed",
        "acceleration",
    ];
    for (k, yaw) in yaws.iter().enumerate() {
        let block = &rows[k * n..(k + 1) * n];
        let mut inside = 0;
        for row in block {
            assert_eq!(number(&row[3]), *yaw);
            let is_inside: bool = row[4].parse().unwrap();
            assert!(!row[5].is_empty());
            assert!(kinds.contains(&&row[6]), "{:?}", &row[6]);
            let margin = number(&row[7]);
            if is_inside {
                inside += 1;
                assert_eq!(
                    &row[6], "joint_limit",
                    "inside, the bound is the nearest limit"
                );
                assert!(margin >= 0.0, "{row:?}");
            } else {
                assert!(margin.is_nan(), "{row:?}");
            }
        }
        assert_eq!(json["yaws"][k]["inside"], inside);
        assert_eq!(json["yaws"][k]["yaw_deg"], *yaw);
    }
    assert_eq!(
        json["grid"]["counts"],
        serde_json::json!([points, points, points])
    );
}

#[test]
fn small_grids_write_every_file_with_the_library_s_numbers() {
    let dir = scratch("small");
    let out = workspace(
        &["--points", "9", "--static-points", "5", "--samples", "20"],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in FILES {
        assert!(dir.join(name).is_file(), "{name} missing");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("workspace.json")).unwrap())
            .unwrap();
    assert_eq!(json["settings"]["points"], 9);
    assert_eq!(json["settings"]["cone"]["model"], "exact");
    assert_eq!(
        json["limits"]["torque_limit_nm"],
        serde_json::json!([3.0, 9.0, 4.0])
    );
    assert_eq!(
        json["limits"]["joint_lower_deg"],
        serde_json::json!([-60.0, -90.0, 0.0])
    );
    assert_eq!(json["limits"]["mu"], 0.5);
    assert_eq!(json["monte_carlo"]["samples"], 20);
    assert_eq!(json["monte_carlo"]["seed"], 2007);

    // The kinematic workspaces: points³ rows per yaw.
    let robot = records(&dir.join("robot_workspace.csv"), &KINEMATIC_HEADER);
    check_kinematic(&robot, 9, &YAWS_DEG, &json["robot"]);
    let leg = records(&dir.join("leg_workspace.csv"), &KINEMATIC_HEADER);
    check_kinematic(&leg, 9, &[0.0], &json["leg"]);
    // The nominal pose is inside the robot's workspace at yaw 0, and a volume is the
    // count times the cell.
    let yaw0 = &json["robot"]["yaws"][1];
    assert!(yaw0["inside"].as_u64().unwrap() > 0);
    let cell = (0.30 / 8.0) * (0.30 / 8.0) * (0.28 / 8.0);
    let volume = yaw0["volume_m3"].as_f64().unwrap();
    assert!((volume - yaw0["inside"].as_f64().unwrap() * cell).abs() < 1e-12);

    // The static workspace: 5 × 5 rows, a margin, a binding, a held, a least factor and its
    // binding column per stance set.
    let mut header = vec!["x_m", "y_m", "z_m", "reachable"];
    let columns: Vec<String> = ["margin", "binding", "held", "least", "least_binding"]
        .iter()
        .flat_map(|prefix| {
            STANCES
                .iter()
                .map(move |(s, _)| format!("{prefix}_{}", s.replace(' ', "_")))
        })
        .collect();
    header.extend(columns.iter().map(String::as_str));
    let statics = records(&dir.join("static_workspace.csv"), &header);
    assert_eq!(statics.len(), 25);
    let n = STANCES.len();
    for (k, _) in STANCES.iter().enumerate() {
        // Inside: the actual weight held, the factor 1 between the least factor and the margin.
        let inside: Vec<_> = statics
            .iter()
            .filter(|r| &r[4 + 2 * n + k] == "true")
            .collect();
        for r in &inside {
            assert!(
                number(&r[4 + 3 * n + k]) <= 1.0 && 1.0 <= number(&r[4 + k]),
                "{r:?}"
            );
        }
        let stance = &json["statics"]["stances"][k];
        assert_eq!(stance["inside"], inside.len());
        assert_eq!(stance["inside_share"], inside.len() as f64 / 25.0);
        // On the boundary: x or y at an edge of the body box (z has one point).
        let edge = |v: f64| (v.abs() - 0.15).abs() < 1e-12;
        let touches = inside
            .iter()
            .any(|r| edge(number(&r[0])) || edge(number(&r[1])));
        assert_eq!(stance["touches_boundary"], touches, "stance {k}");
    }
    let reachable = statics.iter().filter(|r| &r[3] == "true").count();
    assert_eq!(json["statics"]["reachable"], reachable);
    assert_eq!(json["statics"]["reachable_share"], reachable as f64 / 25.0);
    // The robot's workspace at the body yaws of the design: ±15° and level.
    assert_eq!(YAWS_DEG, [-15.0, 0.0, 15.0]);
    for row in &statics {
        assert_eq!(number(&row[2]), -0.11, "the nominal height");
        if &row[3] == "false" {
            assert!((4..4 + STANCES.len()).all(|c| row[c].is_empty()));
            assert!((4 + 3 * n..4 + 4 * n).all(|c| row[c].is_empty()));
            assert!((4 + 2 * n..4 + 3 * n).all(|c| &row[c] == "false"));
        }
    }
    assert!(json["statics"]["stances"][0]["inside"].as_u64().unwrap() > 0);

    // requirements.csv is requirements::check's report.
    let report = requirements::check(&Quadruped::<f64>::preset().unwrap(), [1.0; 3]);
    let rows = records(
        &dir.join("requirements.csv"),
        &["name", "pass", "margin", "unit", "detail"],
    );
    assert_eq!(rows.len(), report.requirements.len());
    for (row, r) in rows.iter().zip(&report.requirements) {
        assert_eq!(&row[0], r.name);
        assert_eq!(row[1].parse::<bool>().unwrap(), r.pass);
        let margin = number(&row[2]);
        assert!(
            margin == r.margin || (margin.is_nan() && r.margin.is_nan()),
            "{}: {margin} against {}",
            r.name,
            r.margin
        );
        assert_eq!(&row[3], r.unit);
        assert_eq!(&row[4], r.detail);
    }
    assert_eq!(
        json["requirements"]["sizing"],
        serde_json::json!(report.sizing)
    );

    // summary.md names every requirement with its verdict.
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    for r in &report.requirements {
        let verdict = if r.pass { "pass" } else { "fail" };
        assert!(
            md.contains(&format!("| {} | {verdict} |", r.name)),
            "{} missing or without {verdict}:\n{md}",
            r.name
        );
    }
    // What it prints is what it writes.
    assert_eq!(String::from_utf8_lossy(&out.stdout), md);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_pyramid_cone_is_recorded_and_a_second_run_writes_the_same_files() {
    let dir = scratch("pyramid");
    let args = [
        "--points",
        "5",
        "--static-points",
        "3",
        "--samples",
        "5",
        "--seed",
        "7",
        "--cone",
        "pyramid",
        "--faces",
        "4",
    ];
    let out = workspace(&args, &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("workspace.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["settings"]["cone"],
        serde_json::json!({"model": "pyramid", "faces": 4})
    );
    assert_eq!(json["monte_carlo"]["seed"], 7);
    let again = dir.join("again");
    assert!(workspace(&args, &again).status.success());
    for name in FILES {
        assert_eq!(
            std::fs::read(dir.join(name)).unwrap(),
            std::fs::read(again.join(name)).unwrap(),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_are_exit_code_2_naming_the_argument_and_write_nothing() {
    for (args, named) in [
        (&["--points", "0"][..], "--points"),
        (&["--points", "100000"][..], "--points"),
        (&["--static-points", "0"][..], "--static-points"),
        (&["--static-points", "100000"][..], "--static-points"),
        (&["--samples", "0"][..], "--samples"),
        (&["--samples", "100001"][..], "--samples"),
        (&["--cone", "banana"][..], "--cone"),
        (&["--faces", "2"][..], "--faces"),
        (&["--faces", "8"][..], "--faces"),
        (&["--seed=-1"][..], "--seed"),
    ] {
        let parent = scratch("bad");
        let out = workspace(args, &parent.join("out"));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert!(!parent.exists(), "{args:?} wrote {}", parent.display());
    }
}

/// More samples than an analysis may take (the robot's grid at its 3 yaws: 10⁷, the limit
/// Python has too) are refused before any work: one line naming `--points`, exit code 2,
/// nothing written. 149 points per axis is the most (149³ × 3 = 9 923 847 samples).
#[test]
fn more_samples_than_the_limit_are_refused_before_any_work() {
    let limit = leg_sim::workspace::MAX_GRID_POINTS;
    assert!(
        149_usize.pow(3) * YAWS_DEG.len() <= limit && 150_usize.pow(3) * YAWS_DEG.len() > limit
    );
    for points in ["150", "180", "215"] {
        let parent = scratch("too-many");
        let out = workspace(&["--points", points], &parent.join("out"));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{points}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.starts_with(&format!("leg-sim: --points {points}: "))
                && stderr.contains(&limit.to_string()),
            "{stderr}"
        );
        assert!(
            !parent.exists(),
            "--points {points} wrote {}",
            parent.display()
        );
    }
}

/// Samples within the limit whose memory the machine does not give (an address space of
/// 700 MB, the robot's 149³ × 3 samples needing more) are a one-line error and exit code 1,
/// not an abort, and no file is written.
#[cfg(unix)]
#[test]
fn samples_whose_memory_cannot_be_reserved_are_a_clean_error() {
    let parent = scratch("memory");
    let script = format!(
        "ulimit -v 700000 && exec \"$0\" workspace --points 149 --static-points 1 --samples 1 --out '{}'",
        parent.join("out").display()
    );
    let out = Command::new("sh")
        .args(["-c", &script, env!("CARGO_BIN_EXE_leg-sim")])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(
            "leg-sim: the robot's workspace: cannot reserve the memory of 9923847 samples"
        ),
        "{stderr}"
    );
    // The output folder's parent was made (to check it can be written in), nothing in it.
    let left: Vec<_> = std::fs::read_dir(&parent).map_or(Vec::new(), |d| d.collect());
    assert!(left.is_empty(), "wrote {left:?}");
    let _ = std::fs::remove_dir_all(&parent);
}

#[test]
fn an_output_folder_that_cannot_be_written_is_exit_code_1() {
    let file = scratch("file");
    std::fs::write(&file, "not a folder").unwrap();
    let out = workspace(
        &["--points", "3", "--static-points", "2", "--samples", "2"],
        &file.join("sub"),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot write"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn a_bound_s_kind_is_its_serde_tag() {
    for bound in [
        Bound::JointLimit {
            leg: "FR",
            joint: 1,
            upper: true,
        },
        Bound::Unreachable { leg: "FR" },
        Bound::Platform { leg: "FR" },
        Bound::Ground { leg: "FR" },
        Bound::Body,
        Bound::Feet {
            leg: "FR",
            other: "FL",
        },
        Bound::Speed { leg: "FR" },
        Bound::Acceleration { leg: "FR" },
    ] {
        assert_eq!(
            serde_json::to_value(bound).unwrap()["kind"],
            bound_kind(&bound)
        );
    }
}

/// A summary made by hand: the Markdown is a function of it alone.
#[test]
fn the_markdown_reports_every_part_of_the_summary() {
    let quad = Quadruped::<f64>::preset().unwrap();
    let report = requirements::check(&quad, [1.0; 3]);
    let grid = Grid::new([0.0; 3], [1.0; 3], [2, 2, 2]).unwrap();
    let kinematic = |sampled: &str, yaws: &[f64]| KinematicSummary {
        sampled: sampled.into(),
        grid,
        yaws: yaws
            .iter()
            .map(|&yaw_deg| ws_out::YawSummary {
                yaw_deg,
                inside: 3,
                volume_m3: 3.0,
                frontier: 2,
                touches_boundary: yaw_deg > 0.0,
            })
            .collect(),
    };
    let summary = WorkspaceSummary {
        settings: Settings {
            points: 2,
            static_points: 2,
            samples: 4,
            seed: 11,
            cone: ConeModel::Pyramid(6),
        },
        limits: Limits::of(quad.params()),
        monte_carlo: RequirementsMonteCarlo {
            samples: 4,
            seed: 11,
            pass_share: 0.25,
            per_requirement: report.requirements.iter().map(|r| (r.name, 0.75)).collect(),
            sizing_p95: [1.0, 2.0, 3.0],
        },
        requirements: report.clone(),
        robot: kinematic("body position in W", &[-15.0, 0.0, 15.0]),
        leg: kinematic("FR foot position in H", &[0.0]),
        statics: StaticSummary::of(
            &Grid::new([0.0, 0.0, -0.11], [1.0, 1.0, -0.11], [2, 2, 1]).unwrap(),
            &[],
        ),
    };
    let md = markdown::workspace(&summary);
    for r in &report.requirements {
        assert!(md.contains(r.name), "{}", r.name);
        assert!(md.contains(&format!("| {} | 75.0 % |", r.name)));
        // Its row: the verdict and the margin to four decimals with its unit.
        let verdict = if r.pass { "pass" } else { "fail" };
        let row = format!("| {verdict} | {:.4} {} |", r.margin, r.unit);
        assert!(md.contains(&row), "{row}");
    }
    // A margin that could not be evaluated is a dash.
    let mut unevaluated = summary.clone();
    unevaluated.requirements.requirements[0].margin = f64::NAN;
    unevaluated.requirements.requirements[0].pass = false;
    let md_nan = markdown::workspace(&unevaluated);
    let name = report.requirements[0].name;
    assert!(
        md_nan.contains(&format!("| {name} | fail | – |")),
        "{md_nan}"
    );
    // A pipe in a detail (`|f_t| = …`) is escaped: every row has as many cells as its header.
    assert!(md.contains("\\|f_t\\|"), "{md}");
    let mut columns = None;
    for line in md.lines() {
        if line.starts_with('|') {
            let cells = line.replace("\\|", "").matches('|').count();
            assert_eq!(*columns.get_or_insert(cells), cells, "{line}");
        } else {
            columns = None;
        }
    }
    assert!(md.contains("4 designs (seed 11)"));
    assert!(md.contains("25.0 % pass every requirement"));
    assert!(md.contains("| robot, yaw -15° |"));
    assert!(
        md.contains(
            "| robot, yaw 15° | body position in W | 3.000e0 | 3 | 2 | no: a lower bound |"
        )
    );
    assert!(md.contains("| leg FR | FR foot position in H |"));
    assert!(md.contains("pyramid of 6 faces"));
    assert!(md.contains("2 × 2 × 2 points"));
    assert!(md.contains("2 × 2 points, x ∈ [0.000, 1.000], y ∈ [0.000, 1.000], z = -0.110 m"));
    for (stance, _) in STANCES {
        assert!(
            md.contains(&format!("| {stance} | 0.0 % | yes |")),
            "{stance}"
        );
    }
    for j in 0..3 {
        assert!(md.contains(&format!(
            "| q{} | {:.2} | {} |",
            j + 1,
            report.sizing[j],
            report.torque_limit[j]
        )));
    }
}

#[test]
fn the_grids_are_the_documented_ones() {
    let quad = Quadruped::<f64>::preset().unwrap();
    let robot = ws_out::robot_grid(41).unwrap();
    assert_eq!(robot.lower, [-0.15, -0.15, -0.26]);
    assert_eq!(robot.upper, [0.15, 0.15, 0.02]);
    let leg = ws_out::leg_grid(&quad, 41).unwrap();
    let foot = quad.leg().forward_kinematics(&quad.params().nominal_stance);
    for k in 0..3 {
        assert!((leg.lower[k] - (foot[k] - 0.25)).abs() < 1e-15);
        assert!((leg.upper[k] - (foot[k] + 0.25)).abs() < 1e-15);
    }
    let statics = ws_out::static_grid(&quad, 21).unwrap();
    assert_eq!(statics.counts, [21, 21, 1]);
    assert!((statics.lower[2] + 0.11).abs() < 1e-12);
    assert!(ws_out::robot_grid(216).is_err(), "216³ > 10⁷");
    assert!(ws_out::robot_grid(215).is_ok());
}
