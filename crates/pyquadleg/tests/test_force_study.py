"""The force-control study from Python, its stance part checked in MuJoCo: the same leg,
the same impedance law, Table 1's loads on a ground with real (sticking) friction."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def study():
    return ql.force_study()


def test_the_study_has_every_part(study):
    result, markdown = study
    assert [s["model"] for s in result["swing"]] == ["full", "simplified"]
    assert len(result["stance"]) == 5 and len(result["envelope"]) > 100
    assert markdown.startswith("# Force control at the foot")
    assert isinstance(result, ql.ForceStudy) and isinstance(result.stance[0], ql.StanceResult)
    assert result["swing"][1]["model"] == result.swing[1].model == "simplified"
    json.dumps(result.to_dict())  # plain Python values
    assert ql.ForceStudy.from_dict(result.to_dict()) == result
    # A leg of one's own: heavier links, larger errors of the simplified model.
    heavy = ql.Leg(ql.LegParams(m2=1.8, m3=1.0))
    heavy_result, _ = ql.force_study(heavy)
    assert (heavy_result["stance"][0]["simplified_error_pct"]
            > 1.5 * result["stance"][0]["simplified_error_pct"])
    with pytest.raises(TypeError, match="leg"):
        ql.force_study("paper")


def test_the_stance_forces_are_mujocos(study):
    """MuJoCo runs the leg's MJCF standing on a plane with μ = 0.5 (sticking, with its
    no-slip solver)
    under the impedance law of the study, written here from the leg's kinematics, for 1 s at
    1 kHz. The ground force it measures is the study's within 2 % for both internal models,
    and the simplified model's excess is the predicted J⁻ᵀ G within 3 %: MuJoCo's contact
    sinks the foot by about 0.3 mm, which the impedance spring turns into 0.6 N."""
    mujoco = pytest.importorskip("mujoco")
    result, _ = study
    settings = result["settings"]
    k, b = np.array(settings["stiffness"]), np.array(settings["damping"])
    q_s = np.array(settings["stance_q"])
    p_d = LEG.forward_kinematics(q_s)
    radius = 0.005  # the MJCF's foot sphere
    # noslip: without it MuJoCo's soft friction creeps under a sustained tangential load.
    xml = ql.to_mjcf(LEG).replace('timestep="0.001"', 'timestep="0.0001" noslip_iterations="20"')
    xml = xml.replace("<worldbody>", (
        '<worldbody>\n    <geom name="ground" type="plane" size="1 1 0.01" '
        f'pos="0 0 {p_d[2] + radius}" quat="0 1 0 0" condim="3" friction="0.5" '
        'solref="0.002 1" solimp="0.99 0.999 0.001"/>'))
    model = mujoco.MjModel.from_xml_string(xml)
    for case in [result["stance"][i] for i in (0, 1, 4)]:
        demand = np.array(case["demand_n"])
        measured = {}
        for internal in ("full", "simplified"):
            data = mujoco.MjData(model)
            data.qpos[:] = q_s
            mujoco.mj_forward(model, data)
            for _ in range(1000):
                q, qd = data.qpos.copy(), data.qvel.copy()
                jacobian = LEG.jacobian(q)
                force = -demand + k * (p_d - LEG.forward_kinematics(q)) - b * (jacobian @ qd)
                feedforward = LEG.gravity_torque(q) if internal == "full" else np.zeros(3)
                data.ctrl[:] = jacobian.T @ force + feedforward
                for _ in range(10):
                    mujoco.mj_step(model, data)
            assert data.ncon == 1
            local = np.zeros(6)
            mujoco.mj_contactForce(model, data, 0, local)
            measured[internal] = data.contact[0].frame.reshape(3, 3).T @ local[:3]
            expected = np.array(case[f"{internal}_n"])
            assert np.linalg.norm(measured[internal] - expected) < 0.02 * np.linalg.norm(expected), \
                (case["load"], internal, measured[internal], expected)
        excess = measured["simplified"] - measured["full"]
        predicted = np.array(case["predicted_error_n"])
        assert np.linalg.norm(excess - predicted) < 0.03 * np.linalg.norm(predicted), (excess, predicted)


def test_the_cli_writes_the_same_study(study, tmp_path):
    result, markdown = study
    subprocess.run(["cargo", "run", "--quiet", "-p", "leg-sim", "--", "force", "--out", str(tmp_path)],
                   cwd=ROOT, check=True, capture_output=True)
    assert json.loads((tmp_path / "force.json").read_text()) == json.loads(json.dumps(result.to_dict()))
    assert (tmp_path / "force.md").read_text() == markdown


def test_the_figure_is_drawn(study, tmp_path):
    pytest.importorskip("matplotlib")
    from pyquadleg import plotting

    figure = plotting.plot_force_study(study[0])
    path = tmp_path / "force_control.png"
    figure.savefig(path)
    assert len(figure.axes) >= 3 and path.stat().st_size > 20_000
