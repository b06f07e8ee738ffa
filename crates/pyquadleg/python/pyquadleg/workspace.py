"""Table 1 as requirements (docs/model.md §19) from Python: the core's report and Monte Carlo
as frozen dataclasses. The workspaces themselves are methods of :class:`~pyquadleg.Quadruped`
(``robot_workspace``, ``leg_workspace``, ``static_workspace``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from ._pyquadleg import QuadrupedParams, table1_monte_carlo_raw, table1_requirements_raw

_Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Table1Report:
    """Table 1's requirements on one design, checked on its FR leg (the four are identical)
    over the displacement box around the nominal stance (±0.04 m, ±0.025 m, ±0.03 m along
    the hip frame's x_H, y_H, z_H, 9 × 7 × 7 points) and the 0.10 m lift.

    ``requirements``: per requirement a dict of ``name``, ``pass`` (bool), ``margin`` (the
    least slack, in ``unit``; NaN when a point is out of the workspace), ``unit`` and
    ``detail`` (where the margin is least, or what fails). ``sizing``: the largest torque each
    joint needs over the box under Table 1's loads (N m), ``torque_limit`` the limits it is
    checked against (N m), ``points`` the foot positions checked, ``passed`` whether every
    requirement is met."""

    requirements: List[Dict[str, Any]]
    sizing: _Array
    torque_limit: _Array
    points: int
    passed: bool


@dataclass(frozen=True)
class Table1MonteCarlo:
    """The share of designs within Table 1's ± 10 % of the given leg (its lengths, thickness,
    masses and each foot load) that pass every requirement (``pass_share``, 0 to 1), and per requirement
    (``per_requirement``, name to share, in the report's order); ``sizing_p95`` the 95th
    percentile of each joint's sizing torque (N m)."""

    samples: int
    seed: int
    pass_share: float
    per_requirement: Dict[str, float]
    sizing_p95: _Array


def table1_requirements(params: QuadrupedParams, *, load_scale: Optional[Sequence[float]] = None) -> Table1Report:
    """Checks Table 1's requirements on the design ``params`` (its leg, limits, platform and
    contact), with the loads scaled per component (longitudinal, lateral, supporting) by
    ``load_scale`` (1 for Table 1's own)."""
    raw = table1_requirements_raw(params, load_scale=load_scale)
    return Table1Report(requirements=list(raw["requirements"]), sizing=np.array(raw["sizing"], dtype=float),
                        torque_limit=np.array(raw["torque_limit"], dtype=float), points=int(raw["points"]),
                        passed=bool(raw["passed"]))


def table1_monte_carlo(params: QuadrupedParams, samples: int = 1000, seed: int = 2007) -> Table1MonteCarlo:
    """Table 1's requirements on ``samples`` designs drawn with ``seed`` within Table 1's
    ± 10 % around ``params``: its own leg's lengths, thickness and masses (not the paper's),
    its joint and torque limits, platform and contact kept. The same seed gives the same
    result."""
    raw = table1_monte_carlo_raw(params, samples, seed)
    pairs: List[Tuple[str, float]] = [(str(name), float(share)) for name, share in raw["per_requirement"]]
    return Table1MonteCarlo(samples=int(raw["samples"]), seed=int(raw["seed"]), pass_share=float(raw["pass_share"]),
                            per_requirement=dict(pairs), sizing_p95=np.array(raw["sizing_p95"], dtype=float))
