//! The studies of leg-sim from Python: the paper's, Monte Carlo, the controllers comparison.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::rows_out;
use crate::errors::value_error;

/// The paper's study (leg-sim's `reproduce`) as `(summary_json, summary_markdown, runs)`:
/// the JSON text of `summary.json`, the table of `summary.md`, and per step
/// `(manoeuvre, step, t, q_full, q_simplified, q_des, tau_full, tau_simplified)` with
/// (M,) and (M, 3) arrays in seconds, radians and N m.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn paper_study_raw<'py>(
    py: Python<'py>,
) -> PyResult<(
    String,
    String,
    Vec<(u32, u32, Bound<'py, PyAny>, Vec<Bound<'py, PyAny>>)>,
)> {
    let study = py.detach(|| {
        leg_sim::paper_study(
            &leg_dynamics::Leg::paper_default(),
            &leg_dynamics::control::PdGains::paper_default(),
            leg_sim::LoopConfig::default(),
        )
    });
    let json = serde_json::to_string(&leg_sim::report::summary_json(&study))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let markdown = leg_sim::report::summary_markdown(&study);
    let mut runs = Vec::new();
    for s in &study.steps {
        let t = PyArray1::from_vec(py, s.full.t.clone()).into_any();
        let arrays = [
            &s.full.q,
            &s.simplified.q,
            &s.full.q_des,
            &s.full.tau,
            &s.simplified.tau,
        ]
        .iter()
        .map(|rows| rows_out(py, rows))
        .collect::<PyResult<Vec<_>>>()?;
        runs.push((s.manoeuvre, s.step, t, arrays));
    }
    Ok((json, markdown, runs))
}

/// Monte Carlo over Table 1's tolerances (leg-sim's `montecarlo`): the JSON text of
/// `montecarlo.json`.
#[pyfunction]
#[pyo3(signature = (samples, seed, *, normal=false))]
pub fn monte_carlo_raw(py: Python<'_>, samples: i64, seed: i64, normal: bool) -> PyResult<String> {
    let samples = usize::try_from(samples)
        .ok()
        .filter(|n| *n >= 1)
        .ok_or_else(|| {
            PyValueError::new_err(format!("samples must be a positive integer, got {samples}"))
        })?;
    let seed = u64::try_from(seed).map_err(|_| {
        PyValueError::new_err(format!("seed must be a non-negative integer, got {seed}"))
    })?;
    let spread = if normal {
        leg_sim::montecarlo::Spread::Normal
    } else {
        leg_sim::montecarlo::Spread::Uniform
    };
    let mc = py
        .detach(|| {
            leg_sim::montecarlo::run(
                samples,
                seed,
                spread,
                &leg_dynamics::control::PdGains::paper_default(),
                leg_sim::LoopConfig::default(),
                leg_sim::montecarlo::progress_bar(samples),
            )
        })
        .map_err(|(i, e)| PyValueError::new_err(format!("sample {i} drew an invalid leg: {e}")))?;
    serde_json::to_string(&leg_sim::report::monte_carlo_json(&mc))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// leg-sim's `controllers` comparison on the paper's leg: the JSON text of
/// `controllers.json`.
#[pyfunction]
pub fn controllers_raw(py: Python<'_>) -> PyResult<String> {
    let results = py
        .detach(|| {
            leg_sim::controllers::compare_controllers(
                &leg_dynamics::Leg::paper_default(),
                leg_sim::LoopConfig::default(),
            )
        })
        .map_err(value_error)?;
    serde_json::to_string(&leg_sim::report::controllers_json(&results))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}
