"""The native module; import `pyquadleg` instead."""

from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["__version__", "ControlOutput", "Controller", "ForceDistribution", "ForcePolytope", "FrictionCone", "Leg", "LegParams", "Quadruped", "QuadrupedParams", "Reference", "StaticWorkspace", "Workspace",
           "bar_inertia", "controllers_raw", "force_study_raw", "force_polytope", "monte_carlo_raw", "paper_study_raw", "simulate_raw", "table1_monte_carlo_raw",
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
    """Physical parameters of one leg (docs/model.md §4), SI units; every keyword is optional
    and defaults to the paper's leg. Invalid values, and values of the wrong type, raise
    `pyquadleg.ArgumentError` (a ValueError) whose `argument` is the field and whose message
    begins with it. Integers and booleans convert to floats; complex numbers do not."""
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
    def paper_default() -> LegParams:
        """The paper's leg (docs/model.md §13)."""
    @staticmethod
    def from_dict(fields: Mapping[str, Any]) -> LegParams:
        """The parameters from a mapping of field names (a `to_dict()`, a JSON object);
        missing fields take the paper's values."""
    def to_dict(self) -> Dict[str, Any]:
        """Every field by name: floats and 3-tuples of floats (SI units)."""
    def replace(self, **changes: Any) -> LegParams:
        """A copy with the given fields changed, validated. Literal, as a dataclass's replace:
        no other field follows, so `replace(a3=0.1)` keeps the old shank's `r3` and
        `inertia3`; `with_shank_bar` and `with_thigh_bar` change a link with the values that
        follow from its dimensions."""
    def with_thigh_bar(self, length: float, mass: float, thickness: float) -> LegParams:
        """A copy whose thigh (link 2) is a uniform bar of length `length` (m), mass `mass` (kg)
        and square section `thickness` × `thickness` (m): `a2`, `m2`, `r2 = a2 / 2` and
        `inertia2 = bar_inertia(m2, a2, thickness)`; every other field kept; validated."""
    def with_shank_bar(self, length: float, mass: float, thickness: float) -> LegParams:
        """A copy whose shank (link 3) is a uniform bar of length `length` (m), mass `mass` (kg)
        and square section `thickness` × `thickness` (m): `a3`, `m3`, `r3 = a3 / 2` and
        `inertia3 = bar_inertia(m3, a3, thickness)`; every other field kept; validated."""
    def _field(self, name: str) -> Any: ...
    def __getnewargs_ex__(self) -> Tuple[Tuple[()], Dict[str, Any]]: ...
    @property
    def d1(self) -> float:
        """Length of link 1 along z_H, hip yaw to hip pitch (m)."""
    @property
    def a2(self) -> float:
        """Length of link 2, the thigh (m)."""
    @property
    def a3(self) -> float:
        """Length of link 3, the shank (m)."""
    @property
    def r2(self) -> float:
        """Distance of link 2's centre of mass from joint 2 along the link (m), in [0, a2]."""
    @property
    def r3(self) -> float:
        """Distance of link 3's centre of mass from joint 3 along the link (m), in [0, a3]."""
    @property
    def m1(self) -> float:
        """Mass of link 1 (kg); its centre of mass is at (0, 0, d1/2)."""
    @property
    def m2(self) -> float:
        """Mass of link 2 (kg)."""
    @property
    def m3(self) -> float:
        """Mass of link 3 (kg)."""
    @property
    def inertia1(self) -> _Vec3:
        """Principal moments (Ixx, Iyy, Izz) of link 1 about its centre of mass (kg m²)."""
    @property
    def inertia2(self) -> _Vec3:
        """Principal moments (Ixx, Iyy, Izz) of link 2 about its centre of mass (kg m²)."""
    @property
    def inertia3(self) -> _Vec3:
        """Principal moments (Ixx, Iyy, Izz) of link 3 about its centre of mass (kg m²)."""
    @property
    def gravity(self) -> _Vec3:
        """Gravitational acceleration in H (m/s²); (0, 0, 9.81) for a level body."""
    @property
    def armature(self) -> _Vec3:
        """Reflected rotor inertia N² J_m per joint (kg m²), added to D's diagonal."""
    @property
    def viscous(self) -> _Vec3:
        """Viscous friction coefficient b per joint (N m s/rad)."""
    @property
    def coulomb(self) -> _Vec3:
        """Coulomb friction torque f_c per joint (N m)."""
    @property
    def friction_smoothing(self) -> float:
        """Speed ω_s (rad/s) of the smooth Coulomb model f_c tanh(q̇/ω_s)."""
    @property
    def torque_limit(self) -> _Vec3:
        """Actuator torque limit τ_max per joint (N m); inf for none."""
    @property
    def joint_lower(self) -> _Vec3:
        """Lower joint limit per joint (rad)."""
    @property
    def joint_upper(self) -> _Vec3:
        """Upper joint limit per joint (rad)."""

@final
class ControlOutput:
    """One control step's outputs (a batch's, row by row): `torque` (3,) or (N, 3) in N m,
    finite and within the torque limits; `fault` None or the fault's name
    ("non_finite_state", "non_finite_reference", "non_finite_torque"), a list for a batch;
    `saturated` and `reference_clamped`, booleans or boolean arrays (N,)."""
    @property
    def torque(self) -> _Array:
        """The actuator torque (N m): (3,), or (N, 3) for a batch; finite and within the
        torque limits."""
    @property
    def fault(self) -> Union[Optional[str], List[Optional[str]]]:
        """None, or the guard's fault ("non_finite_state", "non_finite_reference",
        "non_finite_torque"); a list, one per row, for a batch."""
    @property
    def saturated(self) -> Union[bool, npt.NDArray[np.bool_]]:
        """Whether any joint's torque was limited to its ±τ_max (a boolean array (N,) for a
        batch)."""
    @property
    def reference_clamped(self) -> Union[bool, npt.NDArray[np.bool_]]:
        """Whether any reference angle was clamped into the joint limits (a boolean array (N,)
        for a batch)."""

@final
class Reference:
    """A desired joint trajectory `q_d(t)` with its rates `q̇_d(t)`, `q̈_d(t)` (rad, rad/s,
    rad/s²), for `simulate(leg, q0, reference, ...)` in place of an array of angles; build it
    with `Reference.step`, `Reference.minimum_jerk` or `Reference.waypoints` (docs/model.md
    §13). Immutable; safe to share between threads."""
    @staticmethod
    def step(q: _ArrayLike) -> Reference:
        """Hold `q` (rad, (3,)) from t = 0: the paper's steps."""
    @staticmethod
    def minimum_jerk(q_from: _ArrayLike, q_to: _ArrayLike, duration: float, start: float = 0.0) -> Reference:
        """The minimum-jerk (quintic) move from `q_from` to `q_to` (rad, (3,) each) starting at
        `start` (s) and lasting `duration` (s), at rest at both ends; `q_from` is held
        before it and `q_to` after."""
    @staticmethod
    def waypoints(t: _ArrayLike, q: _ArrayLike) -> Reference:
        """Minimum-jerk moves through the waypoints: times `t` (s, (M,), strictly increasing)
        and angles `q` (rad, (M, 3)), at rest at each; the first held before, the last after."""
    def at(self, t: Union[float, _ArrayLike]) -> Tuple[_Array, _Array, _Array]:
        """`(q_d, q̇_d, q̈_d)` at time `t` (s): (3,) arrays each for a number, (N, 3) for a
        (N,) array of times."""
    @property
    def kind(self) -> Literal["step", "minimum_jerk", "waypoints", "sampled"]:
        """The kind: "step", "minimum_jerk", "waypoints" or "sampled"."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...

@final
class Controller:
    """A controller of `leg` in its guard (docs/model.md §12, §21): `Controller(leg, kind,
    model=…, kp=…, kd=…)` for "pd", "pd_gravity", "feedforward" or "computed_torque" (gains
    default to the kind's: the paper's PD gains, N m/rad and N m s/rad, or for computed
    torque 1/s² and 1/s), or `Controller.impedance(leg, stiffness, damping, …)`. `model` is
    the internal model, "full" or "simplified"."""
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
    ) -> Controller:
        """Cartesian impedance at the foot (docs/model.md §21): `u = Jᵀ [F_ff + K_c (p_d − p) +
        B_c (v_d − v)] + τ_ff`, with `stiffness` `K_c` (N/m) and `damping` `B_c` (N s/m), each
        (3,) along x_H, y_H, z_H; `foot_force` `F_ff` (N, in H, the force the leg applies: for
        a ground force `F_d`, pass `−F_d`); `feedforward` "gravity" (`Ĝ(q)`, zero for the
        simplified model) or "inverse_dynamics" (along the reference); `fallback_damping`
        (N m s/rad, (3,)) for the guard, the paper's `K_d` by default."""
    def torque(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        q_des: _ArrayLike,
        qd_des: Optional[_ArrayLike] = None,
        qdd_des: Optional[_ArrayLike] = None,
    ) -> ControlOutput:
        """One guarded step per row: the torques (N m) for the measured `q` (rad), `qd` (rad/s)
        and the reference `q_des`, `qd_des` (zero if not given), `qdd_des` (zero if not
        given), each (3,) or (N, 3) (a (3,) or (1, 3) one stands for every row). NaN and
        infinite values are the guard's to answer (the fault and the damping fallback), not
        errors."""
    def torque_toward_foot(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        foot_position: _ArrayLike,
        foot_velocity: Optional[_ArrayLike] = None,
    ) -> ControlOutput:
        """For an impedance controller, one guarded step per row toward a foot reference given
        in the hip frame H: the foot position `foot_position` (m) and velocity
        `foot_velocity` (m/s, zero if not given), each (3,) or (N, 3), with `q`, `qd` as for
        `torque`. The law of `torque` without evaluating the leg at `q_des` (so about a third
        cheaper); its feed-forward is the internal model's gravity compensation. Raises an
        ArgumentError naming `foot_position` for a controller that is not an impedance."""
    def __reduce__(self) -> Tuple[Any, Tuple[()]]: ...

@final
class Leg:
    """A leg: the closed-form model of `LegParams` (docs/model.md §5–§11)."""
    def __new__(cls, params: LegParams) -> Leg: ...
    def __getnewargs__(self) -> Tuple[LegParams]: ...
    @property
    def params(self) -> LegParams:
        """The parameters."""
    def forward_kinematics(self, q: _ArrayLike) -> _Array:
        """Foot position in H (m): (3,) or (N, 3)."""
    def jacobian(self, q: _ArrayLike) -> _Array:
        """Foot Jacobian ∂foot/∂q (m/rad): (3, 3) or (N, 3, 3)."""
    def mass_matrix(self, q: _ArrayLike) -> _Array:
        """Mass matrix D (kg m²): (3, 3) or (N, 3, 3)."""
    def coriolis_matrix(self, q: _ArrayLike, qd: _ArrayLike) -> _Array:
        """Coriolis matrix C in Christoffel form (N m s/rad): (3, 3) or (N, 3, 3)."""
    def gravity_torque(self, q: _ArrayLike) -> _Array:
        """Gravity torque G (N m): (3,) or (N, 3)."""
    def forward_dynamics(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau: _ArrayLike,
        f_ext: Optional[_ArrayLike] = None,
        model: _Model = "full",
        out: Optional[_Array] = None,
    ) -> _Array:
        """Joint accelerations q̈ (rad/s²) under torques `tau` (N m) and foot force `f_ext` (N,
        in H): (3,) or (N, 3). `model` is "full" or "simplified". With `out`, a float64
        array of the result's shape, the result is written into it (and it is returned): a
        loop over batches then allocates nothing. Without a foot force, batches are evaluated
        four states at a time in the lockstep lanes of leg-dynamics, bit for bit the single
        calls' results."""
    def inverse_dynamics(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        qdd: _ArrayLike,
        f_ext: Optional[_ArrayLike] = None,
        model: _Model = "full",
        out: Optional[_Array] = None,
    ) -> _Array:
        """Actuator torques u (N m) for accelerations `qdd` (rad/s²) with foot force `f_ext`:
        (3,) or (N, 3). `model` is "full" or "simplified". `out` as for `forward_dynamics`."""
    def energy(self, q: _ArrayLike, qd: _ArrayLike) -> Union[Tuple[float, float], Tuple[_Array, _Array]]:
        """(kinetic, potential) energy (J): two floats, or two (N,) arrays (the columns of one
        (N, 2) array)."""
    def inverse_kinematics(self, p: _ArrayLike, knee: _Knee = "preset") -> _Array:
        """Joint angles (rad) that put the foot at `p` (m, in H), within the joint limits:
        (3,) or (N, 3). `knee`: "preset" or "positive" (q3 ≥ 0), "negative" (q3 ≤ 0). A point
        out of reach or beyond a joint limit raises an ArgumentError naming `p` (and the row)
        and the joint."""
    def static_torque(self, q: _ArrayLike, f_ext: _ArrayLike) -> _Array:
        """Joint torques u = G − Jᵀ F_e (N m) that hold the leg still, hip held, under the foot
        force `f_ext` (N, in H; a supporting ground has F_e,z < 0): (3,) or (N, 3)."""
    def coriolis_torque(self, q: _ArrayLike, qd: _ArrayLike) -> _Array:
        """Coriolis and centrifugal torque C(q, q̇) q̇ (N m) at joint velocities `qd` (rad/s):
        (3,) or (N, 3)."""
    def bias_torque(self, q: _ArrayLike, qd: _ArrayLike) -> _Array:
        """Bias torque C(q, q̇) q̇ + G(q) (N m): what the actuators supply, beyond D q̈, to move
        the frictionless, unloaded leg: (3,) or (N, 3)."""
    def friction_torque(self, qd: _ArrayLike) -> _Array:
        """Friction torque τ_f = −b q̇ − f_c tanh(q̇/ω_s) (N m) on the joints at velocities `qd`
        (rad/s) (docs/model.md §9): (3,) or (N, 3)."""
    def foot_force_torque(self, q: _ArrayLike, force: _ArrayLike) -> _Array:
        """Joint torques Jᵀ F (N m) of the foot force `force` (N, in H): (3,) or (N, 3)."""
    def static_foot_force(self, q: _ArrayLike, torque: _ArrayLike) -> _Array:
        """The foot force F_e = J⁻ᵀ (G − u) (N, in H) that the joint torques `torque` (N m) hold
        at rest, hip held: the inverse of `static_torque` (docs/model.md §5a); (3,) or (N, 3).
        Where J is singular (the foot on the yaw axis, the knee stretched or folded) it raises
        an ArgumentError naming `q` (and the row)."""
    def jacobian_determinant(self, q: _ArrayLike) -> Union[float, _Array]:
        """det J (m³) of the foot Jacobian, in closed form: a float, or an (N,) array."""
    def com_positions(self, q: _ArrayLike) -> _Array:
        """Centres of mass of links 1–3 in H (m), one row per link: (3, 3) or (N, 3, 3)."""
    def com_jacobians(self, q: _ArrayLike) -> _Array:
        """Jacobians ∂p_i/∂q (m/rad) of the centres of mass of links 1–3, one per link:
        (3, 3, 3) or (N, 3, 3, 3)."""
    def velocity_capability(self, q: _ArrayLike, speed_limit: _ArrayLike) -> Union[float, _Array]:
        """The largest foot speed (m/s) reachable in every direction at `q` within the joint
        speed limits `speed_limit` (rad/s, (3,), positive, inf for none) (docs/model.md §17);
        zero at a singular configuration. A float, or an (N,) array."""
    def acceleration_capability(self, q: _ArrayLike, torque_limit: _ArrayLike) -> Union[float, _Array]:
        """The largest foot acceleration (m/s²) reachable from rest in every direction at `q`
        within the torque limits `torque_limit` (N m, (3,), positive, inf for none), gravity
        held (docs/model.md §17); zero at a singular configuration, negative where gravity
        alone exceeds a joint's limit. A float, or an (N,) array."""
    def force_polytope(self, q: _ArrayLike, torque_limit: Optional[_ArrayLike] = None) -> ForcePolytope:
        """The force polytope at the joint angles `q` (rad, (3,)) of the torque limits
        `torque_limit` (N m, (3,), each positive and at most 1e8; the leg's own if None); the
        same as `force_polytope(leg, q, torque_limit)`."""
    def with_gravity(self, gravity: _ArrayLike) -> Leg:
        """The same leg under the gravity `gravity` (m/s², in H, (3,)): a leg of a quadruped
        under a tilted body. Only what depends on gravity is checked again."""
    def dynamics_bounds(self) -> Dict[str, float]:
        """Bounds of the dynamics over every configuration and velocity, which `Leg(params)`
        checked: a dict of `lambda_min`, `lambda_max` (bounds of D's eigenvalues, kg m²),
        `condition` (their ratio), `coriolis` (K_C, N m s²: |C q̇|_∞ ≤ K_C |q̇|²_∞) and
        `gravity` (a bound of |G|_∞, N m)."""

@final
class QuadrupedParams:
    """The quadruped's parameters (docs/model.md §16): the leg (a LegParams, with its joint and
    torque limits), the platform, the legs' mounting yaws (FR, FL, HR, HL), the limits and the
    nominal stance, SI units and radians. Every keyword is optional and defaults to the
    preset's; invalid values raise `pyquadleg.ArgumentError` naming the field.

    The legs' limits: `torque_limit`, `joint_lower` and `joint_upper` if given; else the
    `leg`'s, where it sets them; else the preset's. A `LegParams` that leaves a limit at its
    default (the paper's leg has none: torque inf, joints ±π) keeps the preset's, so that
    `QuadrupedParams(leg=LegParams(a3=0.1))` keeps the preset's joint and torque limits; pass
    `torque_limit=[inf, inf, inf]` for a quadruped without torque limits."""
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
        torque_limit: Optional[_ArrayLike] = None,
        joint_lower: Optional[_ArrayLike] = None,
        joint_upper: Optional[_ArrayLike] = None,
    ) -> QuadrupedParams: ...
    @staticmethod
    def preset() -> QuadrupedParams:
        """The preset of docs/model.md §16."""
    def __getnewargs_ex__(self) -> Tuple[Tuple[()], Dict[str, Any]]: ...
    @property
    def leg(self) -> LegParams:
        """The leg's parameters, with the quadruped's joint and torque limits."""
    @property
    def side(self) -> float:
        """Side of the square platform (m)."""
    @property
    def thickness(self) -> float:
        """Thickness of the platform (m)."""
    @property
    def body_mass(self) -> float:
        """Body mass (kg)."""
    @property
    def mounting_yaw(self) -> Tuple[float, float, float, float]:
        """Mounting yaw of each leg, FR, FL, HR, HL (rad)."""
    @property
    def joint_speed_limit(self) -> _Vec3:
        """Joint speed limit per joint (rad/s)."""
    @property
    def mu(self) -> float:
        """Foot–ground friction coefficient."""
    @property
    def normal_min(self) -> float:
        """Least normal force of a stance foot (N)."""
    @property
    def normal_max(self) -> float:
        """Largest normal force of a stance foot (N)."""
    @property
    def nominal_stance(self) -> _Vec3:
        """Joint angles of the nominal stance (rad)."""
    @property
    def gravity(self) -> _Vec3:
        """Gravity in W (m/s²)."""

