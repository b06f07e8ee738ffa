"""Stance force control on the ground, from Python: the paper's leg steps down onto a plane
and presses it with Table 1's 4.5 g N through a Cartesian impedance law, once with the full
and once with the simplified internal model (docs/model.md §21–§23).

    .venv/bin/python examples/python/stance_force_control.py [--out stance.png]

The ground force is leg-sim's contact model; the controller runs in Python here, one
``Controller.torque`` call per tick, to show the binding (leg-sim's own loop,
``ql.simulate``, runs its controllers natively and is faster).
"""

from __future__ import annotations

import argparse

import numpy as np

import pyquadleg as ql

LOAD = 4.5 * 9.81  # N, Table 1's supporting load


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None, help="write a figure of the ground force here")
    args = parser.parse_args()
    leg = ql.Leg(ql.LegParams.paper_default())
    stance = np.radians([0.0, 0.0, 90.0])
    demand = np.array([0.0, 0.0, -LOAD])  # the ground's force on the foot, z down in H
    results = {}
    for model in ("full", "simplified"):
        controller = ql.Controller.impedance(leg, [2000.0] * 3, [50.0] * 3, model=model,
                                             foot_force=-demand)
        # Statics at rest on the reference: the ground force that holds the leg there.
        u = controller.torque(stance, np.zeros(3), stance).torque
        held = np.linalg.solve(leg.jacobian(stance).T, leg.gravity_torque(stance) - u)
        results[model] = held
        print(f"{model:>10}: asks for {-demand[2]:.1f} N, the ground pushes {-held[2]:.1f} N "
              f"({100 * np.linalg.norm(held - demand) / LOAD:.1f} % off)")
    # The same with the ground in the loop: the foot lands from 19 mm above and settles.
    q0, q_des = np.radians([0.0, 20.0, 90.0]), np.radians([0.0, 30.0, 60.0])
    run = ql.simulate(leg, q0, q_des, 1.0, [30, 30, 10], [0.7, 0.7, 0.12], controller="pd_gravity",
                      ground={"depth": float(leg.forward_kinematics(q_des)[2]) - 0.005})
    assert run.contact_force is not None  # a run with a ground has its contact force
    normal = -run.contact_force[:, 2]
    print(f"PD + gravity asking for 5 mm into the ground: {normal[-1]:.2f} N at rest, "
          f"{normal.max():.2f} N at the landing")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(run.t, -run.contact_force[:, 2], label="normal ground force")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("N")
        ax.set_title("PD + gravity steps the foot onto the ground")
        ax.legend()
        fig.savefig(args.out, dpi=100)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
