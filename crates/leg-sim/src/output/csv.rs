//! The CSV files: one row per control tick, numbers with ten significant digits.

use std::path::Path;

use leg_dynamics::nalgebra::Vector3;

use super::WriteError;
use crate::simulate::Trajectory;
use crate::study::force::EnvelopePoint;
use crate::study::paper::StepResult;

/// Writes `header` and then each row of `rows`, every number as `{:.9e}`.
fn write_rows(
    path: &Path,
    header: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<(), WriteError> {
    super::write_atomically(path, |file| {
        let fail = |e: ::csv::Error| WriteError::new(path, e);
        let mut w = ::csv::Writer::from_writer(file);
        w.write_record(header).map_err(fail)?;
        for row in rows {
            w.write_record(row.iter().map(|x| format!("{x:.9e}")))
                .map_err(fail)?;
        }
        w.flush().map_err(|e| WriteError::new(path, e))
    })
}

/// `v` in degrees.
fn deg(v: &Vector3<f64>) -> impl Iterator<Item = f64> + '_ {
    v.iter().map(|x| x.to_degrees())
}

/// Writes one step's CSV: time (s), both models' angles (deg), the command (deg), both
/// torques (N m).
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_step_csv(path: &Path, step: &StepResult) -> Result<(), WriteError> {
    let header = [
        "t_s",
        "q1_full_deg",
        "q2_full_deg",
        "q3_full_deg",
        "q1_simplified_deg",
        "q2_simplified_deg",
        "q3_simplified_deg",
        "q1_des_deg",
        "q2_des_deg",
        "q3_des_deg",
        "tau1_full_nm",
        "tau2_full_nm",
        "tau3_full_nm",
        "tau1_simplified_nm",
        "tau2_simplified_nm",
        "tau3_simplified_nm",
    ];
    let (f, s) = (&step.full, &step.simplified);
    let rows = (0..f.t.len().min(s.t.len())).map(|i| {
        let mut row = vec![f.t[i]];
        row.extend(deg(&f.q[i]));
        row.extend(deg(&s.q[i]));
        row.extend(deg(&f.q_des[i]));
        row.extend(f.tau[i].iter());
        row.extend(s.tau[i].iter());
        row
    });
    write_rows(path, &header, rows)
}

/// Writes a trajectory: time (s), angles (deg), velocities (rad/s), torques (N m) and the
/// reference angles (deg), one row per control tick.
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_trajectory_csv(path: &Path, run: &Trajectory) -> Result<(), WriteError> {
    let mut header = vec![
        "t_s",
        "q1_deg",
        "q2_deg",
        "q3_deg",
        "qd1_rad_s",
        "qd2_rad_s",
        "qd3_rad_s",
        "tau1_nm",
        "tau2_nm",
        "tau3_nm",
        "q1_des_deg",
        "q2_des_deg",
        "q3_des_deg",
    ];
    // The ground's force, for a run with a ground.
    let contact = !run.contact_force.is_empty();
    if contact {
        header.extend(["fx_contact_n", "fy_contact_n", "fz_contact_n"]);
    }
    let rows = (0..run.t.len()).map(|i| {
        let mut row = vec![run.t[i]];
        row.extend(deg(&run.q[i]));
        row.extend(run.qd[i].iter());
        row.extend(run.tau[i].iter());
        row.extend(deg(&run.q_des[i]));
        if contact {
            row.extend(run.contact_force[i].iter());
        }
        row
    });
    write_rows(path, &header, rows)
}

/// Writes the force study's envelope: foot position (m), the simplified model's force (%)
/// and position (mm) errors at rest, and the largest valid joint speed (rad/s) with the
/// simplified model and with a model that drops only C (NaN where not valid even at rest).
///
/// # Errors
/// The CSV or I/O error, with the file.
pub fn write_envelope_csv(path: &Path, envelope: &[EnvelopePoint]) -> Result<(), WriteError> {
    let header = [
        "x_m",
        "z_m",
        "force_error_at_rest_pct",
        "position_error_at_rest_mm",
        "max_speed_rad_s",
        "max_speed_without_coriolis_rad_s",
    ];
    let rows = envelope.iter().map(|p| {
        vec![
            p.x,
            p.z,
            p.force_error_at_rest_pct,
            p.position_error_at_rest_mm,
            p.max_speed_rad_s.unwrap_or(f64::NAN),
            p.max_speed_without_coriolis_rad_s.unwrap_or(f64::NAN),
        ]
    });
    write_rows(path, &header, rows)
}
