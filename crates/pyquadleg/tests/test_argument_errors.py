"""Every bad argument of every public function is an error that names it in its message: a
wrong type (``ArgumentTypeError``, a TypeError), a wrong value (``ArgumentError``, a
ValueError), a batch too large (MemoryError); never a crash, a silent conversion or an
error that says only in ``__notes__`` which argument it is about."""

import pickle
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
Z = np.zeros(3)


def raised(call):
    """The exception `call` raises (and a failure if it returns)."""
    with pytest.raises((ValueError, TypeError, MemoryError)) as info:
        call()
    return info.value


def assert_names(error, argument):
    """`error` names `argument` at the start of its message, and in `.argument` if it has it."""
    assert str(error).startswith(argument), (argument, repr(error))
    if isinstance(error, (ql.ArgumentError, ql.ArgumentTypeError)):
        assert error.argument == argument, (argument, repr(error))


class _no_warning:
    """No warning (numpy's ComplexWarning, once the only sign of a dropped imaginary part)."""

    def __enter__(self):
        import warnings
        self._catch = warnings.catch_warnings()
        self._catch.__enter__()
        warnings.simplefilter("error")

    def __exit__(self, *exc):
        return self._catch.__exit__(*exc)


# One example of each class of failure, with the message it now gives.
@pytest.mark.parametrize("call, kind, argument, message", [
    (lambda: LEG.forward_kinematics(None), ql.ArgumentTypeError, "q",
     "q must be an array of real numbers, of shape (3,) or (N, 3), got None"),
    (lambda: LEG.forward_dynamics(Z, Z, Z, model=None), ql.ArgumentTypeError, "model", "model must be a string, got None"),
    (lambda: ql.simulate(LEG, Z, Z, None, Z, Z), ql.ArgumentTypeError, "duration",
     "duration must be a real number, got None"),
    (lambda: ql.simulate(LEG, Z, Z, 0.1, Z, Z, substeps=2**70), ql.ArgumentError, "substeps",
     "substeps must be an integer from 1 to 4294967295, got 1180591620717411303424 (int)"),
    (lambda: ql.monte_carlo(1, 2**70), ql.ArgumentError, "seed",
     "seed must be an integer from 0 to 18446744073709551615, got 1180591620717411303424 (int)"),
    (lambda: ql.monte_carlo(1.5, 1), ql.ArgumentTypeError, "samples", "samples must be an integer, got 1.5 (float)"),
    (lambda: LEG.forward_kinematics([[1, 2, 3], [1, 2]]), ql.ArgumentError, "q",
     "q is not an array of numbers: setting an array element with a sequence"),
    (lambda: LEG.forward_kinematics(np.zeros((4, 2))), ql.ArgumentError, "q",
     "q must have shape (3,) or (N, 3), got (4, 2)"),
    (lambda: LEG.forward_kinematics(np.array([[0, 0, 0], [0, np.nan, 0]])), ql.ArgumentError, "q",
     "q contains NaN or infinite values (row 1)"),
    (lambda: ql.LegParams(inertia1=[1, 2]), ql.ArgumentError, "inertia1", "inertia1: invalid length 2, expected an array of 3 numbers"),
    (lambda: ql.LegParams(inertia1=[1, None, 2]), ql.ArgumentError, "inertia1",
     "inertia1[1]: must be real number, not NoneType"),
    (lambda: ql.LegParams(a2=None), ql.ArgumentError, "a2", "a2: must be real number, not NoneType"),
    (lambda: ql.LegParams(joint_lower=[np.nan, 0, 0]), ql.ArgumentError, "joint_lower",
     "joint_lower[0]: joint 0 limits must satisfy lower < upper, got [NaN, "),
    (lambda: ql.LegParams(joint_upper=[1.0, np.nan, 1.0]), ql.ArgumentError, "joint_upper",
     "joint_upper[1]: joint 1 limits"),
    (lambda: ql.LegParams(joint_lower=[2.0, 0, 0], joint_upper=[1.0, 1, 1]), ql.ArgumentError, "joint_lower",
     "joint_lower[0] and joint_upper[0]: joint 0 limits"),
    (lambda: ql.LegParams(joint_upper=[1.0, -4.0, 1.0]), ql.ArgumentError, "joint_upper",
     "joint_upper[1]: joint 1 limits must satisfy lower < upper"),
    (lambda: ql.LegParams.paper_default().replace(joint_lower=[0, 0, 4.0]), ql.ArgumentError, "joint_lower",
     "joint_lower[2]: joint 2 limits"),
    (lambda: ql.LegParams(a2=0.03), ql.ArgumentError, "a2", "a2: r2 = 0.06 m puts the centre of mass beyond its link"),
    (lambda: ql.LegParams.paper_default().replace(a3=0.03), ql.ArgumentError, "a3", "a3: r3 = "),
    (lambda: ql.LegParams(r2=0.5), ql.ArgumentError, "r2", "r2 = 0.5 m puts the centre of mass beyond its link"),
    (lambda: ql.LegParams(a2=0.03, r2=0.04), ql.ArgumentError, "r2", "r2 = 0.04 m puts"),
    (lambda: ql.Leg(None), ql.ArgumentTypeError, "params", "params must be a pyquadleg.LegParams, got None"),
    (lambda: ql.Leg(ql.LegParams(a2=1e200)), ql.ArgumentError, "params", "params: a2 makes the mass matrix"),
    (lambda: ql.monte_carlo(100_001, 1), ql.ArgumentError, "samples",
     "samples must be an integer from 1 to 100000, got 100001 (int)"),
    (lambda: ql.simulate(LEG, Z, Z, 0.1, [30, 30, 10], [0.7, -1, 0.1]), ql.ArgumentError, "kd", "kd[1] must be"),
])
def test_each_kind_of_failure_names_its_argument_in_the_message(call, kind, argument, message):
    error = raised(call)
    assert type(error) is kind
    assert str(error).startswith(message), str(error)
    assert_names(error, argument)


