"""Workspaces and Table 1 as requirements (docs/model.md §19) from Python: the nominal pose in the
kinematic workspace, volumes that converge as the grid refines, frontiers within a grid step
of a joint limit, Table 1's actuator sizing recomputed in numpy from the leg's own statics, the
static workspace's centre, and bad arguments that name themselves."""

import math

import numpy as np
import pytest

import pyquadleg as ql

QP = ql.QuadrupedParams.preset()
QUAD = ql.Quadruped(QP)
LEG = QUAD.leg
G = 9.81
MASS = QP.body_mass + 4 * (QP.leg.m1 + QP.leg.m2 + QP.leg.m3)
NOMINAL = np.array([0.0, 0.0, -0.11])
# A box around the nominal pose enclosing the robot's kinematic workspace.
BODY_LOWER, BODY_UPPER = NOMINAL - [0.15, 0.15, 0.14], NOMINAL + [0.15, 0.15, 0.14]
# A box in H enclosing most of a leg's workspace.
FOOT_LOWER, FOOT_UPPER = np.array([-0.02, -0.2, -0.2]), np.array([0.24, 0.2, 0.24])


def test_the_nominal_pose_is_inside_the_kinematic_workspace():
    one = QUAD.robot_workspace(NOMINAL, NOMINAL, (1, 1, 1))
    assert one.inside.tolist() == [True] and one.margin[0] > 0
    assert one.bound_kind == ["joint_limit"]
    ws = QUAD.robot_workspace(BODY_LOWER, BODY_UPPER, (9, 9, 9))
    centre = np.flatnonzero(np.all(np.isclose(ws.positions, NOMINAL, atol=1e-12), axis=1))
    assert len(centre) == 1 and ws.inside[centre[0]]
    assert ws.positions.shape == (9 ** 3, 3) and ws.grid_shape == (9, 9, 9)
    # x fastest.
    assert np.allclose(ws.positions[1] - ws.positions[0], [ws.spacing[0], 0, 0], rtol=0, atol=1e-15)
    assert not ws.touches_boundary()
    kinds = set(ws.bound_kind)
    assert "joint_limit" in kinds and kinds - {"joint_limit"}, kinds
    assert np.all(np.isnan(ws.margin[~ws.inside])) and np.all(ws.margin[ws.inside] >= 0)
    assert len(ws.bound) == len(ws.bound_kind) == len(ws.inside)
    # The leg's own workspace holds the nominal foot.
    foot = LEG.forward_kinematics(QP.nominal_stance)
    leg = QUAD.leg_workspace(foot, foot, (1, 1, 1), leg="HL")
    assert leg.inside.tolist() == [True]


def test_yaws_are_sampled_block_by_block():
    ws = QUAD.robot_workspace(BODY_LOWER, BODY_UPPER, (5, 5, 5), yaws=(0.0, 0.1, -0.3))
    n = 125
    assert ws.yaw_values == [0.0, 0.1, -0.3] and ws.positions.shape == (3 * n, 3)
    assert np.array_equal(ws.yaws, np.repeat([0.0, 0.1, -0.3], n))
    assert np.array_equal(ws.positions[:n], ws.positions[n:2 * n])
    # Turning the body away from its feet shrinks the workspace.
    assert ws.volume(2) < ws.volume(0)
    assert np.all(ws.frontier(1) >= n) and np.all(ws.frontier(1) < 2 * n)


@pytest.mark.parametrize("which", ["robot", "leg"])
def test_volumes_converge_as_the_grid_refines(which):
    volumes = []
    counts = (9, 17, 33, 65)  # the step halved each time
    for n in counts:
        if which == "robot":
            ws = QUAD.robot_workspace(BODY_LOWER, BODY_UPPER, (n, n, n))
            assert not ws.touches_boundary()
        else:
            ws = QUAD.leg_workspace(FOOT_LOWER, FOOT_UPPER, (n, n, n))
            assert not ws.touches_boundary()
        volumes.append(ws.volume())
    print(f"{which} workspace volume (m^3) at n = {counts} points per axis: {volumes}")
    changes = np.abs(np.diff(volumes)) / volumes[-1]
    # The changes shrink and the last is within 2 %.
    assert changes[-1] < 0.02, (volumes, changes)
    assert changes[-1] < changes[0], (volumes, changes)


