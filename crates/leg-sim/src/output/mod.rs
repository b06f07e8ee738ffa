//! Writing results: CSV ([`csv`]), JSON (serde) and Markdown ([`markdown`]).
//!
//! Results and measured times go to separate files: `summary.json` and `controllers.json`
//! hold only results, the same bit for bit on every run, and `timing.json` and
//! `controllers_timing.json` the times measured in that run.

pub mod csv;
pub mod markdown;

use core::fmt;
use std::fs;
use std::path::{Path, PathBuf};

use serde::Serialize;

pub use self::csv::{write_step_csv, write_trajectory_csv};
use crate::study::controllers::{Comparison, ComparisonTiming};
use crate::study::montecarlo::MonteCarlo;
use crate::study::paper::{Study, Timing};

/// A file or folder that could not be written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WriteError {
    /// The file or folder.
    pub path: PathBuf,
    /// Why.
    pub reason: String,
}

impl WriteError {
    fn new(path: &Path, reason: impl fmt::Display) -> Self {
        Self {
            path: path.to_path_buf(),
            reason: reason.to_string(),
        }
    }
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.reason)
    }
}

impl std::error::Error for WriteError {}

/// Creates `dir` and its parents if missing.
///
/// # Errors
/// The I/O error, with the folder.
pub fn create_dir(dir: &Path) -> Result<(), WriteError> {
    fs::create_dir_all(dir).map_err(|e| WriteError::new(dir, e))
}

/// Writes `text` to `path`.
///
/// # Errors
/// The I/O error, with the file.
pub fn write_text(path: &Path, text: &str) -> Result<(), WriteError> {
    fs::write(path, text).map_err(|e| WriteError::new(path, e))
}

/// Writes `document` to `path` as pretty JSON with a final newline (infinities, which JSON
/// lacks, as `null`).
///
/// # Errors
/// The I/O or serialisation error, with the file.
pub fn write_json(path: &Path, document: &impl Serialize) -> Result<(), WriteError> {
    let json = serde_json::to_string_pretty(document).map_err(|e| WriteError::new(path, e))?;
    write_text(path, &(json + "\n"))
}

/// Writes the paper's study into `dir` (created if missing): `manoeuvre{m}_step{s}.csv` per
/// step, `summary.json` (results only), `summary.md` (the table, and the measured times
/// when given) and, when given, `timing.json`.
///
/// # Errors
/// The first file that could not be written.
pub fn write_study(dir: &Path, study: &Study, timing: Option<&Timing>) -> Result<(), WriteError> {
    create_dir(dir)?;
    for step in &study.steps {
        let m = &step.metrics;
        let path = dir.join(format!("manoeuvre{}_step{}.csv", m.manoeuvre, m.step));
        write_step_csv(&path, step)?;
    }
    let summary = study.summary();
    write_json(&dir.join("summary.json"), &summary)?;
    write_text(
        &dir.join("summary.md"),
        &markdown::summary(&summary, timing),
    )?;
    timing.map_or(Ok(()), |t| write_json(&dir.join("timing.json"), t))
}

/// Writes `montecarlo.json` and `montecarlo.md` into `dir` (created if missing).
///
/// # Errors
/// The first file that could not be written.
pub fn write_monte_carlo(dir: &Path, mc: &MonteCarlo) -> Result<(), WriteError> {
    create_dir(dir)?;
    let summary = mc.summary();
    write_json(&dir.join("montecarlo.json"), &summary)?;
    write_text(&dir.join("montecarlo.md"), &markdown::monte_carlo(&summary))
}

/// Writes `controllers.json` (results only), `controllers.md` (with the costs when given)
/// and, when given, `controllers_timing.json` into `dir` (created if missing).
///
/// # Errors
/// The first file that could not be written.
pub fn write_controllers(
    dir: &Path,
    comparison: &Comparison,
    timing: Option<&ComparisonTiming>,
) -> Result<(), WriteError> {
    create_dir(dir)?;
    write_json(&dir.join("controllers.json"), comparison)?;
    write_text(
        &dir.join("controllers.md"),
        &markdown::controllers(comparison, timing),
    )?;
    timing.map_or(Ok(()), |t| {
        write_json(&dir.join("controllers_timing.json"), t)
    })
}
