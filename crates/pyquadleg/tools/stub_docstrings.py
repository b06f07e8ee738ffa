"""The docstrings of the native module's stub, ``_pyquadleg.pyi``, kept those of the compiled
module, so that editors and type checkers show them.

``python tools/stub_docstrings.py`` rewrites the stub with the installed module's docstrings;
``--check`` only reports the names whose docstrings differ (exit 1 if any). The test suite
runs the check (tests/test_stub_docstrings.py).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import sys
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

STUB = Path(__file__).resolve().parents[1] / "python" / "pyquadleg" / "_pyquadleg.pyi"
MODULE = "pyquadleg._pyquadleg"

Node = ast.AST


def documented(tree: ast.Module) -> Iterator[Tuple[str, Node]]:
    """Every public class, function, method and property of the stub, by qualified name (the
    module itself as "")."""
    yield "", tree
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            yield node.name, node
            if isinstance(node, ast.ClassDef):
                for member in node.body:
                    if isinstance(member, ast.FunctionDef) and not member.name.startswith("_"):
                        yield f"{node.name}.{member.name}", member


def runtime_doc(qualname: str) -> Optional[str]:
    """``inspect.getdoc`` of the compiled module's object of that name."""
    obj = importlib.import_module(MODULE)
    for part in filter(None, qualname.split(".")):
        obj = inspect.getattr_static(obj, part)
    if isinstance(obj, staticmethod):
        obj = obj.__func__
    return inspect.getdoc(obj)


def stub_doc(node: Node) -> Optional[str]:
    return ast.get_docstring(node)  # type: ignore[arg-type]


def differences(source: str) -> List[str]:
    """The names whose stub docstring is not the runtime's (or where neither has one)."""
    out = []
    for name, node in documented(ast.parse(source)):
        want = runtime_doc(name)
        if not want or stub_doc(node) != want:
            out.append(name or "<module>")
    return out


def _literal(doc: str, indent: str) -> List[str]:
    """``doc`` as the lines of a docstring indented by ``indent``."""
    prefix = "r" if "\\" in doc else ""
    lines = doc.split("\n")
    body = [f'{indent}{prefix}"""{lines[0]}'] + [f"{indent}{line}" if line else "" for line in lines[1:]]
    body[-1] += '"""'
    return body


def rewrite(source: str) -> str:
    """``source`` with every public definition's docstring the runtime's, last first so that
    the line numbers of the ones before stay right."""
    lines = source.split("\n")
    tree = ast.parse(source)
    nodes = sorted(documented(tree), key=lambda item: getattr(item[1], "lineno", 0), reverse=True)
    for name, node in nodes:
        doc = runtime_doc(name)
        if not doc:
            continue
        if isinstance(node, ast.Module):
            first = node.body[0]
            if stub_doc(node) is not None:
                lines[first.lineno - 1:first.end_lineno] = _literal(doc, "")  # type: ignore[misc]
            else:
                lines[0:0] = _literal(doc, "")
            continue
        indent = " " * (node.col_offset + 4)  # type: ignore[attr-defined]
        body: List[ast.stmt] = node.body  # type: ignore[attr-defined]
        first = body[0]
        if stub_doc(node) is not None:
            lines[first.lineno - 1:first.end_lineno] = _literal(doc, indent)  # type: ignore[misc]
        elif isinstance(first, ast.Expr) and first.value.__class__ is ast.Constant and first.value.value is ...:
            # `def f(...) -> T: ...`: the ellipsis becomes the docstring on the lines below.
            row = first.lineno - 1
            if first.end_lineno != first.lineno or len(body) != 1:
                raise ValueError(f"{name}: an unexpected body in the stub")
            lines[row] = lines[row][:first.col_offset].rstrip() + lines[row][first.end_col_offset:]
            lines[row + 1:row + 1] = _literal(doc, indent)
        else:
            # A class whose body starts on the line after its header (at its first member's
            # first decorator).
            start = min([first.lineno] + [d.lineno for d in getattr(first, "decorator_list", [])])
            lines[start - 1:start - 1] = _literal(doc, indent)
    return "\n".join(lines)


def main(argv: List[str]) -> int:
    source = STUB.read_text()
    if "--check" in argv:
        wrong = differences(source)
        for name in wrong:
            print(f"{name}: the stub's docstring is not the module's", file=sys.stderr)
        return 1 if wrong else 0
    STUB.write_text(rewrite(source))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