@final
class Quadruped:
    """A quadruped (docs/model.md §16): four legs of `QuadrupedParams.leg` at the corners of
    the platform. Positions in W (m, z toward the ground), body orientation as (roll, pitch,
    yaw) (rad) with R_WB = Rz(yaw) Ry(pitch) Rx(roll); legs in the order FR, FL, HR, HL."""
    def __new__(cls, params: QuadrupedParams) -> Quadruped: ...
    def __getnewargs__(self) -> Tuple[QuadrupedParams]: ...
    @property
    def params(self) -> QuadrupedParams:
        """The parameters."""
    @property
    def leg(self) -> Leg:
        """The leg (the same for all four), with the gravity of a level body."""
    @staticmethod
    def leg_names() -> Tuple[str, str, str, str]:
        """The leg names in the order of every (4, 3) array: ("FR", "FL", "HR", "HL")."""
    def hip_positions(self) -> _Array:
        """The hips in the body frame B (m): (4, 3)."""
    def nominal_feet(self, body_position: _ArrayLike, body_rpy: _ArrayLike) -> _Array:
        """The feet of the nominal stance in W (m) for the body pose: (4, 3)."""
    def feet_in_world(self, body_position: _ArrayLike, body_rpy: _ArrayLike, q: _ArrayLike) -> _Array:
        """The feet in W (m) at joint angles `q` (rad, (4, 3)) for the body pose: (4, 3)."""
    def gravity_in_hip(self, body_rpy: _ArrayLike, leg: Optional[_LegName] = None) -> _Array:
        """Gravity in the hip frame (m/s²) for the body orientation `body_rpy` (rad): of each
        leg, (4, 3), or of the leg `leg` ("FR", "FL", "HR" or "HL"), (3,)."""
    def gravity_in_hips(self, body_rpy: _ArrayLike) -> _Array:
        """Deprecated: `gravity_in_hip(body_rpy)`, the core's name."""
    def hip_position(self, leg: _LegName) -> _Array:
        """Hip `leg`'s position in the body frame B (m): (3,)."""
    def mounting_rotation(self, leg: _LegName) -> _Array:
        """R_BH = Rz(ψ) of leg `leg` (B ← H): p_B = h + R_BH p_H; (3, 3)."""
    def hip_rotation(self, leg: _LegName) -> _Array:
        """R_HB = Rz(ψ)ᵀ of leg `leg` (H ← B): p_H = R_HB (p_B − h); (3, 3)."""
    def foot_in_hip(self, leg: _LegName, body_position: _ArrayLike, body_rpy: _ArrayLike, foot: _ArrayLike) -> _Array:
        """The point `foot` (m, (3,), in W) in leg `leg`'s hip frame H for the body pose (m):
        (3,)."""
    def foot_in_world(self, leg: _LegName, body_position: _ArrayLike, body_rpy: _ArrayLike, q: _ArrayLike) -> _Array:
        """Leg `leg`'s foot in W (m) at joint angles `q` (rad, (3,)) for the body pose: (3,)."""
    def leg_under(self, leg: _LegName, body_rpy: _ArrayLike) -> Leg:
        """Leg `leg` under the body orientation `body_rpy` (rad): the quadruped's leg with the
        gravity `gravity_in_hip(body_rpy, leg)`, for its dynamics with the hip held."""
    def interference(self, leg: _LegName, body_position: _ArrayLike, body_rpy: _ArrayLike, q: _ArrayLike) -> Dict[str, Any]:
        """How leg `leg` at joint angles `q` (rad, (3,)) stands with the platform and the ground
        under the body pose (docs/model.md §16): a dict of `platform` (whether link 2 or 3
        enters the platform), `knee_clearance` (the knee's height above the ground, m; < 0
        is interference) and `clear` (neither)."""
    def platform_clearance(self, body_position: _ArrayLike, body_rpy: _ArrayLike) -> float:
        """Height of the platform's lowest corner above the ground (m; positive: above) for the
        body pose."""
    def adjacent_feet_distance(self, feet: _ArrayLike) -> Tuple[float, Tuple[str, str]]:
        """The least distance (m) between adjacent feet (FR–FL, FR–HR, FL–HL, HR–HL) of the four
        feet `feet` (m, (4, 3), any one frame), and that pair's names: `(distance, (a, b))`."""
    def stance_ik(self, body_position: _ArrayLike, body_rpy: _ArrayLike, feet: _ArrayLike, knee: _Knee = "preset") -> _Array:
        """Joint angles (rad, (4, 3)) that put the feet at `feet` (m, (4, 3), in W) for the body
        pose, within the joint limits. `knee`: "preset" or "positive" (q3 ≥ 0), "negative".
        An error names the leg and the joint (or that the foot is out of reach)."""
    def distribute_forces(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: Optional[int] = None,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> ForceDistribution:
        """The ground forces (N, W) that hold the robot with its body at the pose and its feet
        at `feet` (m, (4, 3), W; a swing foot's row places its leg), `stance` saying which
        feet are down (FR, FL, HR, HL), with an extra force `load` (N, W) at the centre of
        mass beside the weight and a `moment` (N m, W) about it, of least Σ‖F‖² within every
        foot's torque limits, normal force bounds and friction (docs/model.md §18). `cone`:
        "exact" (the second-order cone) or "pyramid" (the inscribed pyramid of `faces` faces,
        4 if None; `faces` with the exact cone is refused). Angles from stance
        inverse kinematics (the preset's knee); a foot out of reach or beyond a joint limit
        raises an ArgumentError naming `feet`, the leg and the joint."""
    def margin_stance(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: Optional[int] = None,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> Tuple[Optional[float], _Binding]:
        """The load margin of the stance (docs/model.md §18): the largest factor λ ≥ 0 by which
        the weight plus `load` could grow and still be held, `(λ, binding)` with the
        constraints binding at λ as `(leg, constraint)` pairs; `(None, [])` when no scale can
        be held (the centre of mass outside the support polygon, a normal-force floor that
        cannot be met). Arguments as `distribute_forces`. leg-sim's `forces::margin_stance`."""
    def load_margin(
        self,
        body_position: _ArrayLike,
        body_rpy: _ArrayLike,
        feet: _ArrayLike,
        stance: Sequence[bool] = (True, True, True, True),
        load: _ArrayLike = (0.0, 0.0, 0.0),
        cone: _Cone = "exact",
        faces: Optional[int] = None,
        moment: _ArrayLike = (0.0, 0.0, 0.0),
    ) -> Tuple[Optional[float], _Binding]:
        """Deprecated: `margin_stance` (the name of leg-sim's function; its `load_margin` is the
        margin of a bare problem). Warns with DeprecationWarning."""
    def robot_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, yaws: _ArrayLike = ...  # (0.0,): inspect reads a 1-tuple default as its item
    ) -> Workspace:
        """The robot's kinematic workspace (Fig. 3, docs/model.md §19): the level body's
        positions (m, W) on the grid from `lower` to `upper` with `counts` points per axis
        (x fastest), at each yaw of `yaws` (rad), at which all four legs reach their feet,
        fixed on the ground at the nominal stance of the nominal pose, within their joint
        limits and clear of the platform and the ground. leg-sim's
        `kinematic::robot_workspace`."""
    def kinematic_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, yaws: _ArrayLike = ...  # (0.0,): inspect reads a 1-tuple default as its item
    ) -> Workspace:
        """Deprecated: `robot_workspace` (the name of leg-sim's function). Warns with
        DeprecationWarning."""
    def leg_workspace(self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, leg: _LegName = "FR") -> Workspace:
        """Leg `leg`'s kinematic workspace (docs/model.md §19): the foot positions (m, in the
        leg's hip frame H) on the grid that it reaches within its joint limits, the body in
        the nominal pose and the other feet at the nominal stance, clear of the platform, the
        ground and the other feet, with a foot speed of 0.3 m/s and an acceleration of
        3 m/s² in every direction."""
    def static_workspace(
        self, lower: _ArrayLike, upper: _ArrayLike, counts: _Counts, cone: _Cone = "exact", faces: Optional[int] = None
    ) -> StaticWorkspace:
        """The static workspace (Fig. 4, docs/model.md §19): per level body position (m, W) on
        the grid, for all four feet and each tripod, whether they hold the robot's actual
        weight and the interval of factors on it they hold (least factor to load margin),
        the feet on the ground at the nominal stance of the nominal pose. `cone` and `faces`
        as `distribute_forces`."""

