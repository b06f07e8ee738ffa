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

/// Parameters as the generator wrote them (the `LegParams` fields, in SI).
#[derive(Debug, Deserialize)]
#[allow(missing_docs)]
pub struct ReferenceParams {
    pub d1: f64,
    pub a2: f64,
    pub a3: f64,
    pub r2: f64,
    pub r3: f64,
    pub m1: f64,
    pub m2: f64,
    pub m3: f64,
    pub inertia1: [f64; 3],
    pub inertia2: [f64; 3],
    pub inertia3: [f64; 3],
    pub gravity: [f64; 3],
    pub armature: [f64; 3],
    pub viscous: [f64; 3],
    pub coulomb: [f64; 3],
    pub friction_smoothing: f64,
}

/// One parameter set and the states evaluated with it.
#[derive(Debug, Deserialize)]
pub struct ReferenceSet {
    /// The parameters.
    pub params: ReferenceParams,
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

impl ReferenceParams {
    /// As `LegParams` in the scalar `T`, with the defaults' torque and joint limits.
    pub fn to_params<T: Real>(&self) -> LegParams<T> {
        let f = T::cast_f64;
        LegParams {
            d1: f(self.d1),
            a2: f(self.a2),
            a3: f(self.a3),
            r2: f(self.r2),
            r3: f(self.r3),
            m1: f(self.m1),
            m2: f(self.m2),
            m3: f(self.m3),
            inertia1: vector(&self.inertia1),
            inertia2: vector(&self.inertia2),
            inertia3: vector(&self.inertia3),
            gravity: vector(&self.gravity),
            armature: vector(&self.armature),
            viscous: vector(&self.viscous),
            coulomb: vector(&self.coulomb),
            friction_smoothing: f(self.friction_smoothing),
            ..LegParams::paper_default()
        }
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
