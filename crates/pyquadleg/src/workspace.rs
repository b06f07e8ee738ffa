//! leg-sim's workspaces and Table 1's requirements (docs/model.md §19) from Python:
//! `Workspace` (kinematic, of the robot or of one leg), `StaticWorkspace`, and the Table 1
//! report and Monte Carlo as dicts (through the core's serde types). Every grid is computed
//! with the GIL released.

use indicatif::ProgressBar;
use leg_dynamics::LegId;
use leg_sim::workspace::{self, Grid, MAX_GRID_POINTS, kinematic, requirements, statics};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pythonize::pythonize;

use crate::args::{described, instance, integer, text};
use crate::arrays::{array, array_out, reserve, vector};
use crate::errors::{argument_error, argument_error_text, memory_error, value_error};
use crate::forces::{cone_model, force_error};
use crate::interrupt::run_cancellable;
use crate::quadruped::QuadrupedParams;

/// `leg`: a leg's name.
pub fn leg_name<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("leg", obj)
}

/// The leg named `name` ("FR", "FL", "HR", "HL").
pub fn leg_id(name: &str) -> PyResult<LegId> {
    LegId::ALL
        .into_iter()
        .find(|l| l.name() == name)
        .ok_or_else(|| {
            argument_error(
                "leg",
                format!("is not valid (\"FR\", \"FL\", \"HR\" or \"HL\"), got {name:?}"),
            )
        })
}

/// `yaw_index`: a yaw's number; whether it was sampled is checked by the workspace.
fn yaw_number(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    integer("yaw_index", obj, 0, usize::MAX)
}

/// `samples` of the Table 1 Monte Carlo: from 1 to leg-sim's limit.
fn mc_samples(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    integer("samples", obj, 1, leg_sim::study::montecarlo::MAX_SAMPLES)
}

/// `seed` of the Table 1 Monte Carlo: any u64, as for the CLI.
fn mc_seed(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    integer("seed", obj, 0, u64::MAX)
}

/// The grid of `lower`, `upper` (m, (3,) each) and `counts` (three integers ≥ 1).
pub fn grid(
    lower: &Bound<'_, PyAny>,
    upper: &Bound<'_, PyAny>,
    counts: &Bound<'_, PyAny>,
) -> PyResult<Grid> {
    let lo = vector("lower", lower)?;
    let hi = vector("upper", upper)?;
    let counts_error = || {
        argument_error(
            "counts",
            format!(
                "must be three integers, points per axis (x, y, z), got {}",
                described(counts)
            ),
        )
    };
    if counts.is_instance_of::<pyo3::types::PyString>() {
        return Err(counts_error());
    }
    let items: Vec<Bound<'_, PyAny>> = counts
        .try_iter()
        .map_err(|_| counts_error())?
        .collect::<PyResult<_>>()
        .map_err(|_| counts_error())?;
    let [nx, ny, nz] = items.as_slice() else {
        return Err(counts_error());
    };
    let n = [nx, ny, nz].map(|c| integer::<usize>("counts", c, 1, MAX_GRID_POINTS));
    let [nx, ny, nz] = n;
    let counts = [nx?, ny?, nz?];
    Grid::new(lo.into(), hi.into(), counts).map_err(|e| {
        // Finite corners and counts ≥ 1 are checked above: what is left is the order of
        // the corners or the total.
        if e.message.contains("exceeds") {
            argument_error_text("counts", format!("counts: {e}"))
        } else {
            argument_error_text("upper", format!("upper must not be below lower: {e}"))
        }
    })
}

/// `yaws` (rad): a 1-D sequence of finite values, at least one.
pub fn yaws(obj: &Bound<'_, PyAny>, grid: &Grid) -> PyResult<Vec<f64>> {
    let a = array("yaws", obj)?;
    let view = a.as_array();
    if view.ndim() != 1 || view.is_empty() {
        return Err(argument_error(
            "yaws",
            format!(
                "must be a 1-D array of at least one yaw (rad), got shape {:?}",
                view.shape()
            ),
        ));
    }
    if view.iter().any(|y| !y.is_finite()) {
        return Err(argument_error("yaws", "contains NaN or infinite values"));
    }
    if workspace::sample_count(grid, view.len()).is_err() {
        return Err(argument_error(
            "yaws",
            format!(
                "times the grid's {} points exceeds the limit of {MAX_GRID_POINTS} samples",
                grid.len()
            ),
        ));
    }
    Ok(view.iter().copied().collect())
}

