"""``python -m pyquadleg reproduce --out DIR``: the paper's study with its figures, and the
quadruped's workspaces (Figs. 3 and 4), a force polytope, the actuator sizing and the
force-control study."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._pyquadleg import QuadrupedParams, paper_study_raw
from .study import StepRun, controller_costs, force_study
from .workspace import table1_requirements


def main(argv: "list[str] | None" = None) -> int:
    parser = argparse.ArgumentParser(prog="pyquadleg", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    reproduce = commands.add_parser(
        "reproduce", help="the paper's study: Figs. 5-10, differences, summaries, the controllers comparison, "
        "the quadruped's Figs. 3-4, force polytope and actuator sizing, and the force-control study")
    reproduce.add_argument("--out", type=Path, required=True, help="folder to write into (created if missing)")
    args = parser.parse_args(argv)
    try:
        import matplotlib

        matplotlib.use("Agg")  # the command line writes files; it needs no display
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
        (args.out / "controllers.json").write_text(json.dumps(comparison.to_dict(), indent=2) + "\n")
        (args.out / "controllers_timing.json").write_text(json.dumps(costs, indent=2) + "\n")
        plotting.plot_controllers(comparison, args.out / "controllers.png")
        paths.append(args.out / "controllers.png")
        print("computing the quadruped's workspaces, static workspace and Table 1 ...", file=sys.stderr)
        paths += plotting.write_quadruped_figures(args.out)
        print("force control at the foot: stance, swing and the validity envelope ...", file=sys.stderr)
        force, force_md = force_study()
        (args.out / "force.json").write_text(json.dumps(force.to_dict(), indent=2) + "\n")
        (args.out / "force.md").write_text(force_md)
        figure = plotting.plot_force_study(force.to_dict())
        figure.savefig(args.out / "force_control.png", dpi=110)
        paths.append(args.out / "force_control.png")
        report = table1_requirements(QuadrupedParams.preset())
        (args.out / "table1.json").write_text(json.dumps(
            {"requirements": report.requirements, "sizing": report.sizing.tolist(),
             "torque_limit": report.torque_limit.tolist(), "points": report.points, "passed": report.passed},
            indent=2) + "\n")
    except OSError as e:
        print(f"pyquadleg: cannot write {args.out}: {e}", file=sys.stderr)
        return 2
    print(markdown)
    print(f"wrote {len(paths)} figures, summary.json, summary.md, table1.json and force.json to {args.out}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
