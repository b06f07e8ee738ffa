//! The studies of leg-sim from Python: their results as Python objects (through the core's
//! serde types), runs as numpy arrays, measured times apart from results.

use leg_sim::study::{controllers, force, montecarlo, paper};
use leg_sim::{LoopConfig, output};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;

use crate::args::instance;
use crate::args::integer;
use crate::arrays::rows_out;
use crate::errors::{argument_error, argument_error_text, leg_error, value_error};
use crate::leg::Leg;

/// What a run of the paper's study is called in an error (it has no argument to blame).
const STUDY: &str = "the paper's study";

/// The paper's study (leg-sim's `reproduce`): a dict with `summary` (the `summary.json`
/// document), `runs` (per step a dict of `manoeuvre`, `step`, `t` (M,) in s and `q_full`,
/// `q_simplified`, `q_des` (M, 3) in rad, `tau_full`, `tau_simplified` (M, 3) in N m),
/// `markdown` (the `summary.md` table) and, if `measure`, `timing` (the measured cost of
/// forward dynamics, `timing.json`; else None).
/// The study runs on `leg` (the paper's if None) under PD gains `kp`, `kd` (N m/rad,
/// N m s/rad; the paper's where not given).
#[pyfunction]
#[pyo3(signature = (leg=None, *, kp=None, kd=None, measure=false))]
pub fn paper_study_raw<'py>(
    py: Python<'py>,
    leg: Option<&Bound<'py, PyAny>>,
    kp: Option<&Bound<'py, PyAny>>,
    kd: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::args::measure)] measure: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let leg = leg_or_paper(leg)?;
    let paper = leg_dynamics::control::PdGains::<f64>::paper_default();
    let gains = leg_dynamics::control::PdGains::new(
        kp.map_or(Ok(*paper.kp()), |v| crate::arrays::vector("kp", v))?,
        kd.map_or(Ok(*paper.kd()), |v| crate::arrays::vector("kd", v))?,
    )
    .map_err(|e| leg_error(&e, "kp"))?;
    // On a worker thread, so that Ctrl-C (polled every 20 ms) stops it at the next tick.
    let study = crate::interrupt::run_cancellable(py, "paper_study", |cancel| {
        paper::paper_study_until(&leg, &gains, LoopConfig::default(), cancel)
    })?;
    let timing = measure.then(|| py.detach(|| paper::measure_forward_dynamics(&leg)));
    let summary = study.summary();
    let out = PyDict::new(py);
    out.set_item("summary", pythonize(py, &summary).map_err(value_error)?)?;
    out.set_item(
        "markdown",
        output::markdown::summary(&summary, timing.as_ref()),
    )?;
    out.set_item("timing", pythonize(py, &timing).map_err(value_error)?)?;
    let runs = study
        .steps
        .into_iter()
        .map(|s| {
            let run = PyDict::new(py);
            run.set_item("manoeuvre", s.metrics.manoeuvre)?;
            run.set_item("step", s.metrics.step)?;
            run.set_item("t", PyArray1::from_vec(py, s.full.t))?;
            run.set_item("q_full", rows_out(py, STUDY, s.full.q)?)?;
            run.set_item("q_simplified", rows_out(py, STUDY, s.simplified.q)?)?;
            run.set_item("q_des", rows_out(py, STUDY, s.full.q_des)?)?;
            run.set_item("tau_full", rows_out(py, STUDY, s.full.tau)?)?;
            run.set_item("tau_simplified", rows_out(py, STUDY, s.simplified.tau)?)?;
            Ok(run)
        })
        .collect::<PyResult<Vec<_>>>()?;
    out.set_item("runs", runs)?;
    Ok(out)
}

