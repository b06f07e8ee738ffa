"""Statics with the hip held and the force polytope (docs/model.md §5a) against pycapacity,
inverse dynamics at rest, and the torque box; and their bad arguments."""

import math
import warnings

import numpy as np
import pytest

with warnings.catch_warnings():
    # pycapacity imports numpy.matlib, which warns of its deprecation.
    warnings.simplefilter("ignore", PendingDeprecationWarning)
    import pycapacity.robot

import pyquadleg as ql

RNG = np.random.default_rng(11)
LIMIT = np.array([3.0, 9.0, 4.0])  # the quadruped preset's torque limits (N m)


def random_leg(rng):
    """The paper's leg with lengths and masses within ±30 % and gravity tilted up to 30°."""
    d = ql.LegParams.paper_default()
    f = rng.uniform(0.7, 1.3, 6)
    a2, a3 = d.a2 * f[0], d.a3 * f[1]
    tilt, heading = rng.uniform(0, 0.52), rng.uniform(-math.pi, math.pi)
    gravity = 9.81 * np.array([math.sin(tilt) * math.cos(heading), math.sin(tilt) * math.sin(heading), math.cos(tilt)])
    return ql.Leg(d.replace(a2=a2, a3=a3, r2=a2 / 2, r3=a3 / 2, m2=d.m2 * f[2], m3=d.m3 * f[3], d1=d.d1 * f[4],
                            gravity=tuple(gravity)))


def regular_q(rng, leg):
    """Joint angles where J is well away from singular (knee ≥ 3° from straight, foot ≥ 2 % of the
    reach from the yaw axis)."""
    p = leg.params
    while True:
        q = rng.uniform(-math.pi, math.pi, 3)
        rho = p.a2 * math.cos(q[1]) + p.a3 * math.cos(q[1] + q[2])
        if abs(math.sin(q[2])) > 0.05 and abs(rho) > 0.02 * (p.a2 + p.a3):
            return q


def with_decimal_gravity_torque(leg, q):
    """The leg with its gravity vector nudged so that G(q) has four decimals (N m).

    pycapacity rounds its torque vertices, tau - t_bias, to 7 decimals before mapping them to
    forces, which moves its force vertices by up to ~1e-6 N; with G and the limits on a decimal
    grid that rounding is exact and the two can agree to 1e-9. G is linear in g: its columns are
    G(q) of the same leg under unit gravity along x, y and z of H."""
    p = leg.params
    columns = np.column_stack([ql.Leg(p.replace(gravity=tuple(e))).gravity_torque(q) for e in np.eye(3)])
    g = np.linalg.solve(columns, np.round(leg.gravity_torque(q), 4))
    assert np.linalg.norm(g - np.array(p.gravity)) < 0.05
    nudged = ql.Leg(p.replace(gravity=tuple(g)))
    assert np.array_equal(np.round(nudged.gravity_torque(q), 4), np.round(leg.gravity_torque(q), 4))
    return nudged


def case(rng, leg):
    q = regular_q(rng, leg)
    return with_decimal_gravity_torque(leg, q), q, np.round(rng.uniform(0.5, 10.0, 3), 3)


CASES = [case(RNG, leg) for leg in [ql.Leg(ql.LegParams.paper_default())] + [random_leg(RNG) for _ in range(7)]]


def matched(ours, theirs, tol):
    """Whether two (8, 3) vertex sets are equal as sets: each of ours within tol of a distinct one
    of theirs."""
    distance = np.linalg.norm(ours[:, None, :] - theirs[None, :, :], axis=2)
    nearest = distance.argmin(axis=1)
    return len(set(nearest)) == len(ours) and distance.min(axis=1).max() <= tol


@pytest.mark.parametrize("index", range(len(CASES)))
def test_vertices_equal_pycapacitys(index):
    # pycapacity's force polytope is {f : J^T f = tau - t_bias, t_min <= tau <= t_max}, f the force the
    # robot applies. With t_bias = G, f = J^-T (tau - G) = -F_e: the ground's force on the foot is its
    # negative, F_e = J^-T (G - tau).
    leg, q, limit = CASES[index]
    poly = ql.force_polytope(leg, q, limit)
    theirs = pycapacity.robot.force_polytope(leg.jacobian(q), limit, -limit, leg.gravity_torque(q))
    f_e = -np.asarray(theirs.vertices).T
    assert poly.vertices.shape == (8, 3) and f_e.shape == (8, 3)
    assert matched(poly.vertices, f_e, 1e-9), (poly.vertices, f_e)
    # Its torque vertices are tau - G for each vertex; ours hold tau = G - J^T F_e = the box's corners.
    held = leg.static_torque(np.broadcast_to(q, (8, 3)), poly.vertices)
    assert matched(held, np.asarray(theirs.torque_vertices).T + leg.gravity_torque(q), 1e-9)


