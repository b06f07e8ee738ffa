"""The paper's study from Python: leg-sim's ``reproduce``, ``montecarlo`` and
``controllers``, computed natively; results as dicts equal to the CLI's JSON documents."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from ._pyquadleg import Leg, controllers_raw, force_study_raw, monte_carlo_raw, paper_study_raw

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
    """The ``summary.json`` document of ``leg-sim reproduce``, as a dict (no measured times:
    the same numbers on every run)."""
    return paper_study_raw()["summary"]


def paper_study_runs(*, measure: bool = False) -> Tuple[Dict[str, Any], str, List[StepRun]]:
    """The summary dict, the ``summary.md`` table and the six steps' trajectories. With
    ``measure``, the table also gives the forward dynamics' measured cost."""
    study = paper_study_raw(measure=measure)
    return study["summary"], study["markdown"], [StepRun(**run) for run in study["runs"]]


def forward_dynamics_timing() -> Dict[str, float]:
    """The measured cost of one forward-dynamics evaluation of each model on this machine
    (``timing.json``: ``full_ns``, ``simplified_ns``, ``saving_percent``)."""
    timing: Dict[str, float] = paper_study_raw(measure=True)["timing"]
    return timing


def monte_carlo(samples: int, seed: int, *, normal: bool = False) -> Dict[str, Any]:
    """leg-sim's ``montecarlo``: the paper's study on ``samples`` legs drawn within Table 1's
    ± 10 % (uniform, or normal with ± 10 % as its 95 % range), as the ``montecarlo.json``
    dict: per step and metric, the mean and 5th/95th percentiles per joint. The same seed
    gives the same numbers, bit for bit.

    ``seed`` is any integer from 0 to 2**64 - 1, as for the CLI; ``samples`` at least 1. A
    bad argument raises :class:`~pyquadleg.ArgumentError` or
    :class:`~pyquadleg.ArgumentTypeError` naming it. The run cannot yet be interrupted with
    Ctrl-C (leg-sim has no cancellation hook)."""
    result: Dict[str, Any] = monte_carlo_raw(samples, seed, normal=normal)
    return result


def compare_controllers() -> Dict[str, Any]:
    """leg-sim's ``controllers``: every controller with each internal model on the full plant
    of the paper's leg, on the manoeuvres and a gait path, as the ``controllers.json`` dict
    (RMS and peak tracking error in degrees). The measured cost per tick is apart, in
    :func:`controller_costs`."""
    comparison: Dict[str, Any] = controllers_raw()["comparison"]
    return comparison


def controller_costs() -> Tuple[Dict[str, Any], Dict[str, Any], str]:
    """The comparison, each controller's measured cost per tick on this machine
    (``controllers_timing.json``) and the ``controllers.md`` table with both."""
    run = controllers_raw()
    return run["comparison"], run["timing"], run["markdown"]


def force_study(leg: Optional[Leg] = None) -> Tuple[Dict[str, Any], str]:
    """leg-sim's ``force`` on ``leg`` (the paper's by default; docs/model.md §23): a
    Cartesian impedance controller with the full and the simplified internal model. Returns
    the ``force.json`` dict and the ``force.md`` summary.

    The dict has ``settings``; ``stance``, per Table 1 load, the ground force asked for
    (``demand_n``), the one holding the leg at rest with each model (``full_n``,
    ``simplified_n``, N in H) and the SPEC's prediction of the simplified error
    (``predicted_error_n``, ``J⁻ᵀ G``); ``swing``, per model, the foot's RMS and peak error
    (mm) along the 0.10 m lift; ``envelope``, per foot position ``(x, z)`` of the sagittal
    plane, the simplified model's force (% of 4.5 g N) and position (mm) errors at rest and
    the largest joint speed (rad/s) within 5 % and 1 mm, for the simplified model and for a
    model that drops only C (None where not even at rest)."""
    run = force_study_raw(leg)
    return run["study"], run["markdown"]