@final
class ForceDistribution:
    """The ground forces that hold the quadruped on its stance feet with the least Σ‖F‖²
    (docs/model.md §18), made by `Quadruped.distribute_forces`. Forces in W (N, ground on
    foot, z toward the ground: a supporting force has F_z < 0), torques in N m, angles in rad;
    per-leg arrays are (4, 3) in the order FR, FL, HR, HL, zero force rows for swing feet.
    It pickles (to ship between processes) and `to_dict()` gives it as plain data."""
    @property
    def feasible(self) -> bool:
        """Whether forces within every constraint exist."""
    @property
    def forces(self) -> _Array:
        """The ground's force on each foot (N, W), (4, 3): zero for a swing foot, all zero when
        infeasible."""
    @property
    def torques(self) -> _Array:
        """Each leg's joint torques (N m), (4, 3): a stance leg's u = G(q) − Jᵀ F_H (zero when
        infeasible); a swing leg's, the torques that hold it against gravity at its pose,
        G(q), what its motors must give (feasible or not)."""
    @property
    def q(self) -> _Array:
        """The stance's joint angles from stance inverse kinematics (rad), (4, 3)."""
    @property
    def stance(self) -> _Stance:
        """Which feet stand, FR, FL, HR, HL."""
    @property
    def objective(self) -> float:
        """Σ‖F_i‖² (N²); NaN when infeasible."""
    @property
    def binding(self) -> _Binding:
        """The constraints at their limits as `(leg, constraint)`, e.g. `("FR", "torque q2 +")`,
        `("HL", "friction")`, `("FL", "normal force min")`: at the solution, or when
        infeasible at the largest feasible scale of the load (the ones that stop it)."""
    @property
    def iterations(self) -> int:
        """Interior-point iterations of the solve; 0 when no inequality binds and the answer is
        the closed-form least-norm one of equilibrium, or the support polygon decided."""
    @property
    def infeasibility(self) -> Optional[str]:
        """Why no distribution exists, None when feasible: the centre of mass outside the
        support polygon, no scale of the load held, or the load above the largest (below
        the least) factor held, with that factor; `binding` names the constraints there."""
    @property
    def problem(self) -> Dict[str, Any]:
        """The program's data, to re-solve it: a dict with `legs` (the stance feet's names),
        per stance foot `positions` (k, 3) relative to the centre of mass (m, W),
        `torque_maps` (k, 3, 3) M_i and `torque_biases` (k, 3) b_i with u_i = b_i − M_i F_i
        (m and N m), `torque_limits` (k, 3) (N m, inf for none); `force` (3,) and `moment`
        (3,), the external wrench at the centre of mass, the weight included (N, N m, W), so
        that Σ F_i + force = 0 and Σ r_i × F_i + moment = 0; `mu`, `normal_min` and
        `normal_max` (N) of every foot's contact with the ground (normal (0, 0, 1) in W, into
        the ground: f_n = −F_z)."""
    def to_dict(self) -> Dict[str, Any]:
        """Everything as plain data: a dict of `feasible`, `forces`, `torques`, `q` (arrays as
        above), `stance`, `objective`, `binding` (a list of (leg, constraint) pairs),
        `iterations`, `infeasibility` and `problem`."""

