//! `Quadruped.distribute_forces`, `Quadruped.margin_stance` and `ForceDistribution`: leg-sim's
//! force distribution over the stance feet (docs/model.md §18) on numpy arrays, in W.

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{BodyPose, FrictionCone, LegError, LegId};
use leg_sim::forces::{
    self, Binding, ConeModel, Constraint, Distribution, ForceError, ForceProblem, Infeasibility,
    Load, StanceError, StanceFoot, StanceForces,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{described, flag, integer, text};
use crate::arrays::{array_out, reserve, vector_row};
use crate::errors::{argument_error, value_error};

/// The most pyramid faces `faces` may ask for: far more than any linearisation needs, few
/// enough that the program stays small.
pub const MAX_FACES: usize = 1024;

/// `cone`: a string; its value is read by [`cone_model`].
pub fn cone<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("cone", obj)
}

/// `faces`: an integer; fewer than three is the core's to refuse.
pub fn faces(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    integer("faces", obj, 0, MAX_FACES)
}

/// `faces` of a cone choice: None (not given) or as [`faces`].
pub fn optional_faces(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if obj.is_none() {
        Ok(None)
    } else {
        faces(obj).map(Some)
    }
}

/// The pyramid's faces when `faces` is not given.
const DEFAULT_FACES: usize = 4;

/// `stance`: four booleans, FR, FL, HR, HL.
pub fn stance(obj: &Bound<'_, PyAny>) -> PyResult<[bool; 4]> {
    let shape_error = || {
        argument_error(
            "stance",
            format!(
                "must be four booleans, one per leg (FR, FL, HR, HL), got {}",
                described(obj)
            ),
        )
    };
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(shape_error());
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| shape_error())?
        .collect::<PyResult<_>>()
        .map_err(|_| shape_error())?;
    let [a, b, c, d] = items.as_slice() else {
        return Err(shape_error());
    };
    Ok([
        flag("stance", a)?,
        flag("stance", b)?,
        flag("stance", c)?,
        flag("stance", d)?,
    ])
}

/// The friction model: `"exact"` (the second-order cone) or `"pyramid"` with `faces` faces
/// (4 if not given); `faces` with the exact cone is refused, as the CLI refuses it, rather
/// than ignored.
pub fn cone_model(name: &str, faces: Option<usize>) -> PyResult<ConeModel> {
    match (name, faces) {
        ("exact", None) => Ok(ConeModel::Exact),
        ("exact", Some(n)) => Err(argument_error(
            "faces",
            format_args!("applies to cone=\"pyramid\" only, got {n} with cone=\"exact\""),
        )),
        ("pyramid", faces) => Ok(ConeModel::Pyramid(faces.unwrap_or(DEFAULT_FACES))),
        _ => Err(argument_error(
            "cone",
            format!("is not valid (\"exact\" or \"pyramid\"), got {name:?}"),
        )),
    }
}

/// A core force error as an `ArgumentError` naming the argument it is about.
pub fn force_error(e: &ForceError) -> PyErr {
    match e {
        ForceError::NoStanceFeet => argument_error("stance", format_args!("has no foot down: {e}")),
        ForceError::TooFewFaces { .. } => argument_error("faces", format_args!("invalid: {e}")),
        ForceError::NotFinite { what } if what == "load" || what == "moment" => {
            argument_error(what, "contains NaN or infinite values")
        }
        ForceError::TooLarge { what, value, limit } if what == "load" || what == "moment" => {
            argument_error(
                what,
                format_args!(
                    "must be at most {limit:e} (N or N m) in each component, got {value:?}"
                ),
            )
        }
        _ => value_error(e),
    }
}

/// A stance error: stance inverse kinematics names `feet` (and, in its message, the leg and
/// the joint); the rest as [`force_error`].
fn stance_error(e: &StanceError) -> PyErr {
    match e {
        StanceError::Leg(e) => leg_stance_error(e),
        StanceError::Force(e) => force_error(e),
    }
}

fn leg_stance_error(e: &LegError) -> PyErr {
    match e {
        LegError::StanceIk { .. } => argument_error("feet", format_args!("cannot be reached: {e}")),
        _ => value_error(e),
    }
}

/// The binding constraints as `(leg, constraint)`, e.g. `("FR", "torque q2 +")`.
fn binding_pairs(binding: &[Binding]) -> Bindings {
    binding
        .iter()
        .map(|b| (b.name.to_owned(), b.constraint.to_string()))
        .collect()
}

/// The core's force distribution for a quadruped's stance (no GIL held).
pub fn distribute(
    py: Python<'_>,
    quad: &leg_dynamics::Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
    cone: ConeModel,
) -> PyResult<ForceDistribution> {
    let inner = py
        .detach(|| forces::distribute_forces(quad, pose, feet, stance, load, cone))
        .map_err(|e| stance_error(&e))?;
    Ok(ForceDistribution { inner })
}

