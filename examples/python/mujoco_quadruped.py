"""Co-simulation of the preset quadruped in MuJoCo: every 1 ms quadleg plans the ground
forces (``Quadruped.distribute_forces``, docs/model.md §18) and their joint torques for the
measured pose, and MuJoCo integrates the 18-DoF robot on its floating base with real
contacts (the MJCF of ``ql.to_mjcf``, docs/model.md §20).

    .venv/bin/python examples/python/mujoco_quadruped.py [--scenario stand|shift|tripod|step] [--out forces.png]

The controller, per tick: the body's path gives the force that accelerates it, and its
position and velocity errors a corrective force (a PD, N/m and N s/m); its tilt and turning
rate a corrective moment (a PD, N m/rad and N m s/rad). Both go to the distribution as the
load at the centre of mass; the distribution's torques are each stance leg's statics
`G − Jᵀ F`, nothing added, so that the feet push with the planned forces. A swing leg gets
its gravity torque (the body about level) and a joint PD toward its lifted foot.

Scenarios: ``stand`` on four feet (2 s); ``shift`` the body through its static workspace
along a figure of eight of ±3 cm (4 s); ``tripod``: shift the body over the triangle of
three feet, then lift the fourth 3 cm (2.5 s); ``step`` in place: each leg in turn (FL, HR,
FR, HL), the body shifted over the other three, the foot lifted 3 cm and put down (6.4 s).
"""

from __future__ import annotations

import argparse
import time
from typing import Any, Callable, Dict, Tuple

import numpy as np

import pyquadleg as ql

FOOT_RADIUS = 0.005  # the MJCF's foot spheres: their surface, not their centre, touches
BODY_GAINS = (8000.0, 300.0)  # N/m, N s/m
ATTITUDE_GAINS = (400.0, 20.0)  # N m/rad, N m s/rad
JOINT_GAINS = (5.0, 0.2)  # N m/rad, N m s/rad: the swing legs only


def _rpy(quat: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (rad) of MuJoCo's (w, x, y, z) quaternion."""
    w, x, y, z = quat
    return np.array([np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                     np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)),
                     np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))])


def _rotation_vector(quat: np.ndarray) -> np.ndarray:
    """The rotation vector (axis times angle, rad, W) of MuJoCo's (w, x, y, z) quaternion."""
    w, v = quat[0], quat[1:]
    if w < 0:
        w, v = -w, -v
    s = np.linalg.norm(v)
    return np.zeros(3) if s == 0.0 else v * (2.0 * np.arctan2(s, w) / s)


def _world_rate(quat: np.ndarray, body_rate: np.ndarray) -> np.ndarray:
    """A free joint's angular velocity (MuJoCo gives it in the body's frame) in W."""
    import mujoco  # type: ignore[import-untyped]

    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, quat)
    return rotation.reshape(3, 3) @ body_rate


def _model(quad: Any) -> Any:
    import mujoco  # type: ignore[import-untyped]

    xml = ql.to_mjcf(quad)
    # The ground lowered by the foot's radius, so that the foot point is on it at the
    # nominal stance; stiff contacts with μ = 0.5 and the no-slip solver (soft friction
    # creeps under a sustained tangential load otherwise).
    xml = xml.replace('<geom name="ground" type="plane" size="0 0 1" zaxis="0 0 -1"/>', (
        f'<geom name="ground" type="plane" size="0 0 1" zaxis="0 0 -1" pos="0 0 {FOOT_RADIUS}" '
        f'friction="{quad.params.mu}" solref="0.002 1" solimp="0.99 0.999 0.001"/>'))
    xml = xml.replace('timestep="0.001"', 'timestep="0.0005" noslip_iterations="10"')
    return mujoco.MjModel.from_xml_string(xml)


Plan = Callable[[float], Tuple[np.ndarray, Tuple[bool, bool, bool, bool], np.ndarray]]


