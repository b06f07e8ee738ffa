"""The model files (docs/model.md §20) loaded by the tools they are for: Pinocchio's URDF
parser and MuJoCo's MJCF compiler must give the project's D(q), C(q, q̇) q̇, G(q) and foot
positions, for the leg (the paper's and random ones) and for the quadruped on its four legs."""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql

# Skipped, not an error, without them: the reference generator imports Pinocchio.
pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "pinocchio"))
import generate_reference as pinref  # noqa: E402

RNG = np.random.default_rng(11)
LEGS = [ql.LegParams.paper_default()] + [ql.LegParams(**pinref.random_params(RNG, level=i % 2 == 0)) for i in range(5)]


def rel(a, b):
    return np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), 1e-300)


def states(rng, params, n):
    lower, upper = np.array(params.joint_lower), np.array(params.joint_upper)
    return rng.uniform(lower, upper, (n, 3)), rng.uniform(-5, 5, (n, 3))


def pinocchio_from_urdf(urdf, gravity, armature, free=False):
    model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer()) if free else pin.buildModelFromXML(urdf)
    model.gravity.linear = np.asarray(gravity, dtype=float)
    offset = model.nv - len(armature)
    model.armature[offset:] = armature
    return model, model.createData()


@pytest.mark.parametrize("index", range(len(LEGS)))
def test_the_leg_urdf_in_pinocchio_is_the_leg(index):
    params = LEGS[index]
    leg = ql.Leg(params)
    model, data = pinocchio_from_urdf(ql.to_urdf(leg), params.gravity, params.armature)
    assert model.nq == 3 and [model.names[i] for i in range(1, 4)] == ["hip_yaw", "hip_pitch", "knee"]
    # The file's limits, damping and friction are the parameters'.
    assert np.allclose(model.lowerPositionLimit, params.joint_lower) and np.allclose(model.upperPositionLimit, params.joint_upper)
    assert np.allclose(model.damping, params.viscous) and np.allclose(model.friction, params.coulomb)
    foot = model.getFrameId("foot")
    for q, qd in zip(*states(np.random.default_rng(index), params, 20)):
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        assert rel(leg.mass_matrix(q), mass) <= 1e-12
        assert rel(leg.coriolis_matrix(q, qd), pin.computeCoriolisMatrix(model, data, q, qd)) <= 1e-12
        assert rel(leg.gravity_torque(q), pin.computeGeneralizedGravity(model, data, q)) <= 1e-12
        pin.framesForwardKinematics(model, data, q)
        assert rel(leg.forward_kinematics(q), data.oMf[foot].translation) <= 1e-12


@pytest.mark.parametrize("index", range(len(LEGS)))
def test_the_leg_mjcf_in_mujoco_is_the_leg(index):
    params = LEGS[index]
    leg = ql.Leg(params)
    model = mujoco.MjModel.from_xml_string(ql.to_mjcf(leg))
    data = mujoco.MjData(model)
    assert model.nq == 3 and model.nu == 3
    assert np.allclose(model.dof_armature, params.armature) and np.allclose(model.dof_damping, params.viscous)
    assert np.allclose(model.jnt_range, np.column_stack([params.joint_lower, params.joint_upper]))
    limits = np.array(params.torque_limit)
    finite = np.isfinite(limits)
    assert np.array_equal(model.actuator_ctrllimited.astype(bool), finite)
    assert np.allclose(model.actuator_ctrlrange[finite, 1], limits[finite])
    for q, qd in zip(*states(np.random.default_rng(50 + index), params, 20)):
        data.qpos[:], data.qvel[:] = q, qd
        mujoco.mj_forward(model, data)
        full = np.zeros((3, 3))
        mujoco.mj_fullM(model, data, full)
        assert rel(leg.mass_matrix(q), full) <= 1e-9
        bias = leg.coriolis_matrix(q, qd) @ qd + leg.gravity_torque(q)
        assert rel(bias, data.qfrc_bias) <= 1e-9
        assert rel(leg.forward_kinematics(q), data.site("foot").xpos) <= 1e-9


