"""The closed loop from Python: leg-sim's simulator (controller at a fixed rate, zero-order
hold, RK4 with substeps) on one leg."""

from __future__ import annotations

from dataclasses import dataclass, fields
import sys
import warnings
from typing import Any, Callable, Dict, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._errors import ArgumentError
from ._pyquadleg import Leg, Reference, simulate_raw

_Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SimulationResult:
    """Samples at every control tick including t = 0: ``t`` (M,) in s; ``q``, ``qd``,
    ``tau``, ``q_des`` (M, 3) in rad, rad/s, N m, rad; with a ground, ``contact_force``
    (M, 3): the ground's force on the foot (N, in the hip frame H), else None."""

    t: _Array
    q: _Array
    qd: _Array
    tau: _Array
    q_des: _Array
    contact_force: Optional[_Array] = None

    def to_dict(self) -> Dict[str, Any]:
        """The fields by name (``contact_force`` only with a ground); :meth:`from_dict`
        gives the result back."""
        return {f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) is not None}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "SimulationResult":
        """From :meth:`to_dict`'s dict (arrays or nested lists, as from JSON): each field
        as a float64 array of its shape, (M,) for ``t`` and (M, 3) for the others."""
        names = [f.name for f in fields(cls)]
        unknown = sorted(set(d) - set(names))
        if unknown:
            raise ArgumentError(unknown[0], f"{unknown[0]} is not a field of SimulationResult ({', '.join(names)})")
        out: Dict[str, Any] = {}
        for name in names:
            if name not in d or (name == "contact_force" and d[name] is None):
                if name != "contact_force":
                    raise ArgumentError(name, f"{name} is missing")
                continue
            value = np.asarray(d[name], dtype=np.float64)
            shape = "(M,)" if name == "t" else "(M, 3)"
            if value.ndim != (1 if name == "t" else 2) or (name != "t" and value.shape[1] != 3):
                raise ArgumentError(name, f"{name} must have shape {shape}, got {value.shape}")
            out[name] = value
        rows = {name: len(v) for name, v in out.items()}
        if len(set(rows.values())) > 1:
            raise ArgumentError("t", f"t and the other fields must have as many rows, got {rows}")
        return cls(**out)

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per tick: ``t``, then ``q1`` … ``q3``, ``qd1`` …,
        ``tau1`` …, ``q_des1`` … and with a ground ``contact_force1`` … (SI units, rad).
        Needs pandas."""
        return to_dataframe(self.to_dict())


def columns(arrays: Mapping[str, Any]) -> Dict[str, Any]:
    """``arrays`` as columns: an (M,) array as it is, an (M, 3) one as ``name1`` … ``name3``."""
    out: Dict[str, Any] = {}
    for name, value in arrays.items():
        value = np.asarray(value)
        if value.ndim == 1:
            out[name] = value
        else:
            for j in range(value.shape[1]):
                out[f"{name}{j + 1}"] = value[:, j]
    return out


def to_dataframe(arrays: Mapping[str, Any]) -> Any:
    """A pandas DataFrame of :func:`columns` of ``arrays``; an ImportError naming pandas if it
    is not installed."""
    try:
        import pandas  # type: ignore  # optional, and without stubs
    except ImportError as e:
        raise ImportError("to_dataframe needs pandas (pip install pandas)") from e
    return pandas.DataFrame(columns(arrays))


#: A control law written in Python: ``law(t, q, qd, q_des, qd_des, qdd_des) -> tau`` (s, rad,
#: rad/s, rad, rad/s, rad/s²; (3,) arrays in, three torques in N m out).
PythonLaw = Callable[[float, _Array, _Array, _Array, _Array, _Array], npt.ArrayLike]


def _progress_bar(done: int, total: int) -> None:
    """``progress=True``: a one-line bar on stderr."""
    width = 30
    filled = width * done // max(total, 1)
    end = "\n" if done >= total else ""
    sys.stderr.write(f"\rsimulate [{'#' * filled}{'.' * (width - filled)}] {done}/{total} ticks{end}")
    sys.stderr.flush()


def simulate(
    leg: Leg,
    q0: npt.ArrayLike,
    q_des: Union[npt.ArrayLike, Reference],
    duration: float,
    kp: npt.ArrayLike,
    kd: npt.ArrayLike,
    *,
    qd_des: Optional[npt.ArrayLike] = None,
    qdd_des: Optional[npt.ArrayLike] = None,
    qd0: Optional[npt.ArrayLike] = None,
    plant: str = "full",
    controller: Union[str, PythonLaw] = "pd",
    internal_model: str = "full",
    rate: float = 1000.0,
    substeps: int = 10,
    ground: Optional[Mapping[str, Any]] = None,
    integrator: str = "rk4",
    progress: Union[bool, Callable[[int, int], Any], None] = None,
    foot_force: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
    model: Optional[str] = None,
) -> SimulationResult:
    """Simulates ``leg`` from ``(q0, qd0)`` for ``duration`` s under ``controller``
    ("pd" | "pd_gravity" | "feedforward" | "computed_torque", or a Python callable) with
    gains ``kp``, ``kd`` and the ``internal_model`` ("full" | "simplified"); the plant's
    model is ``plant`` ("full" | "simplified"), as a scenario file's ``plant``. ``model`` is
    the deprecated name of ``plant`` (a DeprecationWarning): "model" is a controller's
    internal model everywhere else (``Controller(model=…)``).

    The reference ``q_des`` is a :class:`Reference` (``Reference.step``,
    ``Reference.minimum_jerk``, ``Reference.waypoints``, each with its own rates), angles
    held (a (3,) array, as the paper's steps), or a trajectory sampled at every tick:
    ``q_des`` and optionally ``qd_des``, ``qdd_des``, each (3,) or (M, 3) with
    M = round(duration · rate) + 1. What is not given is derived from the samples by finite
    differences, so feed-forward and computed torque get the reference's velocity and
    acceleration. Gains are N m/rad and N m s/rad, but for "computed_torque" they act on
    accelerations: 1/s² and 1/s.

    A callable ``controller`` is a law for prototyping:
    ``controller(t, q, qd, q_des, qd_des, qdd_des)`` returns the three joint torques (N m).
    It runs in the guard every built-in law runs in (docs/model.md §14): torques saturated at
    the leg's limits, a non-finite torque replaced by the damping ``−kd ⊙ q̇``; ``kp`` is not
    used. It is called once per control tick with the GIL held, at the cost of a Python
    call (a few µs a tick against well under 1 µs for a built-in law); an exception it
    raises stops the run and is raised here.

    ``integrator``: "rk4" (default) or "semi_implicit_euler", each with ``substeps`` per
    control period, or "dormand_prince" (adaptive, relative and absolute tolerances 1e-10 and
    1e-12: the reference the fixed-step ones are judged against). ``progress``: True for a
    bar on stderr, or a callable ``progress(done, total)`` (ticks), called about every
    20 ms and once at the end with the tick the run reached: a run that stops early (one
    that diverges) ends its report there, short of ``total``.

    ``foot_force``: a schedule of forces on the foot, ``(times, forces)`` with times (K,)
    in s, strictly increasing, and forces (K, 3) in N in H, each acting from its time until
    the next (none before the first), as a scenario file's ``[[foot_force]]``; the ground's
    force, if there is one, adds to it.

    ``ground`` puts a plane under the foot (docs/model.md §22): a mapping with ``depth`` (m
    below the hip along the normal, required) and optionally ``normal`` (into the ground, in
    H; default (0, 0, 1)), ``stiffness`` (N/m, 1e5), ``damping`` (N s/m, 400), ``friction``
    (μ, 0.5) and ``slip_speed`` (m/s, 0.01). Its contact force, a spring-damper along the
    normal that never pulls and regularised Coulomb friction, acts on the foot at every
    stage of the integrator and is returned as ``contact_force``.

    Bad input raises :class:`~pyquadleg.ArgumentError` (a ValueError) or
    :class:`~pyquadleg.ArgumentTypeError` (a TypeError) whose message begins with the
    argument's name. Ctrl-C stops the run at the next tick (``KeyboardInterrupt``); its
    length is bounded by leg-sim's limit on ticks."""
    if model is not None:
        warnings.warn("simulate(model=…) is deprecated: use plant=…", DeprecationWarning, stacklevel=2)
        plant = model
    report = _progress_bar if progress is True else (None if progress is False else progress)
    try:
        run = simulate_raw(
            leg, q0, q_des, duration, kp, kd, qd_des=qd_des, qdd_des=qdd_des, qd0=qd0, plant=plant,
            controller=controller, internal_model=internal_model, rate=rate, substeps=substeps,
            ground=ground, integrator=integrator, progress=report, foot_force=foot_force)
    except BaseException:
        # The bar is abandoned where the run got to, its line ended.
        if progress is True:
            sys.stderr.write("\n")
            sys.stderr.flush()
        raise
    return SimulationResult(**run)
