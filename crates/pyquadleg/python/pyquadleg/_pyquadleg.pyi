"""Type stubs of the native module."""

from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["__version__", "ControlOutput", "Controller", "ForceDistribution", "ForcePolytope", "Leg", "LegParams", "Quadruped", "QuadrupedParams", "Reference", "StaticWorkspace", "Workspace",
           "controllers_raw", "force_study_raw", "force_polytope", "monte_carlo_raw", "paper_study_raw", "simulate_raw", "table1_monte_carlo_raw",
           "table1_requirements_raw", "to_mjcf", "to_urdf"]

__version__: str

_Array = npt.NDArray[np.float64]
_ArrayLike = Union[npt.ArrayLike, Sequence[float]]
_Vec3 = Tuple[float, float, float]
_Model = Literal["full", "simplified"]
_Knee = Literal["preset", "positive", "negative"]
_Cone = Literal["exact", "pyramid"]
_LegName = Literal["FR", "FL", "HR", "HL"]
_Stance = Tuple[bool, bool, bool, bool]
_Counts = Sequence[int]
_Binding = List[Tuple[str, str]]

@final
class LegParams:
    def __new__(
        cls,
        *,
        d1: Optional[float] = None,
        a2: Optional[float] = None,
        a3: Optional[float] = None,
        r2: Optional[float] = None,
        r3: Optional[float] = None,
        m1: Optional[float] = None,
        m2: Optional[float] = None,
        m3: Optional[float] = None,
        inertia1: Optional[Sequence[float]] = None,
        inertia2: Optional[Sequence[float]] = None,
        inertia3: Optional[Sequence[float]] = None,
        gravity: Optional[Sequence[float]] = None,
        armature: Optional[Sequence[float]] = None,
        viscous: Optional[Sequence[float]] = None,
        coulomb: Optional[Sequence[float]] = None,
        friction_smoothing: Optional[float] = None,
        torque_limit: Optional[Sequence[float]] = None,
        joint_lower: Optional[Sequence[float]] = None,
        joint_upper: Optional[Sequence[float]] = None,
    ) -> LegParams: ...
    @staticmethod
    def paper_default() -> LegParams: ...
    @staticmethod
    def from_dict(fields: Mapping[str, Any]) -> LegParams: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def replace(self, **changes: Any) -> LegParams: ...
    def _field(self, name: str) -> Any: ...
    def __getnewargs_ex__(self) -> Tuple[Tuple[()], Dict[str, Any]]: ...
    @property
    def d1(self) -> float: ...
    @property
    def a2(self) -> float: ...
    @property
    def a3(self) -> float: ...
    @property
    def r2(self) -> float: ...
    @property
    def r3(self) -> float: ...
    @property
    def m1(self) -> float: ...
    @property
    def m2(self) -> float: ...
    @property
    def m3(self) -> float: ...
    @property
    def inertia1(self) -> _Vec3: ...
    @property
    def inertia2(self) -> _Vec3: ...
    @property
    def inertia3(self) -> _Vec3: ...
    @property
    def gravity(self) -> _Vec3: ...
    @property
    def armature(self) -> _Vec3: ...
    @property
    def viscous(self) -> _Vec3: ...
    @property
    def coulomb(self) -> _Vec3: ...
    @property
    def friction_smoothing(self) -> float: ...
    @property
    def torque_limit(self) -> _Vec3: ...
    @property
    def joint_lower(self) -> _Vec3: ...
    @property
    def joint_upper(self) -> _Vec3: ...

@final
class ControlOutput:
    """One guarded step's outputs, or a batch's row by row: ``torque`` (3,) or (N, 3) in N m;
    ``fault`` None or "non_finite_state" | "non_finite_reference" | "non_finite_torque" (a list
    for a batch); ``saturated`` and ``reference_clamped``, booleans or boolean arrays (N,)."""
    @property
    def torque(self) -> _Array: ...
    @property
    def fault(self) -> Union[Optional[str], List[Optional[str]]]: ...
    @property
    def saturated(self) -> Union[bool, npt.NDArray[np.bool_]]: ...
    @property
    def reference_clamped(self) -> Union[bool, npt.NDArray[np.bool_]]: ...