@pytest.mark.parametrize("bad, what", [
    (np.array([1 + 1j, 0, 0]), "complex"), (np.zeros(3, "datetime64[s]"), "datetime64"),
    (np.zeros(3, "timedelta64[ms]"), "timedelta64"), (np.zeros(3, [("a", "f8")]), "('a', '<f8')"),
    (np.array([1.0, None, 2.0], dtype=object), "object"), (np.array(["1", "2", "3"]), "<U1"),
    (np.array([b"1", b"2", b"3"]), "|S1"), ("abc", "<U3"), ([1, 2**70, 3], "object"),
])
def test_arrays_of_what_is_not_a_real_number_are_refused(bad, what):
    for call, argument in [(lambda a: LEG.forward_kinematics(a), "q"), (lambda a: LEG.energy(Z, a), "qd"),
                           (lambda a: ql.simulate(LEG, Z, Z, 0.01, a, Z), "kp")]:
        with _no_warning():
            error = raised(lambda: call(bad))
        assert isinstance(error, ql.ArgumentTypeError) and what in str(error), repr(error)
        assert_names(error, argument)


@pytest.mark.parametrize("bad", [1j, np.complex128(1 + 0j), np.datetime64(1, "s"), "0.1", np.str_("0.1")])
def test_scalars_that_are_not_real_numbers_are_refused(bad):
    with _no_warning():
        error = raised(lambda: ql.simulate(LEG, Z, Z, bad, Z, Z))
    assert isinstance(error, ql.ArgumentTypeError)
    assert_names(error, "duration")
    assert_names(raised(lambda: ql.LegParams(a2=bad)), "a2")


def test_booleans_and_integers_convert_to_float64():
    q = np.array([1.0, 0.0, 1.0])
    expected = LEG.forward_kinematics(q)
    for same in ([1, 0, 1], [True, False, True], q.astype(np.int32), q.astype(np.uint8), q.astype(bool),
                 q.astype(np.float32), q.astype(np.float16), q.astype(">f8")):
        assert np.array_equal(LEG.forward_kinematics(same), expected)
    run = ql.simulate(LEG, [0, 0, 1], [0, 0, 1], 0.01, [30, 30, 10], [1, 1, 0], rate=np.int64(1000),
                      substeps=np.uint8(10))
    assert run.q.shape == (11, 3)
    assert ql.LegParams(m1=1).m1 == 1.0


