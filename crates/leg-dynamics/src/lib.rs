//! # leg-dynamics
//!
//! Closed-form dynamics and control of a quadruped robot's 3-joint leg (hip yaw, hip pitch,
//! knee pitch), after Silvino et al., "Simplified Modelling of Legs Dynamics on Quadruped
//! Robots' Force Control Approach" (2007), with the paper's misprints corrected.
//!
//! The leg obeys `D(q) q̈ + C(q, q̇) q̇ + G(q) = u + τ_f(q̇) + Jᵀ(q) F_e` (Eq. 18) in the hip
//! frame H (z toward the ground); the paper's *simplified* model drops `C` and `G`.
//!
//! `#![no_std]`, no allocation, no panics on the controller path; generic over `f32` and
//! `f64`; builds for bare-metal targets such as `thumbv7em-none-eabihf` with
//! `--no-default-features --features libm`. The model, its frames and every equation are in
//! `docs/model.md`; the docs below cite its sections.
//!
//! The surface:
//!
//! - [`LegParams`] (lengths, masses, inertias, gravity, friction, limits; §4), links as
//!   uniform bars with their centres of mass and inertias ([`bar_inertia`],
//!   [`LegParams::with_thigh_bar`], [`LegParams::with_shank_bar`]); [`Leg::new`] validates
//!   them into a [`Leg`], or returns a [`LegError`].
//! - [`Leg::at`]`(&q)` gives the [`Configuration`] at the joint angles `q` (rad), whose
//!   methods are every quantity at `q`: foot position and Jacobian (§5), D (§6, also as a
//!   [`MassMatrix`]), C (§7), G (§8), energy (§10), forward and inverse dynamics under a
//!   [`Model`] (§11). They share one evaluation of the sines and cosines of `q`. The methods
//!   of [`Leg`] that take `q` are the same calls, one quantity each, at the same cost; the
//!   leg also has inverse kinematics ([`KneeBend`]) and friction (§9).
//! - Foot capability (§17): the largest foot speed and acceleration reachable in every
//!   direction, [`Configuration::velocity_capability`] and
//!   [`Configuration::acceleration_capability`].
//! - [`Quadruped`] ([`QuadrupedParams`], [`LegId`], [`BodyPose`]): four legs on a square
//!   platform, the body, hip and world frames, and the inverse kinematics of a stance.
//! - Statics, hip held (§5a): [`Configuration::static_torque`] `u = G − Jᵀ F_e`, its inverse
//!   [`Configuration::static_foot_force`], the [`ForcePolytope`] of a torque box, and a
//!   foot's [`FrictionCone`] (exact, or as an inscribed [`FrictionPyramid`]).
//! - [`bounds`]: what `Leg::new` proves of the dynamics at every configuration.
//! - [`control`]: PD and model-based joint controllers behind one guard (§12).
//! - [`lanes`]: forward dynamics of `N` legs and states in lockstep ([`LegLanes`]), each
//!   lane bit for bit its scalar call.
//! - [`Real`]: the scalar, `f32` or `f64`. Sines and cosines are the crate's own, to `ε`
//!   absolute (`T::EPSILON`), for every finite `f32` angle and within 1e5 rad for `f64`
//!   (the platform's beyond).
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

mod atan2;
pub mod bounds;
mod capability;
mod configuration;
mod contact;
pub mod control;
mod coriolis;
mod dynamics;
mod energy;
mod error;
mod friction;
mod gravity;
mod interference;
mod kinematics;
pub mod lanes;
mod leg;
mod mass_matrix;
mod params;
mod quadruped;
mod scalar;
mod statics;
mod trig;

pub use bounds::DynamicsBounds;
pub use configuration::Configuration;
pub use contact::{ContactMargin, FrictionCone, FrictionPyramid};
pub use error::LegError;
pub use interference::{ADJACENT_LEGS, Interference, MIN_FOOT_SEPARATION};
pub use kinematics::{KneeBend, UnknownKneeBend};
pub use lanes::{Lanes, LegLanes};
pub use leg::{Leg, Model, UnknownModel};
pub use mass_matrix::MassMatrix;
pub use params::{LegParams, bar_inertia};
pub use quadruped::{BodyPose, LegId, Quadruped, QuadrupedParams};
pub use scalar::Real;
pub use statics::ForcePolytope;

pub use nalgebra;

/// Deserialising exactly three elements (`[E; 3]` that refuses a fourth), for the other
/// crates of the workspace; not part of the API.
#[cfg(feature = "serde")]
#[doc(hidden)]
pub mod serde_support {
    pub use crate::params::three::array as exactly_three;
}

// The Rust guide's code blocks run as doc tests, so that the guide stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/rust.md")]
struct RustGuide;
