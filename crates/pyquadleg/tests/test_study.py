"""The paper's study from Python: the same numbers as leg-sim's CLI, and figures that are not blank."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql
from pyquadleg.__main__ import main

ROOT = Path(__file__).resolve().parents[3]


def test_paper_study_matches_the_cli(tmp_path):
    subprocess.run(["cargo", "run", "--quiet", "-p", "leg-sim", "--", "reproduce", "--out", str(tmp_path)],
                   cwd=ROOT, check=True, capture_output=True)
    cli = json.loads((tmp_path / "summary.json").read_text())
    ours = ql.paper_study()
    for key in ("params", "kp", "kd", "control_rate_hz"):
        assert ours[key] == cli[key], key
    assert len(ours["steps"]) == 6
    for a, b in zip(ours["steps"], cli["steps"]):
        assert a == b, (a["manoeuvre"], a["step"])
    assert set(ours["timing"]) == {"full_ns", "simplified_ns", "saving_percent"}


def test_runs_have_one_sample_per_tick_and_settle_on_the_prediction():
    summary, markdown, runs = ql.paper_study_runs()
    assert "| 3 | 2 |" in markdown
    assert [(r.manoeuvre, r.step) for r in runs] == [(1, 1), (1, 2), (2, 1), (2, 2), (3, 1), (3, 2)]
    for run, step in zip(runs, summary["steps"]):
        assert run.t.shape == (1001,) and run.q_full.shape == (1001, 3)
        end = np.degrees(run.q_full[-1] - run.q_simplified[-1])
        assert np.allclose(end, step["steady_state_diff_deg"], atol=1e-9)
        assert np.allclose(end, step["predicted_steady_state_diff_deg"], atol=0.01)


def test_reproduce_writes_figures_that_are_not_blank(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib.image as mpimg

    assert main(["reproduce", "--out", str(tmp_path)]) == 0
    names = [f"fig{n:02d}.png" for n in range(5, 11)] + ["difference.png"]
    for name in names:
        image = mpimg.imread(tmp_path / name)
        assert image.shape[0] > 400 and image.shape[1] > 400, name
        # A blank canvas is one colour; curves, axes and labels make many.
        assert image[..., :3].std() > 0.05, name
        assert len(np.unique(image[..., :3].reshape(-1, 3), axis=0)) > 50, name
    assert json.loads((tmp_path / "summary.json").read_text())["steps"][0]["manoeuvre"] == 1
    assert (tmp_path / "summary.md").read_text().startswith("# The paper's study")


def test_unwritable_output_is_exit_code_2(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["reproduce", "--out", str(blocker / "sub")]) == 2
    assert "cannot write" in capsys.readouterr().err
