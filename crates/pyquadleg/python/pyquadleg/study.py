"""The paper's study (SPEC §5) from Python: leg-sim's ``reproduce``, computed natively."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Dict, List, Tuple

import numpy as np
import numpy.typing as npt

from ._pyquadleg import controllers_raw, monte_carlo_raw, paper_study_raw

_Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class StepRun:
    """Both plants' runs of one step: time (M,) in s, angles (M, 3) in rad, torques in N m."""

    manoeuvre: int
    step: int
    t: _Array
    q_full: _Array
    q_simplified: _Array
    q_des: _Array
    tau_full: _Array
    tau_simplified: _Array


def paper_study() -> Dict[str, Any]:
    """The ``summary.json`` content of ``leg-sim reproduce``, as a dict."""
    return json.loads(paper_study_raw()[0])


def paper_study_runs() -> Tuple[Dict[str, Any], str, List[StepRun]]:
    """The summary dict, the ``summary.md`` table and the six steps' trajectories."""
    summary, markdown, raw = paper_study_raw()
    runs = [StepRun(m, s, t, *arrays) for m, s, t, arrays in raw]
    return json.loads(summary), markdown, runs


def monte_carlo(samples: int, seed: int, *, normal: bool = False) -> Dict[str, Any]:
    """leg-sim's ``montecarlo``: the paper's study on ``samples`` legs drawn within Table 1's
    ± 10 % (uniform, or normal with ± 10 % as its 95 % range), as the ``montecarlo.json``
    dict: per step and metric, the mean and 5th/95th percentiles per joint. The same seed
    gives the same numbers, bit for bit."""
    return json.loads(monte_carlo_raw(samples, seed, normal=normal))


def compare_controllers() -> Dict[str, Any]:
    """leg-sim's ``controllers``: every controller with each internal model on the full plant
    of the paper's leg, on the manoeuvres and a gait path, as the ``controllers.json`` dict
    (RMS and peak tracking error in degrees, cost per tick in ns)."""
    return json.loads(controllers_raw())
