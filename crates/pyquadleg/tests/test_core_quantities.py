"""Every core quantity from Python, each against a route of its own in numpy (the matrices
the bindings give, solved or multiplied by numpy, or finite differences), single states
against batches; the names the core uses, the old ones warning; links from their dimensions;
the quadruped's limits kept under a leg of the user's."""

import math
import pickle
import warnings

import numpy as np
import pytest

import pyquadleg as ql

RNG = np.random.default_rng(11)
PARAMS = ql.LegParams(viscous=[0.02, 0.03, 0.01], coulomb=[0.05, 0.02, 0.04], gravity=[1.2, -0.7, 9.7],
                      armature=[1e-4, 2e-4, 5e-5])
LEG = ql.Leg(PARAMS)
N = 64
Q = RNG.uniform(-math.pi, math.pi, (N, 3))
QD = RNG.uniform(-6, 6, (N, 3))


def each_row(f, *arrays):
    """`f` of every row, stacked: the single-state route to compare a batch with."""
    return np.array([f(*rows) for rows in zip(*arrays)])


def test_coriolis_torque_is_the_coriolis_matrix_times_the_velocities():
    expected = np.einsum("nij,nj->ni", LEG.coriolis_matrix(Q, QD), QD)
    assert np.allclose(LEG.coriolis_torque(Q, QD), expected, rtol=1e-12, atol=1e-14)
    assert np.array_equal(LEG.coriolis_torque(Q, QD), each_row(LEG.coriolis_torque, Q, QD))
    assert LEG.coriolis_torque(Q[0], QD[0]).shape == (3,)


def test_bias_torque_is_what_inverse_dynamics_asks_at_rest_acceleration_without_friction():
    frictionless = ql.Leg(PARAMS.replace(viscous=[0, 0, 0], coulomb=[0, 0, 0]))
    expected = frictionless.inverse_dynamics(Q, QD, np.zeros((N, 3)))
    assert np.allclose(LEG.bias_torque(Q, QD), expected, rtol=1e-12, atol=1e-13)
    assert np.allclose(LEG.bias_torque(Q, QD), LEG.coriolis_torque(Q, QD) + LEG.gravity_torque(Q), atol=1e-13)


def test_friction_torque_is_what_friction_takes_from_inverse_dynamics_and_never_adds_energy():
    frictionless = ql.Leg(PARAMS.replace(viscous=[0, 0, 0], coulomb=[0, 0, 0]))
    qdd = RNG.uniform(-10, 10, (N, 3))
    expected = frictionless.inverse_dynamics(Q, QD, qdd) - LEG.inverse_dynamics(Q, QD, qdd)
    assert np.allclose(LEG.friction_torque(QD), expected, rtol=1e-9, atol=1e-12)
    assert np.all(np.einsum("ni,ni->n", LEG.friction_torque(QD), QD) <= 0)


def test_foot_force_torque_is_the_jacobian_transposed_times_the_force():
    force = RNG.uniform(-40, 40, (N, 3))
    expected = np.einsum("nji,nj->ni", LEG.jacobian(Q), force)
    assert np.allclose(LEG.foot_force_torque(Q, force), expected, rtol=1e-12, atol=1e-12)


def test_static_foot_force_solves_the_transposed_jacobian_and_inverts_static_torque():
    q = np.column_stack([RNG.uniform(-1, 1, N), RNG.uniform(-1.2, 1.2, N), RNG.uniform(0.3, 2.6, N)])
    u = RNG.uniform(-3, 3, (N, 3))
    f = LEG.static_foot_force(q, u)
    expected = np.linalg.solve(np.transpose(LEG.jacobian(q), (0, 2, 1)), (LEG.gravity_torque(q) - u)[..., None])[..., 0]
    assert np.allclose(f, expected, rtol=1e-9, atol=1e-9)
    assert np.allclose(LEG.static_torque(q, f), u, atol=1e-10)
    assert np.array_equal(LEG.static_foot_force(q[3], u[3]), f[3])


def test_static_foot_force_at_a_singular_jacobian_names_q_and_the_row():
    q = np.array([[0.0, 0.3, 1.2], [0.0, 0.3, 0.0]])  # the second's knee is stretched
    with pytest.raises(ql.ArgumentError) as info:
        LEG.static_foot_force(q, np.zeros(3))
    assert info.value.argument == "q" and str(info.value).startswith("q row 1") and "singular" in str(info.value)
    with pytest.raises(ql.ArgumentError, match=r"^q: "):
        LEG.static_foot_force(q[1], np.zeros(3))