@pytest.mark.parametrize("index", range(len(CASES)))
def test_half_spaces_agree_with_pycapacitys_hull(index):
    leg, q, limit = CASES[index]
    poly = ql.force_polytope(leg, q, limit)
    theirs = pycapacity.robot.force_polytope(leg.jacobian(q), limit, -limit, leg.gravity_torque(q))
    theirs.find_halfplanes()
    h, d = np.asarray(theirs.H), np.asarray(theirs.d).ravel()
    centre = poly.vertices.mean(axis=0)
    forces = centre + (poly.vertices[RNG.integers(0, 8, 400)] - centre) * RNG.uniform(0, 2, (400, 1)) \
        + RNG.normal(0, 1, (400, 3))
    ours = np.all(forces @ poly.A.T <= poly.b, axis=1)
    # Their hull is of the robot's force -F_e.
    hull = np.all((-forces) @ h.T <= d + 1e-9, axis=1)
    margin = poly.margin(forces)
    clear = np.abs(margin) > 1e-6
    assert np.array_equal(ours[clear], hull[clear])
    assert 0 < ours.sum() < len(ours)


def test_polytope_arrays_and_active_rows():
    leg, q, limit = CASES[0]
    poly = ql.force_polytope(leg, q, limit)
    for array, shape in [(poly.vertices, (8, 3)), (poly.A, (6, 3)), (poly.b, (6,)), (poly.torque_limit, (3,))]:
        assert isinstance(array, np.ndarray) and array.dtype == np.float64 and array.shape == shape
    np.testing.assert_array_equal(poly.torque_limit, limit)
    jt = leg.jacobian(q).T
    np.testing.assert_allclose(poly.A, np.vstack([-jt, jt]), rtol=0, atol=1e-15)
    # Vertex k: joint j at +tau_max when bit j of k is set; rows j (upper) or 3 + j (lower) active.
    for k, v in enumerate(poly.vertices):
        bits = np.array([(k >> j) & 1 for j in range(3)])
        np.testing.assert_allclose(leg.static_torque(q, v), np.where(bits == 1, limit, -limit), atol=1e-9)
        slack = poly.b - poly.A @ v
        active = sorted(np.flatnonzero(np.abs(slack) <= 1e-9))
        assert active == sorted(j if bits[j] else 3 + j for j in range(3))
        assert np.all(slack >= -1e-9)


def test_contains_and_margin_match_the_torque_box():
    leg, q, limit = CASES[1]
    poly = ql.force_polytope(leg, q, limit)
    scale = np.abs(poly.vertices).max()
    forces = RNG.uniform(-scale, scale, (500, 3))
    u = leg.static_torque(q, forces)
    in_box = np.all(np.abs(u) <= limit, axis=1)
    margin = np.min(1 - np.abs(u) / limit, axis=1)
    inside = poly.contains(forces)
    assert inside.dtype == np.bool_ and inside.shape == (500,)
    clear = np.abs(margin) > 1e-9
    assert np.array_equal(inside[clear], in_box[clear]) and 0 < in_box.sum() < 500
    np.testing.assert_allclose(poly.margin(forces), margin, atol=1e-12)
    assert [poly.contains(f) for f in forces[:20]] == list(inside[:20])
    assert isinstance(poly.contains(forces[0]), bool) and isinstance(poly.margin(forces[0]), float)
    # The force that needs no torque, J^-T G, is the centre: margin 1.
    centre = poly.vertices.mean(axis=0)
    assert poly.contains(centre) and abs(poly.margin(centre) - 1) < 1e-12