@final
class Workspace:
    """A kinematic workspace over a grid (docs/model.md §19): the robot's (body positions in W,
    at each yaw) from `Quadruped.robot_workspace`, or a leg's (foot positions in its hip
    frame H) from `Quadruped.leg_workspace`. Sample m is grid point `m % N` (N points, x
    fastest: `positions.reshape(len(yaws), nz, ny, nx, 3)`) at yaw number `m // N`. Inside,
    `margin` is Eq. 27's least joint-limit margin (rad) and `bound` the nearest joint limit;
    outside, `margin` is NaN and `bound` the constraint violated."""
    @property
    def positions(self) -> _Array:
        """The sampled positions (m), (M, 3): the body's in W, or the foot's in H."""
    @property
    def yaws(self) -> _Array:
        """Each sample's body yaw (rad), (M,); 0 for a leg's workspace."""
    @property
    def yaw_values(self) -> List[float]:
        """The yaws sampled (rad), one per block of N samples."""
    @property
    def inside(self) -> npt.NDArray[np.bool_]:
        """Whether each sample is inside, (M,) bool."""
    @property
    def margin(self) -> _Array:
        """Eq. 27's least joint-limit margin (rad) inside; NaN outside. (M,)."""
    @property
    def bound(self) -> List[str]:
        """The bounding constraint of each sample, as text ("FR q2 upper limit", "HL out of
        reach", …): M strings."""
    @property
    def bound_kind(self) -> List[str]:
        """The kind of each sample's bounding constraint: "joint_limit", "unreachable",
        "platform", "ground", "body", "feet", "speed" or "acceleration". M strings."""
    @property
    def grid_shape(self) -> Tuple[int, int, int]:
        """Points per axis (nx, ny, nz)."""
    @property
    def lower(self) -> _Vec3:
        """The grid's least corner (m)."""
    @property
    def upper(self) -> _Vec3:
        """The grid's greatest corner (m)."""
    @property
    def spacing(self) -> _Vec3:
        """The grid's spacing per axis (m; 0 on a one-point axis)."""
    def volume(self, yaw_index: int = 0) -> float:
        """The volume at yaw number `yaw_index` (m³; of the axes with more than one point):
        inside samples times the cell's volume."""
    def touches_boundary(self, yaw_index: int = 0) -> bool:
        """Whether an inside sample at yaw number `yaw_index` lies on the grid's boundary: the
        grid does not enclose the workspace and the volume is a lower bound."""
    def frontier(self, yaw_index: int = 0) -> npt.NDArray[np.intp]:
        """The frontier at yaw number `yaw_index`: the indices (into `positions`, M) of inside
        samples with an outside neighbour along an axis."""

