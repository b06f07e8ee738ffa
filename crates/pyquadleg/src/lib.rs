//! Python bindings of quadleg: a thin layer over leg-dynamics and leg-sim.
//!
//! Each module mirrors the core: convert and check the arguments, call the core, return
//! numpy arrays or Python objects. No validation or dispatch of its own beyond types, shapes
//! and memory: bad values are rejected by the core, whose typed errors become
//! `pyquadleg.ArgumentError`s (a `ValueError`) naming the argument.

mod args;
mod arrays;
mod contact;
mod controllers;
mod deprecated;
mod errors;
mod forces;
mod interrupt;
mod leg;
mod model_files;
mod params;
mod quadruped;
mod reference;
mod simulation;
mod statics;
mod studies;
mod workspace;

use pyo3::prelude::*;

/// The native module; import `pyquadleg` instead.
#[pymodule]
fn _pyquadleg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<params::LegParams>()?;
    m.add_class::<leg::Leg>()?;
    m.add_class::<controllers::Controller>()?;
    m.add_class::<controllers::StepOutput>()?;
    m.add_class::<reference::Reference>()?;
    m.add_class::<quadruped::QuadrupedParams>()?;
    m.add_class::<quadruped::Quadruped>()?;
    m.add_class::<statics::ForcePolytope>()?;
    m.add_class::<contact::FrictionCone>()?;
    m.add_class::<forces::ForceDistribution>()?;
    m.add_class::<workspace::Workspace>()?;
    m.add_class::<workspace::StaticWorkspace>()?;
    m.add_function(wrap_pyfunction!(workspace::table1_requirements_raw, m)?)?;
    m.add_function(wrap_pyfunction!(workspace::table1_monte_carlo_raw, m)?)?;
    // The crate's version is the package's (maturin reads it from Cargo.toml).
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(statics::force_polytope, m)?)?;
    m.add_function(wrap_pyfunction!(params::bar_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(model_files::to_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(model_files::to_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(studies::paper_study_raw, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate_raw, m)?)?;
    m.add_function(wrap_pyfunction!(studies::monte_carlo_raw, m)?)?;
    m.add_function(wrap_pyfunction!(studies::controllers_raw, m)?)?;
    m.add_function(wrap_pyfunction!(studies::force_study_raw, m)?)?;
    Ok(())
}
