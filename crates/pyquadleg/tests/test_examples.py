"""The repository's Python examples run and print what they promise."""

import subprocess
import sys
from pathlib import Path

import pytest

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
