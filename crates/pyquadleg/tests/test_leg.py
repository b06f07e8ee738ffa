"""pyquadleg against Pinocchio (live) and MuJoCo, batches against single states, and bad input."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql

# Skipped, not an error, without them: the reference generator imports Pinocchio.
pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")
# One Pinocchio model of the leg (docs/model.md §3) for the whole project: the reference generator's.
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "pinocchio"))
import generate_reference as pinref  # noqa: E402
from leg_calls import CALLS, LEG  # noqa: E402

RNG = np.random.default_rng(7)
PARAMETER_SETS = [pinref.paper_default()] + [pinref.random_params(RNG, level=i % 3 == 0) for i in range(9)]


def make_leg(p):
    return ql.Leg(ql.LegParams(**p))


def random_states(rng, n):
    return (rng.uniform(-math.pi, math.pi, (n, 3)), rng.uniform(-5, 5, (n, 3)), rng.uniform(-5, 5, (n, 3)),
            rng.uniform(-50, 50, (n, 3)), rng.uniform(-20, 20, (n, 3)))


def rel(a, b):
    return np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b))


@pytest.mark.parametrize("index", range(len(PARAMETER_SETS)))
def test_every_function_agrees_with_pinocchio(index):
    p = PARAMETER_SETS[index]
    leg = make_leg(p)
    model = pinref.build_model(p)
    data = model.createData()
    rng = np.random.default_rng(index)
    for q, qd, tau, qdd, f in zip(*random_states(rng, 10)):
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        assert rel(leg.mass_matrix(q), mass) <= 1e-12
        assert rel(leg.coriolis_matrix(q, qd), pin.computeCoriolisMatrix(model, data, q, qd)) <= 1e-12
        assert rel(leg.gravity_torque(q), pin.computeGeneralizedGravity(model, data, q)) <= 1e-12
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        foot = model.getFrameId("foot")
        assert rel(leg.forward_kinematics(q), data.oMf[foot].translation) <= 1e-12
        jacobian = pin.computeFrameJacobian(model, data, q, foot, pin.LOCAL_WORLD_ALIGNED)[:3]
        assert rel(leg.jacobian(q), jacobian) <= 1e-12
        tau_f = pinref.friction(p, qd)
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        local = data.oMi[3].rotation.T @ f
        fext[3] = pin.Force(local, np.cross([p["a3"], 0.0, 0.0], local))
        assert rel(leg.forward_dynamics(q, qd, tau, f_ext=f), pin.aba(model, data, q, qd, tau + tau_f, fext)) <= 1e-12
        assert rel(leg.inverse_dynamics(q, qd, qdd, f_ext=f), pin.rnea(model, data, q, qd, qdd, fext) - tau_f) <= 1e-12
        simplified = np.linalg.solve(mass, tau + tau_f + jacobian.T @ f)
        assert rel(leg.forward_dynamics(q, qd, tau, f_ext=f, model="simplified"), simplified) <= 1e-12
        kinetic, potential = leg.energy(q, qd)
        assert abs(kinetic - 0.5 * qd @ mass @ qd) <= 1e-12 * abs(kinetic)
        assert abs(potential - pin.computePotentialEnergy(model, data, q)) <= 1e-12 * (abs(potential) + abs(kinetic))


def mjcf(p):
    """The leg of docs/model.md §3 in MuJoCo: hinge z at the origin, two hinges about −y of their parent frames."""
    v = lambda x: " ".join(repr(float(c)) for c in x)
    return f"""
<mujoco>
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="{v(p['gravity'])}"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="hip_yaw" type="hinge" axis="0 0 1" armature="{float(p['armature'][0])!r}"/>
      <inertial pos="0 0 {float(p['d1']) / 2!r}" mass="{float(p['m1'])!r}" diaginertia="{v(p['inertia1'])}"/>
      <body name="link2" pos="0 0 {float(p['d1'])!r}">
        <joint name="hip_pitch" type="hinge" axis="0 -1 0" armature="{float(p['armature'][1])!r}"/>
        <inertial pos="{float(p['r2'])!r} 0 0" mass="{float(p['m2'])!r}" diaginertia="{v(p['inertia2'])}"/>
        <body name="link3" pos="{float(p['a2'])!r} 0 0">
          <joint name="knee" type="hinge" axis="0 -1 0" armature="{float(p['armature'][2])!r}"/>
          <inertial pos="{float(p['r3'])!r} 0 0" mass="{float(p['m3'])!r}" diaginertia="{v(p['inertia3'])}"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


