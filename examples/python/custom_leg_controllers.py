"""A controller comparison on a leg of your own: every controller with each internal model,
on the paper's manoeuvres and a gait path, for the paper's leg and a heavier, longer-shanked
one (or any LegParams keywords given on the command line).

    .venv/bin/python examples/python/custom_leg_controllers.py [--out controllers.png] [a3=0.12 m3=0.7 ...]
"""

from __future__ import annotations

import argparse
from typing import Any, Dict, List

import pyquadleg as ql

# A 0.12 m shank of 0.7 kg, a bar of 0.02 m square section (its inertia about its centre).
DEFAULT_CHANGES = {"a3": 0.12, "r3": 0.06, "m3": 0.7, "inertia3": [4.6667e-5, 8.6333e-4, 8.6333e-4]}


def parse_changes(items: List[str]) -> Dict[str, Any]:
    """``name=value`` pairs as LegParams keywords (a number, or a comma-separated triple)."""
    changes: Dict[str, Any] = {}
    for item in items:
        name, _, value = item.partition("=")
        numbers = [float(v) for v in value.split(",")]
        changes[name] = numbers[0] if len(numbers) == 1 else numbers
    return changes


def compare(changes: Dict[str, Any]) -> Dict[str, Dict[str, Any]]:
    """The comparison (leg-sim's controllers study) for the paper's leg and the changed one."""
    paper = ql.LegParams.paper_default()
    custom = paper.replace(**changes)
    return {"paper": ql.compare_controllers(ql.Leg(paper)), "custom": ql.compare_controllers(ql.Leg(custom))}


def table(comparisons: Dict[str, Dict[str, Any]], task: str) -> List[str]:
    rows = {(r["controller"], r["internal_model"]): r["rms_error_deg"]
            for r in comparisons["paper"]["results"] if r["task"] == task}
    custom = {(r["controller"], r["internal_model"]): r["rms_error_deg"]
              for r in comparisons["custom"]["results"] if r["task"] == task}
    lines = [f"{task}: RMS tracking error (deg)", f"{'controller':<16} {'model':<11} {'paper':>9} {'custom':>9}"]
    for (controller, model), value in rows.items():
        lines.append(f"{controller:<16} {model:<11} {value:>9.4f} {custom[controller, model]:>9.4f}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None, help="write the custom leg's comparison figure here")
    parser.add_argument("changes", nargs="*", help="LegParams keywords, name=value")
    args = parser.parse_args()
    changes = parse_changes(args.changes) if args.changes else DEFAULT_CHANGES
    print("custom leg: the paper's with " + ", ".join(f"{k} = {v}" for k, v in changes.items()))
    comparisons = compare(changes)
    tasks = list(dict.fromkeys(r["task"] for r in comparisons["paper"]["results"]))
    for task in (tasks[0], tasks[-1]):
        print("\n".join(table(comparisons, task)))
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        from pyquadleg.plotting import plot_controllers

        fig = plot_controllers(comparisons["custom"])
        fig.savefig(args.out, dpi=100)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