def test_frontier_samples_are_within_a_grid_step_of_a_joint_limit():
    # Foot in H: a step h of the foot moves each joint by at most h ‖J⁻¹‖; where the outside
    # neighbours all fail by a joint limit the margin is at most that.
    largest = []
    for n in (29, 57):
        ws = QUAD.leg_workspace(FOOT_LOWER, FOOT_UPPER, (n, n, n))
        h = max(ws.spacing)
        kinds = np.array(ws.bound_kind)
        inside = ws.inside
        nx, ny, nz = ws.grid_shape
        frontier = ws.frontier()
        assert len(frontier) > 0 and np.all(inside[frontier])
        margins = []
        q = LEG.inverse_kinematics(ws.positions[frontier])
        for f, qi in zip(frontier.tolist(), q):
            i, j, k = f % nx, (f // nx) % ny, f // (nx * ny)
            neighbours = [f + s for s, ok in ((-1, i > 0), (1, i < nx - 1), (-nx, j > 0), (nx, j < ny - 1),
                                               (-nx * ny, k > 0), (nx * ny, k < nz - 1)) if ok]
            outside = [m for m in neighbours if not inside[m]]
            assert outside
            if all(kinds[m] == "joint_limit" for m in outside):
                jinv = np.linalg.inv(LEG.jacobian(qi))
                bound = h * np.abs(jinv).sum(axis=1).max()
                assert ws.margin[f] <= 1.5 * bound, (ws.positions[f], ws.margin[f], bound)  # 1.5: the curvature
                margins.append(ws.margin[f])
        assert len(margins) > 100
        largest.append(np.median(margins))
    # Half the step, about half the margin.
    assert largest[1] < 0.75 * largest[0], largest


def table1_box():
    nominal = LEG.forward_kinematics(QP.nominal_stance)
    half = np.array([0.04, 0.025, 0.03])
    axes = [np.linspace(nominal[k] - half[k], nominal[k] + half[k], n) for k, n in enumerate((9, 7, 7))]
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def test_table1_sizing_against_numpy_over_the_box():
    report = ql.table1_requirements(QP)
    assert isinstance(report, ql.Table1Report)
    assert report.passed == all(r["pass"] for r in report.requirements)
    assert np.allclose(report.sizing, [1.0, 7.2, 2.8], atol=0.05), report.sizing
    assert np.array_equal(report.torque_limit, QP.leg.torque_limit)
    assert report.points == 9 * 7 * 7 + 11
    for r in report.requirements:
        assert set(r) == {"name", "pass", "margin", "unit", "detail"} and r["pass"] == (r["margin"] >= 0)
    # The preset meets every requirement but the foot's speed, which its 2π rad/s joints give only
    # where the knee is bent enough (the box's far corners are near the knee's stretch).
    assert [r["pass"] for r in report.requirements] == [True, False, True, True, True, True]
    q = LEG.inverse_kinematics(table1_box())
    needed = np.zeros(3)
    for sx in (1, -1):
        for sy in (1, -1):
            force = np.array([sx * 1.0 * G, sy * 0.5 * G, -4.5 * G])
            needed = np.maximum(needed, np.abs(LEG.static_torque(q, np.tile(force, (len(q), 1)))).max(axis=0))
    assert np.allclose(report.sizing, needed, rtol=1e-12, atol=0)
    torque = next(r for r in report.requirements if "torque limits" in r["name"])
    assert torque["margin"] == pytest.approx((np.array(QP.leg.torque_limit) - needed).min(), rel=1e-12)
    # Weaker joints fail that requirement, by what they lack.
    weak = QP.leg.replace(torque_limit=(3.0, 6.0, 4.0))
    failing = ql.table1_requirements(ql.QuadrupedParams(leg=weak))
    assert not failing.passed
    torque = next(r for r in failing.requirements if "torque limits" in r["name"])
    assert not torque["pass"] and torque["margin"] == pytest.approx(6.0 - needed[1], rel=1e-12)


def test_table1_monte_carlo_is_reproducible():
    mc = ql.table1_monte_carlo(QP, samples=200, seed=2007)
    assert mc.samples == 200 and mc.seed == 2007 and 0.0 <= mc.pass_share <= 1.0
    assert list(mc.per_requirement) == [r["name"] for r in ql.table1_requirements(QP).requirements]
    assert all(mc.pass_share <= share <= 1.0 for share in mc.per_requirement.values())
    assert mc.sizing_p95.shape == (3,) and np.all(mc.sizing_p95 > 0)
    again = ql.table1_monte_carlo(QP, samples=200, seed=2007)
    assert (again.pass_share, again.per_requirement) == (mc.pass_share, mc.per_requirement)
    assert np.array_equal(again.sizing_p95, mc.sizing_p95)
    other = ql.table1_monte_carlo(QP, samples=200, seed=1)
    assert not np.array_equal(other.sizing_p95, mc.sizing_p95)
    # The sizing's 95th percentile over ± 10 % designs and loads is above the preset's own.
    assert np.all(mc.sizing_p95 > ql.table1_requirements(QP).sizing)


def test_the_static_workspace_centre_holds_four_times_the_normal_limit_over_the_weight():
    sw = QUAD.static_workspace(NOMINAL, NOMINAL, (1, 1, 1))
    assert sw.stances == ["all", "no FR", "no FL", "no HR", "no HL"]
    assert sw.reachable.tolist() == [True] and sw.margins.shape == (1, 5)
    assert sw.margins[0, 0] == pytest.approx(4 * 100 / (MASS * G), rel=1e-7)
    # Every normal force at its largest there; each tripod's centre of mass on its edge.
    assert sorted(sw.binding[0][0]) == sorted(f"{leg} normal force max" for leg in QUAD.leg_names())
    assert np.all(np.isnan(sw.margins[0, 1:]))
    # The same margin from the force distribution's own load margin.
    factor, _ = QUAD.margin_stance(NOMINAL, np.zeros(3), QUAD.nominal_feet(NOMINAL, np.zeros(3)))
    assert factor == pytest.approx(sw.margins[0, 0], rel=1e-9)
    # Over a grid: unreachable samples have no margin; each tripod holds its weight somewhere.
    grid = QUAD.static_workspace(NOMINAL - [0.05, 0.05, 0], NOMINAL + [0.05, 0.05, 0], (11, 11, 1))
    assert np.all(np.isnan(grid.margins[~grid.reachable]))
    assert np.all(np.nanmax(grid.margins[:, 1:], axis=0) > 1.0)


def test_bad_arguments_name_themselves():
    def names(argument, call):
        with pytest.raises((ql.ArgumentError, ql.ArgumentTypeError)) as info:
            call()
        assert info.value.argument == argument and str(info.value).startswith(argument), repr(info.value)

    box = (BODY_LOWER, BODY_UPPER)
    names("counts", lambda: QUAD.robot_workspace(*box, (0, 3, 3)))
    names("counts", lambda: QUAD.robot_workspace(*box, (3, 3)))
    names("counts", lambda: QUAD.robot_workspace(*box, "abc"))
    names("counts", lambda: QUAD.robot_workspace(*box, (1.5, 3, 3)))
    names("counts", lambda: QUAD.robot_workspace(*box, (10_000, 10_000, 10)))
    names("upper", lambda: QUAD.robot_workspace(BODY_UPPER, BODY_LOWER, (3, 3, 3)))
    names("lower", lambda: QUAD.robot_workspace((np.nan, 0, 0), BODY_UPPER, (3, 3, 3)))
    names("yaws", lambda: QUAD.robot_workspace(*box, (3, 3, 3), yaws=()))
    names("yaws", lambda: QUAD.robot_workspace(*box, (3, 3, 3), yaws=(np.inf,)))
    names("leg", lambda: QUAD.leg_workspace(*box, (3, 3, 3), leg="XX"))
    names("leg", lambda: QUAD.leg_workspace(*box, (3, 3, 3), leg=0))
    names("cone", lambda: QUAD.static_workspace(*box, (1, 1, 1), cone="cubic"))
    names("faces", lambda: QUAD.static_workspace(*box, (1, 1, 1), cone="pyramid", faces=2))
    ws = QUAD.robot_workspace(*box, (3, 3, 3))
    names("yaw_index", lambda: ws.volume(1))
    names("yaw_index", lambda: ws.frontier(-1))
    names("params", lambda: ql.table1_requirements(None))
    names("params", lambda: ql.table1_monte_carlo(QUAD))
    names("samples", lambda: ql.table1_monte_carlo(QP, samples=0))
    names("seed", lambda: ql.table1_monte_carlo(QP, samples=1, seed=-1))


def test_table1_monte_carlo_draws_around_the_given_leg():
    """A 0.16 m shank passes every requirement at its nominal values, the paper's 0.08 m one
    does not (its foot is too slow): their Monte Carlos differ, each around its own leg."""
    long = ql.QuadrupedParams(leg=QP.leg.replace(a3=0.16, r3=0.08))
    assert ql.table1_requirements(long).passed and not ql.table1_requirements(QP).passed
    short_mc = ql.table1_monte_carlo(QP, samples=40, seed=3)
    long_mc = ql.table1_monte_carlo(long, samples=40, seed=3)
    assert long_mc.pass_share > 0.5 > short_mc.pass_share
    # A longer shank needs more knee torque for the same loads.
    assert long_mc.sizing_p95[2] > short_mc.sizing_p95[2]