@final
class Reference:
    @staticmethod
    def step(q: _ArrayLike) -> Reference: ...
    @staticmethod
    def minimum_jerk(q_from: _ArrayLike, q_to: _ArrayLike, duration: float, start: float = 0.0) -> Reference: ...
    @staticmethod
    def waypoints(t: _ArrayLike, q: _ArrayLike) -> Reference: ...
    def at(self, t: Union[float, _ArrayLike]) -> Tuple[_Array, _Array, _Array]: ...
    @property
    def kind(self) -> Literal["step", "minimum_jerk", "waypoints", "sampled"]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...

@final
class Controller:
    """A controller of a leg in its guard: a joint law ("pd", "pd_gravity", "feedforward",
    "computed_torque") or, with :meth:`impedance`, the Cartesian impedance at the foot."""
    def __new__(
        cls,
        leg: Leg,
        kind: Literal["pd", "pd_gravity", "feedforward", "computed_torque"] = "pd",
        *,
        model: _Model = "full",
        kp: Optional[_ArrayLike] = None,
        kd: Optional[_ArrayLike] = None,
    ) -> Controller: ...
    @staticmethod
    def impedance(
        leg: Leg,
        stiffness: _ArrayLike,
        damping: _ArrayLike,
        *,
        model: _Model = "full",
        feedforward: Literal["gravity", "inverse_dynamics"] = "gravity",
        foot_force: Optional[_ArrayLike] = None,
        fallback_damping: Optional[_ArrayLike] = None,
    ) -> Controller: ...
    def torque(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        q_des: _ArrayLike,
        qd_des: Optional[_ArrayLike] = None,
        qdd_des: Optional[_ArrayLike] = None,
    ) -> ControlOutput: ...
    def torque_toward_foot(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        foot_position: _ArrayLike,
        foot_velocity: Optional[_ArrayLike] = None,
    ) -> ControlOutput: ...
    def __reduce__(self) -> Tuple[Any, Tuple[()]]: ...

@final
class Leg:
    def __new__(cls, params: LegParams) -> Leg: ...
    def __getnewargs__(self) -> Tuple[LegParams]: ...
    @property
    def params(self) -> LegParams: ...
    def forward_kinematics(self, q: _ArrayLike) -> _Array: ...
    def jacobian(self, q: _ArrayLike) -> _Array: ...
    def mass_matrix(self, q: _ArrayLike) -> _Array: ...
    def coriolis_matrix(self, q: _ArrayLike, qd: _ArrayLike) -> _Array: ...
    def gravity_torque(self, q: _ArrayLike) -> _Array: ...
    def forward_dynamics(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau: _ArrayLike,
        f_ext: Optional[_ArrayLike] = None,
        model: _Model = "full",
        out: Optional[_Array] = None,
    ) -> _Array: ...
    def inverse_dynamics(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        qdd: _ArrayLike,
        f_ext: Optional[_ArrayLike] = None,
        model: _Model = "full",
        out: Optional[_Array] = None,
    ) -> _Array: ...
    def energy(self, q: _ArrayLike, qd: _ArrayLike) -> Union[Tuple[float, float], Tuple[_Array, _Array]]: ...
    def inverse_kinematics(self, p: _ArrayLike, knee: _Knee = "preset") -> _Array: ...
    def static_torque(self, q: _ArrayLike, f_ext: _ArrayLike) -> _Array: ...

