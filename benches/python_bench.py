"""Speed of pyquadleg from Python, against Pinocchio's Python API, measured in one run.

    .venv/bin/python benches/python_bench.py

Reports medians: the per-call cost of mass_matrix on one state, forward_dynamics on a batch
of 10^6 states (into a fresh array and into a reused one with out=), and the same forward
dynamics with Pinocchio's aba called in a Python loop; for the quadruped, inverse kinematics
(one point and a batch), the force polytope against pycapacity's on the same Jacobian, torque
limits and gravity, and one force distribution over four feet against cvxpy (SCS) on the same
program, standing and under a side load. A comparison whose library is missing is left out.

A batch's wall time is its CPU time shared over the cores it got: the bench prints how many
cores were busy on average (CPU time over wall time) and the load average before it, since
on a two-core machine a second core taken by other work doubles the batch's wall time.
"""

import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import pyquadleg as ql


def median_seconds(fn, repeats, number=1):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - start) / number)
    return statistics.median(times)


def median_wall_and_cpu(fn, repeats):
    """Medians of the wall time and of the process's CPU time (every thread's) of one call."""
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall), statistics.median(cpu)


def _pinocchio():
    try:
        import pinocchio as pin
    except ImportError:
        return None
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "pinocchio"))
    import generate_reference as pinref

    return pin, pinref


def main():
    leg = ql.Leg(ql.LegParams.paper_default())
    rng = np.random.default_rng(0)
    q1 = rng.uniform(-3, 3, 3)
    n = 1_000_000
    q, qd, tau = (rng.uniform(-3, 3, (n, 3)) for _ in range(3))
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")

    per_call = median_seconds(lambda: leg.mass_matrix(q1), repeats=15, number=20_000)
    # The first batch starts the thread pool and faults the output's pages in; it is left out.
    start = time.perf_counter()
    leg.forward_dynamics(q, qd, tau)
    first = time.perf_counter() - start
    batch, batch_cpu = median_wall_and_cpu(lambda: leg.forward_dynamics(q, qd, tau), repeats=7)
    into = np.empty((n, 3))
    batch_into, into_cpu = median_wall_and_cpu(lambda: leg.forward_dynamics(q, qd, tau, out=into), repeats=7)
    single_loop_n = 20_000
    ours_loop = median_seconds(
        lambda: [leg.forward_dynamics(q[i], qd[i], tau[i]) for i in range(single_loop_n)], repeats=5)

    print(f"machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, Python {platform.python_version()},"
          f" {cores} cores, load average {load:.1f} at the start")
    print(f"mass_matrix, one state, per call:            {per_call * 1e9:8.0f} ns  (target 500 ns)")
    print(f"forward_dynamics, batch of 10^6:              {batch * 1e3:8.1f} ms  (target 10 ms;"
          f" CPU {batch_cpu * 1e3:.1f} ms, {batch_cpu / batch:.1f} cores busy)")
    print(f"forward_dynamics, batch of 10^6, out=:        {batch_into * 1e3:8.1f} ms  "
          f"(CPU {into_cpu * 1e3:.1f} ms, {into_cpu / batch_into:.1f} cores busy)")
    print(f"forward_dynamics, first batch (pool started): {first * 1e3:8.1f} ms")
    print(f"forward_dynamics, Python loop, per state:    {ours_loop / single_loop_n * 1e9:8.0f} ns")

    reference = _pinocchio()
    if reference is None:
        print("Pinocchio not installed: its comparison is left out")
    else:
        pin, pinref = reference
        model = pinref.build_model(pinref.paper_default())
        data = model.createData()
        pin_loop = median_seconds(
            lambda: [pin.aba(model, data, q[i], qd[i], tau[i]) for i in range(single_loop_n)], repeats=5)
        pin_per_state = pin_loop / single_loop_n
        print(f"Pinocchio aba, Python loop, per state:       {pin_per_state * 1e9:8.0f} ns")
        print(f"Pinocchio loop over 10^6 states (scaled):     {pin_per_state * n * 1e3:8.1f} ms"
              f"  = {pin_per_state * n / batch:.0f}x the pyquadleg batch")
    quadruped()