@pytest.mark.parametrize("index", range(len(PARAMETER_SETS)))
def test_mass_matrix_and_bias_agree_with_mujoco(index):
    p = PARAMETER_SETS[index]
    leg = make_leg(p)
    model = mujoco.MjModel.from_xml_string(mjcf(p))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(100 + index)
    for q, qd, *_ in zip(*random_states(rng, 10)):
        data.qpos[:] = q
        data.qvel[:] = qd
        mujoco.mj_forward(model, data)
        full = np.zeros((3, 3))
        mujoco.mj_fullM(model, data, full)
        assert rel(leg.mass_matrix(q), full) <= 1e-9
        bias = leg.coriolis_matrix(q, qd) @ qd + leg.gravity_torque(q)
        assert rel(bias, data.qfrc_bias) <= 1e-9


def test_batches_equal_single_states():
    leg = make_leg(PARAMETER_SETS[3])
    q, qd, tau, qdd, f = random_states(np.random.default_rng(1), 50)
    batched = {
        "fk": leg.forward_kinematics(q), "jac": leg.jacobian(q), "mass": leg.mass_matrix(q),
        "c": leg.coriolis_matrix(q, qd), "g": leg.gravity_torque(q),
        "fd": leg.forward_dynamics(q, qd, tau, f_ext=f), "id": leg.inverse_dynamics(q, qd, qdd, model="simplified"),
    }
    assert batched["mass"].shape == (50, 3, 3) and batched["fd"].shape == (50, 3)
    kinetic, potential = leg.energy(q, qd)
    assert kinetic.shape == (50,) and potential.shape == (50,)
    for i in range(50):
        assert np.array_equal(batched["fk"][i], leg.forward_kinematics(q[i]))
        assert np.array_equal(batched["jac"][i], leg.jacobian(q[i]))
        assert np.array_equal(batched["mass"][i], leg.mass_matrix(q[i]))
        assert np.array_equal(batched["c"][i], leg.coriolis_matrix(q[i], qd[i]))
        assert np.array_equal(batched["g"][i], leg.gravity_torque(q[i]))
        assert np.array_equal(batched["fd"][i], leg.forward_dynamics(q[i], qd[i], tau[i], f_ext=f[i]))
        assert np.array_equal(batched["id"][i], leg.inverse_dynamics(q[i], qd[i], qdd[i], model="simplified"))
        assert (kinetic[i], potential[i]) == leg.energy(q[i], qd[i])
    # Any memory layout: Fortran order, strided views, lists, integers.
    expected = leg.mass_matrix(np.ascontiguousarray(q))
    assert np.array_equal(leg.mass_matrix(np.asfortranarray(q)), expected)
    assert np.array_equal(leg.mass_matrix(np.ascontiguousarray(np.repeat(q, 2, axis=0))[::2]), expected)
    assert np.array_equal(leg.mass_matrix(q.tolist()), expected)
    assert np.array_equal(leg.gravity_torque([0, 1, 2]), leg.gravity_torque([0.0, 1.0, 2.0]))
    # A (3,) argument is used for every row of a batch.
    assert np.array_equal(leg.forward_dynamics(q, qd, tau[0]), np.array([leg.forward_dynamics(a, b, tau[0]) for a, b in zip(q, qd)]))


@pytest.mark.parametrize("model", ["full", "simplified"])
def test_large_batches_in_lanes_and_threads_equal_single_states(model):
    """From 4096 rows on, forward dynamics runs four states at a time in leg-dynamics'
    lanes on rayon's threads: every row is still, bit for bit, the single call's, the rows
    past the last full block of four included, and a non-finite value anywhere is named."""
    leg = make_leg(PARAMETER_SETS[5])
    n = 4096 + 4 * 50 + 3
    q, qd, tau, _, _ = random_states(np.random.default_rng(3), n)
    q[::97] *= 1e6  # some angles beyond the fast trigonometry's range
    batch = leg.forward_dynamics(q, qd, tau, model=model)
    for i in list(range(0, n, 61)) + list(range(n - 8, n)):
        assert np.array_equal(batch[i], leg.forward_dynamics(q[i], qd[i], tau[i], model=model)), i
    # Into a buffer: the same numbers, the buffer returned, nothing else allocated for them.
    out = np.full((n, 3), np.nan)
    assert leg.forward_dynamics(q, qd, tau, model=model, out=out) is out
    assert np.array_equal(out, batch)
    qdd = leg.inverse_dynamics(q, qd, batch, model=model, out=np.empty((n, 3)))
    np.testing.assert_allclose(qdd, tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())
    for row in (n - 1, 4097, 0):
        bad = qd.copy()
        bad[row, 1] = np.nan
        with pytest.raises(ql.ArgumentError, match=rf"^qd contains NaN or infinite values \(row {row}\)"):
            leg.forward_dynamics(q, bad, tau, model=model)


