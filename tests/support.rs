//! Reading the reference data that `tests/pinocchio/generate_reference.py` wrote with
//! Pinocchio, and comparing against it.

use std::path::PathBuf;

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{LegParams, Real};
use serde::Deserialize;

/// The whole reference file.
#[derive(Debug, Deserialize)]
pub struct Reference {
    /// Pinocchio's version that computed it.
    pub pinocchio_version: String,
    /// One entry per random parameter set.
    pub sets: Vec<ReferenceSet>,
}

/// One parameter set and the states evaluated with it.
#[derive(Debug, Deserialize)]
pub struct ReferenceSet {
    /// The parameters as the generator wrote them: `LegParams`' own schema, in SI (the
    /// fields it leaves out, the limits, are the paper's).
    pub params: serde_json::Value,
    /// The states.
    pub states: Vec<ReferenceState>,
}

/// Inputs and Pinocchio's outputs at one state; matrices row-major.
#[derive(Debug, Deserialize)]
#[allow(missing_docs)]
pub struct ReferenceState {
    pub q: [f64; 3],
    pub qd: [f64; 3],
    pub tau: [f64; 3],
    pub qdd: [f64; 3],
    pub f_ext: [f64; 3],
    pub mass_matrix: [f64; 9],
    pub coriolis_matrix: [f64; 9],
    pub gravity_torque: [f64; 3],
    pub foot: [f64; 3],
    pub jacobian: [f64; 9],
    /// Centres of mass of links 1, 2, 3 in H, one after the other.
    pub com_positions: [f64; 9],
    pub forward_dynamics_full: [f64; 3],
    pub forward_dynamics_simplified: [f64; 3],
    pub inverse_dynamics_full: [f64; 3],
    pub inverse_dynamics_simplified: [f64; 3],
    pub kinetic_energy: f64,
    pub potential_energy: f64,
}

/// Reads `tests/data/pinocchio_reference.json`.
///
/// # Panics
/// If the file is missing or malformed (a test failure, with the reason).
pub fn load() -> Reference {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/pinocchio_reference.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("malformed {}: {e}", path.display()))
}

/// `v` in the scalar `T`.
pub fn vector<T: Real>(v: &[f64; 3]) -> Vector3<T> {
    Vector3::new(T::cast_f64(v[0]), T::cast_f64(v[1]), T::cast_f64(v[2]))
}

/// A row-major 3×3 matrix.
pub fn matrix(m: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::from_row_slice(m)
}

impl ReferenceSet {
    /// The parameters in the scalar `T` (each number rounded once, as `Real::cast_f64`).
    ///
    /// # Panics
    /// If they do not follow `LegParams`' schema (a test failure, with the reason).
    pub fn params<T: Real + serde::de::DeserializeOwned>(&self) -> LegParams<T> {
        LegParams::deserialize(&self.params).unwrap_or_else(|e| panic!("reference parameters: {e}"))
    }
}

/// Norm-wise relative error `‖x − reference‖∞ / ‖reference‖∞` of any 3-vector or 3×3 matrix
/// (given as its entries), computed in `f64`.
pub fn relative_error(
    x: impl IntoIterator<Item = f64>,
    reference: impl IntoIterator<Item = f64>,
) -> f64 {
    let (mut diff, mut scale) = (0.0f64, 0.0f64);
    for (a, b) in x.into_iter().zip(reference) {
        diff = diff.max((a - b).abs());
        scale = scale.max(b.abs());
    }
    diff / scale.max(f64::MIN_POSITIVE)
}
