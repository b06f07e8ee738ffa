//! # leg-sim
//!
//! Simulation of the quadleg leg under control: a controller ticking at a fixed rate with
//! zero-order hold, the plant (full or simplified model) integrated between ticks, and the
//! paper's study (SPEC §5) end to end.

pub mod controllers;
pub mod integrate;
pub mod montecarlo;
pub mod reference;
pub mod report;
pub mod scenario;
pub mod simulate;
pub mod study;

pub use integrate::{Integrator, Plant, State};
pub use simulate::{LoopConfig, MAX_TICKS, Trajectory, simulate};
pub use study::{PAPER_MANOEUVRES, Study, paper_study, pd_equilibrium};
