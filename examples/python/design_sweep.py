"""A design sweep: thigh and shank lengths × thigh mass × PD gain scale, and for each design
the paper's study (the simplified model's worst steady-state and transient difference from
the full one, and the worst lag) and Table 1's requirements on the preset quadruped with that
leg (pass or fail, and the worst margin). Serially, or on Dask.

    .venv/bin/python examples/python/design_sweep.py [--dask | --scheduler tcp://HOST:8786] [--out sweep.csv]

``--dask`` starts a local cluster (two worker processes, one thread each); ``--scheduler``
sends the designs to a running cluster instead (``dask scheduler`` on one machine,
``dask worker tcp://HOST:8786`` on each of the others, every one with pyquadleg installed).
Each design is a pure function of its parameters, so the results are the same numbers
wherever they are computed.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import sys
import time
from typing import Any, Dict, List, Optional, Sequence

import pyquadleg as ql

THIGHS = (0.11, 0.12, 0.13)  # a2 (m)
SHANKS = (0.07, 0.08, 0.09)  # a3 (m)
THIGH_MASSES = (0.8, 0.9)  # m2 (kg)
GAIN_SCALES = (1.0, 2.0)  # on the paper's PD gains
PAPER_KP, PAPER_KD = (30.0, 30.0, 10.0), (0.7, 0.7, 0.12)


def designs() -> List[Dict[str, float]]:
    return [{"a2": a2, "a3": a3, "m2": m2, "gain_scale": k}
            for a2, a3, m2, k in itertools.product(THIGHS, SHANKS, THIGH_MASSES, GAIN_SCALES)]


def bar(m: float, length: float, t: float = 0.02) -> List[float]:
    """A bar's principal inertias about its centre (kg m²): along it, then across."""
    side = m * (length**2 + t**2) / 12
    return [m * t * t / 6, side, side]


def evaluate(design: Dict[str, float]) -> Dict[str, Any]:
    """One design's metrics: a pure function of ``design``, safe to run anywhere."""
    a2, a3, m2, k = design["a2"], design["a3"], design["m2"], design["gain_scale"]
    preset = ql.QuadrupedParams.preset()
    params = preset.leg.replace(a2=a2, a3=a3, r2=a2 / 2, r3=a3 / 2, m2=m2,
                                inertia2=bar(m2, a2), inertia3=bar(preset.leg.m3, a3))
    kp = [k * v for v in PAPER_KP]
    kd = [k * v for v in PAPER_KD]
    study = ql.paper_study(ql.Leg(params), kp=kp, kd=kd)
    steps = study["steps"]
    report = ql.table1_requirements(ql.QuadrupedParams(leg=params))
    return {
        **design,
        "steady_state_diff_deg": max(abs(v) for s in steps for v in s["steady_state_diff_deg"]),
        "max_abs_diff_deg": max(abs(v) for s in steps for v in s["max_abs_diff_deg"]),
        # A joint the step does not move has no lag (None).
        "lag_ms": max(v for s in steps for v in s["lag_ms"] if v is not None),
        "table1_passed": report.passed,
        "table1_met": sum(r["pass"] for r in report.requirements),
        "table1_failed": "; ".join(r["name"] for r in report.requirements if not r["pass"]),
    }


def _progress(done: int, total: int) -> None:
    if sys.stderr.isatty() or done == total:
        sys.stderr.write(f"\rdesigns {done}/{total}" + ("\n" if done == total else ""))
    sys.stderr.flush()


def sweep(items: Sequence[Dict[str, float]], client: Optional[Any] = None) -> List[Dict[str, Any]]:
    """Every design's metrics, in order: here, or on the Dask ``client``'s cluster."""
    if client is None:
        out = []
        for i, design in enumerate(items):
            out.append(evaluate(design))
            _progress(i + 1, len(items))
        return out
    from dask.distributed import as_completed

    futures = client.map(evaluate, list(items), pure=True)
    for i, _ in enumerate(as_completed(futures)):
        _progress(i + 1, len(items))
    results: List[Dict[str, Any]] = client.gather(futures)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--dask", action="store_true", help="on a local Dask cluster")
    where.add_argument("--scheduler", default=None, help="on the Dask cluster of this scheduler address")
    parser.add_argument("--out", default=None, help="write the table as CSV here")
    args = parser.parse_args()
    items = designs()
    start = time.perf_counter()
    if args.dask or args.scheduler:
        from dask.distributed import Client, LocalCluster

        if args.scheduler:
            with Client(args.scheduler) as client:
                results = sweep(items, client)
        else:
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                results = sweep(items, client)
    else:
        results = sweep(items)
    wall = time.perf_counter() - start
    passing = [r for r in results if r["table1_passed"]]
    most = max(r["table1_met"] for r in results)
    # Of the designs that meet the most of Table 1, the one the simplified model errs least on.
    best = min((r for r in results if r["table1_met"] == most), key=lambda r: r["steady_state_diff_deg"])
    print(f"{len(results)} designs in {wall:.1f} s; {len(passing)} pass all of Table 1, the best meet {most} "
          "of its 6 requirements")
    print(f"among those, the smallest simplified-model error: {best['steady_state_diff_deg']:.3f} deg at "
          f"a2 = {best['a2']} m, a3 = {best['a3']} m, m2 = {best['m2']} kg, gains x{best['gain_scale']} "
          f"(failing: {best['table1_failed'] or 'none'})")
    if args.out:
        with open(args.out, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(results[0]))
            writer.writeheader()
            writer.writerows(results)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
