"""The paper's study from Python: leg-sim's ``reproduce``, ``montecarlo`` and
``controllers``, computed natively; results as dicts equal to the CLI's JSON documents."""

from __future__ import annotations

from dataclasses import dataclass, fields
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

    def to_dict(self) -> Dict[str, Any]:
        """The fields by name; ``StepRun(**d)`` gives the run back."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per sample: ``t``, ``q_full1`` … ``tau_simplified3``
        (the manoeuvre and step left out). Needs pandas."""
        from .simulation import to_dataframe

        return to_dataframe({k: v for k, v in self.to_dict().items() if k not in ("manoeuvre", "step")})


def paper_study(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                kd: Optional[npt.ArrayLike] = None) -> Dict[str, Any]:
    """The ``summary.json`` document of ``leg-sim reproduce``, as a dict (no measured times:
    the same numbers on every run), for ``leg`` (the paper's by default) under PD gains
    ``kp``, ``kd`` (N m/rad, N m s/rad; the paper's where not given)."""
    summary: Dict[str, Any] = paper_study_raw(leg, kp=kp, kd=kd)["summary"]
    return summary


def paper_study_runs(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                     kd: Optional[npt.ArrayLike] = None,
                     measure: bool = False) -> Tuple[Dict[str, Any], str, List[StepRun]]:
    """The summary dict, the ``summary.md`` table and the six steps' trajectories, for
    ``leg`` and the gains as :func:`paper_study`. With ``measure``, the table also gives the
    forward dynamics' measured cost."""
    study = paper_study_raw(leg, kp=kp, kd=kd, measure=measure)
    return study["summary"], study["markdown"], [StepRun(**run) for run in study["runs"]]


def forward_dynamics_timing() -> Dict[str, float]:
    """The measured cost of one forward-dynamics evaluation of each model on this machine
    (``timing.json``: ``full_ns``, ``simplified_ns``, ``saving_percent``)."""
    timing: Dict[str, float] = paper_study_raw(measure=True)["timing"]
    return timing


def monte_carlo(samples: int, seed: int, *, normal: bool = False,
                return_samples: bool = False) -> Any:
    """leg-sim's ``montecarlo``: the paper's study on ``samples`` legs drawn within Table 1's
    ± 10 % (uniform, or normal with ± 10 % as its 95 % range), as the ``montecarlo.json``
    dict: per step and metric, the mean and 5th/95th percentiles per joint. The same seed
    gives the same numbers, bit for bit.

    With ``return_samples``, returns ``(summary, legs, metrics)``: the dict, the
    :class:`~pyquadleg.LegParams` drawn, and each sample's metrics of the six steps (lists
    of dicts as in ``summary.json``'s ``steps``), in sample order.

    ``seed`` is any integer from 0 to 2**64 - 1, as for the CLI; ``samples`` at least 1. A
    bad argument raises :class:`~pyquadleg.ArgumentError` or
    :class:`~pyquadleg.ArgumentTypeError` naming it. Ctrl-C stops it
    (``KeyboardInterrupt``)."""
    if not return_samples:
        result: Dict[str, Any] = monte_carlo_raw(samples, seed, normal=normal)
        return result
    run = monte_carlo_raw(samples, seed, normal=normal, with_samples=True)
    return run["summary"], run["legs"], run["samples"]


def compare_controllers(leg: Optional[Leg] = None) -> Dict[str, Any]:
    """leg-sim's ``controllers``: every controller with each internal model on the full plant
    of ``leg`` (the paper's by default), on the manoeuvres and a gait path, as the
    ``controllers.json`` dict (RMS and peak tracking error in degrees). The measured cost
    per tick is apart, in :func:`controller_costs`."""
    comparison: Dict[str, Any] = controllers_raw(leg)["comparison"]
    return comparison


def controller_costs(leg: Optional[Leg] = None) -> Tuple[Dict[str, Any], Dict[str, Any], str]:
    """The comparison on ``leg`` (the paper's by default), each controller's measured cost
    per tick on this machine (``controllers_timing.json``) and the ``controllers.md`` table
    with both."""
    run = controllers_raw(leg)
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
