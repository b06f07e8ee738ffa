"""The repository's Python examples run and print what they promise."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql

ROOT = Path(__file__).resolve().parents[3]


def test_stance_force_control_example(tmp_path):
    pytest.importorskip("matplotlib")
    figure = tmp_path / "stance.png"
    out = subprocess.run([sys.executable, str(ROOT / "examples/python/stance_force_control.py"), "--out", str(figure)],
                         check=True, capture_output=True, text=True).stdout
    assert "full: asks for 44.1 N, the ground pushes 44.1 N (0.0 % off)" in out
    assert "simplified: asks for 44.1 N, the ground pushes 53.5 N" in out
    assert figure.stat().st_size > 10_000


def test_the_console_script_runs_the_cli():
    """The installed ``pyquadleg`` script is ``python -m pyquadleg``."""
    script = Path(sys.executable).parent / "pyquadleg"
    if not script.exists():
        pytest.skip("pyquadleg is not installed with its scripts here")
    out = subprocess.run([str(script), "--help"], check=True, capture_output=True, text=True).stdout
    assert "reproduce" in out
    bad = subprocess.run([str(script), "reproduce"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--out" in bad.stderr


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples/python" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_gait_torque_analysis_example(tmp_path):
    pytest.importorskip("matplotlib")
    figure = tmp_path / "gait.png"
    out = subprocess.run([sys.executable, str(ROOT / "examples/python/gait_torques.py"), "--out", str(figure)],
                         check=True, capture_output=True, text=True).stdout
    assert figure.stat().st_size > 20_000
    gait = _load("gait_torques")
    result = gait.analyse()
    # The path is what IK was asked for: FK of the reference is the foot path.
    np.testing.assert_allclose(result["leg"].forward_kinematics(result["q"]), gait.foot_path(result["t"]), atol=1e-12)
    # What the simplified model leaves out along it is C q̇ + G, computed here on its own.
    leg, q = result["leg"], result["q"]
    qd = np.gradient(q, result["t"], axis=0)
    bias = np.array([leg.coriolis_matrix(a, b) @ b for a, b in zip(q, qd)]) + leg.gravity_torque(q)
    np.testing.assert_allclose(result["full"] - result["simplified"], bias, atol=1e-9)
    # With the full internal model, feed-forward tracks the swing within 0.1 mm; with the
    # simplified one, it errs by millimetres (the paper's point, at the foot).
    assert "feedforward, full internal model: foot error RMS 0.0" in out
    for (name, model), run in result["runs"].items():
        error = np.linalg.norm(leg.forward_kinematics(run.q) - gait.foot_path(result["t"]), axis=1)
        if name != "pd_gravity":
            assert (error.max() < 2e-4) == (model == "full"), (name, model, error.max())


def test_controller_comparison_on_a_custom_leg_example():
    example = _load("custom_leg_controllers")
    comparisons = example.compare(example.DEFAULT_CHANGES)
    paper = {(r["task"], r["controller"], r["internal_model"]): r["rms_error_deg"] for r in comparisons["paper"]["results"]}
    custom = {(r["task"], r["controller"], r["internal_model"]): r["rms_error_deg"] for r in comparisons["custom"]["results"]}
    assert paper.keys() == custom.keys() and paper != custom
    # The paper's leg here is the study's: the same numbers as compare_controllers() alone.
    alone = {(r["task"], r["controller"], r["internal_model"]): r["rms_error_deg"]
             for r in ql.compare_controllers()["results"]}
    assert paper == alone
    out = subprocess.run([sys.executable, str(ROOT / "examples/python/custom_leg_controllers.py"), "m2=1.5"],
                         check=True, capture_output=True, text=True).stdout
    assert "m2 = 1.5" in out and "computed_torque  simplified" in out


def test_design_sweep_gives_the_same_numbers_on_dask_as_serially():
    distributed = pytest.importorskip("dask.distributed")
    sweep = _load("design_sweep")
    items = [d for d in sweep.designs() if d["a3"] == 0.07]  # 12 of the 36
    serial = sweep.sweep(items)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        remote = sweep.sweep(items, client)
    assert remote == serial
    # The designs differ where they should: a longer thigh sags more under the simplified model.
    by = {(r["a2"], r["a3"], r["m2"], r["gain_scale"]): r for r in serial}
    assert by[0.13, 0.07, 0.8, 1.0]["steady_state_diff_deg"] > by[0.11, 0.07, 0.8, 1.0]["steady_state_diff_deg"]
    # Doubling the gains halves the steady-state error of gravity (a PD's sag is G / Kp).
    ratio = by[0.11, 0.07, 0.8, 2.0]["steady_state_diff_deg"] / by[0.11, 0.07, 0.8, 1.0]["steady_state_diff_deg"]
    assert ratio == pytest.approx(0.5, rel=0.05)
