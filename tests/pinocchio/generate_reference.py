"""Reference values of the leg model from Pinocchio, for the Rust cross-validation tests.

Builds the geometry of docs/model.md §3 as a Pinocchio model (three revolute joints, link
inertias diagonal in their link frames, armature, gravity vector), samples parameter sets
within ±50 % of the paper's defaults and random states, and writes what Pinocchio computes:
CRBA mass matrix, Coriolis matrix, generalized gravity, foot placement and Jacobian, the
links' centres of mass, ABA forward dynamics and RNEA inverse dynamics (with the foot force
as an external spatial force on link 3), kinetic and potential energy.

Gravity is level (along z_H), tilted about a random horizontal axis, or, in the last sets,
tilted about x_H alone or y_H alone (one horizontal component exactly zero): a slope about
one axis is where a test of "is gravity level" that looks at one component goes wrong.

The only model quantity computed here outside Pinocchio is joint friction,
τ_f = −b q̇ − f_c tanh(q̇/ω_s), which Pinocchio does not model; it enters as a joint torque.

Usage: python tests/pinocchio/generate_reference.py [--out tests/data/pinocchio_reference.json]
"""

import argparse
import json
import math
from pathlib import Path

import numpy as np
import pinocchio as pin

SEED = 20070101
PARAMETER_SETS = 32
# After those, one set per slope about a single horizontal axis of H, each way: (axis, sign).
SINGLE_AXIS_SLOPES = (("x", 1.0), ("x", -1.0), ("y", 1.0), ("y", -1.0))
STATES_PER_SET = 10


def paper_default():
    t = 0.02

    def bar(m, length):
        side = m * (length**2 + t**2) / 12.0
        return [m * t * t / 6.0, side, side]

    return dict(
        d1=0.03, a2=0.12, a3=0.08, r2=0.06, r3=0.04, m1=0.6, m2=0.9, m3=0.5,
        inertia1=[1.6e-4] * 3, inertia2=bar(0.9, 0.12), inertia3=bar(0.5, 0.08),
        gravity=[0.0, 0.0, 9.81], armature=[0.0] * 3, viscous=[0.0] * 3, coulomb=[0.0] * 3,
        friction_smoothing=0.01,
    )


def physical(inertia):
    i = sorted(inertia)
    return i[2] <= i[0] + i[1]


def random_params(rng, level, slope=None):
    """Masses, lengths and inertias within ±50 % of the defaults; armature, friction and a
    gravity vector tilted by up to 30° (or along z_H, if `level`; or by 5° to 30° about the
    single axis x_H or y_H, if `slope` is `(axis, sign)`)."""
    p = paper_default()
    spread = lambda x: x * rng.uniform(0.5, 1.5)
    for key in ("d1", "a2", "a3", "m1", "m2", "m3"):
        p[key] = spread(p[key])
    p["r2"] = p["a2"] * rng.uniform(0.25, 0.75)
    p["r3"] = p["a3"] * rng.uniform(0.25, 0.75)
    for key in ("inertia1", "inertia2", "inertia3"):
        while True:
            candidate = [spread(x) for x in p[key]]
            if physical(candidate):
                p[key] = candidate
                break
    tilt = 0.0 if level else rng.uniform(0.0, math.radians(30.0))
    heading = rng.uniform(-math.pi, math.pi)
    g = 9.81 * rng.uniform(0.9, 1.1)
    p["gravity"] = [0.0, 0.0, g] if level else [
        g * math.sin(tilt) * math.cos(heading), g * math.sin(tilt) * math.sin(heading), g * math.cos(tilt)]
    if slope is not None:
        # A rotation of g about x_H alone moves it within the y-z plane, about y_H alone
        # within the x-z plane: the other horizontal component is exactly zero.
        axis, sign = slope
        angle = sign * rng.uniform(math.radians(5.0), math.radians(30.0))
        across = g * math.sin(angle)
        p["gravity"] = [0.0, across, g * math.cos(angle)] if axis == "x" else [across, 0.0, g * math.cos(angle)]
    p["armature"] = list(rng.uniform(1e-5, 1e-3, 3))
    p["viscous"] = list(rng.uniform(0.0, 0.05, 3))
    p["coulomb"] = list(rng.uniform(0.0, 0.2, 3))
    p["friction_smoothing"] = rng.uniform(0.01, 0.1)
    return p