def test_out_must_be_the_results_array():
    leg = make_leg(PARAMETER_SETS[0])
    q = np.zeros((5, 3))
    for bad, kind, text in [
        (np.empty((4, 3)), ql.ArgumentError, "shape"), (np.empty((5, 3), dtype=np.float32), ql.ArgumentTypeError, "float64"),
        (np.empty((3, 5)).T, ql.ArgumentError, "contiguous"), ([[0.0] * 3] * 5, ql.ArgumentTypeError, "float64"),
        (np.empty(3), ql.ArgumentError, "shape"),
    ]:
        with pytest.raises(kind, match=f"^out .*{text}"):
            leg.forward_dynamics(q, q, q, out=bad)
    frozen = np.empty((5, 3))
    frozen.flags.writeable = False
    with pytest.raises(ql.ArgumentError, match="^out"):
        leg.inverse_dynamics(q, q, q, out=frozen)
    one = np.empty(3)
    assert leg.forward_dynamics(q[0], q[0], q[0], out=one) is one


def test_a_one_row_batch_broadcasts_as_numpy_would():
    leg = make_leg(PARAMETER_SETS[2])
    q, qd, tau, qdd, f = random_states(np.random.default_rng(5), 20)
    # (1, 3) beside (N, 3) is the (3,) row for every row, in any argument.
    expected = leg.forward_dynamics(q, qd, tau[0], f_ext=f[0])
    assert np.array_equal(leg.forward_dynamics(q, qd, tau[:1], f_ext=f[:1]), expected)
    assert np.array_equal(leg.forward_dynamics(q[:1], qd, tau, f_ext=f),
                          leg.forward_dynamics(q[0], qd, tau, f_ext=f))
    assert np.array_equal(leg.coriolis_matrix(q[:1], qd), leg.coriolis_matrix(q[0], qd))
    # A (1, 3) batch alone, or beside (3,) states, is a batch of one row.
    assert leg.mass_matrix(q[:1]).shape == (1, 3, 3)
    one = leg.inverse_dynamics(q[:1], qd[0], qdd[0])
    assert one.shape == (1, 3) and np.array_equal(one[0], leg.inverse_dynamics(q[0], qd[0], qdd[0]))
    # Batches of more rows must still agree.
    with pytest.raises(ql.ArgumentError, match="qd"):
        leg.coriolis_matrix(q[:5], qd[:2])


GOOD = np.zeros(3)


@pytest.mark.parametrize("name", CALLS)
@pytest.mark.parametrize("bad, reason", [
    (np.zeros(2), "shape"), (np.zeros((4, 2)), "shape"), (np.zeros((2, 3, 3)), "shape"),
    (np.array([0.0, np.nan, 0.0]), "NaN"), (np.array([np.inf, 0.0, 0.0]), "infinite"),
])
def test_bad_arrays_raise_value_error_naming_the_argument(name, bad, reason):
    for position, argument in enumerate(CALLS[name]):
        args = [GOOD] * len(CALLS[name])
        args[position] = bad
        with pytest.raises(ValueError, match=argument) as info:
            getattr(LEG, name)(*args)
        assert reason in str(info.value)


