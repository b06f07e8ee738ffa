"""Long calls stop at Ctrl-C within a tick, progress stops where a run got to, a batch too
large for the machine is a MemoryError before any work, and the studies' typed results
round-trip."""

import _thread
import json
import os
import re
import threading
import time

import numpy as np
import pytest

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
QUAD = ql.Quadruped(ql.QuadrupedParams.preset())
PRESET = ql.QuadrupedParams.preset()


def _timed(call):
    start = time.perf_counter()
    result = call()
    return time.perf_counter() - start, result


@pytest.fixture(scope="module")
def comparison():
    """The default comparison and how long it takes uninterrupted (s)."""
    return _timed(ql.compare_controllers)


def _interrupted_after(call, delay):
    """How long `call` takes when Ctrl-C arrives `delay` s after it starts; it must raise
    KeyboardInterrupt."""
    timer = threading.Timer(delay, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    return time.perf_counter() - start


def _assert_stops_early(name, call, full):
    """Ctrl-C at a fifth of `call`'s uninterrupted duration `full` stops it well before
    it would have finished: the work stops at its next tick, sample or point."""
    took = _interrupted_after(call, 0.2 * full)
    assert took < 0.6 * full, f"{name}: {took:.2f} s interrupted against {full:.2f} s whole"


# Each long call as a function of a size factor k, its work growing with k.
CANCELLABLE = {
    "monte_carlo": lambda k: ql.monte_carlo(2 * k, seed=1),
    "table1_monte_carlo": lambda k: ql.table1_monte_carlo(PRESET, samples=400 * k),
    "static_workspace": lambda k: QUAD.static_workspace([-0.1, -0.1, -0.05], [0.1, 0.1, 0.05], (20, 20, 5 * k)),
    "robot_workspace": lambda k: QUAD.robot_workspace([-0.1, -0.1, -0.1], [0.1, 0.1, 0.1], (40, 40, 40 * k)),
    "leg_workspace": lambda k: QUAD.leg_workspace([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3], (100, 100, 100 * k)),
}

# Long enough that a fifth of it is several of the binding's 20 ms polls of Ctrl-C.
LONG = 0.5


def _long_call(make):
    """`make(k)` with the least power of two k whose call takes at least LONG s, and that
    duration."""
    k = 1
    while True:
        full, _ = _timed(lambda: make(k))
        if full >= LONG or k >= 2**12:
            return (lambda: make(k)), full
        k *= 2


@pytest.mark.parametrize("name", sorted(CANCELLABLE))
def test_ctrl_c_stops_a_long_call_within_a_tick(name):
    call, full = _long_call(CANCELLABLE[name])
    assert full >= LONG, f"{name}: {full:.2f} s at the largest size"
    _assert_stops_early(name, call, full)


def test_ctrl_c_stops_the_controllers_comparison(comparison):
    # The comparison has no size to grow, but lasts several polls on any build. (The paper
    # study, a few polls at most, is stopped mid-run by the same flag in leg-sim's tests.)
    full, _ = comparison
    _assert_stops_early("compare_controllers", ql.compare_controllers, full)
    _assert_stops_early("controller_costs", ql.controller_costs, full)


def test_the_comparison_takes_its_gains(comparison):
    """Softer PD gains change every law of the PD family and not computed torque, and the
    document records both sets."""
    _, default = comparison
    soft = ql.compare_controllers(kp=[10.0, 10.0, 4.0], kd=[0.3, 0.3, 0.05])
    assert soft.pd_gains == {"kp": (10.0, 10.0, 4.0), "kd": (0.3, 0.3, 0.05)}
    assert soft.computed_torque_gains == default.computed_torque_gains
    paper = ql.paper_study()
    assert default.pd_gains == {"kp": paper.kp, "kd": paper.kd}
    for a, b in zip(default.results, soft.results):
        assert (a.task, a.controller, a.internal_model) == (b.task, b.controller, b.internal_model)
        if a.controller == "computed_torque":
            assert a == b
        else:
            # Softer gains track worse.
            assert b.rms_error_deg > a.rms_error_deg, (a, b)
    with pytest.raises(ql.ArgumentError, match=r"^computed_torque_kd") as e:
        ql.compare_controllers(computed_torque_kd=[1.0, -1.0, 1.0])
    assert e.value.argument == "computed_torque_kd"


# A 100 Hz loop under gains far too stiff for it: the run leaves the state envelope early.
UNSTABLE = dict(leg=LEG, q0=[0.0, 0.0, 1.5], q_des=[0.5, 0.3, 1.0], duration=1.0, kp=[1e5] * 3, kd=[0.0] * 3,
                rate=100.0)


def test_a_diverged_run_abandons_its_progress_where_it_stopped(capsys):
    reports = []
    with pytest.raises(RuntimeError, match=r"diverged at t = .* \(tick (\d+)\)") as e:
        ql.simulate(**UNSTABLE, progress=lambda done, total: reports.append((done, total)))
    tick = int(re.search(r"\(tick (\d+)\)", str(e.value)).group(1))
    total = 100
    assert 0 < tick < total
    assert all(t == total for _, t in reports)
    # The last report is the last tick recorded (the one before the state left), not total.
    assert reports[-1] == (tick - 1, total)
    with pytest.raises(RuntimeError, match="diverged"):
        ql.simulate(**UNSTABLE, progress=True)
    err = capsys.readouterr().err
    assert f"{total}/{total} ticks" not in err and f"{tick - 1}/{total} ticks\n" in err


def test_monte_carlo_reports_its_progress_in_samples():
    reports = []
    summary = ql.monte_carlo(2, seed=4, progress=lambda done, total: reports.append((done, total)))
    assert summary == ql.monte_carlo(2, seed=4)
    done = [d for d, _ in reports]
    assert reports[-1] == (2, 2) and done == sorted(done) and all(t == 2 for _, t in reports)


@pytest.mark.skipif(not os.path.exists("/proc/meminfo"), reason="the OS reports no available memory")
def test_a_batch_beyond_the_machines_memory_is_a_memory_error_before_any_work():
    """10⁹ rows (or more, on a machine with more than 24 GB) of one broadcast state: 24
    bytes of input, a result larger than physical memory. Refused in less time than a
    thousandth of the rows takes to compute."""
    physical = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    rows = max(10**9, physical // 24 + 1)
    small, _ = _timed(lambda: LEG.gravity_torque(np.broadcast_to(np.zeros(3), (rows // 1000, 3))))
    start = time.perf_counter()
    with pytest.raises(MemoryError, match=r"^q asks for \d+ rows.* GB of memory available"):
        LEG.gravity_torque(np.broadcast_to(np.zeros(3), (rows, 3)))
    assert time.perf_counter() - start < small


def test_bad_values_are_refused_naming_their_argument_and_bound():
    cases = [
        (lambda: ql.simulate(LEG, [1e308, 1.0, 1.0], [0.0, 0.0, 1.5], 0.01, [30] * 3, [1] * 3),
         "q0", r"^q0\[0\] must be finite and within ±1e4 rad, got 1e308$"),
        (lambda: ql.simulate(LEG, [0.0, 0.0, 1.5], [0.0, 0.0, 1.5], 0.01, [30] * 3, [1] * 3, qd0=[0.0, 0.0, -2e4]),
         "qd0", r"^qd0\[2\] must be finite and within ±1e4 rad/s, got -20000.0$"),
        (lambda: ql.table1_requirements(PRESET, load_scale=[1.0, 1e308, 1.0]),
         "load_scale", r"^load_scale\[1\] must be a factor from 0 to 1e6, got 1e308$"),
        (lambda: ql.Reference.step([0.0, 0.0, 1.0]).at([0.0, float("nan")]),
         "t", r"^t must be finite \(s\), got NaN at t\[1\]$"),
        (lambda: ql.force_polytope(LEG, [0.0, 0.3, 1.5], [1e308, 1.0, 1.0]),
         "torque_limit", r"^torque_limit\[0\] must be positive and at most 1e8 N m .*got 1e308$"),
    ]
    for call, argument, message in cases:
        with pytest.raises(ql.ArgumentError, match=message) as e:
            call()
        assert e.value.argument == argument
    # The state envelope's edge is inside it, as for the CLI.
    ql.simulate(LEG, [1e4, 0.0, 1.5], [1e4, 0.0, 1.5], 0.0, [30] * 3, [1] * 3)
    assert np.isfinite(ql.table1_requirements(PRESET, load_scale=[1e6, 0.0, 1.0]).sizing).all()
    for junk in ("no", 0, 1):
        with pytest.raises(ql.ArgumentTypeError, match="^return_samples must be True or False"):
            ql.monte_carlo(1, seed=1, return_samples=junk)


def test_a_simulation_result_round_trips_through_its_dict_and_json():
    run = ql.simulate(LEG, [0.0, 0.0, 1.5], [0.2, 0.1, 1.4], 0.02, [30, 30, 10], [0.7, 0.7, 0.12],
                      ground={"depth": 0.3})
    again = ql.SimulationResult.from_dict(json.loads(json.dumps({k: v.tolist() for k, v in run.to_dict().items()})))
    for name, value in run.to_dict().items():
        np.testing.assert_array_equal(getattr(again, name), value)
        assert getattr(again, name).dtype == np.float64
    bare = ql.simulate(LEG, [0.0, 0.0, 1.5], [0.2, 0.1, 1.4], 0.02, [30, 30, 10], [0.7, 0.7, 0.12])
    assert ql.SimulationResult.from_dict(bare.to_dict()).contact_force is None
    with pytest.raises(ql.ArgumentError, match="^q must have shape") as e:
        ql.SimulationResult.from_dict({**bare.to_dict(), "q": bare.q[:, :2]})
    assert e.value.argument == "q"
    with pytest.raises(ql.ArgumentError, match="^tau is missing"):
        ql.SimulationResult.from_dict({k: v for k, v in bare.to_dict().items() if k != "tau"})
    with pytest.raises(ql.ArgumentError, match="^t and the other fields"):
        ql.SimulationResult.from_dict({**bare.to_dict(), "t": bare.t[:-1]})
    with pytest.raises(ql.ArgumentError, match="^speed is not a field"):
        ql.SimulationResult.from_dict({**bare.to_dict(), "speed": bare.t})
