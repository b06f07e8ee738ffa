"""The paper's study from Python: leg-sim's ``reproduce``, ``montecarlo`` and
``controllers``, computed natively. Results are typed, frozen objects with documented
attributes; each also reads as the mapping of the CLI's JSON document (``result["steps"]``),
and ``to_dict()`` gives that document as plain dicts and tuples."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Tuple, Union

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


class _Record(Mapping[str, Any]):
    """A typed result that also reads as the mapping of its JSON document: ``r["field"]`` is
    ``r.field``, and ``to_dict()`` is the document with nested results as dicts."""

    def __getitem__(self, key: str) -> Any:
        if key not in self._names():
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    def _names(self) -> Tuple[str, ...]:
        return tuple(f.name for f in fields(self))  # type: ignore[arg-type]

    def to_dict(self) -> Dict[str, Any]:
        """The JSON document's dict: nested results as dicts, sequences of them as lists."""
        return {name: _plain(getattr(self, name)) for name in self._names()}


def _plain(value: Any) -> Any:
    if isinstance(value, _Record):
        return value.to_dict()
    if isinstance(value, tuple) and value and isinstance(value[0], _Record):
        return [_plain(v) for v in value]
    return value


def _frame(rows: List[Dict[str, Any]]) -> Any:
    try:
        import pandas  # type: ignore  # optional, and without stubs
    except ImportError as e:
        raise ImportError("to_dataframe needs pandas (pip install pandas)") from e
    return pandas.DataFrame(rows)


def _per_joint(name: str, values: Tuple[Any, ...]) -> Dict[str, Any]:
    return {f"{name}{j + 1}": v for j, v in enumerate(values)}


@dataclass(frozen=True)
class StudyStep(_Record):
    """One step of the paper's study: the manoeuvre and step numbers, the commanded angles
    (``from_deg``, ``to_deg``), and per joint (3-tuples, degrees and milliseconds) the
    simplified model's steady-state difference from the full one, the analytic prediction
    of it (the full model's sag, ``G(q) / K_p``), the largest difference over the run, and
    the simplified model's lag at half the step (None for a joint the step does not move)."""

    manoeuvre: int
    step: int
    from_deg: Tuple[float, float, float]
    to_deg: Tuple[float, float, float]
    steady_state_diff_deg: Tuple[float, float, float]
    predicted_steady_state_diff_deg: Tuple[float, float, float]
    max_abs_diff_deg: Tuple[float, float, float]
    lag_ms: Tuple[Optional[float], Optional[float], Optional[float]]


@dataclass(frozen=True)
class PaperStudy(_Record):
    """The paper's study (``summary.json``): the leg's parameters (``params``, the
    LegParams fields as a dict), the PD gains ``kp``, ``kd`` (N m/rad, N m s/rad), the
    control rate (Hz) and the six steps (:class:`StudyStep`)."""

    params: Dict[str, Any]
    kp: Tuple[float, float, float]
    kd: Tuple[float, float, float]
    control_rate_hz: float
    steps: Tuple[StudyStep, ...]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "PaperStudy":
        """From the JSON document's dict."""
        return cls(**{**d, "steps": tuple(StudyStep(**s) for s in d["steps"])})

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per step: ``manoeuvre``, ``step`` and each metric per
        joint (``steady_state_diff_deg1`` …). Needs pandas."""
        rows = []
        for s in self.steps:
            row: Dict[str, Any] = {"manoeuvre": s.manoeuvre, "step": s.step}
            for name in ("from_deg", "to_deg", "steady_state_diff_deg", "predicted_steady_state_diff_deg",
                         "max_abs_diff_deg", "lag_ms"):
                row.update(_per_joint(name, getattr(s, name)))
            rows.append(row)
        return _frame(rows)


@dataclass(frozen=True)
class Spread(_Record):
    """A metric's distribution over the Monte Carlo samples: mean, 5th and 95th percentiles."""

    mean: float
    p5: float
    p95: float


@dataclass(frozen=True)
class MonteCarloStep(_Record):
    """One step's metrics over the samples (as :class:`StudyStep`'s, per joint), each a
    :class:`Spread` (None for a lag of a joint the step does not move)."""

    manoeuvre: int
    step: int
    steady_state_diff_deg: Tuple[Spread, Spread, Spread]
    max_abs_diff_deg: Tuple[Spread, Spread, Spread]
    lag_ms: Tuple[Optional[Spread], Optional[Spread], Optional[Spread]]

    def to_dict(self) -> Dict[str, Any]:
        """The fields by name, each :class:`Spread` as its own dict (None stays None)."""
        out = super().to_dict()
        for name in ("steady_state_diff_deg", "max_abs_diff_deg", "lag_ms"):
            out[name] = tuple(None if v is None else v.to_dict() for v in getattr(self, name))
        return out


