//! # leg-dynamics
//!
//! Closed-form dynamics and control of a quadruped robot's 3-joint leg (hip yaw, hip pitch,
//! knee pitch), after Silvino et al., "Simplified Modelling of Legs Dynamics on Quadruped
//! Robots' Force Control Approach" (2007), with the paper's misprints corrected.
//!
//! The leg obeys `D(q) q̈ + C(q, q̇) q̇ + G(q) = u + τ_f(q̇) + Jᵀ(q) F_e` (Eq. 18) in the hip
//! frame H (z toward the ground); the paper's *simplified* model drops `C` and `G`.
//!
//! - `#![no_std]`, no allocation, no panics on the controller path; generic over `f32` and
//!   `f64` ([`Real`]); builds for bare-metal targets such as `thumbv7em-none-eabihf` with
//!   `--no-default-features --features libm`.
//! - Every quantity of a configuration shares one evaluation of its sines and cosines:
//!   [`Leg::at`] returns a [`Configuration`].
//! - Independent states (a simulation's plants, a batch) can be evaluated in lockstep,
//!   `N` lanes wide, with [`LegLanes`]: the same formulas, one chain of SIMD operations.
//!
//! ```
//! use leg_dynamics::{Leg, Model};
//! use nalgebra::Vector3;
//!
//! let leg = Leg::<f64>::paper_default();
//! let q = Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2);
//! let at = leg.at(&q);
//! let d = at.mass_matrix();            // D(q), kg m²
//! let g = at.gravity_torque();         // G(q), N m
//! let qdd = at.forward_dynamics(&Vector3::zeros(), &g, None, Model::Full);
//! assert!(qdd.norm() < 1e-12);         // gravity compensated: at rest
//! assert!(d[(0, 1)] == 0.0);
//! ```
//!
//! Units are SI throughout: m, kg, s, rad, N, N m.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::unimplemented,
    clippy::todo
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("leg-dynamics needs a float library: enable the `std` or the `libm` feature");

#[cfg(feature = "std")]
extern crate std;

mod configuration;
pub mod control;
mod coriolis;
mod dynamics;
mod energy;
mod error;
mod friction;
mod gravity;
mod kinematics;
pub mod lanes;
mod leg;
mod mass_matrix;
mod params;
mod scalar;
mod trig;

pub use configuration::Configuration;
pub use error::LegError;
pub use kinematics::KneeBend;
pub use lanes::{Lanes, LegLanes};
pub use leg::{Leg, Model, UnknownModel};
pub use mass_matrix::MassMatrix;
pub use params::{LegParams, bar_inertia};
pub use scalar::Real;

pub use nalgebra;
