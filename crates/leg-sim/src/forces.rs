//! Force distribution over the stance feet (`docs/model.md` §18): the ground forces that
//! hold the robot in equilibrium within every foot's torque, normal-force and friction
//! limits, with the least `Σ ‖F‖²`, solved by the conic solver Clarabel; the load
//! margin, the largest factor by which the external wrench could grow; and the interval of
//! factors that can be held ([`load_interval`]): with a least normal force `f_min > 0`, or
//! legs whose own weight needs torque, it can start above 0 (and above 1: the actual load
//! too light to press every foot down with `f_min`).
//!
//! The problem is stated in the world frame W (z toward the ground, the ground's normal
//! `n = (0, 0, 1)` pointing into it). For stance foot i, `F_i` is the ground's force on the
//! foot (N, W), `r_i` the foot's position relative to the robot's centre of mass (m, W), and
//! its joints hold `u_i = b_i − M_i F_i` (N m): `b_i = G_i(q_i)` is the leg's gravity torque
//! and `M_i = J_iᵀ R_HW,i` its foot Jacobian turned into W. Constraints:
//!
//! - equilibrium, `Σ F_i + f_ext = 0` and `Σ r_i × F_i + m_ext = 0` (6 rows);
//! - torque, `−τ_max ≤ u_i ≤ τ_max` per joint (infinite limits are left out);
//! - normal force `f_n,i = −n·F_i` in `[f_min, f_max]`;
//! - friction, `‖F_i − (n·F_i) n‖ ≤ μ f_n,i`: the exact cone (a second-order cone), or an
//!   inscribed pyramid of `N` faces, `t_k·F_i ≤ μ cos(π/N) f_n,i` for the `N` horizontal
//!   directions `t_k` at angles `2πk/N` (a QP; each face touches the cone from inside, so a
//!   pyramid-feasible force is cone-feasible). The cone, its bounds and the pyramid's faces
//!   are leg-dynamics' [`FrictionCone`]'s.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use leg_dynamics::nalgebra::{Matrix3, Matrix6, Vector2, Vector3, Vector6};
use leg_dynamics::{BodyPose, FrictionCone, LegError, LegId, Quadruped};

/// One stance foot of a force-distribution problem (module docs for the symbols).
#[derive(Debug, Clone, PartialEq)]
pub struct StanceFoot {
    /// Which foot (a leg's name: `"FR"`, …), for reports.
    pub name: &'static str,
    /// `r_i`: the foot's position relative to the robot's centre of mass (m, W).
    pub position: Vector3<f64>,
    /// `b_i`: the joint torques with no foot force, the leg's gravity torque (N m).
    pub torque_bias: Vector3<f64>,
    /// `M_i`: joint torques per unit foot force, `u_i = b_i − M_i F_i` (m, 3×3).
    pub torque_map: Matrix3<f64>,
    /// `τ_max` per joint (N m, `+∞` for none).
    pub torque_limit: Vector3<f64>,
}

/// How the friction cone is represented.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConeModel {
    /// The exact (second-order) cone.
    Exact,
    /// The inscribed pyramid with this many faces (≥ 3).
    Pyramid(usize),
}

/// A force-distribution problem: the stance feet, their contact and the external wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceProblem {
    /// The stance feet (at least one).
    pub feet: Vec<StanceFoot>,
    /// Their contact with the ground: μ and the normal-force bounds, the same for every foot.
    pub contact: FrictionCone<f64>,
    /// External force on the robot at its centre of mass, its weight included (N, W).
    pub force: Vector3<f64>,
    /// External moment about the centre of mass (N m, W).
    pub moment: Vector3<f64>,
}

/// An external wrench on a quadruped beside its weight: a force at the centre of mass and a
/// moment about it (both in W). A body controller's output, for example: the force that
/// accelerates the body and corrects its position, and the moment that holds its attitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Force at the centre of mass (N, W).
    pub force: Vector3<f64>,
    /// Moment about the centre of mass (N m, W).
    pub moment: Vector3<f64>,
}

impl Load {
    /// No load beyond the weight.
    pub const NONE: Self = Self {
        force: Vector3::new(0.0, 0.0, 0.0),
        moment: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A force (N, W) at the centre of mass and no moment.
    #[must_use]
    pub const fn force(force: Vector3<f64>) -> Self {
        Self {
            force,
            moment: Vector3::new(0.0, 0.0, 0.0),
        }
    }
}

/// A constraint of the problem, as named in reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// Joint `joint`'s torque at `+τ_max` (`upper`) or `−τ_max`.
    Torque {
        /// Joint index, 0 to 2.
        joint: usize,
        /// At the upper limit.
        upper: bool,
    },
    /// The normal force at `f_min`.
    NormalMin,
    /// The normal force at `f_max`.
    NormalMax,
    /// The tangential force on the friction cone (or a pyramid face).
    Friction,
}

impl std::fmt::Display for Constraint {
    /// `torque q2 +`, `normal force min`, `normal force max`, `friction`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Torque { joint, upper } => {
                write!(f, "torque q{} {}", joint + 1, if upper { "+" } else { "-" })
            }
            Self::NormalMin => f.write_str("normal force min"),
            Self::NormalMax => f.write_str("normal force max"),
            Self::Friction => f.write_str("friction"),
        }
    }
}

/// A constraint of one foot at its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binding {
    /// Index of the foot in [`ForceProblem::feet`].
    pub foot: usize,
    /// Its name.
    pub name: &'static str,
    /// The constraint.
    pub constraint: Constraint,
}

impl std::fmt::Display for Binding {
    /// The foot's name and the constraint: `FR torque q2 +`, `HL friction`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.name, self.constraint)
    }
}