/// The constraints at their limits, as `(leg, constraint)` pairs.
pub type Bindings = Vec<(String, String)>;

/// A load margin and its binding constraints: `(factor or None, binding)`.
pub type Margin = (Option<f64>, Bindings);

/// The arguments of a stance's forces: the body pose, the feet (W), the load (N and N m, W)
/// and the friction model.
pub type StanceArgs = (BodyPose<f64>, [Vector3<f64>; 4], Load, ConeModel);

/// The load margin of a quadruped's stance, the core's `margin_stance` (no GIL held):
/// `(factor or None, binding)`.
pub fn margin(
    py: Python<'_>,
    quad: &leg_dynamics::Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
    cone: ConeModel,
) -> PyResult<Margin> {
    let margin = py
        .detach(|| forces::margin_stance(quad, pose, feet, stance, load, cone))
        .map_err(|e| stance_error(&e))?;
    Ok((margin.factor, binding_pairs(&margin.binding)))
}

/// The ground forces that hold the quadruped on its stance feet with the least Σ‖F‖²
/// (docs/model.md §18), made by `Quadruped.distribute_forces`. Forces in W (N, ground on
/// foot, z toward the ground: a supporting force has F_z < 0), torques in N m, angles in rad;
/// per-leg arrays are (4, 3) in the order FR, FL, HR, HL, zero force rows for swing feet.
/// It pickles (to ship between processes) and `to_dict()` gives it as plain data.
#[pyclass(module = "pyquadleg._pyquadleg", frozen)]
#[derive(Debug)]
pub struct ForceDistribution {
    inner: StanceForces,
}

fn four<'py>(py: Python<'py>, rows: [Vector3<f64>; 4]) -> PyResult<Bound<'py, PyAny>> {
    array_out(
        py,
        rows.iter().flat_map(|v| vector_row(*v)).collect(),
        3,
        true,
    )
}

