//! The command line: output files, and bad input giving a one-line error and exit code 2.

use std::process::Command;

fn leg_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_leg-sim"))
}

#[test]
fn reproduce_writes_csvs_and_summaries() {
    let dir = std::env::temp_dir().join(format!("leg-sim-cli-{}", std::process::id()));
    let out = leg_sim()
        .args(["reproduce", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"].as_array().unwrap().len(), 6);
    assert_eq!(summary["kp"], serde_json::json!([30.0, 30.0, 10.0]));
    assert_eq!(summary["steps"][0]["lag_ms"][1], serde_json::Value::Null);
    let csv = std::fs::read_to_string(dir.join("manoeuvre1_step1.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 1001,
        "header plus one row per tick including t = 0"
    );
    assert!(
        std::fs::read_to_string(dir.join("summary.md"))
            .unwrap()
            .contains("| 3 | 2 |")
    );
    assert!(summary.get("timing").is_none(), "times are not results");
    let timing: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("timing.json")).unwrap()).unwrap();
    assert!(timing["full_ns"].as_f64().unwrap() > 0.0);
    // A second run writes the same summary, byte for byte.
    let again = dir.join("again");
    let out = leg_sim()
        .args(["reproduce", "--out"])
        .arg(&again)
        .output()
        .unwrap();
    assert!(out.status.success());
    let bytes = |d: &std::path::Path, name: &str| std::fs::read(d.join(name)).unwrap();
    assert_eq!(bytes(&dir, "summary.json"), bytes(&again, "summary.json"));
    assert_eq!(
        bytes(&dir, "manoeuvre3_step2.csv"),
        bytes(&again, "manoeuvre3_step2.csv")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_argument_is_exit_code_2() {
    let out = leg_sim().arg("reproduce").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out"));
}

#[test]
fn unwritable_output_is_a_one_line_error_and_exit_code_1() {
    let file = std::env::temp_dir().join(format!("leg-sim-file-{}", std::process::id()));
    std::fs::write(&file, "not a folder").unwrap();
    let out = leg_sim()
        .args(["reproduce", "--out"])
        .arg(file.join("sub"))
        .output()
        .unwrap();
    std::fs::remove_file(&file).unwrap();
    // An I/O failure, not bad input: exit code 1.
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let error_lines: Vec<_> = stderr
        .lines()
        .filter(|l| l.starts_with("leg-sim:"))
        .collect();
    assert_eq!(error_lines.len(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