def quadruped():
    qp = ql.QuadrupedParams.preset()
    quad = ql.Quadruped(qp)
    leg = quad.leg
    q = np.array([0.1, -0.2, 1.4])
    foot = leg.forward_kinematics(q)
    rng = np.random.default_rng(1)
    feet = leg.forward_kinematics(np.column_stack([rng.uniform(-1.0, 1.0, 100_000), rng.uniform(-1.2, 1.2, 100_000),
                                                   rng.uniform(0.3, 2.5, 100_000)]))
    tau = np.array(qp.leg.torque_limit)
    ik_one = median_seconds(lambda: leg.inverse_kinematics(foot), repeats=15, number=20_000)
    ik_batch = median_seconds(lambda: leg.inverse_kinematics(feet), repeats=7)
    ours = median_seconds(lambda: ql.force_polytope(leg, q, tau), repeats=15, number=5_000)
    print(f"inverse_kinematics, one point, per call:     {ik_one * 1e9:8.0f} ns")
    print(f"inverse_kinematics, batch of 10^5, per point:{ik_batch / 1e5 * 1e9:8.0f} ns")
    print(f"force_polytope, per call:                     {ours * 1e6:8.2f} us")
    try:
        import pycapacity.robot as pycap
    except ImportError:
        print("pycapacity not installed: its comparison is left out")
    else:
        jacobian, bias = leg.jacobian(q), leg.gravity_torque(q)
        theirs = median_seconds(lambda: pycap.force_polytope(jacobian, tau, -tau, bias), repeats=7, number=50)
        print(f"pycapacity force_polytope, per call:          {theirs * 1e6:8.2f} us  = {theirs / ours:.0f}x pyquadleg")
    distribute = getattr(quad, "distribute_forces", None)
    if distribute is None:
        return
    position, rpy = np.array([0.01, -0.01, -0.11]), np.array([0.05, 0.0, 0.1])
    nominal = quad.nominal_feet(np.array([0.0, 0.0, -0.11]), np.zeros(3))
    ours = median_seconds(lambda: distribute(position, rpy, nominal), repeats=7, number=200)
    print(f"distribute_forces, four feet, exact cone:     {ours * 1e6:8.1f} us")
    cvxpy_time = _cvxpy_distribution_time(distribute(position, rpy, nominal).problem)
    if cvxpy_time is not None:
        print(f"cvxpy (SCS) on the same program:              {cvxpy_time * 1e6:8.1f} us  = {cvxpy_time / ours:.0f}x pyquadleg")
    # A side load at which friction binds: the solver's path, not the closed form.
    side = np.array([44.0, -26.4, 0.0])
    ours = median_seconds(lambda: distribute(position, rpy, nominal, load=side), repeats=7, number=100)
    print(f"distribute_forces, side load (friction binds):{ours * 1e6:8.1f} us")
    cvxpy_time = _cvxpy_distribution_time(distribute(position, rpy, nominal, load=side).problem)
    if cvxpy_time is not None:
        print(f"cvxpy (SCS) on the same program:              {cvxpy_time * 1e6:8.1f} us  = {cvxpy_time / ours:.0f}x pyquadleg")


def _cvxpy_distribution_time(problem):
    """The same program solved by cvxpy with SCS (at its default accuracy), None if cvxpy is
    missing. Timed on solve alone (the problem built once, as a parameterised program would
    be)."""
    try:
        import cvxpy as cp
    except ImportError:
        return None
    p = problem
    k = len(p["positions"]) if isinstance(p, dict) else len(p.positions)
    get = (lambda name: p[name]) if isinstance(p, dict) else (lambda name: getattr(p, name))
    forces = cp.Variable((k, 3))
    cons = [cp.sum(forces, axis=0) + get("force") == 0]
    moment = sum(cp.hstack([r[1] * forces[i, 2] - r[2] * forces[i, 1], r[2] * forces[i, 0] - r[0] * forces[i, 2],
                            r[0] * forces[i, 1] - r[1] * forces[i, 0]]) for i, r in enumerate(get("positions")))
    cons.append(moment + get("moment") == 0)
    for i in range(k):
        u = get("torque_biases")[i] - get("torque_maps")[i] @ forces[i]
        cons += [cp.abs(u) <= get("torque_limits")[i], -forces[i, 2] >= get("normal_min"),
                 -forces[i, 2] <= get("normal_max"), cp.norm(forces[i, :2]) <= get("mu") * -forces[i, 2]]
    program = cp.Problem(cp.Minimize(cp.sum_squares(forces)), cons)
    program.solve(solver="SCS")
    return median_seconds(lambda: program.solve(solver="SCS"), repeats=5, number=5)


if __name__ == "__main__":
    main()