@dataclass(frozen=True)
class MonteCarlo(_Record):
    """The study over legs drawn within Table 1's tolerances (``montecarlo.json``): the
    number of ``samples``, the ``seed``, the ``spread`` ("uniform" or "normal") and its
    relative ``tolerance``, and per step the metrics' spreads (:class:`MonteCarloStep`)."""

    samples: int
    seed: int
    spread: str
    tolerance: float
    steps: Tuple[MonteCarloStep, ...]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "MonteCarlo":
        """From the JSON document's dict."""
        def spreads(values: Any) -> Tuple[Any, ...]:
            return tuple(None if v is None else Spread(**v) for v in values)
        steps = tuple(MonteCarloStep(manoeuvre=s["manoeuvre"], step=s["step"],
                                     steady_state_diff_deg=spreads(s["steady_state_diff_deg"]),  # type: ignore[arg-type]
                                     max_abs_diff_deg=spreads(s["max_abs_diff_deg"]),  # type: ignore[arg-type]
                                     lag_ms=spreads(s["lag_ms"]))  # type: ignore[arg-type]
                      for s in d["steps"])
        return cls(**{**d, "steps": steps})

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per step, metric and joint: ``manoeuvre``, ``step``,
        ``metric``, ``joint`` (1–3), ``mean``, ``p5``, ``p95``. Needs pandas."""
        rows = []
        for s in self.steps:
            for metric in ("steady_state_diff_deg", "max_abs_diff_deg", "lag_ms"):
                for j, v in enumerate(getattr(s, metric)):
                    if v is not None:
                        rows.append({"manoeuvre": s.manoeuvre, "step": s.step, "metric": metric, "joint": j + 1,
                                     "mean": v.mean, "p5": v.p5, "p95": v.p95})
        return _frame(rows)


@dataclass(frozen=True)
class ControllerResult(_Record):
    """One controller with one internal model on one task: RMS and peak tracking error (deg)
    over ``duration_s`` of simulated time (the task's length, or less if the run stopped
    early)."""

    task: str
    controller: str
    internal_model: str
    rms_error_deg: float
    peak_error_deg: float
    duration_s: float


@dataclass(frozen=True)
class ControllerComparison(_Record):
    """Every controller with each internal model on the paper's manoeuvres and a gait path
    (``controllers.json``): the plant's model, the computed-torque gains (1/s², 1/s), the
    gains of PD, PD + gravity and feed-forward (N m/rad, N m s/rad) and the results
    (:class:`ControllerResult`)."""

    plant: str
    computed_torque_gains: Dict[str, Any]
    pd_gains: Dict[str, Any]
    results: Tuple[ControllerResult, ...]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "ControllerComparison":
        """From the JSON document's dict."""
        return cls(**{**d, "results": tuple(ControllerResult(**r) for r in d["results"])})

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per result. Needs pandas."""
        return _frame([r.to_dict() for r in self.results])


def paper_study(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                kd: Optional[npt.ArrayLike] = None) -> PaperStudy:
    """The paper's study (``summary.json`` of ``leg-sim reproduce``; no measured times: the
    same numbers on every run), for ``leg`` (the paper's by default) under PD gains ``kp``,
    ``kd`` (N m/rad, N m s/rad; the paper's where not given), as a :class:`PaperStudy`."""
    return PaperStudy.from_dict(paper_study_raw(leg, kp=kp, kd=kd)["summary"])


def paper_study_runs(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                     kd: Optional[npt.ArrayLike] = None,
                     measure: bool = False) -> Tuple[PaperStudy, str, List[StepRun]]:
    """The study (:class:`PaperStudy`), the ``summary.md`` table and the six steps'
    trajectories, for ``leg`` and the gains as :func:`paper_study`. With ``measure``, the
    table also gives the forward dynamics' measured cost."""
    study = paper_study_raw(leg, kp=kp, kd=kd, measure=measure)
    return (PaperStudy.from_dict(study["summary"]), study["markdown"],
            [StepRun(**run) for run in study["runs"]])


def forward_dynamics_timing() -> Dict[str, float]:
    """The measured cost of one forward-dynamics evaluation of each model on this machine
    (``timing.json``: ``full_ns``, ``simplified_ns``, ``saving_percent``)."""
    timing: Dict[str, float] = paper_study_raw(measure=True)["timing"]
    return timing


def monte_carlo(samples: int, seed: int, *, normal: bool = False,
                return_samples: bool = False,
                progress: Union[bool, Callable[[int, int], Any], None] = None) -> Any:
    """leg-sim's ``montecarlo``: the paper's study on ``samples`` legs drawn within Table 1's
    ± 10 % (uniform, or normal with ± 10 % as its 95 % range), as a :class:`MonteCarlo`
    (``montecarlo.json``): per step and metric, the mean and 5th/95th percentiles per joint.
    The same seed gives the same numbers, bit for bit.

    With ``return_samples``, returns ``(summary, legs, metrics)``: the summary, the
    :class:`~pyquadleg.LegParams` drawn, and each sample's metrics of the six steps (tuples
    of :class:`StudyStep`), in sample order; :func:`monte_carlo_arrays` turns the last two
    into numpy arrays.

    ``progress``: True for leg-sim's bar on stderr, or a callable ``progress(done, total)``
    (samples), called about every 20 ms and once at the end.

    ``seed`` is any integer from 0 to 2**64 - 1, as for the CLI; ``samples`` at least 1;
    ``normal`` and ``return_samples`` True or False. A bad argument raises
    :class:`~pyquadleg.ArgumentError` or :class:`~pyquadleg.ArgumentTypeError` naming it.
    Ctrl-C stops it (``KeyboardInterrupt``), the samples running at their next tick."""
    # The flag is converted (and a non-bool refused) by the native call, not by truthiness.
    run = monte_carlo_raw(samples, seed, normal=normal, return_samples=return_samples, progress=progress)
    if not return_samples:
        return MonteCarlo.from_dict(run)
    metrics = [tuple(StudyStep(**step) for step in sample) for sample in run["samples"]]
    return MonteCarlo.from_dict(run["summary"]), run["legs"], metrics


def monte_carlo_arrays(legs: List[Any], metrics: List[Tuple[StudyStep, ...]]) -> Dict[str, _Array]:
    """The samples of :func:`monte_carlo` (``return_samples=True``) as numpy arrays, one row
    per sample: each LegParams field as ``"params.<field>"`` ((N,) or (N, 3), SI units), and
    each metric of the six steps as (N, 6, 3) (degrees, milliseconds; NaN for a lag of a
    joint the step does not move)."""
    out: Dict[str, _Array] = {}
    if legs:
        for name in legs[0].to_dict():
            out[f"params.{name}"] = np.array([getattr(leg, name) for leg in legs], dtype=float)
    for name in ("steady_state_diff_deg", "predicted_steady_state_diff_deg", "max_abs_diff_deg", "lag_ms"):
        out[name] = np.array([[[np.nan if v is None else v for v in getattr(step, name)] for step in sample]
                              for sample in metrics], dtype=float).reshape(len(metrics), -1, 3)
    return out


def compare_controllers(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                        kd: Optional[npt.ArrayLike] = None,
                        computed_torque_kp: Optional[npt.ArrayLike] = None,
                        computed_torque_kd: Optional[npt.ArrayLike] = None) -> ControllerComparison:
    """leg-sim's ``controllers``: every controller with each internal model on the full plant
    of ``leg`` (the paper's by default), on the manoeuvres and a gait path, as a
    :class:`ControllerComparison` (``controllers.json``: RMS and peak tracking error in
    degrees). The measured cost per tick is apart, in :func:`controller_costs`.

    ``kp``, ``kd``: the gains of PD, PD + gravity and feed-forward (N m/rad, N m s/rad; the
    paper's where not given); ``computed_torque_kp``, ``computed_torque_kd``: computed
    torque's (1/s², 1/s; leg-sim's comparison default where not given). Ctrl-C stops it
    at the next tick (``KeyboardInterrupt``)."""
    run = controllers_raw(leg, kp=kp, kd=kd, computed_torque_kp=computed_torque_kp,
                          computed_torque_kd=computed_torque_kd)
    return ControllerComparison.from_dict(run["comparison"])


def controller_costs(leg: Optional[Leg] = None, *, kp: Optional[npt.ArrayLike] = None,
                     kd: Optional[npt.ArrayLike] = None,
                     computed_torque_kp: Optional[npt.ArrayLike] = None,
                     computed_torque_kd: Optional[npt.ArrayLike] = None,
                     ) -> Tuple[ControllerComparison, Dict[str, Any], str]:
    """The comparison on ``leg`` (the paper's by default) under the gains of
    :func:`compare_controllers`, each controller's measured cost per tick on this machine
    (``controllers_timing.json``) and the ``controllers.md`` table with both. Ctrl-C stops
    it (``KeyboardInterrupt``)."""
    run = controllers_raw(leg, kp=kp, kd=kd, computed_torque_kp=computed_torque_kp,
                          computed_torque_kd=computed_torque_kd)
    return ControllerComparison.from_dict(run["comparison"]), run["timing"], run["markdown"]


@dataclass(frozen=True)
class ForceSettings(_Record):
    """What the force study runs with: the foot's stiffness (N/m) and damping (N s/m),
    diagonal in H; the stance pose ``stance_q`` (rad); the envelope's force tolerance (a
    share of 4.5 g N) and position tolerance (m); its largest joint speed (rad/s), the
    number of speeds sampled up to it, and its grid step (m)."""

    stiffness: Tuple[float, float, float]
    damping: Tuple[float, float, float]
    stance_q: Tuple[float, float, float]
    force_tolerance: float
    position_tolerance: float
    max_speed: float
    speeds: int
    grid_step: float


@dataclass(frozen=True)
class StanceResult(_Record):
    """One Table 1 load in stance: the ground force asked for (``demand_n``), the one that
    holds the leg at rest with each internal model (``full_n``, ``simplified_n``; N in H),
    their errors (% of the demand) and the predicted simplified error ``J⁻ᵀ G`` (N)."""

    load: str
    demand_n: Tuple[float, float, float]
    full_n: Tuple[float, float, float]
    simplified_n: Tuple[float, float, float]
    full_error_pct: float
    simplified_error_pct: float
    predicted_error_n: Tuple[float, float, float]


@dataclass(frozen=True)
class SwingResult(_Record):
    """The 0.10 m swing under one internal model: the foot's RMS and peak distance from its
    reference (mm)."""

    model: str
    rms_error_mm: float
    peak_error_mm: float


@dataclass(frozen=True)
class EnvelopePoint(_Record):
    """One foot position ``(x, z)`` (m, z down) of the sagittal plane: the simplified
    model's force (% of 4.5 g N) and position (mm) errors at rest, and the largest joint
    speed (rad/s) within both tolerances for the simplified model and for one that drops
    only C (None where not even at rest)."""

    x: float
    z: float
    force_error_at_rest_pct: float
    position_error_at_rest_mm: float
    max_speed_rad_s: Optional[float]
    max_speed_without_coriolis_rad_s: Optional[float]


@dataclass(frozen=True)
class ForceStudy(_Record):
    """The force-control study (``force.json``): its :class:`ForceSettings`, Table 1's
    loads in stance (:class:`StanceResult`), the swing per model (:class:`SwingResult`) and
    the validity envelope (:class:`EnvelopePoint`, row by row)."""

    settings: ForceSettings
    stance: Tuple[StanceResult, ...]
    swing: Tuple[SwingResult, ...]
    envelope: Tuple[EnvelopePoint, ...]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "ForceStudy":
        """From the JSON document's dict."""
        return cls(settings=ForceSettings(**d["settings"]),
                   stance=tuple(StanceResult(**s) for s in d["stance"]),
                   swing=tuple(SwingResult(**s) for s in d["swing"]),
                   envelope=tuple(EnvelopePoint(**p) for p in d["envelope"]))

    def to_dataframe(self) -> Any:
        """A pandas DataFrame of the envelope, one row per foot position. Needs pandas."""
        return _frame([p.to_dict() for p in self.envelope])


def force_study(leg: Optional[Leg] = None) -> Tuple[ForceStudy, str]:
    """leg-sim's ``force`` on ``leg`` (the paper's by default; docs/model.md §23): a
    Cartesian impedance controller with the full and the simplified internal model. Returns
    the study as a :class:`ForceStudy` (``force.json``; ``to_dict()`` gives the document)
    and the ``force.md`` summary.

    The study has ``settings``; ``stance``, per Table 1 load, the ground force asked for
    (``demand_n``), the one holding the leg at rest with each model (``full_n``,
    ``simplified_n``, N in H) and the predicted simplified error
    (``predicted_error_n``, ``J⁻ᵀ G``); ``swing``, per model, the foot's RMS and peak error
    (mm) along the 0.10 m lift; ``envelope``, per foot position ``(x, z)`` of the sagittal
    plane, the simplified model's force (% of 4.5 g N) and position (mm) errors at rest and
    the largest joint speed (rad/s) within 5 % and 1 mm, for the simplified model and for a
    model that drops only C (None where not even at rest)."""
    run = force_study_raw(leg)
    return ForceStudy.from_dict(run["study"]), run["markdown"]