def test_jacobian_determinant_is_numpys():
    assert np.allclose(LEG.jacobian_determinant(Q), np.linalg.det(LEG.jacobian(Q)), rtol=1e-10, atol=1e-15)
    assert isinstance(LEG.jacobian_determinant(Q[0]), float)


def test_centres_of_mass_and_their_jacobians_by_finite_differences():
    p = LEG.com_positions(Q)
    assert p.shape == (N, 3, 3)
    # Link 1's centre at (0, 0, d1/2); a shank with its centre at the foot puts link 3's there.
    assert np.allclose(p[:, 0], [0.0, 0.0, PARAMS.d1 / 2])
    at_foot = ql.Leg(PARAMS.replace(r3=PARAMS.a3))
    assert np.allclose(at_foot.com_positions(Q)[:, 2], at_foot.forward_kinematics(Q), atol=1e-15)
    jac = LEG.com_jacobians(Q)
    assert jac.shape == (N, 3, 3, 3) and LEG.com_jacobians(Q[0]).shape == (3, 3, 3)
    h = 1e-6
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        numeric = (LEG.com_positions(Q + step) - LEG.com_positions(Q - step)) / (2 * h)
        assert np.allclose(jac[..., k], numeric, atol=1e-8)


def test_capabilities_are_the_rows_of_the_inverse_jacobian_and_of_d_times_it():
    q = np.column_stack([RNG.uniform(-1, 1, N), RNG.uniform(-1.2, 1.2, N), RNG.uniform(0.3, 2.6, N)])
    omega = np.array([6.0, 5.0, 7.0])
    tau = np.array([3.0, 9.0, 4.0])
    inverse = np.linalg.inv(LEG.jacobian(q))
    # A foot velocity s u needs q̇ = s J⁻¹ u: |q̇_j| ≤ ω_j in every direction u up to s = ω_j / |row j|.
    speed = np.min(omega / np.linalg.norm(inverse, axis=2), axis=1)
    assert np.allclose(LEG.velocity_capability(q, omega), speed, rtol=1e-9)
    d_inv = LEG.mass_matrix(q) @ inverse
    left = tau - np.abs(LEG.gravity_torque(q))
    acceleration = np.min(left / np.linalg.norm(d_inv, axis=2), axis=1)
    assert np.allclose(LEG.acceleration_capability(q, tau), acceleration, rtol=1e-9)
    assert isinstance(LEG.velocity_capability(q[0], omega), float)
    assert LEG.velocity_capability(q[0], [np.inf, np.inf, np.inf]) == np.inf
    assert LEG.velocity_capability([0.0, 0.3, 0.0], omega) == 0.0  # stretched knee: singular
    with pytest.raises(ql.ArgumentError, match=r"^speed_limit\[1\] must be positive"):
        LEG.velocity_capability(q[0], [1.0, 0.0, 1.0])


def test_the_force_polytope_method_is_the_function():
    q, limit = [0.1, 0.3, 1.2], [3.0, 9.0, 4.0]
    assert np.array_equal(LEG.force_polytope(q, limit).vertices, ql.force_polytope(LEG, q, limit).vertices)


def test_with_gravity_is_the_leg_of_that_gravity():
    g = [0.5, -2.0, 9.5]
    assert LEG.with_gravity(g) == ql.Leg(PARAMS.replace(gravity=g))
    with pytest.raises(ql.ArgumentError, match="^gravity"):
        LEG.with_gravity([np.nan, 0.0, 9.81])


def test_dynamics_bounds_hold_at_every_sampled_state():
    b = LEG.dynamics_bounds()
    eig = np.linalg.eigvalsh(LEG.mass_matrix(Q))
    assert b["lambda_min"] <= eig.min() and eig.max() <= b["lambda_max"]
    assert b["condition"] == pytest.approx(b["lambda_max"] / b["lambda_min"])
    assert np.all(np.abs(LEG.gravity_torque(Q)).max(axis=1) <= b["gravity"])
    assert np.all(np.abs(LEG.coriolis_torque(Q, QD)).max(axis=1) <= b["coriolis"] * np.abs(QD).max(axis=1) ** 2)


# --- names: the core's, the old ones warning ---------------------------------------------

QUAD = ql.Quadruped(ql.QuadrupedParams.preset())


