"""The quadruped co-simulated in MuJoCo (examples/python/mujoco_quadruped.py): quadleg's
force distribution and torques every 1 ms, MuJoCo's floating base and contacts."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def cosim():
    pytest.importorskip("mujoco")
    spec = importlib.util.spec_from_file_location("mujoco_quadruped", ROOT / "examples/python/mujoco_quadruped.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def window(run, start, end=None):
    end = run["t"][-1] + 1 if end is None else end
    return (run["t"] >= start) & (run["t"] < end)


def body_error(run):
    return np.abs(run["position"] - run["desired"]).max(axis=1)


def within_plan(cosim, run, share=0.05):
    """Whether every stance foot carries its planned force within ``share`` of a standing
    foot's load on every steady tick (not in the 50 ms after a lift-off or touch-down)."""
    calm = cosim.steady(run)
    down = run["stance"].astype(bool)
    return cosim.force_error(run)[calm][down[calm]].max() < share


def test_standing_holds_the_body_and_the_planned_forces(cosim):
    run = cosim.cosimulate("stand")
    settled = window(run, 0.2)
    assert body_error(run)[settled].max() < 5e-3
    assert np.abs(run["rpy"][settled]).max() < 1e-3
    # Every foot carries what the distribution planned, within 5 % of a standing foot's load.
    assert cosim.force_error(run)[settled].max() < 0.05
    weight = -run["measured"][-1, :, 2].sum()
    assert weight == pytest.approx(13.0 * 9.81, rel=1e-3)  # the robot's 13 kg


def test_shifting_the_body_tracks_its_path_with_the_planned_forces(cosim):
    """Along a ±3 cm figure of eight through the static workspace the body stays within
    5 mm of its path and level, and each foot pushes with its planned force within 5 %:
    the stance legs apply their statics and nothing else, and the attitude is held through
    the plan's moment, not by joint stiffness that would add forces of its own."""
    run = cosim.cosimulate("shift")
    moving = window(run, 0.2)
    assert body_error(run)[moving].max() < 5e-3
    assert np.abs(run["rpy"][moving]).max() < 1e-2
    assert cosim.force_error(run)[moving].max() < 0.05
    # The forces do move: each foot's planned normal force swings by more than 20 %.
    share = -run["planned"][0, :, 2].sum() / 4.0
    swing = np.ptp(run["planned"][moving, :, 2], axis=0) / share
    assert (swing > 0.2).all(), swing


def test_a_tripod_lifts_the_fourth_foot(cosim):
    run = cosim.cosimulate("tripod")
    assert run["feasible"].all()
    lifted = window(run, 1.6)
    stance = run["stance"][lifted].astype(bool)
    assert not stance[:, 1].any() and stance[:, [0, 2, 3]].all()
    # FL is off the ground and the three others carry the robot, as planned within 5 %: on
    # three feet the forces are determined by the weight at the centre of mass, which the
    # plan places with the legs' links where they are.
    assert np.abs(run["measured"][lifted, 1]).max() == 0.0
    assert within_plan(cosim, run)
    assert body_error(run)[window(run, 0.2)].max() < 5e-3


def test_stepping_in_place_lifts_each_leg_in_turn(cosim):
    run = cosim.cosimulate("step")
    assert run["feasible"].all()
    assert body_error(run)[window(run, 0.2)].max() < 5e-3
    # FL, HR, FR, HL: each one's foot off the ground in the middle of its swing, and only then.
    for k, leg in enumerate([1, 2, 0, 3]):
        swing = window(run, 1.6 * k + 0.85, 1.6 * k + 1.15)
        assert np.abs(run["measured"][swing, leg]).max() == 0.0, leg
        others = [i for i in range(4) if i != leg]
        assert (-run["measured"][swing][:, others, 2] > 5.0).all(), leg
    # Between contact changes the feet carry the plan within 5 %; at a touch-down the foot
    # lands with its swing's tracking speed and the contact answers with an impact.
    assert within_plan(cosim, run)


def test_the_figure_is_drawn(cosim, tmp_path):
    pytest.importorskip("matplotlib")
    run = cosim.cosimulate("stand")
    path = tmp_path / "forces.png"
    cosim.plot(run, str(path))
    assert path.stat().st_size > 20_000