@final
class StaticWorkspace:
    """The static workspace (docs/model.md §19, Fig. 4) over a grid of level body positions in
    W, the feet on the ground at the nominal stance of the nominal pose; made by
    `Quadruped.static_workspace`. Per sample and stance set of `stances` (all four feet, then
    each tripod): whether its feet hold the robot's actual weight (`held`: inside), and the
    interval of factors on the weight they hold, from `least_loads` to `margins` (with a
    least normal force it can start above 1: a margin ≥ 1 alone is not inside); NaN where no
    load can be held or the pose is unreachable."""
    @property
    def positions(self) -> _Array:
        """The body positions (m, W), (M, 3), x fastest."""
    @property
    def reachable(self) -> npt.NDArray[np.bool_]:
        """Whether all four legs reach their feet there, (M,) bool."""
    @property
    def margins(self) -> _Array:
        """The load margins, (M, 5), a column per stance set of `stances`: the largest factor on
        the robot's weight its feet hold; NaN where none."""
    @property
    def least_loads(self) -> _Array:
        """The least factors on the robot's weight its feet hold, (M, 5); NaN where none."""
    @property
    def held(self) -> npt.NDArray[np.bool_]:
        """Whether the feet hold the robot's actual weight, (M, 5) bool: inside the static
        workspace (`least_loads <= 1 <= margins`)."""
    @property
    def stances(self) -> List[str]:
        """The names of the stance sets: ("all", "no FR", "no FL", "no HR", "no HL")."""
    @property
    def binding(self) -> List[List[List[str]]]:
        """Per sample, per stance set, the constraints binding at its margin ("FR torque q2 +",
        "HL friction", …)."""
    @property
    def least_binding(self) -> List[List[List[str]]]:
        """Per sample, per stance set, the constraints binding at its least factor."""
    @property
    def grid_shape(self) -> Tuple[int, int, int]:
        """Points per axis (nx, ny, nz)."""
    @property
    def spacing(self) -> _Vec3:
        """The grid's spacing per axis (m)."""

