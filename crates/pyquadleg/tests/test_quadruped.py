"""Inverse kinematics and the quadruped from Python: checked by Pinocchio's forward kinematics
of the returned angles and by its roll-pitch-yaw rotations, single states against batches,
and errors that name the argument, the leg and the joint."""

import math
import pickle
import sys
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql

# Skipped, not an error, without them: the reference generator imports Pinocchio.
pin = pytest.importorskip("pinocchio")
# One Pinocchio model of the leg (docs/model.md §3) for the whole project: the reference generator's.
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "pinocchio"))
import generate_reference as pinref  # noqa: E402

QP = ql.QuadrupedParams.preset()
QUAD = ql.Quadruped(QP)
LEG = ql.Leg(QP.leg)
STANDING = ([0.0, 0.0, -0.11], [0.0, 0.0, 0.0])
DEG = math.pi / 180.0


def pinocchio_leg(params):
    model = pinref.build_model(params.to_dict())
    return model, model.createData(), model.getFrameId("foot")


def pinocchio_feet(params, q):
    """The foot in H at each row of `q`, by Pinocchio's forward kinematics."""
    model, data, foot = pinocchio_leg(params)
    out = []
    for row in np.atleast_2d(q):
        pin.forwardKinematics(model, data, np.asarray(row, dtype=float))
        pin.updateFramePlacements(model, data)
        out.append(data.oMf[foot].translation.copy())
    return np.array(out)


def in_limits(rng, params, n):
    lo, hi = np.array(params.joint_lower), np.array(params.joint_upper)
    return rng.uniform(lo, hi, (n, 3))


def away_from_singularities(params, q, rho_min=1e-3, s3_min=1e-3):
    rho = params.a2 * np.cos(q[:, 1]) + params.a3 * np.cos(q[:, 1] + q[:, 2])
    return (np.abs(rho) > rho_min) & (np.abs(np.sin(q[:, 2])) > s3_min)


def test_inverse_kinematics_is_checked_by_pinocchio_forward_kinematics():
    rng = np.random.default_rng(11)
    q = in_limits(rng, QP.leg, 5000)
    feet = pinocchio_feet(QP.leg, q)
    solved = LEG.inverse_kinematics(feet)
    assert solved.shape == (5000, 3)
    # Pinocchio puts the feet of the returned angles on the targets ...
    assert np.max(np.abs(pinocchio_feet(QP.leg, solved) - feet)) < 1e-12
    # ... and, away from the yaw axis and the knee's extension, gives back the angles.
    keep = away_from_singularities(QP.leg, q)
    assert keep.sum() > 4000
    assert np.max(np.abs(solved[keep] - q[keep])) < 1e-9
    # Within the limits.
    assert np.all(solved >= np.array(QP.leg.joint_lower)) and np.all(solved <= np.array(QP.leg.joint_upper))


def test_the_negative_knee_branch_against_pinocchio():
    params = ql.LegParams.paper_default()
    leg = ql.Leg(params)
    rng = np.random.default_rng(12)
    q = np.column_stack([rng.uniform(-1.5, 1.5, 2000), rng.uniform(-3.0, 3.0, 2000), rng.uniform(-3.0, -0.01, 2000)])
    feet = pinocchio_feet(params, q)
    solved = leg.inverse_kinematics(feet, knee="negative")
    assert np.all(solved[:, 2] <= 0.0)
    assert np.max(np.abs(pinocchio_feet(params, solved) - feet)) < 1e-12
    keep = away_from_singularities(params, q)
    assert np.max(np.abs(solved[keep] - q[keep])) < 1e-9
    positive = leg.inverse_kinematics(feet, knee="positive")
    assert np.array_equal(positive, leg.inverse_kinematics(feet))
    assert np.all(positive[:, 2] >= 0.0)


