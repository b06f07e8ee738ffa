"""The paper's figures: joint angles of the full (solid) and simplified (dashed) model; and the
quadruped's workspaces (Figs. 3 and 4), a force polytope and the actuator sizing.

Figs. 5–10 of the paper are the three manoeuvres' two steps, in order: Fig. 5 is manoeuvre 1
step 1, Fig. 6 its step 2, …, Fig. 10 manoeuvre 3 step 2. Needs matplotlib (the ``[plot]``
extra).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np

from ._errors import ArgumentTypeError
from .study import StepRun

JOINTS = ("θ1 (hip yaw)", "θ2 (hip pitch)", "θ3 (knee)")


def _pyplot() -> Any:
    # The user's backend stays theirs: only the command line (``__main__``) chooses Agg.
    import matplotlib.pyplot as plt

    return plt


def _finish(fig: Any, path: "Path | None", created: bool = True) -> Any:
    """Lays out ``fig`` if this module ``created`` it (a user's figure keeps its layout), saves
    it to ``path`` and closes it if a path is given; returns ``fig``."""
    if created:
        fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
        _pyplot().close(fig)
    return fig


def figure_number(run: StepRun) -> int:
    """The paper's figure number of a step: 5 + 2 (manoeuvre − 1) + (step − 1)."""
    return 5 + 2 * (run.manoeuvre - 1) + (run.step - 1)


def _old_axes(ax: Any, axes: Any, function: str) -> Any:
    """``ax``, or the deprecated keyword ``axes`` (with a DeprecationWarning) if given."""
    if axes is None:
        return ax
    warnings.warn(f"{function}(axes=…) is deprecated: use ax=…", DeprecationWarning, stacklevel=3)
    if ax is not None:
        raise TypeError(f"{function}: give ax or axes, not both")
    return axes


def plot_step(run: StepRun, path: "Path | None" = None, ax: Any = None, *, axes: Any = None) -> Any:
    """One figure of the paper: a panel per joint, angle (deg) against time (s). Draws into
    ``ax`` (a sequence of three axes) if given, leaving the rest of their figure as it is,
    else into a new figure; saves it to ``path`` (and closes it) if given. Returns the figure.
    ``axes`` is the deprecated name of ``ax``."""
    plt = _pyplot()
    panels = _old_axes(ax, axes, "plot_step")
    created = panels is None
    if created:
        fig, panels = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    else:
        fig = panels[0].figure
    for j, ax in enumerate(panels):
        ax.plot(run.t, np.degrees(run.q_full[:, j]), "-", color="C0", label="complete model")
        ax.plot(run.t, np.degrees(run.q_simplified[:, j]), "--", color="C3", label="simplified model")
        ax.plot(run.t, np.degrees(run.q_des[:, j]), ":", color="0.5", label="command")
        ax.set_ylabel(f"{JOINTS[j]} (deg)")
        ax.grid(alpha=0.3)
    panels[0].legend(loc="best", fontsize=8)
    panels[-1].set_xlabel("time (s)")
    title = f"Fig. {figure_number(run)}: manoeuvre {run.manoeuvre}, step {run.step}"
    if created:
        fig.suptitle(title)
    else:
        panels[0].set_title(title)
    return _finish(fig, path, created)


def plot_difference(runs: List[StepRun], path: "Path | None" = None, ax: Any = None, *, axes: Any = None) -> Any:
    """The difference q_full − q_simplified (deg) of every step, a panel per joint; into
    ``ax`` (a sequence of three axes) if given, leaving the rest of their figure as it is;
    saved to ``path`` if given. Returns the figure. ``axes`` is the deprecated name of
    ``ax``."""
    plt = _pyplot()
    panels = _old_axes(ax, axes, "plot_difference")
    created = panels is None
    if created:
        fig, panels = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    else:
        fig = panels[0].figure
    for run in runs:
        diff = np.degrees(run.q_full - run.q_simplified)
        for j, ax in enumerate(panels):
            ax.plot(run.t, diff[:, j], label=f"manoeuvre {run.manoeuvre}, step {run.step}")
    for j, ax in enumerate(panels):
        ax.set_ylabel(f"Δ{JOINTS[j].split()[0]} (deg)")
        ax.grid(alpha=0.3)
    panels[0].legend(loc="best", fontsize=7, ncol=2)
    panels[-1].set_xlabel("time (s)")
    if created:
        fig.suptitle("Full minus simplified model")
    else:
        panels[0].set_title("Full minus simplified model")
    return _finish(fig, path, created)


def plot_controllers(comparison: Mapping[str, Any], path: "Path | None" = None, ax: Any = None) -> Any:
    """RMS tracking error (deg, log scale) of every controller and internal model, per task;
    into ``ax`` if given (the rest of its figure left as it is), saved to ``path`` if given.
    Returns the figure."""
    plt = _pyplot()
    results = comparison["results"]
    tasks = list(dict.fromkeys(r["task"] for r in results))
    laws = list(dict.fromkeys((r["controller"], r["internal_model"]) for r in results))
    width = 0.8 / len(laws)
    created = ax is None
    if created:
        fig, ax = plt.subplots(figsize=(9, 4.5))
    else:
        fig = ax.figure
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
    return _finish(fig, path, created)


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


# ---------------------------------------------------------------------------------------------
# The quadruped: workspaces (Figs. 3 and 4), a force polytope with the friction cone, and the
# actuator sizing over Table 1's displacement box (docs/model.md §16–§19).

#: Colours of the bound kinds of a workspace's samples ("inside" for samples inside).
BOUND_COLOURS = {
    "inside": "#8fd18f",
    "joint_limit": "#4c72b0",
    "unreachable": "#c0c0c0",
    "platform": "#dd8452",
    "ground": "#8c564b",
    "body": "#937860",
    "feet": "#da8bc3",
    "speed": "#ccb974",
    "acceleration": "#64b5cd",
}

#: Table 1's displacement box: half-widths along the hip frame's x_H, y_H, z_H (m).
TABLE1_HALF = (0.04, 0.025, 0.03)


def _axes(ax: Any, projection: "str | None" = None, figsize: Tuple[float, float] = (6, 5)) -> Tuple[Any, Any]:
    """`ax` and its figure, or a new figure with one axes."""
    if ax is not None:
        return ax.figure, ax
    plt = _pyplot()
    fig = plt.figure(figsize=figsize)
    return fig, fig.add_subplot(projection=projection)


def _slice(ws: Any, axis: int, value: float) -> Tuple[Any, ...]:
    """The samples of a workspace's first yaw on the grid plane nearest `value` along `axis`
    (0 x, 1 y, 2 z), as 2-D arrays in the plane's other two axes: (u, v, kind, inside, margin)."""
    nx, ny, nz = ws.grid_shape
    n = nx * ny * nz
    positions = ws.positions[:n].reshape(nz, ny, nx, 3)
    kinds = np.array(ws.bound_kind[:n]).reshape(nz, ny, nx)
    inside = ws.inside[:n].reshape(nz, ny, nx)
    margin = ws.margin[:n].reshape(nz, ny, nx)
    # Array axes are (z, y, x): grid axis k is array axis 2 - k.
    along = [positions[0, 0, :, 0], positions[0, :, 0, 1], positions[:, 0, 0, 2]][axis]
    index = int(np.argmin(np.abs(along - value)))
    take = lambda a: np.take(a, index, axis=2 - axis)  # noqa: E731
    others = [k for k in range(3) if k != axis]
    p = take(positions)
    return p[..., others[0]], p[..., others[1]], take(kinds), take(inside), take(margin)


def plot_workspace_slice(ws: Any, axis: int, value: float, ax: Any = None, frame: str = "W") -> Any:
    """A slice of a kinematic workspace: each grid cell coloured by the kind of its bound (inside
    cells green) with the contours of the joint-limit margin (deg) inside. `axis` is the normal
    of the slice (0 x, 1 y, 2 z), `value` its position (m)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    fig, ax = _axes(ax)
    u, v, kinds, inside, margin = _slice(ws, axis, value)
    names = list(BOUND_COLOURS)
    codes = np.where(inside, 0, np.vectorize(names.index)(kinds))
    ax.pcolormesh(u, v, codes, cmap=ListedColormap(list(BOUND_COLOURS.values())), vmin=-0.5, vmax=len(names) - 0.5,
                  shading="nearest")
    if inside.sum() > 3:
        levels = [2, 5, 10, 20, 40]
        cs = ax.contour(u, v, np.where(inside, np.degrees(margin), np.nan), levels=levels, colors="k", linewidths=0.6)
        ax.clabel(cs, fontsize=6, fmt="%g°")
    present = [0] + sorted(set(np.unique(codes)) - {0})
    ax.legend(handles=[Patch(color=BOUND_COLOURS[names[c]], label=names[c].replace("_", " ")) for c in present],
              fontsize=7, loc="upper right", framealpha=0.85)
    labels = ["x", "y", "z"]
    others = [k for k in range(3) if k != axis]
    ax.set_xlabel(f"{labels[others[0]]}_{frame} (m)")
    ax.set_ylabel(f"{labels[others[1]]}_{frame} (m)")
    ax.set_aspect("equal")
    if others[1] == 2:
        ax.invert_yaxis()  # z toward the ground: up is −z
    return fig


def plot_workspace_frontier(ws: Any, ax: Any = None) -> Any:
    """The frontier of a kinematic workspace (its first yaw) in 3-D, coloured by the joint-limit
    margin (deg), z toward the ground drawn downward."""
    fig, ax = _axes(ax, projection="3d")
    f = ws.frontier()
    p = ws.positions[f]
    sc = ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=np.degrees(ws.margin[f]), cmap="viridis", s=4)
    fig.colorbar(sc, ax=ax, shrink=0.6, pad=0.15, label="joint-limit margin (deg)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    ax.invert_zaxis()
    return fig


def _rz(psi: float) -> Any:
    return np.array([[math.cos(psi), -math.sin(psi), 0.0], [math.sin(psi), math.cos(psi), 0.0], [0.0, 0.0, 1.0]])


def plot_feet_workspaces(quad: Any, leg_ws: Any, ax: Any = None) -> Any:
    """Top view of the body frame B: the platform, and for each leg FR's workspace (a slice at
    the nominal foot's height, inside samples) turned by the leg's mounting yaw and moved to its
    hip, with Table 1's displacement box around each nominal foot."""
    from matplotlib.patches import Polygon, Rectangle

    fig, ax = _axes(ax)
    qp = quad.params
    foot = quad.leg.forward_kinematics(qp.nominal_stance)
    u, v, _, inside, _ = _slice(leg_ws, 2, foot[2])
    points = np.column_stack([u[inside], v[inside], np.full(inside.sum(), foot[2])])
    half = qp.side / 2
    ax.add_patch(Rectangle((-half, -half), qp.side, qp.side, facecolor="0.85", edgecolor="k", label="platform"))
    hips = quad.hip_positions()
    box = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.array(TABLE1_HALF[:2]) + foot[:2]
    for i, (name, psi) in enumerate(zip(quad.leg_names(), qp.mounting_yaw)):
        r = _rz(psi)
        mapped = hips[i] + points @ r.T
        ax.scatter(mapped[:, 0], mapped[:, 1], s=3, color=f"C{i}", alpha=0.35, lw=0, label=f"{name}'s workspace")
        corners = hips[i][:2] + box @ r[:2, :2].T
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor="k", lw=1.2,
                             label="Table 1 box" if i == 0 else None))
        nominal = hips[i] + r @ foot
        ax.plot(*nominal[:2], "k+", ms=8)
        ax.plot(*hips[i][:2], "ko", ms=3)
        ax.annotate(name, hips[i][:2] * 0.8, ha="center", va="center", fontsize=9, weight="bold")
    ax.plot([], [], "k+", label="nominal foot")
    ax.set_xlabel("x_B (m), forward")
    ax.set_ylabel("y_B (m), right")
    ax.set_aspect("equal")
    ax.invert_yaxis()  # y to the right seen from above with x up is a left-handed picture: flip y
    ax.legend(fontsize=6, loc="center", markerscale=3, framealpha=0.85,
              title=f"slice at the foot's z_H = {foot[2]:.2f} m", title_fontsize=6)
    ax.grid(alpha=0.3)
    return fig


