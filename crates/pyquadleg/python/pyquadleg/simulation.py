"""The closed loop from Python: leg-sim's simulator (controller at a fixed rate, zero-order
hold, RK4 with substeps) on one leg."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np
import numpy.typing as npt

from ._pyquadleg import Leg, simulate_raw

_Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SimulationResult:
    """Samples at every control tick including t = 0: ``t`` (M,) in s; ``q``, ``qd``,
    ``tau``, ``q_des`` (M, 3) in rad, rad/s, N m, rad."""

    t: _Array
    q: _Array
    qd: _Array
    tau: _Array
    q_des: _Array


def simulate(
    leg: Leg,
    q0: npt.ArrayLike,
    q_des: npt.ArrayLike,
    duration: float,
    kp: npt.ArrayLike,
    kd: npt.ArrayLike,
    *,
    qd0: Optional[npt.ArrayLike] = None,
    model: str = "full",
    controller: str = "pd",
    internal_model: str = "full",
    rate: float = 1000.0,
    substeps: int = 10,
) -> SimulationResult:
    """Simulates ``leg`` from ``(q0, qd0)`` for ``duration`` s under ``controller``
    ("pd" | "pd_gravity" | "feedforward" | "computed_torque") with gains ``kp``, ``kd`` and
    the ``internal_model`` ("full" | "simplified"); the plant is ``model``. ``q_des`` is a
    (3,) constant or an (M, 3) array with one row per tick, M = round(duration · rate) + 1.
    Bad input raises ValueError naming the argument."""
    t, q, qd, tau, q_ref = simulate_raw(
        leg, q0, q_des, duration, kp, kd, qd0=qd0, model=model, controller=controller,
        internal_model=internal_model, rate=rate, substeps=substeps)
    return SimulationResult(t, q, qd, tau, q_ref)