/// The solution of [`distribute`].
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    /// A distribution satisfying every constraint exists.
    pub feasible: bool,
    /// Per foot, the ground's force `F_i` (N, W); zeros when infeasible.
    pub forces: Vec<Vector3<f64>>,
    /// Per foot, the joint torques `u_i = b_i − M_i F_i` (N m); zeros when infeasible.
    pub torques: Vec<Vector3<f64>>,
    /// `Σ ‖F_i‖²` (N²); NaN when infeasible.
    pub objective: f64,
    /// The constraints at their limits: at the solution, or when infeasible the ones that
    /// stop the external wrench at the nearer end of the scales that can be held
    /// ([`load_interval`]: at the largest if the wrench is too large, at the least if too
    /// small); none when no scale can be held.
    pub binding: Vec<Binding>,
    /// Interior-point iterations of the solve; 0 when no inequality binds and the answer is
    /// the closed-form least-norm one of equilibrium, or the support polygon decided.
    pub iterations: u32,
    /// Why no distribution exists; `None` when feasible.
    pub infeasibility: Option<Infeasibility>,
}

/// Why a force distribution is infeasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Infeasibility {
    /// The centre of mass's projection is outside the stance feet's support polygon (under
    /// a vertical load on level feet): no ground forces can hold it.
    OutsideSupport,
    /// No scale of the external wrench can be held (say, a torque limit below what a leg's
    /// own weight needs, or a normal-force floor no equilibrium meets).
    NoLoad,
    /// The wrench exceeds the largest that can be held: [`load_margin`] below 1; `binding`
    /// names the constraints at that scale.
    TooLarge {
        /// The largest factor held.
        greatest: f64,
    },
    /// The wrench is below the least that can be held (the normal-force floors `f_min`
    /// need more load to press every foot down); `binding` names the constraints at that
    /// scale.
    TooSmall {
        /// The least factor held.
        least: f64,
    },
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::OutsideSupport => {
                f.write_str("the centre of mass is outside the stance feet's support polygon")
            }
            Self::NoLoad => f.write_str("no scale of the load can be held"),
            Self::TooLarge { greatest } => write!(
                f,
                "the load exceeds the largest that can be held, {greatest:?} times it"
            ),
            Self::TooSmall { least } => write!(
                f,
                "the load is below the least that can be held, {least:?} times it"
            ),
        }
    }
}

/// The result of [`load_margin`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadMargin {
    /// The largest `λ ≥ 0` for which the wrench `λ (f_ext, m_ext)` can be held (`+∞` if no
    /// constraint bounds it); `None` if no scale can be held (say, the centre of mass is
    /// outside the stance feet's support polygon, or a normal-force floor cannot be met).
    pub factor: Option<f64>,
    /// The constraints at their limits at that scale.
    pub binding: Vec<Binding>,
}

/// The result of [`load_interval`]: the factors `λ` for which the wrench `λ (f_ext, m_ext)`
/// can be held form the interval `[least, greatest]` (a convex set of the line: the
/// feasible `(F, λ)` are convex). Both are `None` when no factor can be held.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadInterval {
    /// The least factor `λ ≥ 0` held.
    pub least: Option<f64>,
    /// The constraints at their limits at `least` (the ones that stop a lighter load).
    pub least_binding: Vec<Binding>,
    /// The largest factor held, [`load_margin`]'s (`+∞` if no constraint bounds it).
    pub greatest: Option<f64>,
    /// The constraints at their limits at `greatest`.
    pub greatest_binding: Vec<Binding>,
}

impl LoadInterval {
    /// Whether the factor `scale` is held: `least ≤ scale ≤ greatest` (1: the actual load).
    #[must_use]
    pub fn holds(&self, scale: f64) -> bool {
        matches!((self.least, self.greatest), (Some(lo), Some(hi)) if lo <= scale && scale <= hi)
    }

    /// Why the factor 1 is not held, and the constraints that stop it, by the nearer end of
    /// the interval: below its midpoint, `least`'s (1 below the interval, or a distribution
    /// found infeasible within the solver's tolerance of `least`); otherwise `greatest`'s
    /// (also when `least` was not solved for, `greatest` being below 1).
    fn why_not_held(self) -> (Infeasibility, Vec<Binding>) {
        match (self.least, self.greatest) {
            (_, None) => (Infeasibility::NoLoad, self.greatest_binding),
            (Some(least), Some(greatest)) if 1.0 < 0.5 * (least + greatest) => {
                (Infeasibility::TooSmall { least }, self.least_binding)
            }
            (_, Some(greatest)) => (Infeasibility::TooLarge { greatest }, self.greatest_binding),
        }
    }
}

/// Why a problem could not be posed or solved.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ForceError {
    /// No stance foot.
    NoStanceFeet,
    /// A number of the problem is NaN or infinite where it must be finite.
    NotFinite {
        /// What, e.g. `"feet[2].position"`.
        what: String,
    },
    /// A stance's load or moment beyond [`MAX_LOAD`], or a problem's external force or moment
    /// beyond [`MAX_WRENCH`], in some component.
    TooLarge {
        /// What: `"load"`, `"moment"` or `"force"`.
        what: String,
        /// The component's value.
        value: f64,
        /// The bound it exceeds.
        limit: f64,
    },
    /// A pyramid with fewer than three faces.
    TooFewFaces {
        /// The number asked for.
        faces: usize,
    },
    /// The solver stopped without an answer (iteration limit, numerical trouble).
    Solver {
        /// Its status.
        status: String,
    },
}

impl std::fmt::Display for ForceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoStanceFeet => write!(f, "a force distribution needs at least one stance foot"),
            Self::NotFinite { what } => write!(f, "{what} must be finite"),
            Self::TooLarge { what, value, limit } => write!(
                f,
                "{what} must be at most {limit:e} (N or N m) in each component, got {value:?}"
            ),
            Self::TooFewFaces { faces } => {
                write!(f, "a friction pyramid needs at least 3 faces, got {faces}")
            }
            Self::Solver { status } => write!(f, "the conic solver stopped with status {status}"),
        }
    }
}

impl std::error::Error for ForceError {}

/// The largest magnitude of a stance's extra load (N) and moment (N m), per component: a
/// million tonnes-force, beyond any legged machine, and well within what the conic solver
/// resolves against the feet's newton-sized bounds (it fails from about 1e100).
pub const MAX_LOAD: f64 = 1e9;

/// The largest magnitude of a force problem's external force (N) and moment (N m) about the
/// centre of mass, per component: a load within [`MAX_LOAD`] and the weight of any robot.
pub const MAX_WRENCH: f64 = 2.0 * MAX_LOAD;