/// A kinematic workspace over a grid (docs/model.md §19): the robot's (body positions in W,
/// at each yaw) from `Quadruped.robot_workspace`, or a leg's (foot positions in its hip
/// frame H) from `Quadruped.leg_workspace`. Sample m is grid point `m % N` (N points, x
/// fastest: `positions.reshape(len(yaws), nz, ny, nx, 3)`) at yaw number `m // N`. Inside,
/// `margin` is Eq. 27's least joint-limit margin (rad) and `bound` the nearest joint limit;
/// outside, `margin` is NaN and `bound` the constraint violated.
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct Workspace {
    pub inner: kinematic::Workspace,
}

impl Workspace {
    fn yaw_index(&self, yaw_index: usize) -> PyResult<usize> {
        if yaw_index < self.inner.yaws.len() {
            Ok(yaw_index)
        } else {
            Err(argument_error(
                "yaw_index",
                format!(
                    "must be below the {} yaws sampled, got {yaw_index}",
                    self.inner.yaws.len()
                ),
            ))
        }
    }
}

fn points_out<'py>(
    py: Python<'py>,
    points: impl ExactSizeIterator<Item = [f64; 3]>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut flat = reserve("positions", points.len(), 3)?;
    flat.extend(points.flatten());
    array_out(py, flat, 3, true)
}

#[pymethods]
impl Workspace {
    /// The sampled positions (m), (M, 3): the body's in W, or the foot's in H.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_out(py, self.inner.samples.iter().map(|s| s.position))
    }

    /// Each sample's body yaw (rad), (M,); 0 for a leg's workspace.
    #[getter]
    fn yaws<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self.inner.samples.iter().map(|s| s.yaw).collect();
        v.into_pyarray(py)
    }

    /// The yaws sampled (rad), one per block of N samples.
    #[getter]
    fn yaw_values(&self) -> Vec<f64> {
        self.inner.yaws.clone()
    }

    /// Whether each sample is inside, (M,) bool.
    #[getter]
    fn inside<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let v: Vec<bool> = self.inner.samples.iter().map(|s| s.inside).collect();
        v.into_pyarray(py)
    }

    /// Eq. 27's least joint-limit margin (rad) inside; NaN outside. (M,).
    #[getter]
    fn margin<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self.inner.samples.iter().map(|s| s.margin).collect();
        v.into_pyarray(py)
    }

    /// The bounding constraint of each sample, as text ("FR q2 upper limit", "HL out of
    /// reach", …): M strings.
    #[getter]
    fn bound(&self) -> Vec<String> {
        self.inner
            .samples
            .iter()
            .map(|s| s.bound.to_string())
            .collect()
    }

    /// The kind of each sample's bounding constraint: "joint_limit", "unreachable",
    /// "platform", "ground", "body", "feet", "speed" or "acceleration". M strings.
    #[getter]
    fn bound_kind(&self) -> PyResult<Vec<String>> {
        self.inner
            .samples
            .iter()
            .map(|s| {
                // The core's own name for the kind, its serde tag.
                serde_json::to_value(s.bound)
                    .ok()
                    .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_owned))
                    .ok_or_else(|| value_error("a bound without a kind"))
            })
            .collect()
    }

    /// Points per axis (nx, ny, nz).
    #[getter]
    fn grid_shape(&self) -> (usize, usize, usize) {
        let [a, b, c] = self.inner.grid.counts;
        (a, b, c)
    }

    /// The grid's least corner (m).
    #[getter]
    fn lower(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.inner.grid.lower;
        (a, b, c)
    }

    /// The grid's greatest corner (m).
    #[getter]
    fn upper(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.inner.grid.upper;
        (a, b, c)
    }

    /// The grid's spacing per axis (m; 0 on a one-point axis).
    #[getter]
    fn spacing(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.inner.grid.spacing();
        (a, b, c)
    }

    /// The volume at yaw number `yaw_index` (m³; of the axes with more than one point):
    /// inside samples times the cell's volume.
    #[pyo3(signature = (yaw_index=0))]
    fn volume(&self, #[pyo3(from_py_with = yaw_number)] yaw_index: usize) -> PyResult<f64> {
        let k = self.yaw_index(yaw_index)?;
        Ok(self.inner.volume(k))
    }

    /// Whether an inside sample at yaw number `yaw_index` lies on the grid's boundary: the
    /// grid does not enclose the workspace and the volume is a lower bound.
    #[pyo3(signature = (yaw_index=0))]
    fn touches_boundary(
        &self,
        #[pyo3(from_py_with = yaw_number)] yaw_index: usize,
    ) -> PyResult<bool> {
        let k = self.yaw_index(yaw_index)?;
        Ok(self.inner.touches_boundary(k))
    }

    /// The frontier at yaw number `yaw_index`: the indices (into `positions`, M) of inside
    /// samples with an outside neighbour along an axis.
    #[pyo3(signature = (yaw_index=0))]
    fn frontier<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = yaw_number)] yaw_index: usize,
    ) -> PyResult<Bound<'py, PyArray1<isize>>> {
        let k = self.yaw_index(yaw_index)?;
        let offset = k * self.inner.grid.len();
        // numpy's index type (intp), so that index arithmetic in Python stays signed.
        let v: Vec<isize> = self
            .inner
            .frontier(k)
            .into_iter()
            .map(|i| isize::try_from(i + offset).unwrap_or(isize::MAX))
            .collect();
        Ok(v.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Workspace(grid_shape={:?}, yaws={}, inside={})",
            self.inner.grid.counts,
            self.inner.yaws.len(),
            self.inner.samples.iter().filter(|s| s.inside).count()
        )
    }
}