def build_model(p):
    """The leg of docs/model.md §3: joint 1 about z_H at the origin, joints 2 and 3 about the
    pitch axis, which is −y in the frame of joint 1 (a = (s1, −c1, 0) in H)."""
    model = pin.Model()
    pitch = np.array([0.0, -1.0, 0.0])
    j1 = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "hip_yaw")
    j2 = model.addJoint(j1, pin.JointModelRevoluteUnaligned(pitch),
                        pin.SE3(np.eye(3), np.array([0.0, 0.0, p["d1"]])), "hip_pitch")
    j3 = model.addJoint(j2, pin.JointModelRevoluteUnaligned(pitch),
                        pin.SE3(np.eye(3), np.array([p["a2"], 0.0, 0.0])), "knee")
    # Link frames are (x along the link, y = a, z = x × y); in each joint frame at zero angle
    # that is diag(1, −1, −1), which leaves a diagonal inertia diagonal.
    for joint, mass, com, inertia in (
        (j1, p["m1"], [0.0, 0.0, p["d1"] / 2.0], p["inertia1"]),
        (j2, p["m2"], [p["r2"], 0.0, 0.0], p["inertia2"]),
        (j3, p["m3"], [p["r3"], 0.0, 0.0], p["inertia3"]),
    ):
        model.appendBodyToJoint(joint, pin.Inertia(mass, np.array(com), np.diag(inertia)),
                                pin.SE3.Identity())
    model.addFrame(pin.Frame("foot", j3, 0, pin.SE3(np.eye(3), np.array([p["a3"], 0.0, 0.0])),
                             pin.FrameType.OP_FRAME))
    model.armature = np.array(p["armature"])
    model.gravity.linear = np.array(p["gravity"])
    return model


def friction(p, qd):
    return -np.array(p["viscous"]) * qd - np.array(p["coulomb"]) * np.tanh(qd / p["friction_smoothing"])


def reference_state(model, data, p, rng):
    q = rng.uniform(-math.pi, math.pi, 3)
    qd = rng.uniform(-5.0, 5.0, 3)
    tau = rng.uniform(-5.0, 5.0, 3)
    qdd = rng.uniform(-50.0, 50.0, 3)
    f_ext = rng.uniform(-20.0, 20.0, 3)
    foot = model.getFrameId("foot")

    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    coriolis = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    gravity = pin.computeGeneralizedGravity(model, data, q).copy()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    foot_position = data.oMf[foot].translation.copy()
    # Each link's centre of mass in H: its inertia's lever placed by its joint's placement.
    coms = [data.oMi[j].act(model.inertias[j].lever) for j in (1, 2, 3)]
    jacobian = pin.computeFrameJacobian(model, data, q, foot, pin.LOCAL_WORLD_ALIGNED)[:3].copy()

    # The foot force as a spatial force on link 3, in its joint frame, about its origin.
    rotation = data.oMi[3].rotation
    lever = np.array([p["a3"], 0.0, 0.0])
    force_local = rotation.T @ f_ext
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[3] = pin.Force(force_local, np.cross(lever, force_local))
    tau_f = friction(p, qd)
    fd_full = pin.aba(model, data, q, qd, tau + tau_f, fext).copy()
    id_full = pin.rnea(model, data, q, qd, qdd, fext).copy() - tau_f
    # Simplified model: no C and G, from Pinocchio's D and J.
    fd_simplified = np.linalg.solve(mass, tau + tau_f + jacobian.T @ f_ext)
    id_simplified = mass @ qdd - tau_f - jacobian.T @ f_ext
    kinetic = 0.5 * qd @ mass @ qd
    potential = pin.computePotentialEnergy(model, data, q)

    as_list = lambda a: [float(x) for x in np.ravel(a)]
    return dict(
        q=as_list(q), qd=as_list(qd), tau=as_list(tau), qdd=as_list(qdd), f_ext=as_list(f_ext),
        mass_matrix=as_list(mass), coriolis_matrix=as_list(coriolis), gravity_torque=as_list(gravity),
        foot=as_list(foot_position), jacobian=as_list(jacobian), com_positions=as_list(coms),
        forward_dynamics_full=as_list(fd_full), forward_dynamics_simplified=as_list(fd_simplified),
        inverse_dynamics_full=as_list(id_full), inverse_dynamics_simplified=as_list(id_simplified),
        kinetic_energy=float(kinetic), potential_energy=float(potential),
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path,
                        default=Path(__file__).resolve().parent.parent / "data" / "pinocchio_reference.json")
    args = parser.parse_args()
    rng = np.random.default_rng(SEED)
    sets = []

    def add_set(p):
        model = build_model(p)
        data = model.createData()
        states = [reference_state(model, data, p, rng) for _ in range(STATES_PER_SET)]
        sets.append(dict(params={k: (float(v) if np.isscalar(v) else [float(x) for x in v]) for k, v in p.items()},
                         states=states))

    for index in range(PARAMETER_SETS):
        # A level body every fourth set: the code paths that skip the yaw trigonometry.
        add_set(paper_default() if index == 0 else random_params(rng, level=index % 4 == 1))
    for slope in SINGLE_AXIS_SLOPES:
        add_set(random_params(rng, level=False, slope=slope))
    document = dict(
        generator="tests/pinocchio/generate_reference.py", pinocchio_version=pin.__version__, seed=SEED,
        matrix_layout="row-major 3x3", sets=sets,
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(document, indent=None, separators=(",", ":")) + "\n")
    print(f"wrote {len(sets)} parameter sets x {STATES_PER_SET} states to {args.out}")


if __name__ == "__main__":
    main()
