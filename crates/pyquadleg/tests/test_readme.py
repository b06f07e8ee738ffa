"""The Python code in the README and the guides runs as written: each file's ```python blocks,
in order, as one program, in an empty folder. A block that stops (an undefined name, a
renamed function, gains in the wrong units that make a run diverge) fails the test."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]

# A fence opening a Python block, its body, and the closing fence, each on its own line.
BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.MULTILINE | re.DOTALL)


def python_blocks(text):
    """The bodies of the ```python blocks of a Markdown text, in order."""
    return BLOCK.findall(text)


def documents():
    """The README, the package's README and every guide in docs/ that has Python blocks."""
    paths = [ROOT / "README.md", ROOT / "crates/pyquadleg/README.md", *sorted((ROOT / "docs").glob("*.md"))]
    return [p for p in paths if python_blocks(p.read_text(encoding="utf-8"))]


def test_blocks_are_found_as_a_reader_sees_them():
    text = "intro\n```python\na = 1\n```\n\n```sh\nls\n```\n```python\nb = a + 1\n```\n"
    assert python_blocks(text) == ["a = 1\n", "b = a + 1\n"]
    # The READMEs and the Python guide are among the documents tested.
    names = {p.relative_to(ROOT).as_posix() for p in documents()}
    assert {"README.md", "crates/pyquadleg/README.md", "docs/python.md"} <= names


@pytest.mark.parametrize("document", documents(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_python_blocks_run_in_order(document, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")  # the figures go to files, not to a window
    namespace = {"__name__": "__main__"}
    for number, block in enumerate(python_blocks(document.read_text(encoding="utf-8")), start=1):
        name = f"{document.relative_to(ROOT).as_posix()}, Python block {number}"
        try:
            exec(compile(block, name, "exec"), namespace)  # noqa: S102 - the documents' own code
        except Exception as e:
            raise AssertionError(f"{name} stops: {type(e).__name__}: {e}") from e