def fig03_workspace(quad: Any, robot_ws: Any, leg_ws: Any) -> Any:
    """Fig. 3: the robot's kinematic workspace (body positions, W) sliced at the nominal height
    (x–y) and at y = 0 (x–z), its frontier in 3-D, and the four feet's workspaces around the
    platform with Table 1's box at each nominal foot."""
    plt = _pyplot()
    fig = plt.figure(figsize=(13, 10.5))
    nominal_z = -float(quad.leg.forward_kinematics(quad.params.nominal_stance)[2])
    plot_workspace_slice(robot_ws, 2, nominal_z, ax=fig.add_subplot(2, 2, 1))
    fig.axes[-1].set_title(f"(a) body positions, x–y at z_W = {nominal_z:.2f} m")
    plot_workspace_slice(robot_ws, 1, 0.0, ax=fig.add_subplot(2, 2, 2))
    fig.axes[-1].set_title("(b) body positions, x–z at y_W = 0")
    ax = fig.add_subplot(2, 2, 3, projection="3d")
    plot_workspace_frontier(robot_ws, ax=ax)
    ax.set_title(f"(c) frontier, volume {robot_ws.volume() * 1e6:.0f} cm³")
    ax = fig.add_subplot(2, 2, 4)
    plot_feet_workspaces(quad, leg_ws, ax=ax)
    ax.set_title("(d) the feet's workspaces (FR's, by mounting) and Table 1's box")
    fig.suptitle("Fig. 3: kinematic workspace of the quadruped (feet fixed at the nominal stance)")
    fig.tight_layout()
    return fig