@final
class ForcePolytope:
    """The foot forces (N, in H) a leg holds at rest at one configuration, hip held, with every
    joint torque within its limit: `{F : -tau_max <= G(q) - J(q)^T F <= tau_max}`, a
    parallelepiped. Made by `force_polytope(leg, q, torque_limit)`."""
    @property
    def vertices(self) -> _Array:
        """The 8 vertices (N, in H), shape (8, 3): vertex k holds the torque-box corner whose
        joint j is at +tau_max[j] if bit j of k is set, else at -tau_max[j]."""
    @property
    def A(self) -> _Array:
        """The half-spaces' normals of `A @ F <= b`, shape (6, 3): rows 0-2 are -J^T (joint j's
        upper limit), rows 3-5 +J^T (its lower limit)."""
    @property
    def b(self) -> _Array:
        """The half-spaces' offsets of `A @ F <= b` (N m), shape (6,): tau_max - G, then
        tau_max + G."""
    @property
    def torque_limit(self) -> _Array:
        """The torque box's half-widths tau_max (N m), shape (3,)."""
    def contains(self, force: _ArrayLike) -> Union[bool, npt.NDArray[np.bool_]]:
        """Whether the polytope holds the foot force `force` (N, in H): a bool for (3,), a
        bool array (N,) for (N, 3)."""
    def margin(self, force: _ArrayLike) -> Union[float, _Array]:
        """The margin of the foot force `force`: min_j (1 - |u_j| / tau_max[j]) with
        u = G - J^T F; >= 0 exactly inside. A float for (3,), an (N,) array for (N, 3)."""

