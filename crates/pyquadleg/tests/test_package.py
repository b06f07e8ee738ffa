"""The installed package describes itself: its version, licence and typing."""

import importlib.metadata
import re
import subprocess
import sys
from pathlib import Path

import pyquadleg as ql


def test_the_version_is_the_distributions():
    assert ql.__version__ == importlib.metadata.version("pyquadleg")
    assert ql.__version__.count(".") == 2


def test_the_metadata_names_the_licence_python_and_readme():
    meta = importlib.metadata.metadata("pyquadleg")
    assert "MIT" in (meta.get("License") or meta.get("License-Expression") or "")
    assert meta["Requires-Python"] == ">=3.10"
    assert "Typing :: Typed" in meta.get_all("Classifier")
    assert "import pyquadleg as ql" in meta.get_payload() or "import pyquadleg as ql" in (meta.get("Description") or "")


def test_it_ships_its_type_information():
    package = Path(ql.__file__).parent
    assert (package / "py.typed").exists() and (package / "_pyquadleg.pyi").exists()


def test_the_reference_tests_skip_without_pinocchio_and_mujoco():
    # Collected in a child interpreter where both imports fail, as on a machine without them:
    # the files that need them are skipped (an import before the skip made them errors), and
    # the bad-input properties, which need neither, are still collected.
    here = Path(__file__).resolve().parent
    files = ["test_leg.py", "test_model_files.py", "test_quadruped.py", "test_bad_input.py"]
    child = ("import sys; sys.modules.update(pinocchio=None, mujoco=None); import pytest; "
             f"raise SystemExit(pytest.main(['--collect-only', '-q', '-rs', '-p', 'no:cacheprovider', *{files!r}]))")
    run = subprocess.run([sys.executable, "-c", child], cwd=here, capture_output=True, text=True, timeout=300)
    report = run.stdout + run.stderr
    assert run.returncode == 0, report
    assert not re.search(r"\d+ errors?\b", report), report
    for skipped in files[:3]:
        assert re.search(rf"SKIPPED \[1\] {skipped}:\d+: could not import 'pinocchio'", report), report
    assert "test_bad_input.py::" in report, report
