"""The notebook runs, and the Python API renders as documentation with every public name
documented."""

import dataclasses
import inspect
from pathlib import Path

import nbclient
import nbformat
import pdoc

import pyquadleg as ql

ROOT = Path(__file__).resolve().parents[3]


def test_the_tour_notebook_runs(tmp_path):
    """Every cell of examples/notebooks/tour.ipynb executes (each asserts what it shows)."""
    nb = nbformat.read(ROOT / "examples/notebooks/tour.ipynb", as_version=4)
    # Kept without outputs in the repository, so that its diffs are its code.
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert "eigenvalues" in text and "weight:" in text
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 2


def _public_members():
    for name in ql.__all__:
        obj = getattr(ql, name)
        if inspect.ismodule(obj):
            continue
        yield name, obj
        if inspect.isclass(obj):
            fields = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
            for member, value in vars(obj).items():
                if not member.startswith("_") and member not in fields:
                    yield f"{name}.{member}", value


def test_every_public_name_has_a_docstring():
    undocumented = [name for name, obj in _public_members() if not (getattr(obj, "__doc__", None) or "").strip()]
    assert not undocumented, undocumented


def test_the_api_renders(tmp_path):
    """pdoc renders the package (the compiled module's docstrings included) to HTML."""
    pdoc.pdoc("pyquadleg", output_directory=tmp_path)
    page = (tmp_path / "pyquadleg.html").read_text()
    for name in ("Leg", "LegParams", "Controller", "Quadruped", "force_polytope", "simulate", "paper_study"):
        assert name in page, name