def test_seeds_take_the_whole_range_of_the_cli():
    assert ql.monte_carlo(1, 2**64 - 1)["seed"] == 2**64 - 1
    assert ql.monte_carlo(1, np.uint64(2**64 - 1)) == ql.monte_carlo(1, 2**64 - 1)
    for seed in (2**64, -1, -2**70):
        error = raised(lambda: ql.monte_carlo(1, seed))
        assert isinstance(error, ql.ArgumentError) and "0 to 18446744073709551615" in str(error)
        assert_names(error, "seed")


def test_argument_errors_pickle_with_their_argument():
    error = raised(lambda: ql.LegParams(inertia1=[1, 2]))
    twin = pickle.loads(pickle.dumps(error))
    assert type(twin) is ql.ArgumentError and twin.argument == "inertia1" and str(twin) == str(error)
    assert isinstance(twin, ValueError)


def run_python(code, **kwargs):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=120, **kwargs)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS as Linux has it")
def test_a_batch_too_large_to_hold_is_a_memory_error_not_an_abort():
    # 10⁹ rows of a zero-strided view: the input takes no memory, the result would take
    # 24 GB (72 GB for matrices). Under a 4 GiB limit each call must raise, before working.
    result = run_python("""
        import resource, time
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
        import numpy as np, pyquadleg as ql
        leg = ql.Leg(ql.LegParams.paper_default())
        huge = np.broadcast_to(np.zeros(3), (10**9, 3))
        for call in (lambda: leg.forward_kinematics(huge), lambda: leg.mass_matrix(huge),
                     lambda: leg.energy(huge, np.zeros(3)), lambda: leg.forward_dynamics(np.zeros(3), huge, huge),
                     lambda: leg.forward_kinematics(np.broadcast_to(np.zeros(3, np.int8), (10**9, 3)))):
            start = time.perf_counter()
            try:
                call()
                print("no error")
            except MemoryError as e:
                assert time.perf_counter() - start < 1.0, "the limit must be found before the work"
                print(str(e).split()[0])
        print(leg.forward_kinematics(np.zeros(3)).shape)
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["q", "q", "q", "qd", "q", "(3,)"], result.stdout


def interrupt(call, after=0.3):
    """Runs `call` in a child Python, sends it SIGINT `after` s into the call, and gives the
    seconds from the signal to its handler and to the call's return."""
    child = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import signal, time
        import numpy as np, pyquadleg as ql
        leg = ql.Leg(ql.LegParams.paper_default())
        q = np.broadcast_to(np.zeros(3), (2 * 10**7, 3))
        def interrupted(*_):
            global at
            at = time.time()
            raise KeyboardInterrupt
        signal.signal(signal.SIGINT, interrupted)
        print("start", flush=True)
        try:
            {call}
            print("finished")
        except KeyboardInterrupt:
            print("interrupted", at, time.time(), flush=True)
    """)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        assert child.stdout.readline().strip() == "start"
        time.sleep(after)
        sent = time.time()
        child.send_signal(signal.SIGINT)
        out = child.communicate(timeout=60)[0].split()
    finally:
        child.kill()
    assert out[0] == "interrupted", out
    return float(out[1]) - sent, float(out[2]) - sent


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process")
def test_ctrl_c_stops_a_long_batch_within_a_fifth_of_a_second():
    handled, returned = interrupt("leg.forward_dynamics(q, q, q)")
    assert handled < 0.2, handled
    assert returned < 1.0, returned  # freeing the partial result takes a moment


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process")
@pytest.mark.parametrize("call", [
    "ql.simulate(leg, [0.0, 0.0, 1.5], [0.1, 0.0, 1.5], duration=900.0, kp=[30, 30, 10], kd=[0.7, 0.7, 0.12], substeps=100)",
    "ql.monte_carlo(20000, 1)",
])
def test_ctrl_c_stops_a_long_simulation_or_study(call):
    handled, returned = interrupt(call, after=0.5)
    assert handled < 0.2, handled
    # The running tick, or the running samples' studies (15 ms each), finish first.
    assert returned < 2.0, returned


# Junk of each kind, every item wrong for every argument of that kind.
JUNK_ARRAY = [None, "abc", b"xy", 1j, 2**70, 1.0, [1, 2], [[1, 2, 3], [1, 2]], [1, None, 3], {}, object(),
              np.zeros((2, 2)), np.zeros(()), np.zeros((2, 3, 3)), np.full(3, np.nan), [np.inf, 0, 0],
              np.zeros(3, complex), np.zeros(3, "datetime64[s]"), np.zeros(3, "timedelta64[s]"),
              np.zeros(3, [("a", "f8")]), np.array([1, None, 2], dtype=object), np.array(["1", "2", "3"])]
# For an array argument whose default is None.
GIVEN_ARRAY = [a for a in JUNK_ARRAY if a is not None]
JUNK_FLOAT = [None, "abc", 1j, np.complex128(1j), np.nan, np.inf, -1.0, 10**400, [1, 2], np.zeros(3), {}, object()]
JUNK_INT = [None, "abc", 1.5, 1j, 2**70, -2**70, -1, [1], np.float64(2.0), {}, object()]
JUNK_TEXT = [None, 1, "", "nope", b"full", ["full"], 1j, object()]
JUNK_FLAG = [None, "yes", 1.5, 2, [True], object()]
JUNK_FIELD = [None, "abc", 1j, np.nan, np.inf, -1.0, 10**400, [1, 2, 3], {}, object()]
JUNK_VECTOR_FIELD = [None, "abc", 1.0, [1, 2], [1, 2, 3, 4], [1, [2], 3], [np.nan, 0, 0], [1j, 0, 0], {}, object()]

SCALAR_FIELDS = ["d1", "a2", "a3", "r2", "r3", "m1", "m2", "m3", "friction_smoothing"]
VECTOR_FIELDS = ["inertia1", "inertia2", "inertia3", "gravity", "armature", "viscous", "coulomb", "torque_limit",
                 "joint_lower", "joint_upper"]

# Every public function: (call taking keyword arguments, the valid arguments, their kinds).
GOOD_SIM = dict(leg=LEG, q0=[0.0, 0.0, 1.5], q_des=[0.1, 0.0, 1.5], duration=0.01, kp=[30, 30, 10],
                kd=[0.7, 0.7, 0.12])
QUAD = ql.Quadruped(ql.QuadrupedParams.preset())
STAND = {"body_position": [0.0, 0.0, -0.11], "body_rpy": Z}
FEET = QUAD.nominal_feet(**STAND)
JUNK_STANCE = [None, 1, "abcd", (True,) * 3, (True,) * 5, (True, True, True, None), (True, True, True, 2), (False,) * 4,
               {}, object()]
JUNK_COUNTS = [None, "abc", 3, (0, 1, 1), (1, 1), (1.5, 1, 1), (1, 1, -1), (1, 1, 2**70), (10**4, 10**4, 10**4), object()]
JUNK_YAWS = [(), [np.nan], np.zeros((2, 2)), "abc", [1j], [None], object()]
BOX = {"lower": [-0.01, -0.01, -0.12], "upper": [0.01, 0.01, -0.10], "counts": (2, 2, 2)}
FUNCTIONS = {
    **{name: (lambda name=name, **kw: getattr(LEG, name)(**kw), {a: Z for a in args}, {a: JUNK_ARRAY for a in args})
       for name, args in [("forward_kinematics", "q"), ("jacobian", "q"), ("mass_matrix", "q"),
                          ("coriolis_matrix", ("q", "qd")), ("gravity_torque", "q"),
                          ("energy", ("q", "qd")), ("coriolis_torque", ("q", "qd")), ("bias_torque", ("q", "qd")),
                          ("friction_torque", "qd"), ("foot_force_torque", ("q", "force")),
                          ("jacobian_determinant", "q"),
                          ("com_positions", "q"), ("com_jacobians", "q")]
       for args in [(args,) if isinstance(args, str) else args]},
    **{name: (lambda name=name, **kw: getattr(LEG, name)(**kw), {"q": Z, "qd": Z, third: Z, "f_ext": Z, "model": "full"},
              {"q": JUNK_ARRAY, "qd": JUNK_ARRAY, third: JUNK_ARRAY, "f_ext": [a for a in JUNK_ARRAY if a is not None],
               "model": JUNK_TEXT,
               "out": [np.empty(2), np.empty((1, 3)), np.empty(3, dtype=np.float32), [0.0, 0.0, 0.0], "out", 1.0]})
       for name, third in [("forward_dynamics", "tau"), ("inverse_dynamics", "qdd")]},
    **{name: (lambda name=name, **kw: getattr(LEG, name)(**kw), {"q": Z, limit: [1.0, 2.0, np.inf]},
              {"q": JUNK_ARRAY, limit: [a for a in JUNK_ARRAY if a is not None] + [[1.0, 0.0, 1.0], [1.0, -1.0, 1.0]]})
       for name, limit in [("velocity_capability", "speed_limit"), ("acceleration_capability", "torque_limit")]},
    "static_foot_force": (lambda **kw: LEG.static_foot_force(**kw), {"q": [0.0, 0.3, 1.2], "torque": Z},
                          {"q": JUNK_ARRAY + [Z, [0.0, 0.3, 0.0]], "torque": JUNK_ARRAY}),
    "force_polytope": (lambda **kw: LEG.force_polytope(**kw), {"q": [0.0, 0.3, 1.2], "torque_limit": [3.0, 9.0, 4.0]},
                       {"q": JUNK_ARRAY, "torque_limit": [a for a in JUNK_ARRAY if a is not None] + [[1.0, 0.0, 1.0]]}),
    "with_gravity": (lambda **kw: LEG.with_gravity(**kw), {"gravity": [0.0, 1.0, 9.7]},
                     {"gravity": [a for a in JUNK_ARRAY if a is not None]}),
    "inverse_kinematics": (lambda **kw: LEG.inverse_kinematics(**kw), {"p": [0.12, 0.0, 0.11], "knee": "preset"},
                           {"p": JUNK_ARRAY + [[1.0, 0.0, 0.0]], "knee": JUNK_TEXT}),
    "QuadrupedParams": (ql.QuadrupedParams, {},
                        {**{f: [j for j in JUNK_FIELD if j is not None] for f in ("side", "thickness", "body_mass", "mu", "normal_min")},
                         "normal_max": [j for j in JUNK_FIELD if j is not None],
                         **{f: [j for j in JUNK_VECTOR_FIELD if j is not None] for f in ("joint_speed_limit", "nominal_stance", "gravity",
                                                                                         "torque_limit", "joint_lower", "joint_upper")},
                         "mounting_yaw": [[1, 2, 3], [0, 0, 0, np.nan], 1.0, "abc", [1j, 0, 0, 0], {}, object()],
                         "leg": [1, "p", LEG, {}, object()]}),
    "Quadruped": (ql.Quadruped, {"params": ql.QuadrupedParams.preset()}, {"params": [None, 1, "p", ql.LegParams(), {}, object()]}),
    **{name: (lambda name=name, **kw: getattr(QUAD, name)(**kw), {**STAND, **extra},
              {"body_position": JUNK_ARRAY, "body_rpy": JUNK_ARRAY,
               **{a: JUNK_ARRAY + [np.zeros((4, 2)), np.zeros((3, 3))] for a in extra if a != "knee"},
               **({"knee": JUNK_TEXT} if "knee" in extra else {})})
       for name, extra in [("nominal_feet", {}), ("feet_in_world", {"q": np.tile([0.0, 0.0, 1.5], (4, 1))}),
                           ("stance_ik", {"feet": FEET, "knee": "preset"})]},
    **{name: (lambda name=name, **kw: getattr(QUAD, name)(**kw), {"leg": "HR", **extra},
              {"leg": JUNK_TEXT + ["fr"], **{a: JUNK_ARRAY for a in extra}})
       for name, extra in [("hip_position", {}), ("mounting_rotation", {}), ("hip_rotation", {}),
                           ("leg_under", {"body_rpy": Z}),
                           ("foot_in_hip", {**STAND, "foot": [0.1, 0.1, 0.0]}),
                           ("foot_in_world", {**STAND, "q": [0.0, 0.0, 1.5]}),
                           ("interference", {**STAND, "q": [0.0, 0.0, 1.5]})]},
    "FrictionCone": (ql.FrictionCone, {"mu": 0.5, "normal_min": 1.0, "normal_max": 100.0},
                     {f: [j for j in JUNK_FIELD if j is not None] for f in ("mu", "normal_min", "normal_max")}),
    **{name: (lambda name=name, **kw: getattr(ql.FrictionCone(0.5, 1.0, 100.0), name)(**kw),
              {"force": [1.0, 0.0, -20.0], "normal": [0.0, 0.0, 1.0]},
              {"force": JUNK_ARRAY, "normal": [a for a in JUNK_ARRAY if a is not None]})
       for name in ("normal_force", "tangential_force", "margin", "contains")},
    "pyramid_faces": (lambda **kw: ql.FrictionCone(0.5, 1.0, 100.0).pyramid_faces(**kw), {"normal": Z + [0, 0, 1], "faces": 4},
                      {"normal": [a for a in JUNK_ARRAY if a is not None], "faces": JUNK_INT + [0, 2, 1025]}),
    "platform_clearance": (lambda **kw: QUAD.platform_clearance(**kw), STAND,
                           {"body_position": JUNK_ARRAY, "body_rpy": JUNK_ARRAY}),
    "adjacent_feet_distance": (lambda **kw: QUAD.adjacent_feet_distance(**kw), {"feet": FEET},
                               {"feet": JUNK_ARRAY + [np.zeros((4, 2)), np.zeros((3, 3))]}),
    "gravity_in_hip": (lambda **kw: QUAD.gravity_in_hip(**kw), {"body_rpy": Z, "leg": "FL"},
                       {"body_rpy": JUNK_ARRAY, "leg": [j for j in JUNK_TEXT if j is not None] + ["fr"]}),
    **{name: (lambda name=name, **kw: getattr(QUAD, name)(**kw),
              {**STAND, "feet": FEET, "stance": (True,) * 4, "load": Z, "cone": "pyramid", "faces": 4},
              {"body_position": JUNK_ARRAY, "body_rpy": JUNK_ARRAY, "feet": JUNK_ARRAY + [np.zeros((4, 2)), FEET + [0.3, 0, 0]],
               "stance": JUNK_STANCE, "load": [a for a in JUNK_ARRAY if a is not None] + [[0, 0, 1e308]],
               "cone": JUNK_TEXT,
               "faces": [j for j in JUNK_INT if j is not None] + [1025]})
       for name in ("distribute_forces", "margin_stance")},
    **{name: (lambda name=name, **kw: getattr(QUAD, name)(**kw), {**BOX, extra: value},
              {"lower": JUNK_ARRAY, "upper": JUNK_ARRAY, "counts": JUNK_COUNTS, extra: junk})
       for name, extra, value, junk in [("robot_workspace", "yaws", (0.0,), JUNK_YAWS),
                                        ("leg_workspace", "leg", "FR", JUNK_TEXT + ["fr"]),
                                        ("static_workspace", "cone", "exact", JUNK_TEXT)]},
    "table1_requirements": (ql.table1_requirements, {"params": ql.QuadrupedParams.preset(), "load_scale": (1, 1, 1)},
                            {"params": [None, 1, "p", LEG, QUAD, ql.LegParams(), object()],
                             "load_scale": [a for a in JUNK_ARRAY if a is not None] + [[1e308] * 3, [1, -1, 1]]}),
    "table1_monte_carlo": (ql.table1_monte_carlo, {"params": ql.QuadrupedParams.preset(), "samples": 1, "seed": 1},
                           {"params": [None, 1, "p", LEG, QUAD, object()], "samples": JUNK_INT + [0, 100_001],
                            "seed": JUNK_INT + [2**64]}),
    "simulate": (ql.simulate, {**GOOD_SIM, "qd0": Z, "qd_des": Z, "qdd_des": Z, "plant": "full", "controller": "pd",
                               "internal_model": "full", "rate": 1000.0, "substeps": 2, "integrator": "rk4"},
                 {"leg": [None, 1, "leg", ql.LegParams.paper_default(), object()],
                  "q0": JUNK_ARRAY + [[1e308, 1, 1], [0, 0, -1.1e4]],
                  "q_des": JUNK_ARRAY + [np.zeros((7, 3))], "duration": JUNK_FLOAT + [1e12],
                  "kp": JUNK_ARRAY + [[30, -1, 10]], "kd": JUNK_ARRAY,
                  "qd0": [a for a in JUNK_ARRAY if a is not None] + [[0, 1e5, 0]],
                  "qd_des": [a for a in JUNK_ARRAY if a is not None],
                  "qdd_des": [a for a in JUNK_ARRAY if a is not None],
                  "plant": JUNK_TEXT, "controller": JUNK_TEXT, "internal_model": JUNK_TEXT,
                  "rate": JUNK_FLOAT + [0.0],
                  "substeps": JUNK_INT + [0], "integrator": JUNK_TEXT + ["euler"],
                  "progress": [1, 2.5, "bar", object()],
                  "foot_force": [1, "f", (1.0,), ([0.1], [[0.0, 0.0, np.nan]]), ([0.2, 0.1], np.zeros((2, 3)))]}),
    "monte_carlo": (ql.monte_carlo, {"samples": 1, "seed": 1, "normal": False, "return_samples": False, "progress": None},
                    {"samples": JUNK_INT + [0, 100_001], "seed": JUNK_INT + [2**64], "normal": JUNK_FLAG,
                     "return_samples": JUNK_FLAG + ["no", 0], "progress": [1, 2.5, "bar", object()]}),
    # Refused before the comparison starts, so a junk value costs nothing.
    **{name: (call, {"leg": LEG},
              {"leg": [1, "leg", ql.LegParams.paper_default(), object()], "kp": GIVEN_ARRAY + [[30, -1, 10]],
               "kd": GIVEN_ARRAY + [[1, 1, -1]], "computed_torque_kp": GIVEN_ARRAY + [[0, 1, 1]],
               "computed_torque_kd": GIVEN_ARRAY + [[1, np.inf, 1]]})
       for name, call in [("compare_controllers", ql.compare_controllers), ("controller_costs", ql.controller_costs)]},
    "force_polytope": (ql.force_polytope, {"leg": LEG, "q": [0.0, 0.0, 1.5], "torque_limit": [3.0, 9.0, 4.0]},
                       {"leg": [None, 1, "leg", object()], "q": JUNK_ARRAY,
                        "torque_limit": [a for a in JUNK_ARRAY if a is not None] + [[1e308, 1, 1], [1, 1, -1]]}),
    "Reference.at": (lambda **kw: ql.Reference.step(Z).at(**kw), {"t": 0.0},
                     {"t": [None, "abc", 1j, np.nan, np.inf, [0.0, np.nan], np.zeros((2, 2)), object()]}),
    "paper_study_runs": (ql.paper_study_runs, {"measure": False}, {"measure": JUNK_FLAG}),
    "Leg": (ql.Leg, {"params": ql.LegParams.paper_default()}, {"params": [None, 1, "p", LEG, {}, object()]}),
    **{f"LegParams{how}": (call, {}, {**{f: JUNK_FIELD for f in SCALAR_FIELDS}, **{f: JUNK_VECTOR_FIELD for f in VECTOR_FIELDS}})
       for how, call in [("", ql.LegParams), (".from_dict", lambda **kw: ql.LegParams.from_dict(kw)),
                         (".replace", lambda **kw: ql.LegParams.paper_default().replace(**kw))]},
}


def test_every_function_and_argument_given_each_junk_raises_naming_it():
    cases = 0
    for name, (call, good, junk) in FUNCTIONS.items():
        for argument, values in junk.items():
            for value in values:
                arguments = {**good, argument: value}
                with _no_warning(), pytest.raises((ValueError, TypeError, MemoryError)) as info:
                    call(**arguments)
                assert_names(info.value, argument)
                if name.startswith("LegParams"):
                    # The parameters' convention: every bad field is a ValueError.
                    assert isinstance(info.value, ql.ArgumentError), (name, argument, value, info.value)
                cases += 1
    assert cases > 1000


@settings(max_examples=400, deadline=None)
@given(data=st.data())
def test_junk_in_any_arguments_raises_naming_one_of_them(data):
    name = data.draw(st.sampled_from(sorted(FUNCTIONS)))
    call, good, junk = FUNCTIONS[name]
    spoilt = data.draw(st.lists(st.sampled_from(sorted(junk)), min_size=1, max_size=3, unique=True))
    arguments = dict(good)
    for argument in spoilt:
        arguments[argument] = data.draw(st.sampled_from(junk[argument]))
    with _no_warning():
        with pytest.raises((ValueError, TypeError, MemoryError)) as info:
            call(**arguments)
    error = info.value
    named = [a for a in spoilt if str(error).startswith(a)]
    assert named, (name, spoilt, repr(error))
    if isinstance(error, (ql.ArgumentError, ql.ArgumentTypeError)):
        assert error.argument in spoilt, (spoilt, repr(error))


# Anything at all: what each argument of a Leg method or a parameter field may be given.
ANY_ARRAY = hnp.arrays(dtype=st.one_of(hnp.scalar_dtypes(), hnp.array_dtypes(allow_subarrays=True)),
                       shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4))
ANYTHING = st.one_of(
    st.none(), st.booleans(), st.integers(-2**80, 2**80), st.floats(), st.complex_numbers(), st.text(max_size=5),
    st.binary(max_size=5), st.lists(st.one_of(st.floats(), st.integers(-2**70, 2**70), st.none(), st.text(max_size=2)),
                                    max_size=4),
    st.lists(st.lists(st.floats(-10, 10), min_size=2, max_size=4), max_size=3), ANY_ARRAY,
    ANY_ARRAY.map(lambda a: a[()] if a.ndim == 0 else a),  # numpy scalars too
)


@settings(max_examples=600, deadline=None)
@given(name=st.sampled_from([n for n in FUNCTIONS if n.startswith(("LegParams", "forward", "inverse", "jacobian", "mass",
                                                                   "coriolis", "gravity", "energy"))]),
       data=st.data(), value=ANYTHING)
def test_any_value_for_any_argument_is_a_result_of_real_numbers_or_an_error_naming_it(name, data, value):
    call, good, junk = FUNCTIONS[name]
    argument = data.draw(st.sampled_from(sorted(junk)))
    with _no_warning():
        try:
            result = call(**{**good, argument: value})
        except (ValueError, TypeError, MemoryError) as error:
            assert_names(error, argument)
            return
    # Accepted: then it was real numbers (or, for a parameter, what the core validated).
    if not name.startswith("LegParams") and not (argument in ("f_ext", "out", "leg") and value is None):
        assert np.asarray(value).dtype.kind in "biuf", (argument, value)
        assert all(np.isfinite(r).all() for r in (result if isinstance(result, tuple) else (result,)))


def test_batches_span_chunks_and_strides_unchanged():
    # More rows than one chunk between polls for signals (2^14), in parallel, read in place
    # through negative, zero and Fortran strides: every row is what it is alone.
    rng = np.random.default_rng(3)
    n = 40_000
    q, qd, tau = rng.uniform(-3, 3, (3, n, 3))
    fd = LEG.forward_dynamics(q, qd, tau)
    for i in (0, 16_383, 16_384, 32_768, n - 1):
        assert np.array_equal(fd[i], LEG.forward_dynamics(q[i], qd[i], tau[i]))
    assert np.array_equal(LEG.forward_dynamics(q[::-1], qd[::-1], tau[::-1]), fd[::-1])
    assert np.array_equal(LEG.forward_dynamics(np.asfortranarray(q), qd, tau), fd)
    assert np.array_equal(LEG.mass_matrix(np.broadcast_to(q[5], (n, 3))), np.broadcast_to(LEG.mass_matrix(q[5]), (n, 3, 3)))
    kinetic, potential = LEG.energy(q, qd)
    assert kinetic.shape == potential.shape == (n,) and (kinetic[7], potential[7]) == LEG.energy(q[7], qd[7])
    # A NaN in a later chunk is found and its row named.
    qd[30_000, 1] = np.nan
    error = raised(lambda: LEG.forward_dynamics(q, qd, tau))
    assert str(error) == "qd contains NaN or infinite values (row 30000)"