def quadrupeds():
    """The preset, and one with a random leg, platform and mountings (and gravity along z_W,
    as the quadruped's model has it)."""
    rng = np.random.default_rng(3)
    preset = ql.QuadrupedParams.preset()
    leg = ql.LegParams(**pinref.random_params(rng, level=True)).replace(
        joint_lower=preset.leg.joint_lower, joint_upper=preset.leg.joint_upper, torque_limit=[2.0, 8.0, 4.0])
    other = ql.QuadrupedParams(leg=leg, side=0.27, thickness=0.04, body_mass=6.5,
                               mounting_yaw=[0.6, -0.7, 2.4, -2.5], nominal_stance=preset.nominal_stance)
    return [ql.Quadruped(preset), ql.Quadruped(other)]


def per_leg_model(quad, leg_index, body_rpy=(0.0, 0.0, 0.0)):
    """Leg `leg_index` with its hip held, under the gravity its hip frame sees."""
    g = quad.gravity_in_hip(np.asarray(body_rpy, dtype=float))[leg_index]
    return ql.Leg(quad.params.leg.replace(gravity=g.tolist()))


@pytest.mark.parametrize("index", range(2))
def test_the_quadruped_urdf_in_pinocchio_holds_the_four_legs(index):
    quad = quadrupeds()[index]
    p = quad.params
    model, data = pinocchio_from_urdf(ql.to_urdf(quad), p.gravity, np.tile(p.leg.armature, 4))
    assert model.nq == 12
    legs = [per_leg_model(quad, i) for i in range(4)]
    rng = np.random.default_rng(20 + index)
    hips = quad.hip_positions()
    # Pinocchio orders the joints its own way: where each of the project's twelve goes.
    order = [model.joints[model.getJointId(f"{leg}_{j}")].idx_q
             for leg in quad.leg_names() for j in ("hip_yaw", "hip_pitch", "knee")]
    assert sorted(order) == list(range(12))
    for _ in range(10):
        ours, ours_d = (a.ravel() for a in states(rng, p.leg, 4))
        q, qd = np.empty(12), np.empty(12)
        q[order], qd[order] = ours, ours_d
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        coriolis = pin.computeCoriolisMatrix(model, data, q, qd)
        gravity = pin.computeGeneralizedGravity(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        feet = quad.feet_in_world(np.zeros(3), np.zeros(3), ours.reshape(4, 3))
        for i, (leg, name) in enumerate(zip(legs, quad.leg_names())):
            mine, block = slice(3 * i, 3 * i + 3), order[3 * i:3 * i + 3]
            others = [k for k in range(12) if k not in block]
            # A fixed body: the legs do not couple, and each is the project's leg.
            assert rel(mass[np.ix_(block, block)], leg.mass_matrix(ours[mine])) <= 1e-12
            assert np.allclose(mass[np.ix_(block, others)], 0.0, atol=1e-15)
            assert rel(coriolis[np.ix_(block, block)], leg.coriolis_matrix(ours[mine], ours_d[mine])) <= 1e-12
            assert rel(gravity[block], leg.gravity_torque(ours[mine])) <= 1e-12
            assert rel(data.oMf[model.getFrameId(f"{name}_foot")].translation, feet[i]) <= 1e-12
            assert np.allclose(data.oMi[model.getJointId(f"{name}_hip_yaw")].translation, hips[i])


@pytest.mark.parametrize("index", range(2))
def test_the_quadruped_urdf_under_a_tilted_body_turns_gravity_into_each_hip(index):
    # The body held rolled, pitched and turned: gravity in B is R_WBᵀ g_W (R_WB = Rz Ry Rx,
    # Pinocchio's rpyToMatrix), and each leg's gravity torque is that of its hip's gravity.
    quad = quadrupeds()[index]
    p = quad.params
    model, data = pinocchio_from_urdf(ql.to_urdf(quad), p.gravity, np.tile(p.leg.armature, 4))
    order = [model.joints[model.getJointId(f"{leg}_{j}")].idx_q
             for leg in quad.leg_names() for j in ("hip_yaw", "hip_pitch", "knee")]
    rng = np.random.default_rng(60 + index)
    for rpy in ([0.3, 0.0, 0.0], [0.0, -0.25, 0.0], [0.2, -0.15, 0.8]):
        r_wb = pin.rpy.rpyToMatrix(*rpy)
        model.gravity.linear = r_wb.T @ np.asarray(p.gravity)
        legs = [per_leg_model(quad, i, rpy) for i in range(4)]
        for _ in range(5):
            ours = states(rng, p.leg, 4)[0].ravel()
            q = np.empty(12)
            q[order] = ours
            gravity = pin.computeGeneralizedGravity(model, data, q)
            for i, leg in enumerate(legs):
                assert rel(gravity[order[3 * i:3 * i + 3]], leg.gravity_torque(ours[3 * i:3 * i + 3])) <= 1e-12


@pytest.mark.parametrize("index", range(2))
def test_the_quadruped_mjcf_in_mujoco_stands_on_its_feet(index):
    quad = quadrupeds()[index]
    p = quad.params
    model = mujoco.MjModel.from_xml_string(ql.to_mjcf(quad))
    data = mujoco.MjData(model)
    assert (model.nq, model.nv, model.nu) == (19, 18, 12)
    total = p.body_mass + 4 * (p.leg.m1 + p.leg.m2 + p.leg.m3)
    assert math.isclose(np.sum(model.body_mass), total, rel_tol=1e-12)
    # The keyframe: the nominal stance, every foot on the ground (z_W = 0).
    mujoco.mj_resetDataKeyframe(model, data, model.key("stance").id)
    mujoco.mj_forward(model, data)
    for name in quad.leg_names():
        assert abs(data.site(f"{name}_foot").xpos[2]) <= 1e-12
    body_position = data.qpos[:3].copy()
    assert np.allclose(quad.nominal_feet(body_position, np.zeros(3)),
                       [data.site(f"{n}_foot").xpos for n in quad.leg_names()], atol=1e-12)
    legs = [per_leg_model(quad, i) for i in range(4)]
    rng = np.random.default_rng(40 + index)
    for _ in range(10):
        q, qd = (a.ravel() for a in states(rng, p.leg, 4))
        data.qpos[:3], data.qpos[3:7], data.qpos[7:] = body_position, [1, 0, 0, 0], q
        data.qvel[:] = 0.0
        data.qvel[6:] = qd
        mujoco.mj_forward(model, data)
        full = np.zeros((18, 18))
        mujoco.mj_fullM(model, data, full)
        for i, leg in enumerate(legs):
            block = slice(6 + 3 * i, 9 + 3 * i)
            # With the body at rest, each leg's rows are its own dynamics with the hip held.
            assert rel(full[block, block], leg.mass_matrix(q[3 * i:3 * i + 3])) <= 1e-9
            bias = leg.coriolis_matrix(q[3 * i:3 * i + 3], qd[3 * i:3 * i + 3]) @ qd[3 * i:3 * i + 3] \
                + leg.gravity_torque(q[3 * i:3 * i + 3])
            assert rel(data.qfrc_bias[block], bias) <= 1e-9


def test_the_files_are_well_formed_and_name_every_joint():
    quad = quadrupeds()[0]
    for text in (ql.to_urdf(quad), ql.to_mjcf(quad), ql.to_urdf(quad.leg), ql.to_mjcf(quad.leg)):
        ET.fromstring(text)
    joints = {j.get("name") for j in ET.fromstring(ql.to_urdf(quad)).iter("joint") if j.get("type") == "revolute"}
    assert joints == {f"{leg}_{j}" for leg in quad.leg_names() for j in ("hip_yaw", "hip_pitch", "knee")}
    with pytest.raises(ql.ArgumentTypeError, match="model"):
        ql.to_mjcf(quad.params)
    with pytest.raises(ql.ArgumentTypeError, match="model"):
        ql.to_urdf("leg")