@final
class FrictionCone:
    """A foot's contact with the ground: friction coefficient `mu` and the normal-force bounds
    `normal_min <= f_n <= normal_max` (N), with 0 <= normal_min < normal_max < inf. The
    contact's unit `normal` points into the ground ((0, 0, 1) on level ground under a level
    body); `force` is the ground's force on the foot (N), whose normal force is
    f_n = -normal · force."""
    def __new__(cls, mu: float, normal_min: float, normal_max: float) -> FrictionCone: ...
    def __getnewargs__(self) -> Tuple[float, float, float]: ...
    @property
    def mu(self) -> float:
        """The friction coefficient μ."""
    @property
    def normal_min(self) -> float:
        """The least normal force f_min (N)."""
    @property
    def normal_max(self) -> float:
        """The largest normal force f_max (N)."""
    def normal_force(self, force: _ArrayLike, normal: _ArrayLike = ...) -> Union[float, _Array]:
        """The normal force f_n = -normal · force (N) of the foot force `force` (N, (3,) or
        (N, 3)): positive when the ground pushes the foot away. A float, or an (N,) array."""
    def tangential_force(self, force: _ArrayLike, normal: _ArrayLike = ...) -> _Array:
        """The tangential force f_t = force - (normal · force) normal (N): (3,) or (N, 3)."""
    def margin(self, force: _ArrayLike, normal: _ArrayLike = ...) -> Dict[str, Union[float, _Array]]:
        """How far the foot force is inside each constraint (N; positive inside): a dict of
        `friction` (μ f_n - |f_t|), `normal_min` (f_n - f_min), `normal_max` (f_max - f_n)
        and `least` (the least of them), floats or (N,) arrays."""
    def contains(self, force: _ArrayLike, normal: _ArrayLike = ...) -> Union[bool, npt.NDArray[np.bool_]]:
        """Whether the contact holds the foot force: the exact cone |f_t| <= μ f_n and
        f_min <= f_n <= f_max (boundaries included). A bool, or an (N,) bool array."""
    def pyramid_faces(self, normal: _ArrayLike = ..., faces: int = 4) -> _Array:
        """The normals a_k (rows, (faces, 3)) of the friction pyramid of `faces` faces (at least
        3) inscribed in this cone at `normal`: its half-spaces a_k · F <= 0, face k toward
        the tangent direction at θ_k = 2π k / faces; with the bounds f_min <= f_n <= f_max
        they make the pyramid, the cone's linearised variant."""

