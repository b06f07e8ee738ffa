"""Type stubs of the native module (SPEC §7)."""

from typing import List, Literal, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["Leg", "LegParams", "controllers_raw", "monte_carlo_raw", "paper_study_raw", "simulate_raw"]

_Array = npt.NDArray[np.float64]
_ArrayLike = Union[npt.ArrayLike, Sequence[float]]
_Vec3 = Tuple[float, float, float]
_Model = Literal["full", "simplified"]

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
class Leg:
    def __new__(cls, params: LegParams) -> Leg: ...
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
    ) -> _Array: ...
    def inverse_dynamics(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        qdd: _ArrayLike,
        f_ext: Optional[_ArrayLike] = None,
        model: _Model = "full",
    ) -> _Array: ...
    def energy(self, q: _ArrayLike, qd: _ArrayLike) -> Union[Tuple[float, float], Tuple[_Array, _Array]]: ...

def paper_study_raw() -> Tuple[str, str, List[Tuple[int, int, _Array, List[_Array]]]]: ...
def simulate_raw(
    leg: Leg,
    q0: _ArrayLike,
    q_des: _ArrayLike,
    duration: float,
    kp: _ArrayLike,
    kd: _ArrayLike,
    *,
    qd0: Optional[_ArrayLike] = None,
    model: str = "full",
    controller: str = "pd",
    internal_model: str = "full",
    rate: float = 1000.0,
    substeps: int = 10,
) -> Tuple[_Array, _Array, _Array, _Array, _Array]: ...
def monte_carlo_raw(samples: int, seed: int, *, normal: bool = False) -> str: ...
def controllers_raw() -> str: ...