/// The robot's kinematic workspace (no GIL held; Ctrl-C stops it).
pub fn robot(
    py: Python<'_>,
    quad: &leg_dynamics::Quadruped<f64>,
    grid: &Grid,
    yaws: &[f64],
) -> PyResult<Workspace> {
    let inner = run_cancellable(py, "robot_workspace", |cancel| {
        let feet = quad.nominal_feet(&workspace::nominal_pose(quad));
        kinematic::robot_workspace_until(quad, &feet, grid, yaws, &ProgressBar::hidden(), cancel)
            .transpose()
    })?;
    Ok(Workspace {
        inner: inner.map_err(|e| samples_error("yaws", &e))?,
    })
}

/// An analysis's samples that are too many (checked by the arguments already) or whose
/// memory cannot be reserved, blamed on `argument`.
fn samples_error(argument: &str, e: &workspace::SamplesError) -> PyErr {
    match e {
        workspace::SamplesError::Memory { .. } => memory_error(
            argument,
            format!("asks for more than can be allocated: {e}"),
        ),
        _ => argument_error(argument, format!("asks for too many samples: {e}")),
    }
}

/// A leg's kinematic workspace (no GIL held; Ctrl-C stops it).
pub fn leg(
    py: Python<'_>,
    quad: &leg_dynamics::Quadruped<f64>,
    leg: LegId,
    grid: &Grid,
) -> PyResult<Workspace> {
    let inner = run_cancellable(py, "leg_workspace", |cancel| {
        kinematic::leg_workspace_until(quad, leg, grid, &ProgressBar::hidden(), cancel).transpose()
    })?;
    Ok(Workspace {
        inner: inner.map_err(|e| samples_error("counts", &e))?,
    })
}

/// The static workspace (docs/model.md §19, Fig. 4) over a grid of level body positions in
/// W, the feet on the ground at the nominal stance of the nominal pose; made by
/// `Quadruped.static_workspace`. Per sample and stance set of `stances` (all four feet, then
/// each tripod): whether its feet hold the robot's actual weight (`held`: inside), and the
/// interval of factors on the weight they hold, from `least_loads` to `margins` (with a
/// least normal force it can start above 1: a margin ≥ 1 alone is not inside); NaN where no
/// load can be held or the pose is unreachable.
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct StaticWorkspace {
    grid: Grid,
    samples: Vec<statics::StaticSample>,
}

#[pymethods]
impl StaticWorkspace {
    /// The body positions (m, W), (M, 3), x fastest.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_out(py, self.samples.iter().map(|s| s.position))
    }

    /// Whether all four legs reach their feet there, (M,) bool.
    #[getter]
    fn reachable<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let v: Vec<bool> = self.samples.iter().map(|s| s.reachable).collect();
        v.into_pyarray(py)
    }

    /// The load margins, (M, 5), a column per stance set of `stances`: the largest factor on
    /// the robot's weight its feet hold; NaN where none.
    #[getter]
    fn margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_stance(py, "margins", |s| &s.margins)
    }

    /// The least factors on the robot's weight its feet hold, (M, 5); NaN where none.
    #[getter]
    fn least_loads<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_stance(py, "least_loads", |s| &s.least_loads)
    }

    /// Whether the feet hold the robot's actual weight, (M, 5) bool: inside the static
    /// workspace (`least_loads <= 1 <= margins`).
    #[getter]
    fn held<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = statics::STANCES.len();
        let flat: Vec<bool> = self.samples.iter().flat_map(|s| s.held.clone()).collect();
        let a = numpy::ndarray::Array2::from_shape_vec((self.samples.len(), n), flat)
            .map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// Per sample, per stance set, the constraints binding at its least factor.
    #[getter]
    fn least_binding(&self) -> Vec<Vec<Vec<String>>> {
        self.samples
            .iter()
            .map(|s| s.least_binding.clone())
            .collect()
    }

    /// The names of the stance sets: ("all", "no FR", "no FL", "no HR", "no HL").
    #[getter]
    fn stances(&self) -> Vec<&'static str> {
        statics::STANCES.iter().map(|(name, _)| *name).collect()
    }

    /// Per sample, per stance set, the constraints binding at its margin ("FR torque q2 +",
    /// "HL friction", …).
    #[getter]
    fn binding(&self) -> Vec<Vec<Vec<String>>> {
        self.samples.iter().map(|s| s.binding.clone()).collect()
    }

    /// Points per axis (nx, ny, nz).
    #[getter]
    fn grid_shape(&self) -> (usize, usize, usize) {
        let [a, b, c] = self.grid.counts;
        (a, b, c)
    }

    /// The grid's spacing per axis (m).
    #[getter]
    fn spacing(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.grid.spacing();
        (a, b, c)
    }

    fn __repr__(&self) -> String {
        format!(
            "StaticWorkspace(grid_shape={:?}, reachable={})",
            self.grid.counts,
            self.samples.iter().filter(|s| s.reachable).count()
        )
    }
}

