"""The stub of the native module carries each public definition's docstring, the same as the
compiled module's, so that editors show them; ``tools/stub_docstrings.py`` rewrites it."""

import ast
import sys
from pathlib import Path

import pyquadleg as ql

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
import stub_docstrings  # noqa: E402


def test_every_docstring_of_the_stub_is_the_modules():
    wrong = stub_docstrings.differences(stub_docstrings.STUB.read_text())
    assert not wrong, f"run tools/stub_docstrings.py to bring these into step: {wrong}"


def test_the_check_sees_a_docstring_out_of_step_and_the_rewrite_mends_it():
    source = stub_docstrings.STUB.read_text()
    stale = source.replace('"""Coriolis and centrifugal torque', '"""Coriolis torque, as it once read', 1)
    assert stale != source
    assert stub_docstrings.differences(stale) == ["Leg.coriolis_torque"]
    assert stub_docstrings.rewrite(stale) == source
    # A definition without a docstring gets one.
    bare = source.replace('    def mass_matrix(self, q: _ArrayLike) -> _Array:\n        """Mass matrix D (kg m²): (3, 3) or (N, 3, 3)."""',
                          "    def mass_matrix(self, q: _ArrayLike) -> _Array: ...", 1)
    assert bare != source and stub_docstrings.differences(bare) == ["Leg.mass_matrix"]
    assert stub_docstrings.rewrite(bare) == source


def test_the_stub_documents_every_public_name_of_the_module():
    names = {name for name, _ in stub_docstrings.documented(ast.parse(stub_docstrings.STUB.read_text()))}
    module = sys.modules["pyquadleg._pyquadleg"]
    for name in dir(module):
        obj = getattr(module, name)
        if name.startswith("_") or not callable(obj):
            continue
        assert name in names, name
        if isinstance(obj, type):
            for member in vars(obj):
                if not member.startswith("_"):
                    assert f"{name}.{member}" in names, f"{name}.{member}"


def test_each_field_of_the_leg_parameters_has_its_docstring():
    assert set(ql._FIELD_DOCS) == set(ql.LegParams.paper_default().to_dict())