def fig04_static_workspace(static_ws: Any) -> Any:
    """Fig. 4: the static workspace at one height, a panel per stance set (all four feet, each
    tripod), coloured by the load margin (the largest factor on the weight its feet hold), the
    contour of the poses where the actual weight is held (``held``: a margin ≥ 1 is not
    enough where a least normal force needs a larger load) bounding the static workspace;
    grey where the pose is unreachable, white where no load can be held."""
    plt = _pyplot()
    nx, ny, _ = static_ws.grid_shape
    p = static_ws.positions.reshape(ny, nx, 3)
    margins = static_ws.margins.reshape(ny, nx, -1)
    held = static_ws.held.reshape(ny, nx, -1).astype(float)
    reachable = static_ws.reachable.reshape(ny, nx)
    fig, axes = plt.subplots(1, 5, figsize=(17, 4.3), sharey=True, layout="constrained")
    top = np.nanmax(margins) if np.isfinite(margins).any() else 1.0
    for k, (ax, name) in enumerate(zip(axes, static_ws.stances)):
        ax.pcolormesh(p[..., 0], p[..., 1], np.where(reachable, np.nan, 0.0), cmap="Greys", vmin=-1, vmax=2,
                      shading="nearest")
        m = ax.pcolormesh(p[..., 0], p[..., 1], margins[..., k], cmap="magma", vmin=0, vmax=top, shading="nearest")
        if held[..., k].any():
            ax.contour(p[..., 0], p[..., 1], held[..., k], levels=[0.5], colors="cyan", linewidths=1.5)
        ax.set_title("four feet" if name == "all" else f"tripod, {name[3:]} lifted")
        ax.set_xlabel("x_W (m)")
        ax.set_aspect("equal")
    axes[0].set_ylabel("y_W (m)")
    axes[0].invert_yaxis()
    fig.colorbar(m, ax=axes, shrink=0.9, label="load margin (× weight)")
    z = p[0, 0, 2]
    fig.suptitle(f"Fig. 4: static workspace of the level body at z_W = {z:.2f} m: load margin (cyan: the bound of "
                 "the poses holding the weight; white: no load held; grey: unreachable)")
    return fig


