//! # leg-sim
//!
//! Simulation of the quadleg leg under control: a controller ticking at a fixed rate with
//! zero-order hold, the plant (full or simplified model) integrated between ticks, and the
//! paper's study (docs/model.md §13) end to end; and the quadruped's statics: its foot
//! forces and workspaces (§18–§19).
//!
//! Layers, each importing only from those above it in this list:
//!
//! 1. **Simulation**: [`ground`] (the foot's contact with a ground plane), [`integrate`] (the plant between ticks), [`simulate`](mod@simulate) (the loop, its
//!    timing and its run length), [`settle`](mod@settle) (the leg brought to rest), [`reference`](mod@reference) (what
//!    the joints are asked to follow).
//!    [`forces`] (the ground forces that hold the quadruped: a conic program per pose)
//!    stands beside them, on leg-dynamics alone, and so does [`model_files`] (the leg and
//!    the quadruped as MJCF and URDF).
//! 2. **Control selection**: [`control`] (a law from its kind, internal model and gains).
//! 3. **Scenarios**: [`scenario`] (TOML files into a checked, runnable [`scenario::Scenario`],
//!    errors naming their key path).
//! 4. **Studies**: [`study`] (the paper's, Monte Carlo, the controllers comparison), timed
//!    with the one timer of [`timing`]; [`workspace`] (the quadruped's kinematic and static
//!    workspaces, Table 1's requirements and their Monte Carlo, on [`forces`] and the
//!    study's leg sampler).
//! 5. **Output**: [`output`] (CSV, JSON and Markdown files; results and times apart).
//!
//! The `leg-sim` binary parses its arguments, calls these and writes their output.

#![deny(missing_docs)]

pub mod control;
pub mod forces;
pub mod ground;
pub mod integrate;
pub mod model_files;
pub mod output;
pub mod reference;
pub mod scenario;
pub mod settle;
pub mod simulate;
pub mod study;
pub mod timing;
pub mod workspace;

pub use control::{AnyController, ControllerKind};
pub use ground::{Ground, GroundError, GroundParams};
pub use integrate::{FootForceError, Integrator, Plant, State, check_foot_force};
pub use reference::{Reference, ReferenceError};
pub use settle::{pd_equilibrium, rest_point, settle, settle_lanes};
pub use simulate::{
    LoopConfig, LoopError, MAX_TICKS, OutOfEnvelope, Stop, Trajectory, check_initial, simulate,
    simulate_lanes, simulate_until,
};
pub use study::paper::{PAPER_MANOEUVRES, Study, paper_study};

/// A number for a one-line message: in decimal where that is short, in scientific notation
/// where decimal would run to hundreds of digits (`1e308`, `1e-200`).
pub(crate) struct Shown(pub f64);

impl core::fmt::Display for Shown {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e16).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Shown;

    /// Decimal from 10⁻⁴ up to below 10¹⁶ (and zero, and what is not finite), scientific
    /// outside, either sign.
    #[test]
    fn numbers_are_shown_short() {
        let shown = |x: f64| Shown(x).to_string();
        for (x, text) in [
            (0.0, "0"),
            (90.0, "90"),
            (-2.5, "-2.5"),
            (1e-4, "0.0001"),
            (9.9e15, "9900000000000000"),
            (1e16, "1e16"),
            (-1e308, "-1e308"),
            (5e-5, "5e-5"),
            (-1e-200, "-1e-200"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(shown(x), text, "{x:e}");
        }
    }
}