/// The ground's normal in W, into the ground.
const GROUND_NORMAL: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// Rows of the equilibrium constraint: force and moment.
const EQUILIBRIUM_ROWS: usize = 6;

/// The relative slack below which a constraint counts as binding.
const BINDING_TOLERANCE: f64 = 1e-6;

/// The stance forces of least `Σ ‖F_i‖²` that hold `problem`'s wrench within every
/// constraint (module docs), or `feasible = false` with the constraints that stop the
/// wrench at its largest feasible scale.
///
/// # Errors
/// [`ForceError`] for a problem that is not finite or a contact out of range, and when the
/// solver stops without an answer.
pub fn distribute(problem: &ForceProblem, cone: ConeModel) -> Result<Distribution, ForceError> {
    check(problem, cone)?;
    let k = problem.feet.len();
    if outside_support_polygon(problem) {
        return Ok(Distribution::infeasible(
            k,
            Infeasibility::OutsideSupport,
            Vec::new(),
            0,
        ));
    }
    let program = Program::new(problem, cone, Objective::LeastForces);
    if let Some(x) = program.least_norm() {
        return Ok(Distribution::solved(problem, cone, &x, 0));
    }
    let solution = program.solve()?;
    match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Distribution::solved(
            problem,
            cone,
            &solution.x,
            solution.iterations,
        )),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            let upper = load_margin(problem, cone)?;
            // Too large a wrench needs no least factor to say so (a shortcut: the least
            // solved for too gives the same reason).
            let interval = match upper.factor {
                Some(greatest) if greatest < 1.0 => LoadInterval {
                    least: None,
                    least_binding: Vec::new(),
                    greatest: upper.factor,
                    greatest_binding: upper.binding,
                },
                _ => widened(problem, cone, upper)?,
            };
            let (why, binding) = interval.why_not_held();
            Ok(Distribution::infeasible(
                k,
                why,
                binding,
                solution.iterations,
            ))
        }
        status => Err(ForceError::Solver {
            status: format!("{status:?}"),
        }),
    }
}

/// The largest factor `λ` by which `problem`'s external wrench could grow and still be
/// held (a second-order cone program maximising `λ` subject to `Σ F_i + λ f_ext = 0`,
/// `Σ r_i × F_i + λ m_ext = 0` and every constraint), with the constraints binding there.
///
/// # Errors
/// As [`distribute`].
pub fn load_margin(problem: &ForceProblem, cone: ConeModel) -> Result<LoadMargin, ForceError> {
    check(problem, cone)?;
    if outside_support_polygon(problem) {
        return Ok(LoadMargin {
            factor: None,
            binding: Vec::new(),
        });
    }
    let k = problem.feet.len();
    let program = Program::new(problem, cone, Objective::LargestLoad);
    let solution = program.solve()?;
    match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let forces = (0..k).map(|i| force_of(&solution.x, i)).collect::<Vec<_>>();
            Ok(LoadMargin {
                factor: solution.x.get(3 * k).copied(),
                binding: binding(problem, cone, &forces),
            })
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(LoadMargin {
            factor: None,
            binding: Vec::new(),
        }),
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => Ok(LoadMargin {
            factor: Some(f64::INFINITY),
            binding: Vec::new(),
        }),
        status => Err(ForceError::Solver {
            status: format!("{status:?}"),
        }),
    }
}

/// The interval of factors `λ` by which `problem`'s external wrench can be scaled and
/// still be held, `[least, greatest]`: `greatest` is [`load_margin`]'s, `least` the same
/// program's with `λ` minimised (0 without solving when zero forces hold `λ = 0`: no
/// normal-force floor and every leg's gravity torque within its limits). The minimum's
/// objective is `λ ‖(f_ext, m_ext)‖`, the least load in N, so that the solver's absolute
/// tolerances are in N: a least factor far below 1 is then found as accurately as a large
/// one.
///
/// # Errors
/// As [`distribute`].
pub fn load_interval(problem: &ForceProblem, cone: ConeModel) -> Result<LoadInterval, ForceError> {
    widened(problem, cone, load_margin(problem, cone)?)
}

/// The interval whose greatest factor is `upper`'s, widened down to the least factor.
fn widened(
    problem: &ForceProblem,
    cone: ConeModel,
    upper: LoadMargin,
) -> Result<LoadInterval, ForceError> {
    let mut interval = LoadInterval {
        least: None,
        least_binding: Vec::new(),
        greatest: upper.factor,
        greatest_binding: upper.binding,
    };
    if interval.greatest.is_none() {
        return Ok(interval);
    }
    let k = problem.feet.len();
    if unloaded_holds(problem) {
        interval.least = Some(0.0);
        interval.least_binding = binding(problem, cone, &vec![Vector3::zeros(); k]);
        return Ok(interval);
    }
    let solution = Program::new(problem, cone, Objective::SmallestLoad).solve()?;
    match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let forces = (0..k).map(|i| force_of(&solution.x, i)).collect::<Vec<_>>();
            interval.least = solution.x.get(3 * k).copied();
            interval.least_binding = binding(problem, cone, &forces);
        }
        // The largest was feasible; a certificate here is the solver's disagreement at
        // the border of feasibility: no factor is held.
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            interval.greatest = None;
            interval.greatest_binding.clear();
        }
        status => {
            return Err(ForceError::Solver {
                status: format!("{status:?}"),
            });
        }
    }
    Ok(interval)
}

/// Whether zero forces hold a zero wrench: no normal-force floor, and every leg's torque
/// with no foot force (its gravity torque) within its limits.
fn unloaded_holds(problem: &ForceProblem) -> bool {
    problem.contact.normal_min() <= 0.0
        && problem.feet.iter().all(|foot| {
            foot.torque_bias
                .iter()
                .zip(foot.torque_limit.iter())
                .all(|(b, t)| b.abs() <= *t)
        })
}

