//! Writing results: CSV ([`csv`]), JSON (serde) and Markdown ([`markdown`]); the files of
//! `leg-sim workspace` and the grids it samples in [`workspace`].
//!
//! Results and measured times go to separate files: `summary.json` and `controllers.json`
//! hold only results, the same bit for bit on every run, and `timing.json` and
//! `controllers_timing.json` the times measured in that run.
//!
//! Output is all or nothing. Each file is written to a temporary file beside it and renamed
//! into place (beside the file a symbolic link points to, so that the link stays; a FIFO or
//! a character device is written through, see [`write_atomically`]); a study's files are written into a temporary folder beside the output folder
//! and moved in only once every one of them is written. A failure leaves the output folder
//! as it was.

pub mod csv;
pub mod markdown;
pub mod workspace;

use core::fmt;
use std::fs;
use std::path::{Path, PathBuf};

use serde::Serialize;

pub use self::csv::{write_step_csv, write_trajectory_csv};
pub use self::workspace::write_workspace;
use crate::study::controllers::{Comparison, ComparisonTiming};
use crate::study::force::ForceStudy;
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

/// The folder `path` is in: empty for a bare name, which the file system calls read as the
/// working folder; `.` for a root, which has none.
fn folder_of(path: &Path) -> &Path {
    path.parent().unwrap_or(Path::new("."))
}

/// Writes `path` through `write`.
///
/// What `path` names decides how:
/// - a regular file, or nothing yet: `write` is given a temporary file in the same folder,
///   renamed into place only if `write` succeeds and removed otherwise, so that a failed
///   run leaves the file as it was;
/// - a symbolic link (or a chain of them): the same for the file it points to, staged
///   beside that file and renamed over it, so that the link stays a link;
/// - a FIFO or a character device (`/dev/null`, a terminal, `/dev/stdout`): written
///   through, opened for writing as it is (nothing to rename over; replacing a device node
///   or a pipe with a regular file would break whoever reads it), so what a failed `write`
///   wrote is already out;
/// - anything else (a folder, a block device, a socket): refused, before `write` runs.
///
/// # Errors
/// The error of `write`, or the I/O error of opening, creating or renaming the file.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut fs::File) -> Result<(), WriteError>,
) -> Result<(), WriteError> {
    // `metadata` follows links: this is what the data would land in.
    match fs::metadata(path) {
        Ok(meta) if meta.is_file() => {}
        Ok(meta) if is_stream(&meta.file_type()) => {
            let mut file = fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| WriteError::new(path, e))?;
            return write(&mut file);
        }
        Ok(meta) => {
            let what = if meta.is_dir() {
                "a folder"
            } else {
                "neither a regular file, a FIFO nor a character device"
            };
            return Err(WriteError::new(path, format!("is {what}")));
        }
        // Nothing there (or nothing reachable): made below, which says what is wrong.
        Err(_) => {}
    }
    let target = link_target(path).map_err(|e| WriteError::new(path, e))?;
    let folder = folder_of(&target);
    let mut builder = tempfile::Builder::new();
    builder.prefix(".leg-sim-partial-");
    // A temporary file is private (0600); a result is an ordinary file (0666 less umask).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut file = builder
        .tempfile_in(folder)
        .map_err(|e| WriteError::new(path, e))?;
    write(file.as_file_mut())?;
    file.persist(&target)
        .map(drop)
        .map_err(|e| WriteError::new(path, e.error))
}

/// Whether a file of type `kind` is written through rather than replaced: a FIFO or a
/// character device.
fn is_stream(kind: &fs::FileType) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        kind.is_fifo() || kind.is_char_device()
    }
    #[cfg(not(unix))]
    {
        let _ = kind;
        false
    }
}

/// The most symbolic links followed from one path (Linux's own limit).
const MAX_LINKS: usize = 40;

/// The path a chain of symbolic links starting at `path` ends at (`path` itself if it is
/// not a link), each relative target taken from its link's folder. The end need not exist:
/// a dangling link's target is where the file is created.
fn link_target(path: &Path) -> std::io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let to = fs::read_link(&at)?;
                at = folder_of(&at).join(to);
            }
            _ => return Ok(at),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links"
    )))
}

