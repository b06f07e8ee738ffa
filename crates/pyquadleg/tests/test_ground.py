"""Ground contact from Python: ``simulate(..., ground=...)`` against MuJoCo's contact on the
same leg, and its bad input."""

import numpy as np
import pytest

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
KP, KD = np.array([30.0, 30.0, 10.0]), np.array([0.7, 0.7, 0.12])
# From a pose with the foot 19 mm above the ground to one that asks for it 5 mm below.
Q0, Q_DES = np.radians([0.0, 20.0, 90.0]), np.radians([0.0, 30.0, 60.0])
DEPTH = 0.165


def step_down(duration=2.0, **ground):
    return ql.simulate(LEG, Q0, Q_DES, duration, KP, KD, controller="pd_gravity",
                       ground={"depth": DEPTH, **ground})


def test_the_leg_lands_and_presses_with_the_springs_force():
    run = step_down()
    assert run.contact_force.shape == run.q.shape
    assert np.array_equal(run.contact_force[0], np.zeros(3))  # in the air at first
    foot = LEG.forward_kinematics(run.q[-1])
    sink = foot[2] - DEPTH
    force = run.contact_force[-1]
    assert 0 < sink < 1e-3
    # At rest: the spring's force along the normal, and friction only from the creep.
    assert force[2] == pytest.approx(-1e5 * sink, rel=1e-3)
    assert abs(force[0]) < 0.05 * -force[2]
    assert ql.simulate(LEG, Q0, Q_DES, 0.1, KP, KD).contact_force is None


def test_the_contact_force_at_rest_is_mujocos():
    """The same leg (its MJCF), the same PD with gravity compensation at 1 kHz, on a
    frictionless plane in MuJoCo (its soft contact, time constant 2 ms): the foot comes to
    rest on the ground with the same force within 2 % and the same place within 0.1 mm.
    Friction is left out because leg-sim's is regularised and creeps where MuJoCo's sticks."""
    mujoco = pytest.importorskip("mujoco")
    run = step_down(friction=0.0)
    radius = 0.005  # the MJCF's foot sphere: its surface, not its centre, touches
    xml = ql.to_mjcf(LEG).replace('timestep="0.001"', 'timestep="0.0001"')
    xml = xml.replace("<worldbody>", (
        '<worldbody>\n    <geom name="ground" type="plane" size="1 1 0.01" '
        f'pos="0 0 {DEPTH + radius}" quat="0 1 0 0" condim="1" solref="0.002 1"/>'))
    xml = xml.replace('<geom name="foot" type="sphere"', '<geom name="foot" type="sphere" condim="1"')
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = Q0
    mujoco.mj_forward(model, data)
    substeps = round(1e-3 / model.opt.timestep)
    for _ in range(len(run.t) - 1):
        q, qd = data.qpos.copy(), data.qvel.copy()
        data.ctrl[:] = KP * (Q_DES - q) - KD * qd + LEG.gravity_torque(q)
        for _ in range(substeps):
            mujoco.mj_step(model, data)
    assert data.ncon == 1
    local = np.zeros(6)
    mujoco.mj_contactForce(model, data, 0, local)
    measured = data.contact[0].frame.reshape(3, 3).T @ local[:3]  # in the world frame, H
    expected = run.contact_force[-1]
    assert measured[2] == pytest.approx(expected[2], rel=0.02)
    assert np.linalg.norm(LEG.forward_kinematics(data.qpos) - LEG.forward_kinematics(run.q[-1])) < 1e-4


@pytest.mark.parametrize("ground, message", [
    ({}, "ground: missing field `depth`"),
    ({"depth": "low"}, "ground.depth"),
    ({"depth": 0.1, "stiffness": -1.0}, "ground.stiffness must be positive"),
    ({"depth": 0.1, "damping": np.nan}, "ground.damping must be non-negative"),
    ({"depth": 0.1, "friction": -0.1}, "ground.friction"),
    ({"depth": 0.1, "slip_speed": 0.0}, "ground.slip_speed"),
    ({"depth": 0.1, "normal": [0.0, 0.0, 0.0]}, "ground.normal must be a finite, non-zero vector"),
    ({"depth": 0.1, "normal": [0.0, 1.0]}, "ground.normal"),
    ({"depth": 0.1, "mu": 0.5}, "unknown field `mu`"),
    ({"depth": 1j}, "ground.depth: must be a real number"),
    (0.165, "ground"),
])
def test_bad_ground_is_a_value_error_naming_it(ground, message):
    with pytest.raises(ql.ArgumentError, match=message.replace("(", r"\(")) as error:
        ql.simulate(LEG, Q0, Q_DES, 0.01, KP, KD, ground=ground)
    assert error.value.argument == "ground"