fn check(problem: &ForceProblem, cone: ConeModel) -> Result<(), ForceError> {
    if problem.feet.is_empty() {
        return Err(ForceError::NoStanceFeet);
    }
    let finite = |what: String, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(ForceError::NotFinite { what })
        }
    };
    for (i, foot) in problem.feet.iter().enumerate() {
        finite(
            format!("feet[{i}].position"),
            all_finite(foot.position.iter()),
        )?;
        finite(
            format!("feet[{i}].torque_bias"),
            all_finite(foot.torque_bias.iter()),
        )?;
        finite(
            format!("feet[{i}].torque_map"),
            all_finite(foot.torque_map.iter()),
        )?;
        if !foot.torque_limit.iter().all(|t| *t > 0.0) {
            return Err(ForceError::NotFinite {
                what: format!("feet[{i}].torque_limit (positive, or +inf)"),
            });
        }
    }
    finite("force".into(), all_finite(problem.force.iter()))?;
    finite("moment".into(), all_finite(problem.moment.iter()))?;
    for (what, part) in [("force", &problem.force), ("moment", &problem.moment)] {
        if let Some(&value) = part.iter().find(|x| x.abs() > MAX_WRENCH) {
            return Err(ForceError::TooLarge {
                what: what.into(),
                value,
                limit: MAX_WRENCH,
            });
        }
    }
    if let ConeModel::Pyramid(faces) = cone
        && faces < 3
    {
        return Err(ForceError::TooFewFaces { faces });
    }
    Ok(())
}

/// Whether no load can be held for geometric reasons alone, so that no program need be
/// solved: at least three feet on one level plane, a purely vertical external force with
/// no moment, and the centre of mass's projection strictly outside the feet's support
/// polygon. The ground forces' centre of pressure lies in that polygon, and in equilibrium
/// under a vertical force it is the centre of mass's projection.
fn outside_support_polygon(problem: &ForceProblem) -> bool {
    let feet = &problem.feet;
    if feet.len() < 3 || !on_one_level(feet) || !purely_downward(problem) {
        return false;
    }
    let points: Vec<_> = feet.iter().map(|f| f.position.xy()).collect();
    !origin_in_hull(&points)
}

/// Whether every foot is on the first one's level plane (to 1e-12 m).
fn on_one_level(feet: &[StanceFoot]) -> bool {
    feet.iter()
        .all(|f| (f.position.z - feet[0].position.z).abs() <= 1e-12)
}