/// Monte Carlo over Table 1's tolerances (leg-sim's `montecarlo`): the `montecarlo.json`
/// document as a dict; with `return_samples`, a dict of it (`summary`), every sample's
/// metrics (`samples`, per sample the six steps' metrics) and the legs drawn (`legs`, each
/// a `LegParams`), in sample order. `progress`: True for leg-sim's bar on stderr, a
/// callable `progress(done, total)` (samples) called about every 20 ms and at the end, or
/// None.
#[pyfunction]
#[pyo3(signature = (samples, seed, *, normal=false, return_samples=false, progress=None))]
pub fn monte_carlo_raw<'py>(
    py: Python<'py>,
    samples: &Bound<'py, PyAny>,
    seed: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = crate::args::normal)] normal: bool,
    #[pyo3(from_py_with = crate::args::return_samples)] return_samples: bool,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    // leg-sim's limit, the CLI's too: each sample runs the whole study.
    let samples: usize = integer("samples", samples, 1, montecarlo::MAX_SAMPLES)?;
    // The CLI's range: any u64.
    let seed: u64 = integer("seed", seed, 0, u64::MAX)?;
    let spread = if normal {
        montecarlo::Spread::Normal
    } else {
        montecarlo::Spread::Uniform
    };
    let progress = crate::args::progress(progress)?;
    let bar = match progress {
        crate::args::Progress::Bar => montecarlo::progress_bar(samples),
        _ => indicatif::ProgressBar::hidden(),
    };
    let report = |done: u64| match progress {
        crate::args::Progress::Call(p) => p.call1((done, samples)).map(drop),
        _ => Ok(()),
    };
    // On worker threads, so that Ctrl-C (polled every 20 ms) skips the samples not started
    // and stops those running at their next tick.
    let mc = crate::interrupt::run_interruptibly_reporting(
        py,
        || report(bar.position()),
        |cancel| {
            montecarlo::run_until(
                samples,
                seed,
                spread,
                &leg_dynamics::control::PdGains::paper_default(),
                LoopConfig::default(),
                bar.clone(),
                cancel,
            )
        },
    )?
    .map_err(|(i, e)| argument_error("seed", format!("drew an invalid leg at sample {i}: {e}")))?
    .ok_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("monte_carlo cancelled"))?;
    report(samples as u64)?;
    let summary = pythonize(py, &mc.summary()).map_err(value_error)?;
    if !return_samples {
        return Ok(summary);
    }
    let legs = (0..mc.samples.len() as u64)
        .map(|i| {
            let params = montecarlo::sample_params(seed, i, spread).map_err(|e| {
                argument_error("seed", format!("drew an invalid leg at sample {i}: {e}"))
            })?;
            Ok(crate::params::LegParams { inner: params })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let out = PyDict::new(py);
    out.set_item("summary", summary)?;
    out.set_item("samples", pythonize(py, &mc.samples).map_err(value_error)?)?;
    out.set_item("legs", legs)?;
    Ok(out.into_any())
}

/// `leg` (a `Leg`), or the paper's for None.
fn leg_or_paper(leg: Option<&Bound<'_, PyAny>>) -> PyResult<leg_dynamics::Leg<f64>> {
    Ok(match leg {
        Some(leg) => instance::<Leg>("leg", "Leg", leg)?.get().inner,
        None => leg_dynamics::Leg::paper_default(),
    })
}

/// leg-sim's `controllers` comparison on `leg` (the paper's if None): a dict with
/// `comparison` (the `controllers.json` document), `timing` (each controller's measured
/// cost per tick, `controllers_timing.json`) and `markdown` (`controllers.md`). `kp`, `kd`
/// are the PD family's gains (N m/rad, N m s/rad), `computed_torque_kp`, `computed_torque_kd` computed torque's
/// (1/s², 1/s); each kind's default where not given.
#[pyfunction]
#[pyo3(signature = (leg=None, *, kp=None, kd=None, computed_torque_kp=None, computed_torque_kd=None))]
pub fn controllers_raw<'py>(
    py: Python<'py>,
    leg: Option<&Bound<'py, PyAny>>,
    kp: Option<&Bound<'py, PyAny>>,
    kd: Option<&Bound<'py, PyAny>>,
    computed_torque_kp: Option<&Bound<'py, PyAny>>,
    computed_torque_kd: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let leg = leg_or_paper(leg)?;
    let defaults = controllers::ComparisonGains::default();
    let given = |name: &str, v: Option<&Bound<'py, PyAny>>, default: [f64; 3]| {
        v.map_or(Ok(default), |v| {
            crate::arrays::vector(name, v).map(Into::into)
        })
    };
    let gains = controllers::ComparisonGains {
        pd: leg_sim::control::Gains {
            kp: given("kp", kp, defaults.pd.kp)?,
            kd: given("kd", kd, defaults.pd.kd)?,
        },
        computed_torque: leg_sim::control::Gains {
            kp: given(
                "computed_torque_kp",
                computed_torque_kp,
                defaults.computed_torque.kp,
            )?,
            kd: given(
                "computed_torque_kd",
                computed_torque_kd,
                defaults.computed_torque.kd,
            )?,
        },
    };
    // Each law's own check of its gains, naming the argument as given here.
    leg_sim::ControllerKind::Pd
        .build(&leg, leg_dynamics::Model::Full, &gains.pd)
        .map_err(|e| leg_error(&e, "kp"))?;
    leg_sim::ControllerKind::ComputedTorque
        .build(&leg, leg_dynamics::Model::Full, &gains.computed_torque)
        .map_err(|e| {
            let field = match e {
                leg_dynamics::LegError::InvalidGain { name: "kd", .. } => "computed_torque_kd",
                _ => "computed_torque_kp",
            };
            argument_error_text(field, format!("{field}: {e}"))
        })?;
    let (comparison, timing) =
        crate::interrupt::run_cancellable(py, "compare_controllers", |cancel| {
            controllers::compare_controllers_until(&leg, &gains, LoopConfig::default(), cancel)
                .transpose()
        })?
        .map_err(|e| argument_error("leg", format!("cannot run the comparison: {e}")))?;
    let out = PyDict::new(py);
    out.set_item(
        "comparison",
        pythonize(py, &comparison).map_err(value_error)?,
    )?;
    out.set_item("timing", pythonize(py, &timing).map_err(value_error)?)?;
    out.set_item(
        "markdown",
        output::markdown::controllers(&comparison, Some(&timing)),
    )?;
    Ok(out)
}

/// leg-sim's `force` on `leg` (the paper's if None): a dict with `study` (the `force.json`
/// document: settings, stance, swing, envelope) and `markdown` (`force.md`).
#[pyfunction]
#[pyo3(signature = (leg=None))]
pub fn force_study_raw<'py>(
    py: Python<'py>,
    leg: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let leg = leg_or_paper(leg)?;
    let study = py
        .detach(|| {
            force::force_study(
                &leg,
                &force::ForceSettings::default(),
                LoopConfig::default(),
            )
        })
        .map_err(|e| leg_error(&e, "leg"))?;
    let out = PyDict::new(py);
    out.set_item("study", pythonize(py, &study).map_err(value_error)?)?;
    out.set_item("markdown", output::markdown::force(&study))?;
    Ok(out)
}