def plot_force_polytope(polytope: Any, ax: Any = None, *, quad: Any = None) -> Any:
    """A :class:`~pyquadleg.ForcePolytope` (N, in H), a parallelepiped, into the 3-D axes ``ax``
    if given, else a new figure. With ``quad`` (a Quadruped), also its foot's friction cone
    (μ, between the normal-force bounds, on level ground) and Table 1's four foot loads, each
    green if the polytope holds it. z_H toward the ground: a supporting force has F_z < 0,
    drawn upward. Returns the figure.

    Passing a Quadruped as ``polytope`` is deprecated (a DeprecationWarning): it plots the
    polytope of its leg at the nominal stance for its torque limits, with ``quad`` that
    quadruped."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    from . import _pyquadleg

    if isinstance(polytope, _pyquadleg.Quadruped):
        warnings.warn("plot_force_polytope(quadruped) is deprecated: pass a ForcePolytope, "
                      "e.g. quad.leg.force_polytope(q, torque_limit), and quad=quadruped",
                      DeprecationWarning, stacklevel=2)
        quad = polytope if quad is None else quad
        qp = polytope.params
        polytope = polytope.leg.force_polytope(qp.nominal_stance, qp.leg.torque_limit)
    if not isinstance(polytope, _pyquadleg.ForcePolytope):
        raise ArgumentTypeError("polytope", f"polytope must be a ForcePolytope, got {type(polytope).__name__}")
    fig, ax = _axes(ax, projection="3d", figsize=(7.5, 6.5))
    v = polytope.vertices
    faces = []
    for j in range(3):
        for bit in (0, 1):
            ks = [k for k in range(8) if (k >> j) & 1 == bit]
            # The four vertices of this face in cyclic order: the other two bits as a Gray code.
            a, b = [i for i in range(3) if i != j]
            order = sorted(ks, key=lambda k: [0, 1, 3, 2].index(((k >> a) & 1) | (((k >> b) & 1) << 1)))
            faces.append(v[order])
    ax.add_collection3d(Poly3DCollection(faces, facecolor="C0", edgecolor="C0", alpha=0.15, lw=0.8))
    limit = tuple(float(x) for x in polytope.torque_limit)
    ax.scatter(*v.T, color="C0", s=10, label=f"force polytope, τ_max = {limit} N m")
    if quad is not None:
        qp = quad.params
        theta = np.linspace(0, 2 * np.pi, 49)
        fn = np.linspace(qp.normal_min, qp.normal_max, 12)
        T, N = np.meshgrid(theta, fn)
        ax.plot_surface(qp.mu * N * np.cos(T), qp.mu * N * np.sin(T), -N, color="C1", alpha=0.25, lw=0)
        ax.plot(qp.mu * qp.normal_max * np.cos(theta), qp.mu * qp.normal_max * np.sin(theta),
                -qp.normal_max * np.ones_like(theta), color="C1", label=f"friction cone, μ = {qp.mu}, "
                f"{qp.normal_min:g}–{qp.normal_max:g} N")
        g = float(np.linalg.norm(qp.gravity))
        loads = np.array([[sx * 1.0 * g, sy * 0.5 * g, -4.5 * g] for sx in (1, -1) for sy in (1, -1)])
        inside = np.asarray(polytope.contains(loads))
        ax.scatter(*loads.T, color=["g" if c else "r" for c in inside], marker="x", s=40, depthshade=False,
                   label="Table 1 loads (green: held)")
    ax.set_xlabel("F_x (N)")
    ax.set_ylabel("F_y (N)")
    ax.set_zlabel("F_z (N)")
    ax.invert_zaxis()
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Foot forces one leg holds at rest, H frame")
    return fig


def actuator_sizing(quad: Any, points: int = 33) -> Any:
    """The actuator-sizing map: over Table 1's displacement box around the nominal foot (in H),
    the torque each joint needs (the largest |u_j| over Table 1's four load sign combinations,
    u = G − Jᵀ F), as a fraction of its limit: in x–z (top, the largest over the box's y) and
    in x–y (bottom, the largest over its z). The largest of each panel is Table 1's sizing."""
    plt = _pyplot()
    qp = quad.params
    leg = quad.leg
    foot = leg.forward_kinematics(qp.nominal_stance)
    half = np.array(TABLE1_HALF)
    limit = np.array(qp.leg.torque_limit)
    g = float(np.linalg.norm(qp.gravity))
    loads = [np.array([sx * 1.0 * g, sy * 0.5 * g, -4.5 * g]) for sx in (1, -1) for sy in (1, -1)]
    axes_points = [np.linspace(foot[k] - half[k], foot[k] + half[k], n) for k, n in enumerate((points, 13, points))]
    # Array axes (z, y, x), x fastest like the core's grids.
    Z, Y, X = np.meshgrid(axes_points[2], axes_points[1], axes_points[0], indexing="ij")
    p = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    q = leg.inverse_kinematics(p)
    need = np.max([np.abs(leg.static_torque(q, np.tile(f, (len(q), 1)))) for f in loads], axis=0)
    need = need.reshape(Z.shape + (3,))
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), layout="constrained")
    for row, (b, collapse) in enumerate(((2, 1), (1, 0))):
        shown = need.max(axis=collapse)  # (z, x) or (y, x)
        A, B = np.meshgrid(axes_points[0], axes_points[b])
        for j in range(3):
            ax = axes[row, j]
            share = shown[..., j] / limit[j]
            m = ax.pcolormesh(A, B, share, cmap="RdYlGn_r", vmin=0, vmax=1.2, shading="nearest")
            cs = ax.contour(A, B, share, levels=[0.25, 0.5, 0.75, 0.9, 1.0], colors="k", linewidths=0.6)
            ax.clabel(cs, fontsize=6, fmt="%g")
            k = np.unravel_index(int(np.argmax(shown[..., j])), share.shape)
            ax.plot(A[k], B[k], "k*", ms=10)
            ax.set_title(f"q{j + 1}: needs up to {shown[..., j].max():.2f} of its {limit[j]:g} N m")
            ax.set_xlabel("x_H (m)")
            ax.set_ylabel(f"{'xyz'[b]}_H (m)")
            if b == 2:
                ax.invert_yaxis()
    fig.colorbar(m, ax=axes, shrink=0.8, label="needed torque / limit")
    fig.suptitle("Actuator sizing over Table 1's box under its loads (top: x–z, largest over y_H; "
                 "bottom: x–y, largest over z_H; ★ the largest)")
    return fig