impl StaticWorkspace {
    /// One factor per sample and stance set as an (M, 5) array, NaN for none.
    fn per_stance<'py>(
        &self,
        py: Python<'py>,
        what: &str,
        of: impl Fn(&statics::StaticSample) -> &Vec<Option<f64>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = statics::STANCES.len();
        let mut flat = reserve(what, self.samples.len(), n)?;
        for s in &self.samples {
            flat.extend(of(s).iter().map(|m| m.unwrap_or(f64::NAN)));
        }
        let a = numpy::ndarray::Array2::from_shape_vec((self.samples.len(), n), flat)
            .map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }
}

/// The static workspace (no GIL held; Ctrl-C stops it).
pub fn static_ws(
    py: Python<'_>,
    quad: &leg_dynamics::Quadruped<f64>,
    grid: Grid,
    cone: &str,
    faces: Option<usize>,
) -> PyResult<StaticWorkspace> {
    let model = cone_model(cone, faces)?;
    if let leg_sim::forces::ConeModel::Pyramid(n) = model
        && n < 3
    {
        return Err(force_error(&leg_sim::forces::ForceError::TooFewFaces {
            faces: n,
        }));
    }
    let samples = run_cancellable(py, "static_workspace", |cancel| {
        let feet = quad.nominal_feet(&workspace::nominal_pose(quad));
        statics::static_workspace_until(quad, &feet, &grid, model, &ProgressBar::hidden(), cancel)
            .transpose()
    })?;
    let samples = samples.map_err(|e| samples_error("counts", &e))?;
    Ok(StaticWorkspace { grid, samples })
}

fn quadruped(params: &Bound<'_, PyAny>) -> PyResult<leg_dynamics::Quadruped<f64>> {
    let params = instance::<QuadrupedParams>("params", "QuadrupedParams", params)?.get();
    leg_dynamics::Quadruped::new(params.inner)
        .map_err(|e| crate::errors::params_error(&e, "params"))
}

/// Table 1 as requirements on the design `params` (a QuadrupedParams; docs/model.md §19):
/// a dict of the core's report, `requirements` (each a dict of `name`, `pass`, `margin`,
/// `unit`, `detail`), `sizing` (the largest torque each joint needs over the displacement
/// box under Table 1's loads, N m), `torque_limit` (N m), `points`, and `passed`.
#[pyfunction]
#[pyo3(signature = (params, *, load_scale=None))]
pub fn table1_requirements_raw<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyAny>,
    load_scale: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let quad = quadruped(params)?;
    let scale = match load_scale {
        Some(s) => vector("load_scale", s)?.into(),
        None => [1.0; 3],
    };
    requirements::check_load_scale(scale)
        .map_err(|e| argument_error_text("load_scale", e.to_string()))?;
    let report = py.detach(|| requirements::check(&quad, scale));
    let out = pythonize(py, &report).map_err(value_error)?;
    out.set_item("passed", report.pass())?;
    Ok(out)
}

/// The Table 1 Monte Carlo over designs within Table 1's ± 10 % around `params`: the core's
/// summary as a dict (`samples`, `seed`, `pass_share`, `per_requirement` as (name, share)
/// pairs, `sizing_p95` in N m).
#[pyfunction]
#[pyo3(signature = (params, samples=1000, seed=2007))]
pub fn table1_monte_carlo_raw<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = mc_samples)] samples: usize,
    #[pyo3(from_py_with = mc_seed)] seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    let params = instance::<QuadrupedParams>("params", "QuadrupedParams", params)?
        .get()
        .inner;
    // Ctrl-C skips the designs not started.
    let mc = run_cancellable(py, "table1_monte_carlo", |cancel| {
        requirements::monte_carlo_until(&params, samples, seed, &ProgressBar::hidden(), cancel)
            .transpose()
    })?
    .map_err(|e| argument_error("seed", format!("drew an invalid design: {e}")))?;
    pythonize(py, &mc).map_err(value_error)
}