def test_mismatched_batches_and_bad_foot_force_and_model():
    with pytest.raises(ValueError, match="qd has 4 rows but q has 5"):
        LEG.coriolis_matrix(np.zeros((5, 3)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="f_ext"):
        LEG.forward_dynamics(GOOD, GOOD, GOOD, f_ext=np.array([np.nan, 0, 0]))
    for call in (LEG.forward_dynamics, LEG.inverse_dynamics):
        with pytest.raises(ValueError, match="model"):
            call(GOOD, GOOD, GOOD, model="approximate")


@pytest.mark.parametrize("keywords, named", [
    ({"m2": -0.9}, "m2"), ({"a2": 0.0}, "a2"), ({"d1": float("nan")}, "d1"),
    ({"inertia2": (-1e-4, 1e-3, 1e-3)}, "inertia2"), ({"r3": 0.2}, "r3"),
    ({"gravity": (0.0, float("inf"), 9.81)}, "gravity"), ({"viscous": (0.0, -1.0, 0.0)}, "viscous"),
])
def test_invalid_parameters_raise_value_error_naming_them(keywords, named):
    with pytest.raises(ValueError, match=named):
        ql.LegParams(**keywords)


def test_parameters_round_trip_and_default():
    p = ql.LegParams.paper_default()
    assert (p.m1 + p.m2 + p.m3) == pytest.approx(2.0)
    assert ql.LegParams(m2=1.1).m2 == 1.1 and ql.LegParams(m2=1.1).a2 == p.a2
    assert ql.Leg(p).params.inertia2 == p.inertia2
    with pytest.raises(TypeError):
        ql.LegParams(0.03)  # keywords only


def test_parameters_behave_like_python_values():
    import copy
    import pickle

    p = ql.LegParams(m2=1.1, torque_limit=(3.0, 9.0, 4.0))
    fields = p.to_dict()
    # Every field of the core's schema, once, in repr, attributes and the dict.
    assert len(fields) == 19 and fields["m2"] == 1.1 and fields["torque_limit"] == (3.0, 9.0, 4.0)
    assert all(f"{name}=" in repr(p) for name in fields)
    assert all(getattr(p, name) == value for name, value in fields.items())
    assert p == ql.LegParams(**fields) == ql.LegParams.from_dict(fields)
    assert p != ql.LegParams.paper_default()
    for twin in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p)):
        assert twin == p
    assert p.replace(m3=0.6) == ql.LegParams(m2=1.1, m3=0.6, torque_limit=(3.0, 9.0, 4.0))
    assert p.replace(m3=0.6).m2 == 1.1 and p.m3 == ql.LegParams.paper_default().m3
    leg = ql.Leg(p)
    assert pickle.loads(pickle.dumps(leg)) == leg and leg != ql.Leg(ql.LegParams.paper_default())
    assert np.array_equal(pickle.loads(pickle.dumps(leg)).mass_matrix(GOOD), leg.mass_matrix(GOOD))


def test_parameters_take_numpy_arrays_and_scalars():
    listed = ql.LegParams(m2=1.1, gravity=[0.0, 1.0, 9.7], torque_limit=[3.0, 9.0, 4.0])
    assert ql.LegParams(m2=1.1, gravity=np.array([0.0, 1.0, 9.7]),
                        torque_limit=np.array([3, 9, 4])) == listed
    assert ql.LegParams(m2=np.float64(1.1), gravity=np.array([0.0, 1.0, 9.7]), torque_limit=(3.0, 9.0, 4.0)) == listed
    assert ql.LegParams.paper_default().replace(m2=np.float64(1.1), gravity=np.array([0.0, 1.0, 9.7]),
                                                torque_limit=np.arange(3.0, 10.0, 3.0)[[0, 2, 1]] - [0, 0, 2]) == listed


@pytest.mark.parametrize("keywords, named", [
    ({"mass2": 1.0}, "mass2"), ({"m2": "heavy"}, "m2"), ({"gravity": (0.0, 9.81)}, "gravity"),
    ({"inertia1": [1e-4, 1e-4, 1e-4, 1e-4]}, "inertia1"), ({"torque_limit": "big"}, "torque_limit"),
    ({"gravity": np.zeros((2, 3))}, "gravity"), ({"gravity": np.array([0, 1j, 9.8])}, "gravity"),
    ({"m2": np.complex128(1 + 1j)}, "m2"), ({"inertia1": np.ones(4) * 1e-4}, "inertia1"),
])
def test_malformed_parameters_raise_value_error_naming_them(keywords, named):
    with pytest.raises(ValueError, match=named):
        ql.LegParams(**keywords)
    with pytest.raises(ValueError, match=named):
        ql.LegParams.paper_default().replace(**keywords)