def test_gravity_in_hip_per_leg_and_for_all_and_the_old_name_warns():
    rpy = [0.1, -0.25, 0.3]
    every = QUAD.gravity_in_hip(rpy)
    assert every.shape == (4, 3)
    for i, name in enumerate(QUAD.leg_names()):
        assert np.array_equal(QUAD.gravity_in_hip(rpy, leg=name), every[i])
    # The norm of gravity is the world's in every hip frame.
    assert np.allclose(np.linalg.norm(every, axis=1), 9.81)
    with pytest.warns(DeprecationWarning, match="gravity_in_hip"):
        old = QUAD.gravity_in_hips(rpy)
    assert np.array_equal(old, every)


def test_simulate_names_the_plant_plant_and_model_warns():
    leg = ql.Leg(ql.LegParams.paper_default())
    args = (leg, [0.0, 0.0, 1.5], [0.2, 0.0, 1.5], 0.05, [30, 30, 10], [0.7, 0.7, 0.12])
    new = ql.simulate(*args, plant="simplified")
    with pytest.warns(DeprecationWarning, match="plant"):
        old = ql.simulate(*args, model="simplified")
    assert np.array_equal(new.q, old.q)
    assert not np.array_equal(new.q, ql.simulate(*args).q)  # the full plant moves otherwise
    with pytest.raises(ql.ArgumentError, match="^plant"):
        ql.simulate(*args, plant="approximate")


# --- links from their dimensions ---------------------------------------------------------

def box_moments(m, l, t, n=40):
    """(Ixx, Iyy, Izz) of a uniform box, l along x, t × t across, by the midpoint rule."""
    x, y, z = np.meshgrid(*[((np.arange(n) + 0.5) / n - 0.5) * s for s in (l, t, t)], indexing="ij")
    dm = m / n**3
    return np.array([np.sum(y**2 + z**2), np.sum(x**2 + z**2), np.sum(x**2 + y**2)]) * dm


def test_bar_inertia_is_a_uniform_bars():
    assert np.allclose(ql.bar_inertia(0.5, 0.08, 0.02), box_moments(0.5, 0.08, 0.02), rtol=1e-3)


def test_a_link_from_its_dimensions_keeps_its_centre_and_inertia_and_replace_is_literal():
    paper = ql.LegParams.paper_default()
    shank = paper.with_shank_bar(length=0.11, mass=0.6, thickness=0.025)
    assert (shank.a3, shank.m3, shank.r3) == (0.11, 0.6, 0.055)
    assert np.allclose(shank.inertia3, box_moments(0.6, 0.11, 0.025), rtol=1e-3)
    thigh = paper.with_thigh_bar(0.14, 1.0, 0.02)
    assert (thigh.a2, thigh.r2) == (0.14, 0.07) and np.allclose(thigh.inertia2, box_moments(1.0, 0.14, 0.02), rtol=1e-3)
    assert shank.to_dict() | {"a3": paper.a3, "m3": paper.m3, "r3": paper.r3, "inertia3": paper.inertia3} == paper.to_dict()
    # The paper's links are such bars: rebuilding them changes nothing.
    assert paper.with_shank_bar(paper.a3, paper.m3, 0.02) == paper
    # replace changes what it is given, nothing else.
    replaced = paper.replace(a3=0.11)
    assert (replaced.r3, replaced.inertia3) == (paper.r3, paper.inertia3)
    with pytest.raises(ql.ArgumentError) as info:
        paper.with_shank_bar(-0.1, 0.6, 0.02)
    assert info.value.argument == "length" and str(info.value).startswith("length")
    with pytest.raises(ql.ArgumentError) as info:
        paper.with_thigh_bar(0.1, 0.0, 0.02)
    assert info.value.argument == "mass"


# --- the quadruped's limits under a leg of the user's --------------------------------------

PRESET = ql.QuadrupedParams.preset()


