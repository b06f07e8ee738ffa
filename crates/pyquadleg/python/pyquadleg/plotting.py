"""The paper's figures: joint angles of the full (solid) and simplified (dashed) model.

Figs. 5–10 of the paper are the three manoeuvres' two steps, in order: Fig. 5 is manoeuvre 1
step 1, Fig. 6 its step 2, …, Fig. 10 manoeuvre 3 step 2. Needs matplotlib (the ``[plot]``
extra).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List

import numpy as np

from .study import StepRun

JOINTS = ("θ1 (hip yaw)", "θ2 (hip pitch)", "θ3 (knee)")


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure_number(run: StepRun) -> int:
    """The paper's figure number of a step: 5 + 2 (manoeuvre − 1) + (step − 1)."""
    return 5 + 2 * (run.manoeuvre - 1) + (run.step - 1)


def plot_step(run: StepRun, path: Path) -> None:
    """One figure of the paper: a panel per joint, angle (deg) against time (s)."""
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for j, ax in enumerate(axes):
        ax.plot(run.t, np.degrees(run.q_full[:, j]), "-", color="C0", label="complete model")
        ax.plot(run.t, np.degrees(run.q_simplified[:, j]), "--", color="C3", label="simplified model")
        ax.plot(run.t, np.degrees(run.q_des[:, j]), ":", color="0.5", label="command")
        ax.set_ylabel(f"{JOINTS[j]} (deg)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Fig. {figure_number(run)}: manoeuvre {run.manoeuvre}, step {run.step}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_difference(runs: List[StepRun], path: Path) -> None:
    """The difference q_full − q_simplified (deg) of every step, a panel per joint."""
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for run in runs:
        diff = np.degrees(run.q_full - run.q_simplified)
        for j, ax in enumerate(axes):
            ax.plot(run.t, diff[:, j], label=f"manoeuvre {run.manoeuvre}, step {run.step}")
    for j, ax in enumerate(axes):
        ax.set_ylabel(f"Δ{JOINTS[j].split()[0]} (deg)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=7, ncol=2)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Full minus simplified model")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_controllers(comparison: Dict[str, Any], path: Path) -> None:
    """RMS tracking error (deg, log scale) of every controller and internal model, per task."""
    plt = _pyplot()
    results = comparison["results"]
    tasks = list(dict.fromkeys(r["task"] for r in results))
    laws = list(dict.fromkeys((r["controller"], r["internal_model"]) for r in results))
    width = 0.8 / len(laws)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k, (controller, model) in enumerate(laws):
        values = [next(r["rms_error_deg"] for r in results if r["task"] == task and r["controller"] == controller
                       and r["internal_model"] == model) for task in tasks]
        label = controller if model == "none" else f"{controller} ({model} model)"
        hatch = "//" if model == "simplified" else None
        ax.bar(np.arange(len(tasks)) + (k - (len(laws) - 1) / 2) * width, values, width, label=label, hatch=hatch)
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(tasks)), tasks)
    ax.set_ylabel("RMS tracking error (deg)")
    ax.set_title("Controllers on the full plant: full against simplified internal model")
    ax.grid(axis="y", alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.1))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_figures(runs: List[StepRun], out: Path) -> List[Path]:
    """``fig05.png`` … ``fig10.png`` and ``difference.png`` in ``out``; returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for run in runs:
        path = out / f"fig{figure_number(run):02d}.png"
        plot_step(run, path)
        paths.append(path)
    path = out / "difference.png"
    plot_difference(runs, path)
    paths.append(path)
    return paths
