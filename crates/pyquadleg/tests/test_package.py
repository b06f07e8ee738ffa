"""The installed package describes itself: its version, licence and typing."""

import importlib.metadata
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