def test_a_leg_without_limits_keeps_the_quadrupeds():
    p = ql.QuadrupedParams(leg=ql.LegParams(a3=0.1, r3=0.05))
    assert p.leg.a3 == 0.1
    for field in ("torque_limit", "joint_lower", "joint_upper"):
        assert getattr(p.leg, field) == getattr(PRESET.leg, field), field
    # A limit the leg sets is its own; the others stay the preset's.
    own = ql.QuadrupedParams(leg=ql.LegParams(torque_limit=[5.0, 5.0, 5.0]))
    assert own.leg.torque_limit == (5.0, 5.0, 5.0) and own.leg.joint_upper == PRESET.leg.joint_upper
    # The keywords win, and say "no limit" too; pickling keeps it.
    free = ql.QuadrupedParams(leg=ql.LegParams(torque_limit=[5.0, 5.0, 5.0]), torque_limit=[np.inf] * 3)
    assert free.leg.torque_limit == (np.inf,) * 3
    assert pickle.loads(pickle.dumps(free)) == free
    assert ql.QuadrupedParams(joint_lower=[-1.0, -1.0, 0.0]).leg.joint_lower == (-1.0, -1.0, 0.0)
    with pytest.raises(ql.ArgumentError) as info:
        ql.QuadrupedParams(torque_limit=[1.0, -1.0, 1.0])
    assert info.value.argument == "torque_limit"
    with pytest.raises(ql.ArgumentError) as info:
        ql.QuadrupedParams(joint_lower=[1.0, -1.0, 0.0], joint_upper=[0.5, 1.0, 2.0])
    assert info.value.argument == "joint_lower" and str(info.value).startswith("joint_lower")
    with pytest.raises(ql.ArgumentError) as info:
        ql.QuadrupedParams(joint_upper=[1.0, 1.0, 1.0])  # the stance's knee at 90° is beyond
    assert info.value.argument == "nominal_stance"


def test_an_unbounded_normal_force_is_refused_naming_it():
    with pytest.raises(ql.ArgumentError) as info:
        ql.QuadrupedParams(normal_max=np.inf)
    assert info.value.argument == "normal_max" and str(info.value).startswith("normal_max")


# --- the quadruped's frames and interference, per leg ---------------------------------------

POSE = ([0.01, -0.02, -0.11], [0.05, -0.1, 0.3])


def rpy_rotation(roll, pitch, yaw):
    """R_WB = Rz(yaw) Ry(pitch) Rx(roll)."""
    c, s = np.cos, np.sin
    rz = np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
    ry = np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
    rx = np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]])
    return rz @ ry @ rx


def test_each_legs_frames_are_the_four_legs_and_rotations_about_z():
    q = np.tile([0.1, -0.2, 1.4], (4, 1))
    feet = QUAD.feet_in_world(*POSE, q)
    for i, name in enumerate(QUAD.leg_names()):
        assert np.array_equal(QUAD.hip_position(name), QUAD.hip_positions()[i])
        psi = QUAD.params.mounting_yaw[i]
        rz = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
        assert np.allclose(QUAD.mounting_rotation(name), rz, atol=1e-15)
        assert np.allclose(QUAD.hip_rotation(name), rz.T, atol=1e-15)
        assert np.allclose(QUAD.foot_in_world(name, *POSE, q[i]), feet[i], atol=1e-15)
        # Back into the hip frame: the leg's own forward kinematics.
        assert np.allclose(QUAD.foot_in_hip(name, *POSE, feet[i]), QUAD.leg.forward_kinematics(q[i]), atol=1e-14)
        under = QUAD.leg_under(name, POSE[1])
        expected = ql.Leg(QUAD.params.leg.replace(gravity=QUAD.gravity_in_hip(POSE[1], leg=name)))
        assert np.allclose(under.gravity_torque(q[i]), expected.gravity_torque(q[i]), atol=1e-14)


def test_interference_is_the_knees_height_and_a_link_through_the_platform():
    p = QUAD.params
    r_wb = rpy_rotation(*POSE[1])
    for i, name in enumerate(QUAD.leg_names()):
        q = np.array([0.2, 0.4, 1.0])
        knee_h = np.array([0.0, 0.0, p.leg.d1]) + p.leg.a2 * np.array(
            [np.cos(q[0]) * np.cos(q[1]), np.sin(q[0]) * np.cos(q[1]), np.sin(q[1])])
        knee_w = np.array(POSE[0]) + r_wb @ (QUAD.hip_position(name) + QUAD.mounting_rotation(name) @ knee_h)
        got = QUAD.interference(name, *POSE, q)
        assert got["knee_clearance"] == pytest.approx(-knee_w[2], abs=1e-14)
        assert not got["platform"] and got["clear"]
        # Turned inward and raised, the thigh passes through the platform.
        inward = QUAD.interference(name, *POSE, [math.pi, -0.5, 0.0])
        assert inward["platform"] and not inward["clear"]