/// Writes `text` to `path` (all or nothing).
///
/// # Errors
/// The I/O error, with the file.
pub fn write_text(path: &Path, text: &str) -> Result<(), WriteError> {
    use std::io::Write;
    write_atomically(path, |f| {
        f.write_all(text.as_bytes())
            .map_err(|e| WriteError::new(path, e))
    })
}

/// A result folder being written: files go into a temporary folder beside `dir`, and
/// [`Staging::commit`] moves them into `dir` once all are written. Dropped without a commit,
/// it removes what it wrote.
#[derive(Debug)]
pub struct Staging {
    dir: PathBuf,
    temporary: tempfile::TempDir,
}

impl Staging {
    /// Starts writing into `dir`: creates its parent if missing and a temporary folder
    /// there, so that a folder that cannot be written fails before any work.
    ///
    /// # Errors
    /// The I/O error, with the folder.
    pub fn new(dir: &Path) -> Result<Self, WriteError> {
        let parent = folder_of(dir);
        create_dir(parent)?;
        if dir.exists() && !dir.is_dir() {
            return Err(WriteError::new(dir, "exists and is not a folder"));
        }
        let temporary = tempfile::Builder::new()
            .prefix(".leg-sim-partial-")
            .tempdir_in(parent)
            .map_err(|e| WriteError::new(dir, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            temporary,
        })
    }

    /// Where to write the file `name` now.
    pub fn path(&self, name: &str) -> PathBuf {
        self.temporary.path().join(name)
    }

    /// Moves every file written into `dir` (created if missing), replacing files of the same
    /// names. Each destination is checked first, so that a name taken by a folder fails
    /// before any file moves.
    ///
    /// # Errors
    /// The I/O error, with the file or folder.
    pub fn commit(self) -> Result<(), WriteError> {
        create_dir(&self.dir)?;
        let entries = fs::read_dir(self.temporary.path())
            .map_err(|e| WriteError::new(self.temporary.path(), e))?;
        let mut names = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| WriteError::new(self.temporary.path(), e))?;
            let destination = self.dir.join(entry.file_name());
            if destination.is_dir() {
                return Err(WriteError::new(&destination, "is a folder"));
            }
            names.push(entry.file_name());
        }
        names.sort();
        for name in names {
            let (from, to) = (self.temporary.path().join(&name), self.dir.join(&name));
            fs::rename(&from, &to).map_err(|e| WriteError::new(&to, e))?;
        }
        Ok(())
    }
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
    let out = Staging::new(dir)?;
    for step in &study.steps {
        let m = &step.metrics;
        let path = out.path(&format!("manoeuvre{}_step{}.csv", m.manoeuvre, m.step));
        write_step_csv(&path, step)?;
    }
    let summary = study.summary();
    write_json(&out.path("summary.json"), &summary)?;
    write_text(
        &out.path("summary.md"),
        &markdown::summary(&summary, timing),
    )?;
    if let Some(t) = timing {
        write_json(&out.path("timing.json"), t)?;
    }
    out.commit()
}

/// Writes `montecarlo.json` and `montecarlo.md` into `dir` (created if missing).
///
/// # Errors
/// The first file that could not be written.
pub fn write_monte_carlo(dir: &Path, mc: &MonteCarlo) -> Result<(), WriteError> {
    let out = Staging::new(dir)?;
    let summary = mc.summary();
    write_json(&out.path("montecarlo.json"), &summary)?;
    write_text(&out.path("montecarlo.md"), &markdown::monte_carlo(&summary))?;
    out.commit()
}

/// Writes the force study: `force.json` (the [`ForceStudy`]), `envelope.csv` and
/// `force.md`, all or none.
///
/// # Errors
/// The first file or folder that could not be written.
pub fn write_force(dir: &Path, study: &ForceStudy) -> Result<(), WriteError> {
    let out = Staging::new(dir)?;
    write_json(&out.path("force.json"), study)?;
    csv::write_envelope_csv(&out.path("envelope.csv"), &study.envelope)?;
    write_text(&out.path("force.md"), &markdown::force(study))?;
    out.commit()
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
    let out = Staging::new(dir)?;
    write_json(&out.path("controllers.json"), comparison)?;
    write_text(
        &out.path("controllers.md"),
        &markdown::controllers(comparison, timing),
    )?;
    if let Some(t) = timing {
        write_json(&out.path("controllers_timing.json"), t)?;
    }
    out.commit()
}