def test_single_states_and_batches_agree():
    rng = np.random.default_rng(13)
    feet = pinocchio_feet(QP.leg, in_limits(rng, QP.leg, 50))
    batch = LEG.inverse_kinematics(feet)
    for i in range(50):
        single = LEG.inverse_kinematics(feet[i])
        assert single.shape == (3,)
        assert np.array_equal(single, batch[i])
    assert LEG.inverse_kinematics(feet[:0]).shape == (0, 3)


def test_inverse_kinematics_errors_name_the_argument_the_row_and_the_joint():
    good = LEG.forward_kinematics([0.0, 0.0, 90 * DEG])
    behind_too_far_up = LEG.forward_kinematics(np.array([0.0, 100 * DEG, 30 * DEG]))
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics(np.array([good, good, behind_too_far_up]))
    assert info.value.argument == "p"
    assert str(info.value).startswith("p row 2") and "q2 (joint 1)" in str(info.value), str(info.value)
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics([0.5, 0.0, 0.0])
    assert info.value.argument == "p" and "unreachable" in str(info.value), str(info.value)
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics(good, knee="sideways")
    assert info.value.argument == "knee"
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics([[0.1, 0.0]])
    assert info.value.argument == "p"
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics([np.nan, 0.0, 0.1])
    assert info.value.argument == "p"
    # The negative knee is beyond the preset's knee limits [0°, 150°].
    with pytest.raises(ql.ArgumentError) as info:
        LEG.inverse_kinematics(good, knee="negative")
    assert "q3 (joint 2)" in str(info.value)


def test_preset_parameters():
    assert (QP.side, QP.thickness, QP.body_mass) == (0.30, 0.05, 5.0)
    assert isinstance(QP.leg, ql.LegParams)
    assert QP.leg.torque_limit == (3.0, 9.0, 4.0)
    assert np.allclose(np.degrees(QP.leg.joint_lower), [-60, -90, 0])
    assert np.allclose(np.degrees(QP.leg.joint_upper), [60, 90, 150])
    assert np.allclose(np.degrees(QP.mounting_yaw), [45, -45, 135, -135])
    assert QP.joint_speed_limit == (2 * math.pi,) * 3
    assert (QP.mu, QP.normal_min, QP.normal_max) == (0.5, 1.0, 100.0)
    assert QP.nominal_stance == (0.0, 0.0, math.pi / 2)
    assert QP.gravity == (0.0, 0.0, 9.81)
    assert repr(QP).startswith("QuadrupedParams(leg=LegParams(")
    assert pickle.loads(pickle.dumps(QP)) == QP
    assert pickle.loads(pickle.dumps(QUAD)) == QUAD
    assert ql.QuadrupedParams(mu=0.8).mu == 0.8
    assert ql.QuadrupedParams(mu=0.8) != QP


@pytest.mark.parametrize("keywords, argument", [
    ({"mu": -1.0}, "mu"), ({"side": 0.0}, "side"), ({"body_mass": -2}, "body_mass"),
    ({"normal_max": 0.5}, "normal_max"), ({"nominal_stance": [0.0, 0.0, 3.0]}, "nominal_stance"),
    ({"mounting_yaw": [0.0, 1.0, 2.0]}, "mounting_yaw"), ({"mounting_yaw": [0.0, 1.0, 2.0, np.nan]}, "mounting_yaw"),
    ({"joint_speed_limit": [1.0, 0.0, 1.0]}, "joint_speed_limit"), ({"leg": ql.LegParams()}, None),
    ({"mu": "high"}, "mu"), ({"leg": 3}, "leg"),
])
def test_invalid_parameters_name_the_field(keywords, argument):
    if argument is None:  # a valid leg: accepted
        ql.QuadrupedParams(**keywords)
        return
    with pytest.raises((ql.ArgumentError, ql.ArgumentTypeError)) as info:
        ql.QuadrupedParams(**keywords)
    assert info.value.argument == argument and str(info.value).startswith(argument), str(info.value)


