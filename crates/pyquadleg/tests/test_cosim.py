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


def test_standing_holds_the_body_and_the_planned_forces(cosim):
    run = cosim.cosimulate("stand")
    settled = window(run, 0.2)
    error = np.abs(run["position"] - run["desired"]).max(axis=1)
    assert error[settled].max() < 5e-3
    # Every foot carries what the distribution planned, within 5 % of a standing foot's load.
    assert cosim.force_error(run)[settled].max() < 0.05
    weight = -run["measured"][-1, :, 2].sum()
    assert weight == pytest.approx(13.0 * 9.81, rel=1e-3)  # the robot's 13 kg


def test_shifting_the_body_tracks_its_path(cosim):
    """Along a ±3 cm figure of eight through the static workspace the body stays within
    5 mm of its path. The feet's forces follow the plan's shape but not within 5 %: with
    four feet the distribution is statically indeterminate, and the joints' damping and
    stiffness add internal forces the least-norm plan does not have (about 12 % here)."""
    run = cosim.cosimulate("shift")
    moving = window(run, 0.2)
    error = np.abs(run["position"] - run["desired"]).max(axis=1)
    assert error[moving].max() < 5e-3
    assert cosim.force_error(run)[moving].max() < 0.2
    # The plan and the measurement rise and fall together on every foot.
    for k in range(4):
        assert np.corrcoef(run["planned"][moving, k, 2], run["measured"][moving, k, 2])[0, 1] > 0.95


def test_a_tripod_lifts_the_fourth_foot(cosim):
    run = cosim.cosimulate("tripod")
    assert run["feasible"].all()
    lifted = window(run, 1.6)
    stance = run["stance"][lifted].astype(bool)
    assert not stance[:, 1].any() and stance[:, [0, 2, 3]].all()
    # FL is off the ground and the three others carry the robot, as planned within 10 %
    # (the plan puts the whole weight at the body's origin, while the legs' 8 kg move the
    # centre of mass with them: about 5 % of a foot's load).
    assert np.abs(run["measured"][lifted, 1]).max() == 0.0
    late = window(run, 2.0)
    assert cosim.force_error(run)[late][:, [0, 2, 3]].max() < 0.1
    error = np.abs(run["position"] - run["desired"]).max(axis=1)
    assert error[window(run, 0.2)].max() < 5e-3


def test_stepping_in_place_lifts_each_leg_in_turn(cosim):
    run = cosim.cosimulate("step")
    assert run["feasible"].all()
    error = np.abs(run["position"] - run["desired"]).max(axis=1)
    assert error[window(run, 0.2)].max() < 5e-3
    # FL, HR, FR, HL: each one's foot off the ground in the middle of its swing, and only then.
    for k, leg in enumerate([1, 2, 0, 3]):
        swing = window(run, 1.6 * k + 0.85, 1.6 * k + 1.15)
        assert np.abs(run["measured"][swing, leg]).max() == 0.0, leg
        others = [i for i in range(4) if i != leg]
        assert (-run["measured"][swing][:, others, 2] > 5.0).all(), leg


def test_the_figure_is_drawn(cosim, tmp_path):
    pytest.importorskip("matplotlib")
    run = cosim.cosimulate("stand")
    path = tmp_path / "forces.png"
    cosim.plot(run, str(path))
    assert path.stat().st_size > 20_000