/// Whether the load is a downward force alone: no horizontal part (to 1e-12 of its size)
/// and no moment.
fn purely_downward(problem: &ForceProblem) -> bool {
    problem.force.xy().norm() <= 1e-12 * problem.force.norm()
        && problem.force.z > 0.0
        && problem.moment.norm() == 0.0
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Twice the signed area of the triangle `abc`, positive counter-clockwise.
fn doubled_area(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> f64 {
    cross(&(b - a), &(c - a))
}

/// Whether the origin (the centre of mass's projection) is in the convex hull of
/// `points`: in a triangle of three of them (Carathéodory), to 1e-12 m; a degenerate
/// triangle counts as holding it, so that the solver decides.
fn origin_in_hull(points: &[Vector2<f64>]) -> bool {
    let tolerance = 1e-12;
    let in_triangle = |a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>| {
        let area = doubled_area(a, b, c);
        if area.abs() <= tolerance {
            return true;
        }
        // The origin's signed distance from each edge pq: `cross(q − p, −p)`, which is
        // `cross(p, q)`, over `|q − p|`.
        let sign = area.signum();
        [(a, b), (b, c), (c, a)].iter().all(|(p, q)| {
            sign * cross(p, q) / (*q - *p).norm().max(f64::MIN_POSITIVE) >= -tolerance
        })
    };
    // Each triangle once, as i > j > k.
    (0..points.len())
        .any(|i| (0..i).any(|j| (0..j).any(|k| in_triangle(&points[i], &points[j], &points[k]))))
}

fn all_finite<'a>(mut values: impl Iterator<Item = &'a f64>) -> bool {
    values.all(|x| x.is_finite())
}

fn force_of(x: &[f64], foot: usize) -> Vector3<f64> {
    Vector3::from_iterator(x.iter().skip(3 * foot).take(3).copied())
}

/// The constraints of `problem` at their limits for the forces `forces`, friction as the
/// program states it (the cone, or the pyramid's nearest face).
fn binding(problem: &ForceProblem, cone: ConeModel, forces: &[Vector3<f64>]) -> Vec<Binding> {
    let c = problem.contact;
    let mut found = Vec::new();
    for (i, (foot, f)) in problem.feet.iter().zip(forces).enumerate() {
        let mut add = |constraint| {
            found.push(Binding {
                foot: i,
                name: foot.name,
                constraint,
            });
        };
        let u = foot.torque_bias - foot.torque_map * f;
        for joint in 0..3 {
            let limit = foot.torque_limit[joint];
            if limit.is_finite() && limit - u[joint].abs() <= BINDING_TOLERANCE * limit {
                add(Constraint::Torque {
                    joint,
                    upper: u[joint] > 0.0,
                });
            }
        }
        let mut margin = c.margin(f, &GROUND_NORMAL);
        if let ConeModel::Pyramid(faces) = cone {
            // Face k holds `a_k·F ≤ 0`.
            margin.friction = (0..faces)
                .map(|k| -c.pyramid_face(&GROUND_NORMAL, k, faces).dot(f))
                .fold(f64::INFINITY, f64::min);
        }
        let tolerance = BINDING_TOLERANCE * (1.0 + c.normal_force(f, &GROUND_NORMAL).abs());
        for (slack, constraint) in [
            (margin.normal_min, Constraint::NormalMin),
            (margin.normal_max, Constraint::NormalMax),
            (margin.friction, Constraint::Friction),
        ] {
            if slack <= tolerance {
                add(constraint);
            }
        }
    }
    found
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Objective {
    /// Minimise `Σ ‖F‖²` with the wrench as given.
    LeastForces,
    /// Maximise the wrench's scale λ (one more variable).
    LargestLoad,
    /// Minimise the wrench's scale λ (one more variable).
    SmallestLoad,
}

impl Objective {
    /// Whether the wrench is scaled by a variable λ.
    fn scales_load(self) -> bool {
        self != Self::LeastForces
    }
}

/// The conic program in Clarabel's form: minimise `½ xᵀ P x + cᵀ x` subject to
/// `A x + s = b`, `s` in the product of the zero cone (equilibrium), the non-negative
/// orthant (torques, normal bounds, pyramid faces) and, for the exact cone, one
/// second-order cone per foot.
struct Program {
    variables: usize,
    objective: Objective,
    /// `‖(f_ext, m_ext)‖` (N, N m).
    load_size: f64,
    rows: Vec<(usize, usize, f64)>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Program {
    fn new(problem: &ForceProblem, cone: ConeModel, objective: Objective) -> Self {
        let k = problem.feet.len();
        let variables = 3 * k + usize::from(objective.scales_load());
        let mut program = Self {
            variables,
            objective,
            load_size: problem.force.norm().hypot(problem.moment.norm()),
            rows: Vec::new(),
            b: Vec::new(),
            cones: Vec::new(),
        };
        program.equilibrium(problem);
        program.inequalities(problem, cone);
        if objective.scales_load() {
            // λ ≥ 0: a load that pulls the robot off the ground is not a margin.
            program.row(&[(3 * k, -1.0)], 0.0);
            if let Some(SupportedConeT::NonnegativeConeT(rows)) = program.cones.last_mut() {
                *rows += 1;
            }
        }
        if cone == ConeModel::Exact {
            program.friction_cones(problem);
        }
        program
    }

    /// Appends a row `a·x + s = b` (its entries as `(variable, coefficient)`, zeros left
    /// out: explicit zeros in `A` made a few solves stall without iterative refinement).
    fn row(&mut self, entries: &[(usize, f64)], b: f64) {
        let r = self.b.len();
        self.rows.extend(
            entries
                .iter()
                .filter(|e| e.1 != 0.0)
                .map(|&(j, v)| (r, j, v)),
        );
        self.b.push(b);
    }

    /// `Σ F + λ f = 0`, `Σ r × F + λ m = 0`: rows of the zero cone.
    fn equilibrium(&mut self, problem: &ForceProblem) {
        let k = problem.feet.len();
        let scaled = self.objective.scales_load();
        let wrench = [problem.force, problem.moment];
        for (block, w) in wrench.iter().enumerate() {
            for axis in 0..3 {
                let mut entries = Vec::with_capacity(3 * k + 1);
                for (i, foot) in problem.feet.iter().enumerate() {
                    // Row `axis` of I (forces) or of [r]× (moments).
                    let coefficients = if block == 0 {
                        Vector3::ith(axis, 1.0)
                    } else {
                        foot.position.cross_matrix().row(axis).transpose()
                    };
                    entries.extend((0..3).map(|j| (3 * i + j, coefficients[j])));
                }
                if scaled {
                    entries.push((3 * k, w[axis]));
                    self.row(&entries, 0.0);
                } else {
                    self.row(&entries, -w[axis]);
                }
            }
        }
        self.cones.push(SupportedConeT::ZeroConeT(EQUILIBRIUM_ROWS));
    }

    /// Torque limits, normal-force bounds and pyramid faces: rows of the orthant.
    fn inequalities(&mut self, problem: &ForceProblem, cone: ConeModel) {
        let start = self.b.len();
        let c = problem.contact;
        for (i, foot) in problem.feet.iter().enumerate() {
            let at = |j: usize| 3 * i + j;
            for joint in 0..3 {
                let limit = foot.torque_limit[joint];
                if !limit.is_finite() {
                    continue;
                }
                let m = foot.torque_map.row(joint);
                let bias = foot.torque_bias[joint];
                // u = b − M F ≤ τ  ⇔  −M F ≤ τ − b;  u ≥ −τ  ⇔  M F ≤ τ + b.
                self.row(
                    &[(at(0), -m[0]), (at(1), -m[1]), (at(2), -m[2])],
                    limit - bias,
                );
                self.row(&[(at(0), m[0]), (at(1), m[1]), (at(2), m[2])], limit + bias);
            }
            let n = GROUND_NORMAL;
            // f_n = −n·F ≥ f_min  ⇔  n·F ≤ −f_min;  f_n ≤ f_max  ⇔  −n·F ≤ f_max.
            for (a, b) in [(n, -c.normal_min()), (-n, c.normal_max())] {
                self.row(&[(at(0), a.x), (at(1), a.y), (at(2), a.z)], b);
            }
            if let ConeModel::Pyramid(faces) = cone {
                for face in 0..faces {
                    let a = c.pyramid_face(&n, face, faces);
                    self.row(&[(at(0), a.x), (at(1), a.y), (at(2), a.z)], 0.0);
                }
            }
        }
        self.cones
            .push(SupportedConeT::NonnegativeConeT(self.b.len() - start));
    }

    /// `(μ f_n, F_x, F_y)` in the second-order cone, per foot.
    fn friction_cones(&mut self, problem: &ForceProblem) {
        let mu = problem.contact.mu();
        for i in 0..problem.feet.len() {
            // s = b − A x: s0 = −μ F_z, s1 = F_x, s2 = F_y.
            self.row(&[(3 * i + 2, mu)], 0.0);
            self.row(&[(3 * i, -1.0)], 0.0);
            self.row(&[(3 * i + 1, -1.0)], 0.0);
            self.cones.push(SupportedConeT::SecondOrderConeT(3));
        }
    }

    /// The least-norm solution of the equilibrium rows alone, `x = Eᵀ (E Eᵀ)⁻¹ b_E`, when it
    /// satisfies every other row as it stands: then no inequality binds, and it is the
    /// optimum, being the least `Σ ‖F‖²` over a set that contains the feasible one. `None`
    /// when `E Eᵀ` is singular (fewer than three feet, or collinear ones), the equilibrium
    /// residual exceeds 1e-9 (N, N m), or a row is violated.
    fn least_norm(&self) -> Option<Vec<f64>> {
        if self.objective != Objective::LeastForces {
            return None;
        }
        let Some(&SupportedConeT::ZeroConeT(EQUILIBRIUM_ROWS)) = self.cones.first() else {
            return None;
        };
        // E's columns, one per variable.
        let mut columns = vec![Vector6::<f64>::zeros(); self.variables];
        for &(r, j, v) in self.rows.iter().filter(|(r, ..)| *r < EQUILIBRIUM_ROWS) {
            columns[j][r] += v;
        }
        let gram = columns
            .iter()
            .map(|e| e * e.transpose())
            .sum::<Matrix6<f64>>();
        let y = gram
            .cholesky()?
            .solve(&Vector6::from_column_slice(&self.b[..EQUILIBRIUM_ROWS]));
        let x: Vec<f64> = columns.iter().map(|e| e.dot(&y)).collect();
        // The slacks s = b − A x, cone by cone.
        let mut slack = self.b.clone();
        for &(r, j, v) in &self.rows {
            slack[r] -= v * x[j];
        }
        let mut start = 0;
        for cone in &self.cones {
            let (rows, holds) = match *cone {
                SupportedConeT::ZeroConeT(d) => (d, slack[..d].iter().all(|s| s.abs() <= 1e-9)),
                SupportedConeT::NonnegativeConeT(d) => {
                    (d, slack[start..start + d].iter().all(|s| *s >= 0.0))
                }
                SupportedConeT::SecondOrderConeT(d) => {
                    let s = &slack[start..start + d];
                    (d, s[0] >= s[1..].iter().map(|v| v * v).sum::<f64>().sqrt())
                }
                _ => return None,
            };
            if !holds {
                return None;
            }
            start += rows;
        }
        Some(x)
    }

    /// Solves the program, reusing this thread's solver for a program of the same shape
    /// (its symbolic factorisation and workspace; every solve starts afresh).
    fn solve(&self) -> Result<Solved, ForceError> {
        let n = self.variables;
        let m = self.b.len();
        let (rows, (cols, values)): (Vec<usize>, (Vec<usize>, Vec<f64>)) =
            self.rows.iter().map(|&(r, j, v)| (r, (j, v))).unzip();
        let a = CscMatrix::new_from_triplets(m, n, rows, cols, values);
        SOLVERS
            .with_borrow_mut(|solvers| {
                let cached = solvers
                    .iter()
                    .position(|(s, _)| s.fits(self.objective, &a, &self.cones));
                let solver = match cached {
                    Some(i) => {
                        let solver = &mut solvers[i].1;
                        solver
                            .update_A(&a.nzval)
                            .and_then(|()| solver.update_b(&self.b))
                            .map_err(|e| ForceError::Solver {
                                status: format!("{e:?}"),
                            })?;
                        solver
                    }
                    None => {
                        let solver = self.new_solver(&a, Settings::Fast)?;
                        if solvers.len() == SOLVER_CACHE {
                            solvers.remove(0);
                        }
                        let shape = Shape {
                            objective: self.objective,
                            colptr: a.colptr.clone(),
                            rowval: a.rowval.clone(),
                            cones: self.cones.clone(),
                        };
                        solvers.push((shape, solver));
                        &mut solvers.last_mut().expect("just pushed").1
                    }
                };
                Ok(Solved::by(solver, 0))
            })
            .and_then(|solved| {
                if concluded(solved.status) {
                    return Ok(solved);
                }
                // The fast settings stalled: solve again with Clarabel's robust defaults.
                let mut solver = self.new_solver(&a, Settings::Robust)?;
                Ok(Solved::by(&mut solver, solved.iterations))
            })
    }

    fn new_solver(
        &self,
        a: &CscMatrix<f64>,
        settings: Settings,
    ) -> Result<DefaultSolver<f64>, ForceError> {
        let n = self.variables;
        let (p, c) = match self.objective {
            // ½ xᵀ (2 I) x = Σ ‖F‖².
            Objective::LeastForces => (
                CscMatrix::new_from_triplets(
                    n,
                    n,
                    (0..n).collect(),
                    (0..n).collect(),
                    vec![2.0; n],
                ),
                vec![0.0; n],
            ),
            Objective::LargestLoad | Objective::SmallestLoad => {
                let mut c = vec![0.0; n];
                c[n - 1] = if self.objective == Objective::LargestLoad {
                    -1.0
                } else {
                    self.load_size
                };
                (CscMatrix::zeros((n, n)), c)
            }
        };
        let fast = settings == Settings::Fast;
        // By the builder, not a struct literal: cargo-mutants deletes a literal's fields one
        // by one and cannot exclude those mutants, and deleting the tuning changes no answer
        // to 1e-9 (RELIABILITY.md).
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_feas(1e-10)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .max_iter(100)
            .equilibrate_enable(!fast)
            .presolve_enable(!fast)
            .iterative_refinement_enable(!fast)
            .build()
            .map_err(|e| ForceError::Solver {
                status: e.to_string(),
            })?;
        DefaultSolver::new(&p, &c, a, &self.b, &self.cones, settings).map_err(|e| {
            ForceError::Solver {
                status: format!("{e:?}"),
            }
        })
    }
}

/// Clarabel's settings for a program.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Settings {
    /// Equilibration, presolve and iterative refinement off. These programs are small and
    /// well scaled (forces in N, lever arms in m) and have no infinite bounds: on 17,700
    /// random stances the answers agreed with the defaults' within 2e-10 relative, with the
    /// same feasibility, in 30 % less time. Presolve off also lets a solver be reused.
    Fast,
    /// Clarabel's defaults, for a program on which the fast settings stalled.
    Robust,
}

/// Whether Clarabel came to a conclusion: a solution or a certificate of infeasibility.
fn concluded(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::Solved
            | SolverStatus::AlmostSolved
            | SolverStatus::PrimalInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostDualInfeasible
    )
}

/// What a solve returns: Clarabel's status, the primal solution and the iterations.
struct Solved {
    status: SolverStatus,
    x: Vec<f64>,
    iterations: u32,
}

impl Solved {
    /// Runs `solver` and takes its answer, counting `earlier` iterations of a stalled solve.
    fn by(solver: &mut DefaultSolver<f64>, earlier: u32) -> Self {
        solver.solve();
        Self {
            status: solver.solution.status,
            x: solver.solution.x.clone(),
            iterations: earlier + solver.solution.iterations,
        }
    }
}

/// What makes a solver reusable for a program: the objective, the sparsity of `A` and the
/// cones (the values of `A` and `b` are updated in place).
struct Shape {
    objective: Objective,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Shape {
    /// Whether a program of this objective, `A` and cones has this shape (compared in place,
    /// so that a reused solver costs no copy of the pattern).
    fn fits(
        &self,
        objective: Objective,
        a: &CscMatrix<f64>,
        cones: &[SupportedConeT<f64>],
    ) -> bool {
        // One comparison of the four (in order, stopping at the first that differs).
        (
            self.objective,
            &self.colptr,
            &self.rowval,
            self.cones.as_slice(),
        ) == (objective, &a.colptr, &a.rowval, cones)
    }
}

/// How many program shapes a thread keeps a solver for: the five stance sets of the static
/// workspace, three objectives, with room to spare.
const SOLVER_CACHE: usize = 16;

thread_local! {
    static SOLVERS: std::cell::RefCell<Vec<(Shape, DefaultSolver<f64>)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// The legs of a quadruped's stance as a [`ForceProblem`]: body pose `pose`, joint angles
/// `q` of the four legs (rad, [`LegId::ALL`] order), `stance[i]` whether leg i's foot is on
/// the ground, and an extra wrench `load` beside the weight (its force at the centre of
/// mass, its moment about it).
///
/// The robot's weight is its total mass (body and legs) times the quadruped's gravity in W,
/// at the centre of mass of the body (at the platform's centre) and every link; each stance
/// foot's `b_i` is its leg's gravity torque under the pose and `M_i = (R_WB R_BH,i J_i)ᵀ`.
///
/// # Errors
/// [`LegError::NonFinitePose`] for a pose that is not finite; the contact errors of
/// [`FrictionCone::new`], which a validated quadruped's contact never has.
pub fn stance_problem(
    quad: &Quadruped<f64>,
    pose: &BodyPose<f64>,
    q: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
) -> Result<ForceProblem, LegError> {
    let r_wb = pose.rotation();
    let to_world = |leg: LegId, p_h: &Vector3<f64>| {
        pose.position + r_wb * (quad.hip_position(leg) + quad.mounting_rotation(leg) * p_h)
    };
    let params = quad.params();
    let leg_params = quad.leg().params();
    let link_masses = [leg_params.m1, leg_params.m2, leg_params.m3];
    let mut mass = params.body_mass;
    let mut moment = pose.position * params.body_mass;
    for (leg, q) in LegId::ALL.iter().zip(q) {
        for (com, m) in quad.leg().at(q).com_positions().iter().zip(link_masses) {
            mass += m;
            moment += to_world(*leg, com) * m;
        }
    }
    let centre = moment / mass;
    let mut feet = Vec::with_capacity(4);
    for ((&leg, q), _) in LegId::ALL.iter().zip(q).zip(stance).filter(|(_, on)| *on) {
        let under = quad.leg_under(leg, pose)?;
        let at = under.at(q);
        let r_wh = r_wb * quad.mounting_rotation(leg);
        feet.push(StanceFoot {
            name: leg.name(),
            position: to_world(leg, &at.forward_kinematics()) - centre,
            torque_bias: at.gravity_torque(),
            torque_map: (r_wh.matrix() * at.jacobian()).transpose(),
            torque_limit: leg_params.torque_limit,
        });
    }
    Ok(ForceProblem {
        feet,
        contact: FrictionCone::new(params.mu, params.normal_min, params.normal_max)?,
        force: params.gravity * mass + load.force,
        moment: load.moment,
    })
}

/// A quadruped's force distribution on feet at given places: the stance's angles, the
/// problem, and its solution per leg.
#[derive(Debug, Clone, PartialEq)]
pub struct StanceForces {
    /// The legs' angles from stance inverse kinematics (rad, [`LegId::ALL`] order).
    pub q: [Vector3<f64>; 4],
    /// Which feet stand.
    pub stance: [bool; 4],
    /// The problem solved (its feet: the stance feet in order).
    pub problem: ForceProblem,
    /// Its solution.
    pub distribution: Distribution,
    /// Per leg, its gravity torque `G(q)` under the pose (N m): the torques that hold it with
    /// no foot force (a stance foot's `b_i`).
    pub gravity_torques: [Vector3<f64>; 4],
}

impl Distribution {
    /// The distribution of the program's solution `x` (the forces, foot after foot).
    fn solved(problem: &ForceProblem, cone: ConeModel, x: &[f64], iterations: u32) -> Self {
        let forces = (0..problem.feet.len())
            .map(|i| force_of(x, i))
            .collect::<Vec<_>>();
        let torques = problem
            .feet
            .iter()
            .zip(&forces)
            .map(|(foot, f)| foot.torque_bias - foot.torque_map * f)
            .collect();
        let objective = forces.iter().map(|f| f.norm_squared()).sum();
        let binding = binding(problem, cone, &forces);
        Self {
            feasible: true,
            forces,
            torques,
            objective,
            binding,
            iterations,
            infeasibility: None,
        }
    }

    /// No distribution, for the reason `why`: zero forces and torques for `feet` feet, the
    /// `binding` constraints that stop the load, after `iterations`.
    fn infeasible(feet: usize, why: Infeasibility, binding: Vec<Binding>, iterations: u32) -> Self {
        Self {
            feasible: false,
            forces: vec![Vector3::zeros(); feet],
            torques: vec![Vector3::zeros(); feet],
            objective: f64::NAN,
            binding,
            iterations,
            infeasibility: Some(why),
        }
    }
}

impl StanceForces {
    /// Per leg, the ground's force on its foot (N, W): zero for a swing foot or when
    /// infeasible.
    pub fn forces(&self) -> [Vector3<f64>; 4] {
        self.per_leg(&self.distribution.forces)
    }

    /// Per leg, the joint torques (N m): a stance leg's `u_i` (zero when infeasible); a
    /// swing leg's, the torques that hold it against gravity at its pose, `G(q)` (what its
    /// motors must give, feasible or not).
    pub fn torques(&self) -> [Vector3<f64>; 4] {
        let mut out = self.gravity_torques;
        self.fill_stance(&mut out, &self.distribution.torques);
        out
    }

    fn per_leg(&self, values: &[Vector3<f64>]) -> [Vector3<f64>; 4] {
        let mut out = [Vector3::zeros(); 4];
        self.fill_stance(&mut out, values);
        out
    }

    /// Writes `values` (one per stance foot, in order) into the stance legs' slots of `out`.
    fn fill_stance(&self, out: &mut [Vector3<f64>; 4], values: &[Vector3<f64>]) {
        let stance_legs = out.iter_mut().zip(self.stance).filter(|(_, on)| *on);
        for ((slot, _), value) in stance_legs.zip(values) {
            *slot = *value;
        }
    }
}

/// Why a stance's forces could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum StanceError {
    /// Stance inverse kinematics failed (naming the leg and joint) or the pose is not
    /// finite.
    Leg(LegError),
    /// The force problem could not be posed or solved.
    Force(ForceError),
}

impl std::fmt::Display for StanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Leg(e) => e.fmt(f),
            Self::Force(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for StanceError {}

/// The force distribution of `quad` standing with its body at `pose` on the feet `feet`
/// (m, W, [`LegId::ALL`] order; a swing foot's entry places its leg), `stance[i]` whether
/// foot i is on the ground, with an extra wrench `load` about the centre of mass:
/// stance inverse kinematics (the preset's knee branch), [`stance_problem`], [`distribute`].
///
/// # Errors
/// [`StanceError::Leg`] when a foot is out of reach or beyond a joint limit;
/// [`StanceError::Force`] as [`distribute`].
pub fn distribute_forces(
    quad: &Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
    cone: ConeModel,
) -> Result<StanceForces, StanceError> {
    let (q, problem) = stance_program(quad, pose, feet, stance, load)?;
    let distribution = distribute(&problem, cone).map_err(StanceError::Force)?;
    let mut gravity_torques = [Vector3::zeros(); 4];
    for ((leg, q), g) in LegId::ALL.iter().zip(&q).zip(&mut gravity_torques) {
        *g = quad
            .leg_under(*leg, pose)
            .map_err(StanceError::Leg)?
            .at(q)
            .gravity_torque();
    }
    Ok(StanceForces {
        q,
        stance,
        problem,
        distribution,
        gravity_torques,
    })
}

/// The [`load_margin`] of `quad` standing with its body at `pose` on the feet `feet`
/// (arguments as [`distribute_forces`]).
///
/// # Errors
/// As [`distribute_forces`].
pub fn margin_stance(
    quad: &Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
    cone: ConeModel,
) -> Result<LoadMargin, StanceError> {
    let (_, problem) = stance_program(quad, pose, feet, stance, load)?;
    load_margin(&problem, cone).map_err(StanceError::Force)
}

/// Stance inverse kinematics (the preset's knee branch) and the [`stance_problem`] of a
/// stance on `feet` (W) with `load`.
fn stance_program(
    quad: &Quadruped<f64>,
    pose: &BodyPose<f64>,
    feet: &[Vector3<f64>; 4],
    stance: [bool; 4],
    load: Load,
) -> Result<([Vector3<f64>; 4], ForceProblem), StanceError> {
    let q = quad
        .stance_ik(pose, feet, leg_dynamics::KneeBend::Positive)
        .map_err(StanceError::Leg)?;
    for (what, part) in [("load", load.force), ("moment", load.moment)] {
        if !part.iter().all(|x| x.is_finite()) {
            return Err(StanceError::Force(ForceError::NotFinite {
                what: what.into(),
            }));
        }
        if let Some(&value) = part.iter().find(|x| x.abs() > MAX_LOAD) {
            return Err(StanceError::Force(ForceError::TooLarge {
                what: what.into(),
                value,
                limit: MAX_LOAD,
            }));
        }
    }
    let problem = stance_problem(quad, pose, &q, stance, load).map_err(StanceError::Leg)?;
    Ok((q, problem))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reason for a wrench not held is the interval's end nearer the factor 1, with the
    /// constraints binding there: the least's below the interval's midpoint, the greatest's
    /// above it or when only the greatest is known; none held is no load.
    #[test]
    fn the_reason_is_the_nearer_end_of_the_interval() {
        let at = |foot| {
            vec![Binding {
                foot,
                name: "FR",
                constraint: Constraint::NormalMin,
            }]
        };
        let interval = |least, greatest| LoadInterval {
            least,
            least_binding: at(0),
            greatest,
            greatest_binding: at(1),
        };
        let too_small = |least| (Infeasibility::TooSmall { least }, at(0));
        let too_large = |greatest| (Infeasibility::TooLarge { greatest }, at(1));
        for (least, greatest, expected) in [
            (Some(0.2), Some(0.8), too_large(0.8)),
            (Some(1.5), Some(3.0), too_small(1.5)),
            (Some(1.2), Some(1.3), too_small(1.2)),
            (Some(0.9), Some(1.05), too_large(1.05)),
            // At the midpoint itself: the greatest end's.
            (Some(0.5), Some(1.5), too_large(1.5)),
            (Some(2.0), Some(f64::INFINITY), too_small(2.0)),
            // Held to within the solver's tolerance: the nearer end.
            (Some(1.0 - 1e-9), Some(5.0), too_small(1.0 - 1e-9)),
            (Some(0.1), Some(1.0 + 1e-9), too_large(1.0 + 1e-9)),
            (None, Some(0.5), too_large(0.5)),
            (None, None, (Infeasibility::NoLoad, at(1))),
        ] {
            assert_eq!(
                interval(least, greatest).why_not_held(),
                expected,
                "{least:?} {greatest:?}"
            );
        }
    }

    /// A conclusion is a solution or a certificate of infeasibility; a solve that ran out of
    /// iterations, time or progress is not one, and goes to the robust settings.
    #[test]
    fn only_a_solution_or_a_certificate_is_a_conclusion() {
        use SolverStatus::*;
        for status in [
            Solved,
            AlmostSolved,
            PrimalInfeasible,
            AlmostPrimalInfeasible,
            DualInfeasible,
            AlmostDualInfeasible,
        ] {
            assert!(concluded(status), "{status:?} is a conclusion");
        }
        for status in [
            Unsolved,
            MaxIterations,
            MaxTime,
            NumericalError,
            InsufficientProgress,
            CallbackTerminated,
        ] {
            assert!(!concluded(status), "{status:?} is not a conclusion");
        }
    }
}