@final
class QuadrupedParams:
    def __new__(
        cls,
        *,
        leg: Optional[LegParams] = None,
        side: Optional[float] = None,
        thickness: Optional[float] = None,
        body_mass: Optional[float] = None,
        mounting_yaw: Optional[_ArrayLike] = None,
        joint_speed_limit: Optional[_ArrayLike] = None,
        mu: Optional[float] = None,
        normal_min: Optional[float] = None,
        normal_max: Optional[float] = None,
        nominal_stance: Optional[_ArrayLike] = None,
        gravity: Optional[_ArrayLike] = None,
    ) -> QuadrupedParams: ...
    @staticmethod
    def preset() -> QuadrupedParams: ...
    def __getnewargs_ex__(self) -> Tuple[Tuple[()], Dict[str, Any]]: ...
    @property
    def leg(self) -> LegParams: ...
    @property
    def side(self) -> float: ...
    @property
    def thickness(self) -> float: ...
    @property
    def body_mass(self) -> float: ...
    @property
    def mounting_yaw(self) -> Tuple[float, float, float, float]: ...
    @property
    def joint_speed_limit(self) -> _Vec3: ...
    @property
    def mu(self) -> float: ...
    @property
    def normal_min(self) -> float: ...
    @property
    def normal_max(self) -> float: ...
    @property
    def nominal_stance(self) -> _Vec3: ...
    @property
    def gravity(self) -> _Vec3: ...

@final
class Quadruped:
    def __new__(cls, params: QuadrupedParams) -> Quadruped: ...
    def __getnewargs__(self) -> Tuple[QuadrupedParams]: ...
    @property
    def params(self) -> QuadrupedParams: ...
    @property
    def leg(self) -> Leg: ...
    @staticmethod
    def leg_names() -> Tuple[str, str, str, str]: ...
    def hip_positions(self) -> _Array: ...
    def nominal_feet(self, body_position: _ArrayLike, body_rpy: _ArrayLike) -> _Array: ...
    def feet_in_world(self, body_position: _ArrayLike, body_rpy: _ArrayLike, q: _ArrayLike) -> _Array: ...
    def gravity_in_hips(self, body_rpy: _ArrayLike) -> _Array: ...
    def stance_ik(self, body_position: _ArrayLike, body_rpy: _ArrayLike, feet: _ArrayLike, knee: _Knee = "preset") -> _Array: ...
    def distribute_forces(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: int = 4,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> ForceDistribution: ...
    def margin_stance(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: int = 4,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> Tuple[Optional[float], _Binding]:
        """The load margin of the stance: the largest factor λ ≥ 0 by which the weight plus
        `load` could grow and still be held, `(λ, binding)`; `(None, [])` when no scale can be
        held. Arguments as `distribute_forces`. leg-sim's `forces::margin_stance`."""
    def load_margin(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: int = 4,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> Tuple[Optional[float], _Binding]:
        """Deprecated: `margin_stance`. Warns with DeprecationWarning."""
    def robot_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, yaws: _ArrayLike = ...  # (0.0,): inspect reads a 1-tuple default as its item
    ) -> Workspace:
        """The robot's kinematic workspace (Fig. 3): the level body's positions on the grid at
        which all four legs reach their nominal feet. leg-sim's `kinematic::robot_workspace`."""
    def kinematic_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, yaws: _ArrayLike = ...  # (0.0,): inspect reads a 1-tuple default as its item
    ) -> Workspace:
        """Deprecated: `robot_workspace`. Warns with DeprecationWarning."""
    def leg_workspace(self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, leg: _LegName = "FR") -> Workspace: ...
    def static_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, cone: _Cone = "exact", faces: int = 4
    ) -> StaticWorkspace: ...

@final
class ForceDistribution:
    @property
    def feasible(self) -> bool: ...
    @property
    def forces(self) -> _Array: ...
    @property
    def torques(self) -> _Array: ...
    @property
    def q(self) -> _Array: ...
    @property
    def stance(self) -> _Stance: ...
    @property
    def objective(self) -> float: ...
    @property
    def binding(self) -> _Binding: ...
    @property
    def iterations(self) -> int: ...
    @property
    def infeasibility(self) -> Optional[str]:
        """Why no distribution exists (None when feasible); `binding` names the constraints there."""
    @property
    def problem(self) -> Dict[str, Any]: ...
    def to_dict(self) -> Dict[str, Any]:
        """Everything as plain data: `feasible`, `forces`, `torques`, `q`, `stance`,
        `objective`, `binding`, `iterations`, `infeasibility` and `problem`."""