def test_hips_at_the_corners_and_the_nominal_stance_on_the_ground():
    hips = QUAD.hip_positions()
    assert QUAD.leg_names() == ("FR", "FL", "HR", "HL")
    assert np.array_equal(hips, [[0.15, 0.15, 0], [0.15, -0.15, 0], [-0.15, 0.15, 0], [-0.15, -0.15, 0]])
    feet = QUAD.nominal_feet(*STANDING)
    outward = hips / np.linalg.norm(hips, axis=1, keepdims=True)
    assert np.max(np.abs(feet[:, 2])) < 1e-15
    assert np.max(np.abs(feet - (hips + QP.leg.a2 * outward))) < 1e-15
    q = QUAD.stance_ik(*STANDING, feet)
    assert np.max(np.abs(q - [0.0, 0.0, math.pi / 2])) < 1e-12


def test_stance_ik_against_pinocchio_and_its_rotations():
    rng = np.random.default_rng(14)
    planted = QUAD.nominal_feet(*STANDING)
    hips = QUAD.hip_positions()
    checked = 0
    for _ in range(200):
        position = np.array([0.0, 0.0, -0.11]) + rng.uniform(-0.01, 0.01, 3)
        rpy = rng.uniform(-0.1, 0.1, 3)
        feet = planted + rng.uniform(-0.01, 0.01, (4, 3))
        q = QUAD.stance_ik(position, rpy, feet)
        rotation = pin.rpy.rpyToMatrix(*rpy)  # Rz(yaw) Ry(pitch) Rx(roll), W <- B
        for i in range(4):
            mounting = pin.rpy.rpyToMatrix(0.0, 0.0, QP.mounting_yaw[i])
            foot_h = pinocchio_feet(QP.leg, q[i])[0]
            foot_w = position + rotation @ (hips[i] + mounting @ foot_h)
            assert np.max(np.abs(foot_w - feet[i])) < 1e-12
        assert np.allclose(QUAD.feet_in_world(position, rpy, q), feet, atol=1e-12, rtol=0)
        checked += 1
    assert checked == 200


def test_a_stance_error_names_the_leg_and_the_joint():
    feet = QUAD.nominal_feet(*STANDING)
    q = np.tile([0.0, 0.0, math.pi / 2], (4, 1))
    q[0] = [70 * DEG, 0.0, math.pi / 2]  # FR turned 10° beyond its yaw limit
    q[3] = [0.0, 0.0, 160 * DEG]  # HL's knee 10° beyond its limit: FR is found first
    target = QUAD.feet_in_world(*STANDING, q)
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.stance_ik(*STANDING, target)
    assert info.value.argument == "feet"
    assert "leg FR" in str(info.value) and "q1 (joint 0)" in str(info.value), str(info.value)
    target[0] = feet[0]
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.stance_ik(*STANDING, target)
    assert "leg HL" in str(info.value) and "q3 (joint 2)" in str(info.value), str(info.value)
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.stance_ik(*STANDING, feet[:3])
    assert info.value.argument == "feet"
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.stance_ik([0.0, 0.0], STANDING[1], feet)
    assert info.value.argument == "body_position"
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.stance_ik(STANDING[0], [0.0, np.inf, 0.0], feet)
    assert info.value.argument == "body_rpy"


def test_gravity_in_the_hips_of_a_body_pitched_nose_down():
    # Nose down by 0.25 rad (a negative pitch, z down): gravity pulls the body forward with
    # g sin 0.25, which the front legs see along +x_H (outward) and the hind legs along -x_H.
    g = QUAD.gravity_in_hip([0.0, -0.25, 0.0])
    assert np.allclose(np.linalg.norm(g, axis=1), 9.81, rtol=1e-15)
    forward = 9.81 * math.sin(0.25)
    psi = np.array(QP.mounting_yaw)
    expected = np.column_stack([forward * np.cos(psi), -forward * np.sin(psi), np.full(4, 9.81 * math.cos(0.25))])
    assert np.max(np.abs(g - expected)) < 1e-14
    assert np.array_equal(QUAD.gravity_in_hip([0.0, 0.0, 0.0]), np.tile([0.0, 0.0, 9.81], (4, 1)))
