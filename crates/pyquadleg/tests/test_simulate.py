"""simulate() beyond held angles and sampled arrays: reference objects against the
quintic written out here, a Python callable as the law against the built-in law it
re-implements, the guard around it, the integrators against each other, and progress."""

import numpy as np
import pytest

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
KP, KD = [30.0, 30.0, 10.0], [0.7, 0.7, 0.12]
START, END = np.array([0.0, 0.0, 1.5]), np.array([0.6, 0.5, 1.0])


def quintic(t, start, duration):
    """The minimum-jerk profile s = 10τ³ − 15τ⁴ + 6τ⁵ and its time derivatives."""
    tau = np.clip((np.asarray(t) - start) / duration, 0.0, 1.0)
    inside = (np.asarray(t) > start) & (np.asarray(t) < start + duration)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = np.where(inside, (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration, 0.0)
    dds = np.where(inside, (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2, 0.0)
    return s, ds, dds


def test_a_minimum_jerk_reference_is_the_quintic():
    ref = ql.Reference.minimum_jerk(START, END, duration=0.4, start=0.1)
    assert ref.kind == "minimum_jerk"
    t = np.linspace(0.0, 0.7, 71)
    q, qd, qdd = ref.at(t)
    s, ds, dds = quintic(t, 0.1, 0.4)
    delta = END - START
    assert q.shape == qd.shape == qdd.shape == (71, 3)
    np.testing.assert_allclose(q, START + np.outer(s, delta), rtol=0, atol=1e-12)
    np.testing.assert_allclose(qd, np.outer(ds, delta), rtol=0, atol=1e-9)
    np.testing.assert_allclose(qdd, np.outer(dds, delta), rtol=0, atol=1e-7)
    one = ref.at(0.3)
    assert one[0].shape == (3,)
    assert ref == ql.Reference.minimum_jerk(START, END, 0.4, 0.1)
    assert ref != ql.Reference.step(START)
    assert "minimum_jerk" in repr(ref)


def test_waypoints_pass_through_each_at_rest():
    t = np.array([0.0, 0.3, 0.5])
    q = np.array([START, END, START])
    ref = ql.Reference.waypoints(t, q)
    at, rate, _ = ref.at(t)
    np.testing.assert_allclose(at, q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rate, 0.0, atol=1e-12)
    # Half way through the second segment, half way between its ends.
    np.testing.assert_allclose(ref.at(0.4)[0], (END + START) / 2, atol=1e-12)


@pytest.mark.parametrize("make, named", [
    (lambda: ql.Reference.minimum_jerk(START, END, duration=0.0), "duration"),
    (lambda: ql.Reference.minimum_jerk(START, END, duration=np.nan), "duration"),
    (lambda: ql.Reference.minimum_jerk(START, [0, np.inf, 0], 1.0), "q_to"),
    (lambda: ql.Reference.minimum_jerk([np.nan, 0, 0], END, 1.0), "q_from"),
    (lambda: ql.Reference.minimum_jerk(START, END, 1.0, start=np.nan), "start"),
    (lambda: ql.Reference.step([0, 0]), "q"),
    (lambda: ql.Reference.waypoints([0.0, 0.2, 0.2], [START, END, START]), "t"),
    (lambda: ql.Reference.waypoints([0.0, 0.2], [START, END, START]), "q"),
    (lambda: ql.Reference.waypoints([], np.zeros((0, 3))), "t"),
    (lambda: ql.Reference.waypoints([[0.0]], [START]), "t"),
    (lambda: ql.Reference.waypoints([0.0], START), "q"),
    (lambda: ql.Reference.step(START).at([[0.0]]), "t"),
])
def test_bad_references_name_the_argument(make, named):
    with pytest.raises(ValueError, match=f"^{named}"):
        make()


def test_simulating_a_reference_object_is_simulating_its_samples():
    """The same move as an object and as per-tick arrays of the quintic (with its exact
    rates) is the same run under feed-forward, which uses all three."""
    duration, rate = 0.8, 1000.0
    ref = ql.Reference.minimum_jerk(START, END, duration=0.5, start=0.1)
    t = np.arange(round(duration * rate) + 1) / rate
    s, ds, dds = quintic(t, 0.1, 0.5)
    delta = END - START
    by_object = ql.simulate(LEG, START, ref, duration, KP, KD, controller="feedforward")
    by_arrays = ql.simulate(LEG, START, START + np.outer(s, delta), duration, KP, KD,
                            qd_des=np.outer(ds, delta), qdd_des=np.outer(dds, delta), controller="feedforward")
    np.testing.assert_allclose(by_object.q, by_arrays.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(by_object.q_des, START + np.outer(s, delta), rtol=0, atol=1e-12)
    # Tracked: feed-forward follows the move within a few mrad.
    assert np.abs(by_object.q - by_object.q_des).max() < 0.01


def test_a_python_law_runs_as_the_built_in_law_it_writes_out():
    """PD plus gravity written in Python (the law u = Kp e + Kd ė + G(q)) gives the
    built-in law's run, to rounding."""
    seen = []

    def pd_gravity(t, q, qd, q_des, qd_des, qdd_des):
        seen.append(t)
        return np.multiply(KP, q_des - q) + np.multiply(KD, qd_des - qd) + LEG.gravity_torque(q)

    ref = ql.Reference.minimum_jerk(START, END, duration=0.3)
    python = ql.simulate(LEG, START, ref, 0.5, KP, KD, controller=pd_gravity)
    built_in = ql.simulate(LEG, START, ref, 0.5, KP, KD, controller="pd_gravity")
    np.testing.assert_allclose(python.q, built_in.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(python.tau, built_in.tau, rtol=0, atol=1e-9)
    # Called once per tick, at the tick's time.
    np.testing.assert_allclose(seen, python.t, rtol=0, atol=1e-12)


def test_a_python_law_is_guarded_like_every_law():
    limit = np.array([4.0, 4.0, 2.0])
    leg = ql.Leg(ql.LegParams(torque_limit=limit))
    state = {"k": 0}

    def wild(t, q, qd, q_des, qd_des, qdd_des):
        state["k"] += 1
        if state["k"] % 2:
            return [np.nan, 0.0, 0.0]
        return 1e6 * np.ones(3)

    run = ql.simulate(leg, START, START, 0.02, KP, KD, controller=wild)
    odd, even = run.tau[0::2], run.tau[1::2]
    # A NaN torque: the damping −Kd q̇, every joint. A huge one: saturated at the limits.
    np.testing.assert_allclose(odd, -np.multiply(KD, run.qd[0::2]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(even, np.broadcast_to(limit, even.shape), rtol=0, atol=0)


def test_a_python_law_that_raises_stops_the_run_with_its_exception():
    def failing(t, *state):
        if t > 0.01:
            raise ZeroDivisionError("the law failed")
        return np.zeros(3)

    with pytest.raises(ZeroDivisionError, match="the law failed"):
        ql.simulate(LEG, START, START, 0.1, KP, KD, controller=failing)
    with pytest.raises(ValueError, match="^controller's return"):
        ql.simulate(LEG, START, START, 0.1, KP, KD, controller=lambda *a: [1.0, 2.0])


@pytest.mark.parametrize("controller", ["pd", lambda t, q, qd, qs, qds, qdds: np.multiply(KP, qs - q) - np.multiply(KD, qd)])
def test_progress_counts_ticks_up_to_the_total(controller):
    reports = []
    run = ql.simulate(LEG, START, END, 0.3, KP, KD, controller=controller,
                      progress=lambda done, total: reports.append((done, total)))
    assert reports, "no report"
    done = [d for d, _ in reports]
    assert all(total == len(run.t) - 1 for _, total in reports)
    assert done == sorted(done) and done[-1] == len(run.t) - 1
    # The total is reported once, at the end.
    assert done.count(done[-1]) == 1, done[-3:]

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ql.simulate(LEG, START, END, 0.3, KP, KD, controller=controller, progress=stop)


def test_progress_true_draws_a_bar(capsys):
    ql.simulate(LEG, START, END, 0.05, KP, KD, progress=True)
    assert "50/50 ticks" in capsys.readouterr().err


def test_the_integrators_agree_with_the_adaptive_reference():
    ref = ql.Reference.minimum_jerk(START, END, duration=0.3)
    runs = {name: ql.simulate(LEG, START, ref, 0.4, KP, KD, controller="pd_gravity", integrator=name)
            for name in ("rk4", "semi_implicit_euler", "dormand_prince")}
    exact = runs["dormand_prince"].q
    rk4 = np.abs(runs["rk4"].q - exact).max()
    euler = np.abs(runs["semi_implicit_euler"].q - exact).max()
    assert rk4 < 1e-8, rk4
    # First order: far from the reference next to RK4, still a tracking run.
    assert rk4 < euler < 1e-2, (rk4, euler)


@pytest.mark.parametrize("keywords, named", [
    ({"integrator": "euler"}, "integrator"), ({"integrator": 4}, "integrator"),
    ({"progress": 3}, "progress"), ({"qd_des": [0.0, 0.0, 0.0]}, "qd_des"),
    ({"qdd_des": np.zeros(3)}, "qdd_des"),
])
def test_bad_simulate_arguments_name_themselves(keywords, named):
    with pytest.raises((ValueError, TypeError), match=f"^{named}"):
        ql.simulate(LEG, START, ql.Reference.step(END), 0.1, KP, KD, **keywords)


def test_a_foot_force_schedule_moves_the_equilibrium_as_the_statics_say():
    """PD with gravity compensation holding q_d, and from 0.2 s a foot force F: the leg
    settles where the PD torque balances the force's, Kp (q_d − q) + Kd·0 = −Jᵀ(q) F
    (the leg's statics, u = G − Jᵀ F, with u = Kp e + G); before 0.2 s it holds q_d."""
    kp, kd = np.array([30.0, 30.0, 10.0]), np.array([0.7, 0.7, 0.12])
    force = np.array([2.0, -1.0, -6.0])
    run = ql.simulate(LEG, START, START, 2.0, kp, kd, controller="pd_gravity",
                      foot_force=([0.2], [force]))
    before = run.t < 0.2
    assert np.abs(run.q[before] - START).max() < 1e-12
    q = run.q[-1]
    assert np.abs(run.qd[-1]).max() < 1e-6
    np.testing.assert_allclose(kp * (START - q), -LEG.jacobian(q).T @ force, atol=1e-6)
    # The force is lifted again at 1 s: back on q_d by the end.
    back = ql.simulate(LEG, START, START, 2.0, kp, kd, controller="pd_gravity",
                       foot_force=([0.2, 1.0], [force, np.zeros(3)]))
    assert np.abs(back.q[-1] - START).max() < 1e-5


@pytest.mark.parametrize("schedule, text", [
    (([0.2, 0.1], [[0, 0, 1], [0, 0, 2]]), "entry 1: the time 0.1 s must be after"),
    (([np.nan], [[0, 0, 1]]), "entry 0: the time must be finite"),
    (([0.1], [[0, np.inf, 1]]), r"entry 0: force\[1\] must be finite"),
    (([0.1, 0.2], [[0, 0, 1]]), "shape"),
    (([0.1], [0, 0, 1]), "shape"),
    ([0.1, 0.2, 0.3], "pair"),
])
def test_a_bad_foot_force_schedule_names_the_entry(schedule, text):
    with pytest.raises((ValueError, TypeError), match=f"^foot_force.*{text}"):
        ql.simulate(LEG, START, START, 0.3, KP, KD, foot_force=schedule)