def force_polytope(leg: Leg, q: _ArrayLike, torque_limit: Optional[_ArrayLike] = None) -> ForcePolytope:
    """The force polytope of `leg` at the joint angles `q` (rad, (3,)) for the torque limits
    `torque_limit` (N m, (3,), each positive and at most 1e8), the leg's own
    (`LegParams.torque_limit`) if not given."""
def bar_inertia(m: float, l: float, t: float) -> _Vec3:
    """Principal moments (Ixx, Iyy, Izz) (kg m²) of a uniform bar of mass `m` (kg), length `l`
    (m) along x and square section `t` × `t` (m), about its centre: a link's inertia."""
def to_mjcf(model: Union[Leg, Quadruped]) -> str:
    """The leg (hip fixed at the origin, gravity its `g`) or the quadruped (body on a free
    joint, the ground, motors and a `stance` keyframe) as an MJCF model for MuJoCo, in the
    project's frames and joint angles. Raises `ArgumentTypeError` for anything else."""
def to_urdf(model: Union[Leg, Quadruped]) -> str:
    """The leg (root link `hip`) or the quadruped (root link `body`) as a URDF robot, in the
    project's frames and joint angles. URDF has no gravity and no rotor inertia: set them in
    the loading tool (Pinocchio: `model.gravity`, `model.armature`). Raises
    `ArgumentTypeError` for anything else."""

def paper_study_raw(
    leg: Optional[Leg] = None, *, kp: Optional[_ArrayLike] = None, kd: Optional[_ArrayLike] = None,
    measure: bool = False,
) -> Dict[str, Any]:
    """The paper's study (leg-sim's `reproduce`): a dict with `summary` (the `summary.json`
    document), `runs` (per step a dict of `manoeuvre`, `step`, `t` (M,) in s and `q_full`,
    `q_simplified`, `q_des` (M, 3) in rad, `tau_full`, `tau_simplified` (M, 3) in N m),
    `markdown` (the `summary.md` table) and, if `measure`, `timing` (the measured cost of
    forward dynamics, `timing.json`; else None).
    The study runs on `leg` (the paper's if None) under PD gains `kp`, `kd` (N m/rad,
    N m s/rad; the paper's where not given)."""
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
    plant: str = "full",
    controller: Union[str, Callable[..., Any]],
    internal_model: str = "full",
    rate: float = 1000.0,
    substeps: int = 10,
    ground: Optional[Mapping[str, Any]] = None,
    integrator: str = "rk4",
    progress: Optional[Callable[[int, int], Any]] = None,
    foot_force: Optional[Tuple[_ArrayLike, _ArrayLike]] = None,
) -> Dict[str, _Array]:
    """The closed loop of leg-sim: returns a dict of `t` (M,) and `q`, `qd`, `tau`, `q_des`
    (M, 3), sampled at every control tick including t = 0 (M = round(duration · rate) + 1),
    and with a `ground` its force on the foot, `contact_force` (M, 3)."""
def monte_carlo_raw(
    samples: int, seed: int, *, normal: bool = False, return_samples: bool = False,
    progress: Union[bool, Callable[[int, int], Any], None] = None,
) -> Dict[str, Any]:
    """Monte Carlo over Table 1's tolerances (leg-sim's `montecarlo`): the `montecarlo.json`
    document as a dict; with `return_samples`, a dict of it (`summary`), every sample's
    metrics (`samples`, per sample the six steps' metrics) and the legs drawn (`legs`, each
    a `LegParams`), in sample order. `progress`: True for leg-sim's bar on stderr, a
    callable `progress(done, total)` (samples) called about every 20 ms and at the end, or
    None."""
def controllers_raw(
    leg: Optional[Leg] = None, *, kp: Optional[_ArrayLike] = None, kd: Optional[_ArrayLike] = None,
    computed_torque_kp: Optional[_ArrayLike] = None, computed_torque_kd: Optional[_ArrayLike] = None,
) -> Dict[str, Any]:
    """leg-sim's `controllers` comparison on `leg` (the paper's if None): a dict with
    `comparison` (the `controllers.json` document), `timing` (each controller's measured
    cost per tick, `controllers_timing.json`) and `markdown` (`controllers.md`). `kp`, `kd`
    are the PD family's gains (N m/rad, N m s/rad), `computed_torque_kp`, `computed_torque_kd` computed torque's
    (1/s², 1/s); each kind's default where not given."""
def force_study_raw(leg: Optional[Leg] = None) -> Dict[str, Any]:
    """leg-sim's `force` on `leg` (the paper's if None): a dict with `study` (the `force.json`
    document: settings, stance, swing, envelope) and `markdown` (`force.md`)."""
def table1_requirements_raw(params: QuadrupedParams, *, load_scale: Optional[_ArrayLike] = None) -> Dict[str, Any]:
    """Table 1 as requirements on the design `params` (a QuadrupedParams; docs/model.md §19):
    a dict of the core's report, `requirements` (each a dict of `name`, `pass`, `margin`,
    `unit`, `detail`), `sizing` (the largest torque each joint needs over the displacement
    box under Table 1's loads, N m), `torque_limit` (N m), `points`, and `passed`."""
def table1_monte_carlo_raw(params: QuadrupedParams, samples: int = 1000, seed: int = 2007) -> Dict[str, Any]:
    """The Table 1 Monte Carlo over designs within Table 1's ± 10 % around `params`: the core's
    summary as a dict (`samples`, `seed`, `pass_share`, `per_requirement` as (name, share)
    pairs, `sizing_p95` in N m)."""
