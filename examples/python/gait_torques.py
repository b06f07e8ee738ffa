"""The researcher's gait-torque analysis: a swing step of the paper's leg at gait speed,
its joint torques from both models, and three controllers tracking it.

    .venv/bin/python examples/python/gait_torques.py [--out gait.png]

The foot path (in the hip frame H, z toward the ground): a 0.10 m lift and a 0.08 m stride
in 0.4 s, forward and back along x_H on a minimum-jerk profile per segment. Inverse
kinematics gives q(t) (rad); its rates come from the samples. Inverse dynamics gives the
torque each model asks for along it (N m); the difference is what the simplified model
leaves out, C q̇ + G. Then PD + gravity, feed-forward and computed torque track it on the
full plant, each with the full and with the simplified internal model.
"""

from __future__ import annotations

import argparse
from typing import Any, Dict, List, Tuple

import numpy as np

import pyquadleg as ql

RATE = 1000.0  # Hz
SWING = 0.4  # s


def foot_path(t: np.ndarray) -> np.ndarray:
    """The swing foot (m, H) at times t (s): up 0.10 m and forward 0.08 m, and down again."""
    tau = np.clip(t / SWING, 0.0, 1.0)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5  # along the stride
    lift = 64 * tau**3 * (1 - tau) ** 3  # up and down, at rest and unaccelerated at both ends
    start = np.array([0.05, 0.0, 0.15])
    return start + np.outer(s, [0.08, 0.0, 0.0]) - np.outer(lift, [0.0, 0.0, 0.10])


def analyse() -> Dict[str, Any]:
    leg = ql.Leg(ql.LegParams.paper_default())
    t = np.arange(round(SWING * RATE) + 1) / RATE
    q = leg.inverse_kinematics(foot_path(t))
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    full = leg.inverse_dynamics(q, qd, qdd, model="full")
    simplified = leg.inverse_dynamics(q, qd, qdd, model="simplified")
    runs = {}
    laws: List[Tuple[str, List[float], List[float]]] = [
        ("pd_gravity", [30, 30, 10], [0.7, 0.7, 0.12]),
        ("feedforward", [30, 30, 10], [0.7, 0.7, 0.12]),
        ("computed_torque", [900] * 3, [60] * 3),  # 1/s², 1/s: ω = 30 rad/s
    ]
    for controller, kp, kd in laws:
        for model in ("full", "simplified"):
            runs[controller, model] = ql.simulate(leg, q[0], q, SWING, kp, kd, qd_des=qd, qdd_des=qdd,
                                                  controller=controller, internal_model=model)
    return {"t": t, "q": q, "full": full, "simplified": simplified, "runs": runs, "leg": leg}


def plot(result: Dict[str, Any], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result["t"]
    fig, (torques, errors) = plt.subplots(1, 2, figsize=(11, 4))
    for j in range(3):
        line, = torques.plot(t, result["full"][:, j], label=f"joint {j + 1}, full model")
        torques.plot(t, result["simplified"][:, j], "--", color=line.get_color(), label=f"joint {j + 1}, simplified")
    torques.set_xlabel("t (s)")
    torques.set_ylabel("inverse-dynamics torque (N m)")
    torques.legend(fontsize=7)
    errors.set_title("solid: full internal model, dashed: simplified", fontsize=9)
    colours: Dict[str, Any] = {}
    for (name, model), run in result["runs"].items():
        error = 1e3 * np.linalg.norm(result["leg"].forward_kinematics(run.q) - foot_path(t), axis=1)
        line, = errors.plot(t[1:], error[1:], "-" if model == "full" else "--", color=colours.get(name),
                            label=f"{name}, {model}")
        colours[name] = line.get_color()
    errors.set_xlabel("t (s)")
    errors.set_ylabel("foot error (mm)")
    errors.set_yscale("log")
    errors.legend(fontsize=8)
    fig.suptitle("A swing step at gait speed: torques of both models, and three controllers")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None, help="write the figure here")
    args = parser.parse_args()
    result = analyse()
    left_out = np.abs(result["full"] - result["simplified"]).max(axis=0)
    peak = np.abs(result["full"]).max(axis=0)
    print("peak torque, full model (N m): " + ", ".join(f"{v:.3f}" for v in peak))
    print("largest C q̇ + G left out by the simplified model (N m): " + ", ".join(f"{v:.3f}" for v in left_out))
    for (name, model), run in result["runs"].items():
        foot = result["leg"].forward_kinematics(run.q)
        error = 1e3 * np.linalg.norm(foot - foot_path(result["t"]), axis=1)
        print(f"{name}, {model} internal model: foot error RMS {np.sqrt(np.mean(error**2)):.2f} mm, "
              f"largest {error.max():.2f} mm")
    if args.out:
        plot(result, args.out)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