def test_static_torque_is_inverse_dynamics_at_rest():
    leg = CASES[2][0]
    q = RNG.uniform(-math.pi, math.pi, (50, 3))
    f = RNG.uniform(-20, 20, (50, 3))
    zero = np.zeros((50, 3))
    u = leg.static_torque(q, f)
    assert u.shape == (50, 3)
    np.testing.assert_allclose(u, leg.inverse_dynamics(q, zero, zero, f_ext=f), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(leg.static_torque(q[3], f[3]), u[3])
    # One q with many forces: the rows are the single calls.
    np.testing.assert_array_equal(leg.static_torque(q[0], f)[7], leg.static_torque(q[0], f[7]))
    # Supporting 4.5 kg at the nominal stance: the hip pitch lifts, G2 + a2 * 44 N.
    paper = ql.Leg(ql.LegParams.paper_default())
    stance = [0.0, 0.0, math.pi / 2]
    u = paper.static_torque(stance, [0.0, 0.0, -4.5 * 9.81])
    assert u[1] == pytest.approx(paper.gravity_torque(stance)[1] + 0.12 * 4.5 * 9.81, abs=1e-12)


def test_bad_arguments_name_themselves():
    leg, q, limit = CASES[0]
    p = leg.params
    on_axis = [0.0, math.atan(p.a2 / p.a3), math.pi / 2]
    for singular in ([0.0, 0.3, 0.0], on_axis):
        with pytest.raises(ql.ArgumentError, match=r"^q: the foot Jacobian is singular") as e:
            ql.force_polytope(leg, singular, limit)
        assert e.value.argument == "q"
    for joint, bad in [(0, math.inf), (1, 0.0), (2, -1.0), (1, math.nan), (0, 1e308), (2, 1.000001e8)]:
        lim = limit.copy()
        lim[joint] = bad
        with pytest.raises(ql.ArgumentError, match=rf"^torque_limit\[{joint}\] must be positive and at most 1e8") as e:
            ql.force_polytope(leg, q, lim)
        assert e.value.argument == "torque_limit"
        # A huge limit is written as Python would, not as 309 digits.
        assert len(str(e.value)) < 120, str(e.value)
    # The largest box still has finite vertices, each holding a corner's torques at rest.
    big = ql.force_polytope(leg, q, [1e8] * 3)
    assert np.isfinite(big.vertices).all()
    np.testing.assert_allclose(np.abs(leg.static_torque(q, big.vertices)).max(axis=1), 1e8, rtol=1e-6)
    with pytest.raises(ql.ArgumentError, match="^torque_limit") as e:
        ql.force_polytope(leg, q, np.ones((2, 3)))
    with pytest.raises(ql.ArgumentError, match="^q") as e:
        ql.force_polytope(leg, [0.0, np.nan, 1.0], limit)
    with pytest.raises(ql.ArgumentError, match="^q"):
        ql.force_polytope(leg, np.ones((2, 3)), limit)
    with pytest.raises(ql.ArgumentTypeError, match="^leg must be a pyquadleg.Leg"):
        ql.force_polytope(leg.params, q, limit)
    poly = ql.force_polytope(leg, q, limit)
    for bad in (np.zeros(2), np.array([0.0, np.inf, 0.0]), None, "abc"):
        with pytest.raises((ql.ArgumentError, ql.ArgumentTypeError), match="^force") as e:
            poly.contains(bad)
        assert e.value.argument == "force"
    for position, name in enumerate(["q", "f_ext"]):
        for bad in (np.zeros(2), np.zeros((4, 2)), np.array([0.0, np.nan, 0.0])):
            args = [np.zeros(3), np.zeros(3)]
            args[position] = bad
            with pytest.raises(ql.ArgumentError, match=rf"^{name}\b") as e:
                leg.static_torque(*args)
            assert e.value.argument == name
    with pytest.raises(ql.ArgumentError, match="^f_ext has 3 rows but q has 2"):
        leg.static_torque(np.zeros((2, 3)), np.zeros((3, 3)))


def test_the_torque_limits_default_to_the_legs_own():
    """Without ``torque_limit`` the polytope is the leg's own box (LegParams.torque_limit);
    the paper's leg has none (+∞), which is refused naming the argument not given."""
    q = [0.0, 0.3, 1.5]
    limited = ql.Leg(ql.LegParams(torque_limit=[3.0, 9.0, 4.0]))
    own = ql.force_polytope(limited, q)
    np.testing.assert_array_equal(own.torque_limit, [3.0, 9.0, 4.0])
    np.testing.assert_array_equal(own.vertices, ql.force_polytope(limited, q, [3.0, 9.0, 4.0]).vertices)
    with pytest.raises(ql.ArgumentError, match=r"^torque_limit not given, and the leg's own") as e:
        ql.force_polytope(ql.Leg(ql.LegParams.paper_default()), q)
    assert e.value.argument == "torque_limit"