#[pymethods]
impl ForceDistribution {
    /// Whether forces within every constraint exist.
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.distribution.feasible
    }

    /// The ground's force on each foot (N, W), (4, 3): zero for a swing foot, all zero when
    /// infeasible.
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        four(py, self.inner.forces())
    }

    /// Each leg's joint torques (N m), (4, 3): a stance leg's u = G(q) − Jᵀ F_H (zero when
    /// infeasible); a swing leg's, the torques that hold it against gravity at its pose,
    /// G(q), what its motors must give (feasible or not).
    #[getter]
    fn torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        four(py, self.inner.torques())
    }

    /// The stance's joint angles from stance inverse kinematics (rad), (4, 3).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        four(py, self.inner.q)
    }

    /// Which feet stand, FR, FL, HR, HL.
    #[getter]
    fn stance(&self) -> (bool, bool, bool, bool) {
        let [a, b, c, d] = self.inner.stance;
        (a, b, c, d)
    }

    /// Σ‖F_i‖² (N²); NaN when infeasible.
    #[getter]
    fn objective(&self) -> f64 {
        self.inner.distribution.objective
    }

    /// The constraints at their limits as `(leg, constraint)`, e.g. `("FR", "torque q2 +")`,
    /// `("HL", "friction")`, `("FL", "normal force min")`: at the solution, or when
    /// infeasible at the largest feasible scale of the load (the ones that stop it).
    #[getter]
    fn binding(&self) -> Bindings {
        binding_pairs(&self.inner.distribution.binding)
    }

    /// Interior-point iterations of the solve; 0 when no inequality binds and the answer is
    /// the closed-form least-norm one of equilibrium, or the support polygon decided.
    #[getter]
    fn iterations(&self) -> u32 {
        self.inner.distribution.iterations
    }

    /// Why no distribution exists, None when feasible: the centre of mass outside the
    /// support polygon, no scale of the load held, or the load above the largest (below
    /// the least) factor held, with that factor; `binding` names the constraints there.
    #[getter]
    fn infeasibility(&self) -> Option<String> {
        self.inner
            .distribution
            .infeasibility
            .map(|why| why.to_string())
    }

    /// Everything as plain data: a dict of `feasible`, `forces`, `torques`, `q` (arrays as
    /// above), `stance`, `objective`, `binding` (a list of (leg, constraint) pairs),
    /// `iterations`, `infeasibility` and `problem`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("feasible", self.feasible())?;
        out.set_item("forces", self.forces(py)?)?;
        out.set_item("torques", self.torques(py)?)?;
        out.set_item("q", self.q(py)?)?;
        out.set_item("stance", self.stance())?;
        out.set_item("objective", self.objective())?;
        out.set_item("binding", self.binding())?;
        out.set_item("iterations", self.iterations())?;
        out.set_item("infeasibility", self.infeasibility())?;
        out.set_item("problem", self.problem(py)?)?;
        Ok(out)
    }

    /// Pickling and copying: the state that rebuilds this distribution.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (State,))> {
        Ok((
            py.get_type::<Self>().getattr("_from_state")?,
            (state_of(&self.inner),),
        ))
    }

    /// The distribution of a pickled state (`__reduce__`'s).
    #[staticmethod]
    fn _from_state(state: State) -> PyResult<Self> {
        Ok(Self {
            inner: from_state(state)?,
        })
    }

    /// The program's data, to re-solve it: a dict with `legs` (the stance feet's names),
    /// per stance foot `positions` (k, 3) relative to the centre of mass (m, W),
    /// `torque_maps` (k, 3, 3) M_i and `torque_biases` (k, 3) b_i with u_i = b_i − M_i F_i
    /// (m and N m), `torque_limits` (k, 3) (N m, inf for none); `force` (3,) and `moment`
    /// (3,), the external wrench at the centre of mass, the weight included (N, N m, W), so
    /// that Σ F_i + force = 0 and Σ r_i × F_i + moment = 0; `mu`, `normal_min` and
    /// `normal_max` (N) of every foot's contact with the ground (normal (0, 0, 1) in W, into
    /// the ground: f_n = −F_z).
    #[getter]
    fn problem<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.inner.problem;
        let k = p.feet.len();
        let mut positions = reserve("problem", k, 3)?;
        let mut maps = reserve("problem", k, 9)?;
        let mut biases = reserve("problem", k, 3)?;
        let mut limits = reserve("problem", k, 3)?;
        for foot in &p.feet {
            positions.extend(vector_row(foot.position));
            maps.extend(crate::arrays::matrix_row(foot.torque_map));
            biases.extend(vector_row(foot.torque_bias));
            limits.extend(vector_row(foot.torque_limit));
        }
        let out = PyDict::new(py);
        let names: Vec<&str> = p.feet.iter().map(|f| f.name).collect();
        out.set_item("legs", names)?;
        out.set_item("positions", array_out(py, positions, 3, true)?)?;
        out.set_item("torque_maps", array_out(py, maps, 9, true)?)?;
        out.set_item("torque_biases", array_out(py, biases, 3, true)?)?;
        out.set_item("torque_limits", array_out(py, limits, 3, true)?)?;
        out.set_item(
            "force",
            array_out(py, vector_row(p.force).to_vec(), 3, false)?,
        )?;
        out.set_item(
            "moment",
            array_out(py, vector_row(p.moment).to_vec(), 3, false)?,
        )?;
        out.set_item("mu", p.contact.mu())?;
        out.set_item("normal_min", p.contact.normal_min())?;
        out.set_item("normal_max", p.contact.normal_max())?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        let d = &self.inner.distribution;
        format!(
            "ForceDistribution(feasible={}, objective={}, binding={:?})",
            if d.feasible { "True" } else { "False" },
            d.objective,
            self.binding()
        )
    }
}

/// One stance foot's data: name, position, torque bias, torque map (row-major), limits.
type FootState = (String, [f64; 3], [f64; 3], [f64; 9], [f64; 3]);

/// A problem: feet, (μ, normal_min, normal_max), force, moment.
type ProblemState = (Vec<FootState>, (f64, f64, f64), [f64; 3], [f64; 3]);

/// A binding constraint: foot, kind (0 torque, 1 normal min, 2 normal max, 3 friction),
/// joint, upper.
type BindingState = (usize, u8, usize, bool);

/// A solution: feasible, forces, torques, objective, binding, iterations, infeasibility
/// (kind: 0 none, 1 outside support, 2 no load, 3 too large, 4 too small; its factor).
type DistributionState = (
    bool,
    Vec<[f64; 3]>,
    Vec<[f64; 3]>,
    f64,
    Vec<BindingState>,
    u32,
    (u8, f64),
);

/// A pickled [`StanceForces`]: q, stance, problem, solution, gravity torques.
type State = (
    Vec<[f64; 3]>,
    [bool; 4],
    ProblemState,
    DistributionState,
    Vec<[f64; 3]>,
);

fn rows(values: &[Vector3<f64>]) -> Vec<[f64; 3]> {
    values.iter().map(|v| vector_row(*v)).collect()
}