def write_quadruped_figures(out: Path) -> List[Path]:
    """``fig03_workspace.png``, ``fig04_static_workspace.png``, ``force_polytope.png`` and
    ``actuator_sizing.png`` for the preset quadruped in ``out``; returns the paths."""
    from . import _pyquadleg

    plt = _pyplot()
    out.mkdir(parents=True, exist_ok=True)
    quad = _pyquadleg.Quadruped(_pyquadleg.QuadrupedParams.preset())
    nominal = -float(quad.leg.forward_kinematics(quad.params.nominal_stance)[2])
    centre = np.array([0.0, 0.0, nominal])
    # Boxes enclosing each workspace.
    robot_ws = quad.robot_workspace(centre - [0.12, 0.12, 0.12], centre + [0.12, 0.12, 0.14], (49, 49, 53))
    leg_ws = quad.leg_workspace((-0.02, -0.2, -0.2), (0.24, 0.2, 0.24), (53, 81, 89))
    static_ws = quad.static_workspace(centre - [0.1, 0.1, 0.0], centre + [0.1, 0.1, 0.0], (49, 49, 1))
    figures = {
        "fig03_workspace.png": fig03_workspace(quad, robot_ws, leg_ws),
        "fig04_static_workspace.png": fig04_static_workspace(static_ws),
        "force_polytope.png": plot_force_polytope(
            quad.leg.force_polytope(quad.params.nominal_stance, quad.params.leg.torque_limit), quad=quad),
        "actuator_sizing.png": actuator_sizing(quad),
    }
    paths = []
    for name, fig in figures.items():
        path = out / name
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_force_study(study: Dict[str, Any]) -> Any:
    """The force-control study (``force_study()``'s dict) in three panels: the simplified
    model's foot-force error at rest over the sagittal plane (% of 4.5 g N, with the 5 %
    contour), the largest joint speed at which a model without C stays within 5 % and 1 mm,
    and the stance forces asked for and held with each internal model. Returns the figure."""
    plt = _pyplot()
    points = study["envelope"]
    x = np.array([p["x"] for p in points])
    z = np.array([p["z"] for p in points])
    force = np.array([p["force_error_at_rest_pct"] for p in points])
    speed = np.array([np.nan if p["max_speed_without_coriolis_rad_s"] is None
                      else p["max_speed_without_coriolis_rad_s"] for p in points])
    fig, axes = plt.subplots(1, 3, figsize=(16, 5))
    ax = axes[0]
    m = ax.scatter(x, z, c=np.minimum(force, 60.0), cmap="magma_r", s=60, marker="s", vmin=0, vmax=60)
    if len(np.unique(x)) > 2 and len(np.unique(z)) > 2:
        ax.tricontour(x, z, force, levels=[5.0], colors="k", linewidths=1.0)
    fig.colorbar(m, ax=ax, label="force error at rest (% of 4.5 g N, clipped at 60)")
    ax.set_title(f"Simplified model (no C, no G): |J⁻ᵀG| / load\nmedian {np.median(force):.1f} %, "
                 f"min {force.min():.1f} %")
    ax = axes[1]
    m = ax.scatter(x, z, c=speed, cmap="viridis", s=60, marker="s", vmin=0,
                   vmax=study["settings"]["max_speed"])
    fig.colorbar(m, ax=ax, label="largest joint speed within 5 % and 1 mm (rad/s)")
    ax.set_title("Without C only (G compensated): where speed breaks it")
    pad = study["settings"]["grid_step"]
    for ax in axes[:2]:
        ax.set_xlim(x.min() - pad, x.max() + pad)
        ax.set_ylim(z.max() + pad, z.min() - pad)  # z down
        ax.set_aspect("equal")
        ax.set_xlabel("x_H (m)")
        ax.set_ylabel("z_H (m, down)")
    ax = axes[2]
    stance = study["stance"]
    labels = [s["load"].replace("supporting", "sup.") for s in stance]
    positions = np.arange(len(stance))
    demand = [-s["demand_n"][2] for s in stance]
    full = [-s["full_n"][2] for s in stance]
    simplified = [-s["simplified_n"][2] for s in stance]
    ax.bar(positions - 0.25, demand, 0.25, label="asked for, F_d")
    ax.bar(positions, full, 0.25, label="held, full model")
    ax.bar(positions + 0.25, simplified, 0.25, label="held, simplified model")
    ax.set_xticks(positions, labels, rotation=20, ha="right")
    ax.set_ylabel("normal ground force (N)")
    swing = {s["model"]: s for s in study["swing"]}
    ax.set_title(f"Stance: the simplified model errs by J⁻ᵀG\nswing RMS foot error: full "
                 f"{swing['full']['rms_error_mm']:.2f} mm, simplified {swing['simplified']['rms_error_mm']:.1f} mm")
    ax.legend(loc="lower right")
    fig.suptitle("Force control at the foot: Cartesian impedance, full against simplified internal model")
    fig.tight_layout()
    return fig