def _scenario(name: str, body0: np.ndarray, feet0: np.ndarray) -> Tuple[float, Plan]:
    """The scenario's duration (s) and its plan: at time t, the desired body position (W),
    which feet are down, and the feet's targets (W; a swing foot's is where it goes)."""
    down = (True, True, True, True)
    if name == "stand":
        return 2.0, lambda t: (body0, down, feet0)
    if name == "shift":
        def shift(t: float) -> Tuple[np.ndarray, Tuple[bool, bool, bool, bool], np.ndarray]:
            w = 2 * np.pi / 4.0
            return body0 + [0.03 * np.sin(w * t), 0.03 * np.sin(2 * w * t), 0.0], down, feet0
        return 4.0, shift
    if name == "tripod":
        lifted = 1  # FL
        support = [i for i in range(4) if i != lifted]
        # Half way to the support triangle's centroid, over 1 s (minimum jerk).
        target = body0 + 0.5 * (feet0[support].mean(axis=0) - body0) * [1, 1, 0]

        def tripod(t: float) -> Tuple[np.ndarray, Tuple[bool, bool, bool, bool], np.ndarray]:
            s = np.clip(t / 1.0, 0.0, 1.0)
            body = body0 + (target - body0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
            if t < 1.2:
                return body, down, feet0
            r = np.clip((t - 1.2) / 0.3, 0.0, 1.0)
            feet = feet0.copy()
            # Up 3 cm (z is down in W) and 3 cm in towards the body, within the leg's reach.
            lift = 10 * r**3 - 15 * r**4 + 6 * r**5
            inward = (body - feet0[lifted]) * [1, 1, 0]
            feet[lifted] += lift * (0.03 * inward / np.linalg.norm(inward) - [0.0, 0.0, 0.03])
            stance = tuple(i != lifted for i in range(4))
            return body, stance, feet  # type: ignore[return-value]
        return 2.5, tripod
    if name == "step":
        order = [1, 2, 0, 3]  # FL, HR, FR, HL: each diagonal in turn
        cycle = 1.6  # s per leg: shift 0.6, hold 0.1, swing 0.6, settle 0.3
        centres = [body0 + 0.5 * (feet0[[i for i in range(4) if i != leg]].mean(axis=0) - body0) * [1, 1, 0]
                   for leg in order]

        def step(t: float) -> Tuple[np.ndarray, Tuple[bool, bool, bool, bool], np.ndarray]:
            k = min(int(t // cycle), 3)
            phase = t - k * cycle
            before = body0 if k == 0 else centres[k - 1]
            s = np.clip(phase / 0.6, 0.0, 1.0)
            body = before + (centres[k] - before) * (10 * s**3 - 15 * s**4 + 6 * s**5)
            leg = order[k]
            if not 0.7 <= phase < 1.3:
                return body, down, feet0
            r = (phase - 0.7) / 0.6
            feet = feet0.copy()
            # Up and down again, 3 cm at the top, drawn in towards the body.
            height = (1 - np.cos(2 * np.pi * r)) / 2
            inward = (body - feet0[leg]) * [1, 1, 0]
            feet[leg] += height * (0.03 * inward / np.linalg.norm(inward) - [0.0, 0.0, 0.03])
            stance = tuple(i != leg for i in range(4))
            return body, stance, feet  # type: ignore[return-value]
        return 4 * cycle, step
    raise ValueError(f"scenario: unknown {name!r}: stand, shift, tripod or step")


def cosimulate(scenario: str = "stand") -> Dict[str, Any]:
    """Runs ``scenario`` at 1 kHz. Returns ``t`` (M,), the body's ``position`` and its
    ``desired`` position (M, 3, W), its attitude ``rpy`` (M, 3, rad), the ``planned`` and ``measured`` ground forces on each
    foot (M, 4, 3, W), the ``stance`` (M, 4), whether each tick's plan was ``feasible`` (M,)
    and the ``wall`` time (s) of the loop."""
    import mujoco  # type: ignore[import-untyped]

    quad = ql.Quadruped(ql.QuadrupedParams.preset())
    names = quad.leg_names()
    model = _model(quad)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stance").id)
    mujoco.mj_forward(model, data)
    feet_geoms = [model.geom(f"{n}_foot").id for n in names]
    mass = float(np.sum(model.body_mass))
    body0 = data.qpos[:3].copy()
    feet0 = np.array([data.site(f"{n}_foot").xpos for n in names])
    duration, plan = _scenario(scenario, body0, feet0)
    (kp_b, kd_b), (kp_r, kd_r), (kp_j, kd_j) = BODY_GAINS, ATTITUDE_GAINS, JOINT_GAINS
    substeps = round(1e-3 / model.opt.timestep)
    ticks = round(duration * 1000)
    log: Dict[str, Any] = {k: [] for k in ("t", "position", "desired", "rpy", "planned", "measured",
                                           "stance", "feasible")}
    contact = np.zeros(6)
    start = time.perf_counter()
    for tick in range(ticks):
        t = tick / 1000.0
        desired, stance, targets = plan(t)
        position, velocity = data.qpos[:3].copy(), data.qvel[:3].copy()
        rpy = _rpy(data.qpos[3:7])
        feet = np.array([data.site(f"{n}_foot").xpos for n in names])
        # The force that accelerates the body along its path (the plan's second difference)
        # and the corrective force enter as a load beside the weight: Σ F = −(weight + load).
        h = 1e-3
        ahead, behind = plan(t + h)[0], plan(max(t - h, 0.0))[0]
        acceleration = (ahead - 2 * desired + behind) / h**2 if t > 0 else 0.0
        desired_velocity = (ahead - behind) / (2 * h)
        correction = mass * acceleration + kp_b * (desired - position) + kd_b * (desired_velocity - velocity)
        # The attitude's PD (level, no yaw) as a moment about the centre of mass.
        tilt, spin = _rotation_vector(data.qpos[3:7]), _world_rate(data.qpos[3:7], data.qvel[3:6])
        turn = -kp_r * tilt - kd_r * spin
        placed = np.where(np.array(stance)[:, None], feet, targets)
        plan_now = quad.distribute_forces(position, rpy, placed, stance=stance, load=-correction, moment=-turn)
        angles = quad.stance_ik(desired, np.zeros(3), targets).ravel()
        q, qd = data.qpos[7:], data.qvel[6:]
        torques = plan_now.torques.copy()
        for k in range(4):
            if not stance[k]:
                # A swing leg carries itself (its gravity torque, the body about level) and
                # tracks its foot's path with a joint PD.
                j = slice(3 * k, 3 * k + 3)
                torques[k] = (quad.leg.gravity_torque(q[j]) + kp_j * (angles[j] - q[j]) - kd_j * qd[j])
        data.ctrl[:] = torques.ravel()
        for _ in range(substeps):
            mujoco.mj_step(model, data)
        measured = np.zeros((4, 3))
        for i in range(data.ncon):
            c = data.contact[i]
            for k, geom in enumerate(feet_geoms):
                if geom in (c.geom1, c.geom2):
                    mujoco.mj_contactForce(model, data, i, contact)
                    force = c.frame.reshape(3, 3).T @ contact[:3]  # geom1 on geom2, W
                    measured[k] += force if c.geom2 == geom else -force
        log["feasible"].append(plan_now.feasible)
        for key, value in (("t", t), ("position", position), ("desired", desired), ("rpy", rpy),
                           ("planned", plan_now.forces), ("measured", measured), ("stance", stance)):
            log[key].append(np.array(value, dtype=float))
    wall = time.perf_counter() - start
    out: Dict[str, Any] = {k: np.array(v) for k, v in log.items()}
    out["wall"] = wall
    out["names"] = names
    return out


def force_error(run: Dict[str, Any]) -> np.ndarray:
    """Each foot's |measured − planned| ground force per tick, as a share of the load a foot
    carries standing on four (the robot's weight over four)."""
    share = -run["planned"][0, :, 2].sum() / 4.0
    return np.linalg.norm(run["measured"] - run["planned"], axis=2) / share


def steady(run: Dict[str, Any], start: float = 0.2, after: float = 0.05) -> np.ndarray:
    """The ticks (M,) from ``start`` (s) on that are not within ``after`` (s) of a change of
    the plan's stance: a foot the plan lifts lets go of its load within a tick of the plan
    dropping it, and a foot put down lands with the speed its swing tracking leaves it,
    an impact the static plan does not have."""
    t, down = run["t"], run["stance"]
    keep = t >= start
    for switch in t[1:][np.any(down[1:] != down[:-1], axis=1)]:
        keep &= ~((t >= switch) & (t < switch + after))
    return keep


def plot(run: Dict[str, Any], path: str) -> None:
    """Planned (dashed) against measured (solid) normal force on each foot over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k, name in enumerate(run["names"]):
        line, = ax.plot(run["t"], -run["measured"][:, k, 2], label=f"{name} measured")
        ax.plot(run["t"], -run["planned"][:, k, 2], "--", color=line.get_color(), label=f"{name} planned")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("normal ground force (N)")
    ax.set_title("MuJoCo co-simulation: the planned force distribution against the measured contact forces")
    ax.legend(ncol=4, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="stand", choices=("stand", "shift", "tripod", "step"))
    parser.add_argument("--out", default=None, help="write the planned and measured forces here")
    args = parser.parse_args()
    run = cosimulate(args.scenario)
    error = np.abs(run["position"] - run["desired"]).max(axis=1)
    down = run["stance"].astype(bool)
    relative = force_error(run)
    settled, calm = run["t"] >= 0.2, steady(run)
    print(f"{args.scenario}: {run['t'][-1] + 1e-3:.1f} s simulated in {run['wall']:.2f} s; body within "
          f"{1e3 * error[settled].max():.2f} mm of its target and {np.abs(run['rpy'][settled]).max():.1e} rad "
          f"of level; stance forces within {100 * relative[calm][down[calm]].max():.2f} % of a foot's "
          f"standing load of the plan ({100 * relative[settled][down[settled]].max():.1f} % with the 50 ms "
          "after each lift-off and touch-down)")
    if args.out:
        plot(run, args.out)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