fn state_of(s: &StanceForces) -> State {
    let p = &s.problem;
    let feet = p
        .feet
        .iter()
        .map(|f| {
            (
                f.name.to_owned(),
                vector_row(f.position),
                vector_row(f.torque_bias),
                crate::arrays::matrix_row(f.torque_map),
                vector_row(f.torque_limit),
            )
        })
        .collect();
    let c = p.contact;
    let d = &s.distribution;
    let binding = d
        .binding
        .iter()
        .map(|b| match b.constraint {
            Constraint::Torque { joint, upper } => (b.foot, 0, joint, upper),
            Constraint::NormalMin => (b.foot, 1, 0, false),
            Constraint::NormalMax => (b.foot, 2, 0, false),
            Constraint::Friction => (b.foot, 3, 0, false),
        })
        .collect();
    let why = match d.infeasibility {
        None => (0, f64::NAN),
        Some(Infeasibility::OutsideSupport) => (1, f64::NAN),
        Some(Infeasibility::NoLoad) => (2, f64::NAN),
        Some(Infeasibility::TooLarge { greatest }) => (3, greatest),
        Some(Infeasibility::TooSmall { least }) => (4, least),
    };
    (
        rows(&s.q),
        s.stance,
        (
            feet,
            (c.mu(), c.normal_min(), c.normal_max()),
            vector_row(p.force),
            vector_row(p.moment),
        ),
        (
            d.feasible,
            rows(&d.forces),
            rows(&d.torques),
            d.objective,
            binding,
            d.iterations,
            why,
        ),
        rows(&s.gravity_torques),
    )
}

fn bad_state(what: impl std::fmt::Display) -> PyErr {
    argument_error(
        "state",
        format_args!("is not a ForceDistribution's: {what}"),
    )
}

fn four_of(what: &str, rows: &[[f64; 3]]) -> PyResult<[Vector3<f64>; 4]> {
    let [a, b, c, d] = rows else {
        return Err(bad_state(format_args!(
            "{what} needs 4 rows, got {}",
            rows.len()
        )));
    };
    Ok([a, b, c, d].map(|r| Vector3::from(*r)))
}

fn from_state(state: State) -> PyResult<StanceForces> {
    let (q, stance, (feet, (mu, normal_min, normal_max), force, moment), solution, gravity) = state;
    let (feasible, forces, torques, objective, binding, iterations, (why, factor)) = solution;
    let leg_name = |name: &str| {
        crate::workspace::leg_id(name)
            .map(LegId::name)
            .map_err(|_| bad_state(format_args!("no leg is named {name:?}")))
    };
    let feet = feet
        .into_iter()
        .map(|(name, position, bias, map, limit)| {
            Ok(StanceFoot {
                name: leg_name(&name)?,
                position: Vector3::from(position),
                torque_bias: Vector3::from(bias),
                torque_map: Matrix3::from_row_slice(&map),
                torque_limit: Vector3::from(limit),
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let k = feet.len();
    if forces.len() != k || torques.len() != k {
        return Err(bad_state("forces and torques need a row per stance foot"));
    }
    if stance.iter().filter(|s| **s).count() != k {
        return Err(bad_state("stance needs a foot down per stance foot"));
    }
    let binding = binding
        .into_iter()
        .map(|(foot, kind, joint, upper)| {
            let constraint = match kind {
                0 if joint < 3 => Constraint::Torque { joint, upper },
                1 => Constraint::NormalMin,
                2 => Constraint::NormalMax,
                3 => Constraint::Friction,
                _ => return Err(bad_state(format_args!("no constraint of kind {kind}"))),
            };
            let name = feet
                .get(foot)
                .ok_or_else(|| bad_state(format_args!("no stance foot {foot}")))?
                .name;
            Ok(Binding {
                foot,
                name,
                constraint,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let infeasibility = match why {
        0 => None,
        1 => Some(Infeasibility::OutsideSupport),
        2 => Some(Infeasibility::NoLoad),
        3 => Some(Infeasibility::TooLarge { greatest: factor }),
        4 => Some(Infeasibility::TooSmall { least: factor }),
        _ => return Err(bad_state(format_args!("no infeasibility of kind {why}"))),
    };
    let contact = FrictionCone::new(mu, normal_min, normal_max).map_err(bad_state)?;
    Ok(StanceForces {
        q: four_of("q", &q)?,
        stance,
        problem: ForceProblem {
            feet,
            contact,
            force: Vector3::from(force),
            moment: Vector3::from(moment),
        },
        distribution: Distribution {
            feasible,
            forces: forces.iter().map(|r| Vector3::from(*r)).collect(),
            torques: torques.iter().map(|r| Vector3::from(*r)).collect(),
            objective,
            binding,
            iterations,
            infeasibility,
        },
        gravity_torques: four_of("gravity torques", &gravity)?,
    })
}