def test_platform_clearance_is_its_lowest_corners_height():
    p = QUAD.params
    half = p.side / 2
    corners = np.array([[sx * half, sy * half, z] for sx in (1, -1) for sy in (1, -1) for z in (0.0, -p.thickness)])
    z = (np.array(POSE[0]) + corners @ rpy_rotation(*POSE[1]).T)[:, 2]
    assert QUAD.platform_clearance(*POSE) == pytest.approx(-z.max(), abs=1e-15)


def test_adjacent_feet_distance_is_the_least_of_the_four_pairs():
    feet = QUAD.nominal_feet(*POSE) + RNG.uniform(-0.05, 0.05, (4, 3))
    names = QUAD.leg_names()
    pairs = [("FR", "FL"), ("FR", "HR"), ("FL", "HL"), ("HR", "HL")]
    d = {pair: np.linalg.norm(feet[names.index(pair[0])] - feet[names.index(pair[1])]) for pair in pairs}
    least = min(d, key=d.get)
    assert QUAD.adjacent_feet_distance(feet) == (pytest.approx(d[least], abs=1e-15), least)


# --- a foot's contact: the friction cone ---------------------------------------------------

def test_the_friction_cone_against_its_geometry():
    cone = ql.FrictionCone(0.5, 1.0, 100.0)
    assert (cone.mu, cone.normal_min, cone.normal_max) == (0.5, 1.0, 100.0)
    assert pickle.loads(pickle.dumps(cone)) == cone
    n = np.array([0.3, -0.2, 0.9])
    n /= np.linalg.norm(n)
    force = RNG.uniform(-40, 40, (N, 3)) - 50 * n
    f_n = -force @ n
    f_t = force - np.outer(force @ n, n)
    assert np.allclose(cone.normal_force(force, n), f_n, atol=1e-12)
    assert np.allclose(cone.tangential_force(force, n), f_t, atol=1e-12)
    assert np.allclose(cone.tangential_force(force, n) @ n, 0.0, atol=1e-12)
    m = cone.margin(force, n)
    assert np.allclose(m["friction"], 0.5 * f_n - np.linalg.norm(f_t, axis=1), atol=1e-12)
    assert np.allclose(m["least"], np.minimum(np.minimum(m["friction"], f_n - 1.0), 100.0 - f_n), atol=1e-12)
    held = cone.contains(force, n)
    assert np.array_equal(held, (np.linalg.norm(f_t, axis=1) <= 0.5 * f_n) & (f_n >= 1.0) & (f_n <= 100.0))
    assert 0 < held.sum() < N  # both kinds sampled
    # Level ground by default; a single force gives floats.
    assert cone.normal_force([0.0, 0.0, -20.0]) == 20.0 and cone.contains([3.0, 4.0, -20.0]) is True
    assert cone.contains([9.0, 12.0, -20.0]) is False  # |f_t| = 15 > μ f_n = 10


def test_the_inscribed_pyramid_holds_only_what_the_cone_holds():
    cone = ql.FrictionCone(0.6, 0.0, 50.0)
    faces = cone.pyramid_faces(faces=6)
    assert faces.shape == (6, 3)
    force = np.column_stack([RNG.uniform(-20, 20, (2000, 2)), -RNG.uniform(0, 40, 2000)])
    in_pyramid = np.all(force @ faces.T <= 0, axis=1)
    assert in_pyramid.any() and np.all(cone.contains(force)[in_pyramid])
    # Its edges, halfway between faces, lie on the cone: there its face rows vanish.
    for k in range(6):
        theta = 2 * np.pi * (k + 0.5) / 6
        edge = np.array([0.6 * np.cos(theta), 0.6 * np.sin(theta), -1.0])
        assert faces[k] @ edge == pytest.approx(0.0, abs=1e-12)


def test_a_cone_of_bad_bounds_names_the_bound():
    for args, name in [((-0.1, 1.0, 10.0), "mu"), ((0.5, -1.0, 10.0), "normal_min"), ((0.5, 1.0, np.inf), "normal_max"),
                       ((0.5, 5.0, 5.0), "normal_max")]:
        with pytest.raises(ql.ArgumentError) as info:
            ql.FrictionCone(*args)
        assert info.value.argument == name and str(info.value).startswith(name)
    with pytest.raises(ql.ArgumentError, match="^faces"):
        ql.FrictionCone(0.5, 1.0, 10.0).pyramid_faces(faces=2)
