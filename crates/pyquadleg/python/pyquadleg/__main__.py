"""``python -m pyquadleg reproduce --out DIR``: the paper's study with its figures."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._pyquadleg import paper_study_raw
from .study import StepRun, controller_costs


def main(argv: "list[str] | None" = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pyquadleg", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    reproduce = commands.add_parser(
        "reproduce", help="the paper's study: Figs. 5-10, differences, summaries, and the controllers comparison")
    reproduce.add_argument("--out", type=Path, required=True, help="folder to write into (created if missing)")
    args = parser.parse_args(argv)
    try:
        from . import plotting
    except ImportError as e:  # pragma: no cover - depends on the environment
        print(f"pyquadleg: plotting needs matplotlib (pip install 'pyquadleg[plot]'): {e}", file=sys.stderr)
        return 2
    print("running the paper's study: 3 manoeuvres x 2 steps x 2 models ...", file=sys.stderr)
    # One run of the study gives its results, its table and the measured cost together.
    study = paper_study_raw(measure=True)
    summary, markdown, timing = study["summary"], study["markdown"], study["timing"]
    runs = [StepRun(**run) for run in study["runs"]]
    try:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        (args.out / "timing.json").write_text(json.dumps(timing, indent=2) + "\n")
        (args.out / "summary.md").write_text(markdown)
        paths = plotting.write_figures(runs, args.out)
        comparison, costs, _ = controller_costs()
        (args.out / "controllers.json").write_text(json.dumps(comparison, indent=2) + "\n")
        (args.out / "controllers_timing.json").write_text(json.dumps(costs, indent=2) + "\n")
        plotting.plot_controllers(comparison, args.out / "controllers.png")
        paths.append(args.out / "controllers.png")
    except OSError as e:
        print(f"pyquadleg: cannot write {args.out}: {e}", file=sys.stderr)
        return 2
    print(markdown)
    print(f"wrote {len(paths)} figures, summary.json and summary.md to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
