"""Speed of pyquadleg from Python, against Pinocchio's Python API, measured in one run.

    .venv/bin/python benches/python_bench.py

Reports medians: the per-call cost of mass_matrix on one state, forward_dynamics on a batch
of 10^6 states, and the same forward dynamics with Pinocchio's aba called in a Python loop.
"""

import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import pyquadleg as ql

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "pinocchio"))
import generate_reference as pinref  # noqa: E402


def median_seconds(fn, repeats, number=1):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - start) / number)
    return statistics.median(times)


def main():
    import pinocchio as pin

    leg = ql.Leg(ql.LegParams.paper_default())
    rng = np.random.default_rng(0)
    q1 = rng.uniform(-3, 3, 3)
    n = 1_000_000
    q, qd, tau = (rng.uniform(-3, 3, (n, 3)) for _ in range(3))

    per_call = median_seconds(lambda: leg.mass_matrix(q1), repeats=15, number=20_000)
    batch = median_seconds(lambda: leg.forward_dynamics(q, qd, tau), repeats=7)
    single_loop_n = 20_000
    ours_loop = median_seconds(
        lambda: [leg.forward_dynamics(q[i], qd[i], tau[i]) for i in range(single_loop_n)], repeats=5)

    p = pinref.paper_default()
    model = pinref.build_model(p)
    data = model.createData()
    pin_loop = median_seconds(lambda: [pin.aba(model, data, q[i], qd[i], tau[i]) for i in range(single_loop_n)],
                              repeats=5)
    pin_per_state = pin_loop / single_loop_n

    print(f"machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, Python {platform.python_version()}")
    print(f"mass_matrix, one state, per call:            {per_call * 1e9:8.0f} ns  (target 1000 ns)")
    print(f"forward_dynamics, batch of 10^6:              {batch * 1e3:8.1f} ms  (target 40 ms)")
    print(f"forward_dynamics, Python loop, per state:    {ours_loop / single_loop_n * 1e9:8.0f} ns")
    print(f"Pinocchio aba, Python loop, per state:       {pin_per_state * 1e9:8.0f} ns")
    print(f"Pinocchio loop over 10^6 states (scaled):     {pin_per_state * n * 1e3:8.1f} ms"
          f"  = {pin_per_state * n / batch:.0f}x the pyquadleg batch")


if __name__ == "__main__":
    main()
