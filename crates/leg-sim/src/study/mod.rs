//! The studies: the paper's ([`paper`]), the same over legs drawn within Table 1's
//! tolerances ([`montecarlo`]), and the question the paper leaves open, what a model-based
//! controller loses with the simplified internal model ([`controllers`]), and the same for
//! force control at the foot ([`force`]).
//!
//! Each returns results that serialise deterministically; what a study measures in time
//! (forward dynamics, controller steps) it returns apart, so that results are the same on
//! every run.

pub mod controllers;
pub mod force;
pub mod montecarlo;
pub mod paper;