@final
class Workspace:
    @property
    def positions(self) -> _Array: ...
    @property
    def yaws(self) -> _Array: ...
    @property
    def yaw_values(self) -> List[float]: ...
    @property
    def inside(self) -> npt.NDArray[np.bool_]: ...
    @property
    def margin(self) -> _Array: ...
    @property
    def bound(self) -> List[str]: ...
    @property
    def bound_kind(self) -> List[str]: ...
    @property
    def grid_shape(self) -> Tuple[int, int, int]: ...
    @property
    def lower(self) -> _Vec3: ...
    @property
    def upper(self) -> _Vec3: ...
    @property
    def spacing(self) -> _Vec3: ...
    def volume(self, yaw_index: int = 0) -> float: ...
    def touches_boundary(self, yaw_index: int = 0) -> bool: ...
    def frontier(self, yaw_index: int = 0) -> npt.NDArray[np.intp]: ...

@final
class StaticWorkspace:
    @property
    def positions(self) -> _Array: ...
    @property
    def reachable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def margins(self) -> _Array: ...
    @property
    def least_loads(self) -> _Array:
        """The least factors on the robot's weight its feet hold, (M, 5); NaN where none."""
    @property
    def held(self) -> npt.NDArray[np.bool_]:
        """Whether the feet hold the robot's actual weight, (M, 5): inside the static workspace."""
    @property
    def stances(self) -> List[str]: ...
    @property
    def binding(self) -> List[List[List[str]]]: ...
    @property
    def least_binding(self) -> List[List[List[str]]]:
        """Per sample, per stance set, the constraints binding at its least factor."""
    @property
    def grid_shape(self) -> Tuple[int, int, int]: ...
    @property
    def spacing(self) -> _Vec3: ...

@final
class ForcePolytope:
    @property
    def vertices(self) -> _Array: ...
    @property
    def A(self) -> _Array: ...
    @property
    def b(self) -> _Array: ...
    @property
    def torque_limit(self) -> _Array: ...
    def contains(self, force: _ArrayLike) -> Union[bool, npt.NDArray[np.bool_]]: ...
    def margin(self, force: _ArrayLike) -> Union[float, _Array]: ...

def force_polytope(leg: Leg, q: _ArrayLike, torque_limit: _ArrayLike) -> ForcePolytope: ...
def to_mjcf(model: Union[Leg, Quadruped]) -> str: ...
def to_urdf(model: Union[Leg, Quadruped]) -> str: ...

def paper_study_raw(
    leg: Optional[Leg] = None, *, kp: Optional[_ArrayLike] = None, kd: Optional[_ArrayLike] = None,
    measure: bool = False,
) -> Dict[str, Any]: ...
def simulate_raw(
    leg: Leg,
    q0: _ArrayLike,
    q_des: Union[_ArrayLike, Reference],
    duration: float,
    kp: _ArrayLike,
    kd: _ArrayLike,
    *,
    qd_des: Optional[_ArrayLike] = None,
    qdd_des: Optional[_ArrayLike] = None,
    qd0: Optional[_ArrayLike] = None,
    model: str = "full",
    controller: Union[str, Callable[..., Any]],
    internal_model: str = "full",
    rate: float = 1000.0,
    substeps: int = 10,
    ground: Optional[Mapping[str, Any]] = None,
    integrator: str = "rk4",
    progress: Optional[Callable[[int, int], Any]] = None,
    foot_force: Optional[Tuple[_ArrayLike, _ArrayLike]] = None,
) -> Dict[str, _Array]: ...
def monte_carlo_raw(samples: int, seed: int, *, normal: bool = False, with_samples: bool = False) -> Dict[str, Any]: ...
def controllers_raw(leg: Optional[Leg] = None) -> Dict[str, Any]: ...
def force_study_raw(leg: Optional[Leg] = None) -> Dict[str, Any]: ...
def table1_requirements_raw(params: QuadrupedParams, *, load_scale: Optional[_ArrayLike] = None) -> Dict[str, Any]: ...
def table1_monte_carlo_raw(params: QuadrupedParams, samples: int = 1000, seed: int = 2007) -> Dict[str, Any]: ...
