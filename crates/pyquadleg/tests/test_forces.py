"""Force distribution over the stance feet (docs/model.md §18) against an independent solver:
each program is rebuilt from ``res.problem`` in cvxpy and solved by SCS (not Clarabel, which
the core uses), and the problem's data is checked
on its own: the weight, the torques from the hip-held statics of each leg, the feet's places.

The reference solver is SCS (a first-order splitting solver, nothing in common with the core's
Clarabel, an interior-point one), run to 1e-10: the objectives agree to 1e-6 and better. CVXOPT
was tried first and fails on these programs (a rank-deficient KKT system after cvxpy's
reductions)."""

import math

import numpy as np
import pytest

import pyquadleg as ql

# The test command installs cvxpy (the [test] extra); a missing reference is a failure, not
# a skip.
import cvxpy as cp  # noqa: E402

SOLVER = "SCS"
assert SOLVER in cp.installed_solvers(), f"cvxpy has no {SOLVER}: {cp.installed_solvers()}"

QP = ql.QuadrupedParams.preset()
QUAD = ql.Quadruped(QP)
G = 9.81
MASS = QP.body_mass + 4 * (QP.leg.m1 + QP.leg.m2 + QP.leg.m3)
NOMINAL = np.array([0.0, 0.0, -0.11])
FEET = QUAD.nominal_feet(NOMINAL, np.zeros(3))
LEGS = QUAD.leg_names()
TOL = 1e-9


def rotation(rpy):
    """R_WB = Rz(yaw) Ry(pitch) Rx(roll) (docs/model.md §16)."""
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def hip_rotations(rpy):
    """R_WH of each leg: the body's rotation, then the leg's mounting yaw about z."""
    return [rotation(rpy) @ rotation((0.0, 0.0, psi)) for psi in QP.mounting_yaw]


def cross_matrix(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def solve_cvxpy(problem, cone, faces=4, largest_load=False, least_load=False):
    """The program of docs/model.md §18 from the data alone: (objective or λ, forces) or None
    if infeasible; λ the largest (`largest_load`) or least (`least_load`) scale held."""
    r = problem["positions"]
    k = len(r)
    F = cp.Variable((k, 3))
    scaled = largest_load or least_load
    lam = cp.Variable() if scaled else 1.0
    scale = lam if scaled else 1.0
    cons = [cp.sum(F, axis=0) + scale * problem["force"] == 0,
            sum(cross_matrix(r[i]) @ F[i] for i in range(k)) + scale * problem["moment"] == 0]
    mu, fmin, fmax = problem["mu"], problem["normal_min"], problem["normal_max"]
    for i in range(k):
        u = problem["torque_biases"][i] - problem["torque_maps"][i] @ F[i]
        tau = problem["torque_limits"][i]
        finite = np.isfinite(tau)
        cons += [u[finite] <= tau[finite], -u[finite] <= tau[finite]]
        fn = -F[i, 2]
        cons += [fn >= fmin, fn <= fmax]
        if cone == "exact":
            cons.append(cp.SOC(mu * fn, F[i, :2]))
        else:
            for face in range(faces):
                t = np.array([math.cos(2 * math.pi * face / faces), math.sin(2 * math.pi * face / faces)])
                cons.append(t @ F[i, :2] <= mu * math.cos(math.pi / faces) * fn)
    if scaled:
        cons.append(lam >= 0)
        objective = cp.Maximize(lam) if largest_load else cp.Minimize(lam)
    else:
        objective = cp.Minimize(cp.sum_squares(F))
    prob = cp.Problem(objective, cons)
    prob.solve(solver=SOLVER, eps_abs=1e-10, eps_rel=1e-10, max_iters=200_000)
    if prob.status in ("infeasible", "infeasible_inaccurate"):
        return None
    assert prob.status == "optimal", prob.status
    return prob.value, F.value


def residuals(res, cone, faces=4):
    """Our solution's violation of each of our constraints, from `res.forces` (N, N m)."""
    p = res.problem
    stance = np.array(res.stance)
    forces = res.forces[stance]
    assert np.all(res.forces[~stance] == 0.0)
    r = p["positions"]
    out = {
        "force balance": np.abs(forces.sum(axis=0) + p["force"]).max(),
        "moment balance": np.abs(sum(np.cross(r[i], forces[i]) for i in range(len(r))) + p["moment"]).max(),
    }
    u = p["torque_biases"] - np.einsum("kij,kj->ki", p["torque_maps"], forces)
    out["torque"] = max(0.0, (np.abs(u) - p["torque_limits"]).max())
    fn = -forces[:, 2]
    out["normal min"] = max(0.0, (p["normal_min"] - fn).max())
    out["normal max"] = max(0.0, (fn - p["normal_max"]).max())
    if cone == "exact":
        out["friction"] = max(0.0, (np.linalg.norm(forces[:, :2], axis=1) - p["mu"] * fn).max())
    else:
        theta = 2 * math.pi * np.arange(faces) / faces
        t = np.column_stack([np.cos(theta), np.sin(theta)])
        out["friction"] = max(0.0, (forces[:, :2] @ t.T - p["mu"] * math.cos(math.pi / faces) * fn[:, None]).max())
    # The torques reported are the ones of the forces reported.
    assert np.allclose(res.torques[stance], u, rtol=0, atol=1e-12)
    return out


def cases():
    """Random poses, stance sets and loads: four feet with the body moved and turned a little,
    and each tripod with the body shifted over its triangle; the feet on the nominal stance's
    places on the ground; every third load with a side force of up to 60 N."""
    rng = np.random.default_rng(2024)
    out = []
    while len(out) < 32:
        stance = [True] * 4
        lifted = None if len(out) % 2 == 0 else int(rng.integers(4))
        position = NOMINAL + rng.uniform([-0.015, -0.015, -0.01], [0.015, 0.015, 0.01])
        rpy = rng.uniform([-0.08, -0.08, -0.12], [0.08, 0.08, 0.12])
        if lifted is not None:
            stance[lifted] = False
            centroid = FEET[[i for i in range(4) if i != lifted]].mean(axis=0)
            position[:2] = rng.uniform(0.5, 0.9) * centroid[:2] + rng.uniform(-0.004, 0.004, 2)
            rpy[:2] *= 0.3
        load = rng.uniform([-6, -6, -10], [6, 6, 15])
        if len(out) % 3 == 2:
            load[:2] *= 10  # side loads at which friction or a torque limit binds
        try:
            QUAD.stance_ik(position, rpy, FEET)
        except ql.ArgumentError:
            continue
        out.append((position, rpy, tuple(stance), load))
    return out


CASES = cases()


@pytest.mark.parametrize("cone", ["exact", "pyramid"])
def test_against_cvxpy_on_random_poses_stances_and_loads(cone):
    feasible = 0
    paths = set()
    for position, rpy, stance, load in CASES:
        res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load, cone=cone)
        ref = solve_cvxpy(res.problem, cone)
        assert res.feasible == (ref is not None), (position, rpy, stance, load)
        if not res.feasible:
            assert math.isnan(res.objective) and np.all(res.forces == 0.0)
            continue
        feasible += 1
        # Both ways to the answer: closed form (no inequality binds) and the solver.
        paths.add(res.iterations == 0)
        assert res.objective == pytest.approx(ref[0], rel=1e-6, abs=1e-9)
        assert res.objective == pytest.approx(float(np.sum(res.forces ** 2)), rel=1e-12)
        for what, violation in residuals(res, cone).items():
            assert violation <= TOL, (what, violation, stance)
        # The same forces as the independent solver's (the objective is strictly convex).
        assert np.abs(res.forces[np.array(stance)] - ref[1]).max() < 1e-4
    assert feasible >= 20, feasible
    assert paths == {True, False}, paths


@pytest.mark.parametrize("cone", ["exact", "pyramid"])
def test_a_moment_beside_the_load_against_cvxpy(cone):
    """A body controller's wrench: the force at the centre of mass and a moment about it
    (an attitude correction), held by the feet as the independent solver holds it."""
    rng = np.random.default_rng(7)
    feasible = 0
    for position, rpy, stance, load in CASES[:16]:
        moment = rng.uniform(-3.0, 3.0, 3)
        res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load, cone=cone, moment=moment)
        assert np.array_equal(res.problem["moment"], moment)
        ref = solve_cvxpy(res.problem, cone)
        assert res.feasible == (ref is not None), (position, rpy, stance, load, moment)
        if not res.feasible:
            continue
        feasible += 1
        assert res.objective == pytest.approx(ref[0], rel=1e-6, abs=1e-9)
        for what, violation in residuals(res, cone).items():
            assert violation <= TOL, (what, violation, stance)
    assert feasible >= 8, feasible
    with pytest.raises(ql.ArgumentError, match="moment"):
        QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET, moment=(0.0, math.nan, 0.0))
    with pytest.raises(ql.ArgumentError, match="moment"):
        QUAD.margin_stance(NOMINAL, np.zeros(3), FEET, moment=(0.0, 1.0))


def test_pyramids_of_more_faces_against_cvxpy():
    for position, rpy, stance, load in CASES[:8]:
        for faces in (3, 6, 8):
            res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load, cone="pyramid", faces=faces)
            ref = solve_cvxpy(res.problem, "pyramid", faces)
            assert res.feasible == (ref is not None)
            if res.feasible:
                assert res.objective == pytest.approx(ref[0], rel=1e-6)
                assert max(residuals(res, "pyramid", faces).values()) <= TOL


@pytest.mark.parametrize("cone", ["exact", "pyramid"])
def test_infeasible_cases_are_infeasible_for_both(cone):
    heavy = QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET, load=(0.0, 0.0, 500.0), cone=cone)
    assert not heavy.feasible and solve_cvxpy(heavy.problem, cone) is None
    # 500 N on top of the weight is more than the four feet's 4 × 100 N: every normal force is at its
    # largest at the largest scale.
    assert sorted(heavy.binding) == sorted((leg, "normal force max") for leg in LEGS)
    for lifted in range(4):
        # The body centred, one foot lifted: the centre of mass is on the edge between two feet and
        # the third cannot keep its 1 N.
        stance = tuple(i != lifted for i in range(4))
        res = QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET, stance=stance, cone=cone)
        assert not res.feasible, lifted
        assert solve_cvxpy(res.problem, cone) is None
        factor, binding = QUAD.margin_stance(NOMINAL, np.zeros(3), FEET, stance=stance, cone=cone)
        assert factor is None and binding == []


def test_the_problem_data_from_the_robot_alone():
    for position, rpy, stance, load in CASES:
        res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load)
        p = res.problem
        on = np.array(stance)
        assert p["legs"] == [leg for leg, s in zip(LEGS, stance) if s]
        # The wrench: the weight of 13 kg at the centre of mass, and the load.
        assert MASS == pytest.approx(13.0)
        assert np.allclose(p["force"], [0.0, 0.0, MASS * G] + load, rtol=0, atol=1e-12)
        assert np.all(p["moment"] == 0.0)
        assert (p["mu"], p["normal_min"], p["normal_max"]) == (QP.mu, QP.normal_min, QP.normal_max)
        assert np.all(p["torque_limits"] == np.array(QP.leg.torque_limit))
        # The stance's angles put the feet on their places, whose differences are the positions'.
        assert np.allclose(QUAD.feet_in_world(position, rpy, res.q), FEET, rtol=0, atol=1e-12)
        r = p["positions"]
        assert np.allclose(r - r[0], FEET[on] - FEET[on][0], rtol=0, atol=1e-12)
        if not res.feasible:
            continue
        # The ground carries the weight and the load.
        assert -res.forces[:, 2].sum() == pytest.approx(MASS * G + load[2], abs=1e-9)
        # Each leg's torques are its hip-held statics, u = G(q) − Jᵀ F_H, with the force turned
        # into its hip frame and gravity too.
        gravity = QUAD.gravity_in_hip(rpy)
        for i, r_wh in enumerate(hip_rotations(rpy)):
            assert np.allclose(gravity[i], r_wh.T @ np.array(QP.gravity), rtol=0, atol=1e-12)
            if not stance[i]:
                continue
            leg = ql.Leg(QP.leg.replace(gravity=tuple(gravity[i])))
            expected = leg.static_torque(res.q[i], r_wh.T @ res.forces[i])
            assert np.allclose(res.torques[i], expected, rtol=0, atol=1e-12), (i, res.torques[i], expected)


def test_the_level_body_on_four_feet_shares_its_weight_evenly():
    res = QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET)
    assert res.feasible and res.binding == []
    assert np.allclose(res.forces, [[0.0, 0.0, -MASS * G / 4]] * 4, rtol=0, atol=1e-7)
    assert np.allclose(res.q, [QP.nominal_stance] * 4, atol=1e-12)
    assert res.objective == pytest.approx(4 * (MASS * G / 4) ** 2, rel=1e-9)


@pytest.mark.parametrize("cone", ["exact", "pyramid"])
def test_load_margin_against_cvxpy_and_the_distribution_at_its_edge(cone):
    weight = np.array([0.0, 0.0, MASS * G])
    checked = 0
    for position, rpy, stance, load in CASES[:12]:
        factor, binding = QUAD.margin_stance(position, rpy, FEET, stance=stance, load=load, cone=cone)
        res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load, cone=cone)
        ref = solve_cvxpy(res.problem, cone, largest_load=True)
        if factor is None:
            assert ref is None
            continue
        assert factor == pytest.approx(ref[0], rel=1e-6)
        assert res.feasible == (factor >= 1.0)
        assert binding and all(leg in LEGS for leg, _ in binding)
        # Just below the margin the scaled wrench is held, just above it is not.
        for scale, held in ((1 - 1e-6, True), (1 + 1e-3, False)):
            scaled = scale * factor * (weight + load) - weight
            at = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=scaled, cone=cone)
            assert at.feasible == held, (factor, scale)
        checked += 1
    assert checked >= 6


def test_the_pyramid_is_inside_the_cone():
    for position, rpy, stance, load in CASES:
        exact, _ = QUAD.margin_stance(position, rpy, FEET, stance=stance, load=load)
        pyramid, _ = QUAD.margin_stance(position, rpy, FEET, stance=stance, load=load, cone="pyramid", faces=4)
        if pyramid is not None:
            assert exact is not None and pyramid <= exact * (1 + 1e-7)


def test_bad_arguments_name_themselves():
    def names(argument, **kw):
        args = dict(body_position=NOMINAL, body_rpy=np.zeros(3), feet=FEET)
        args.update(kw)
        for call in (QUAD.distribute_forces, QUAD.margin_stance):
            with pytest.raises((ql.ArgumentError, ql.ArgumentTypeError)) as info:
                call(**args)
            assert info.value.argument == argument and str(info.value).startswith(argument), repr(info.value)
        return str(info.value)

    far = FEET.copy()
    far[2] += [-0.2, 0.0, 0.0]
    message = names("feet", feet=far)
    assert "HR" in message, message
    sideways = FEET.copy()
    sideways[1] = [0.15, -0.03, 0.0]  # FL's foot to the right of its hip, beyond a joint's limit
    message = names("feet", feet=sideways)
    assert "leg FL: q2 (joint 1) would be" in message, message
    names("cone", cone="cubic")
    names("cone", cone=None)
    names("faces", cone="pyramid", faces=2)
    names("faces", faces=1.5)
    names("stance", stance=(True, True, True))
    names("stance", stance=(True, True, True, "yes"))
    names("stance", stance=(False,) * 4)
    names("load", load=(0.0, np.nan, 0.0))
    names("load", load=(0.0, 0.0))
    names("feet", feet=FEET[:3])
    names("body_rpy", body_rpy=(0.0, np.inf, 0.0))
    # Faces with the exact cone would be ignored: refused, as the CLI refuses --faces.
    message = names("faces", faces=8)
    assert 'cone="pyramid"' in message, message
    # A load or moment the solver cannot resolve is bad input, named with its value and bound.
    message = names("load", load=(0.0, 0.0, 1e308))
    assert "1e308" in message and "1e9" in message, message
    names("moment", moment=(0.0, -1.5e9, 0.0))


def test_the_pyramid_has_four_faces_unless_told_and_the_exact_cone_takes_none():
    # A side load along x of 50 N against the weight's 127.5 N: beyond a 4-face pyramid's
    # μ cos(π/4) = 0.354 of the normal force (45 N), within an 8-face one's 0.462 (59 N).
    args = dict(body_position=NOMINAL, body_rpy=np.zeros(3), feet=FEET, load=(50.0, 0.0, 0.0))
    default = QUAD.distribute_forces(cone="pyramid", **args)
    assert not default.feasible
    assert not QUAD.distribute_forces(cone="pyramid", faces=4, **args).feasible
    assert QUAD.distribute_forces(cone="pyramid", faces=8, **args).feasible
    assert np.array_equal(QUAD.distribute_forces(faces=None, **args).forces, QUAD.distribute_forces(**args).forces)
    with pytest.raises(ql.ArgumentError) as info:
        QUAD.static_workspace(NOMINAL, NOMINAL, (1, 1, 1), cone="exact", faces=6)
    assert info.value.argument == "faces"


def test_a_misspelt_keyword_of_quadruped_params_is_named():
    with pytest.raises(ql.ArgumentError) as info:
        ql.QuadrupedParams(bogus=1)
    assert info.value.argument == "bogus" and str(info.value).startswith("bogus"), repr(info.value)
    assert "normal_max" in str(info.value)


def test_a_distribution_pickles_and_is_plain_data_as_a_dict():
    import copy
    import pickle

    feasible = QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET, load=(5.0, -3.0, 20.0), moment=(0.0, 0.5, 0.1))
    # The tripod without FR, the body shifted away from FR: the centre of mass is outside.
    outside = QUAD.distribute_forces(NOMINAL + [-0.03, -0.03, 0.0], np.zeros(3), FEET, stance=(True, True, True, False))
    heavy = QUAD.distribute_forces(NOMINAL, np.zeros(3), FEET, load=(0.0, 0.0, 500.0))
    for res in (feasible, outside, heavy):
        for back in (pickle.loads(pickle.dumps(res)), copy.deepcopy(res)):
            a, b = res.to_dict(), back.to_dict()
            assert a.keys() == b.keys() == {"feasible", "forces", "torques", "q", "stance", "objective", "binding",
                                            "iterations", "infeasibility", "problem"}
            for key in a:
                if key == "problem":
                    assert a[key].keys() == b[key].keys()
                    for k in a[key]:
                        assert np.array_equal(a[key][k], b[key][k]), k
                else:
                    assert np.array_equal(a[key], b[key], equal_nan=key == "objective"), key
            assert repr(back) == repr(res)
        d = res.to_dict()
        assert d["feasible"] == res.feasible and d["binding"] == res.binding
        assert np.array_equal(d["forces"], res.forces) and d["infeasibility"] == res.infeasibility
    assert feasible.infeasibility is None
    assert "support polygon" in outside.infeasibility and outside.binding == []
    # Too heavy: the largest factor held is below 1, and the normal forces stop it there.
    assert heavy.infeasibility.startswith("the load exceeds the largest that can be held")
    assert sorted(heavy.binding) == sorted((leg, "normal force max") for leg in LEGS)
    with pytest.raises(ql.ArgumentError, match="^state"):
        ql.ForceDistribution._from_state(((), (True,) * 4, ([], (0.5, 1.0, 100.0), (0, 0, 1), (0, 0, 0)),
                                          (False, [], [], 0.0, [], 0, (9, 0.0)), ()))


def test_a_swing_leg_is_held_against_gravity_at_its_pose():
    rpy = np.array([0.05, -0.04, 0.1])
    position = NOMINAL + [0.02, 0.02, 0.0]
    stance = (True, True, True, False)
    for load in ((0.0, 0.0, 0.0), (0.0, 0.0, 900.0)):
        res = QUAD.distribute_forces(position, rpy, FEET, stance=stance, load=load)
        # Its gravity torque under the pose's gravity in its hip frame: the slope of its
        # potential energy, by central differences.
        leg = ql.Leg(QP.leg.replace(gravity=tuple(QUAD.gravity_in_hip(rpy)[3])))

        def energy(q):
            return leg.energy(q, np.zeros(3))[1]

        h = 1e-6
        slope = [(energy(res.q[3] + h * e) - energy(res.q[3] - h * e)) / (2 * h) for e in np.eye(3)]
        assert np.allclose(res.torques[3], slope, rtol=1e-6, atol=1e-8), (res.torques[3], slope)
        assert np.linalg.norm(res.torques[3]) > 0.1
        assert np.all(res.forces[3] == 0.0)
    assert not res.feasible and np.all(res.torques[:3] == 0.0)


def test_the_old_names_warn_and_answer_as_the_new():
    new = QUAD.margin_stance(NOMINAL, np.zeros(3), FEET, load=(0.0, 0.0, 10.0))
    with pytest.warns(DeprecationWarning, match="margin_stance"):
        old = QUAD.load_margin(NOMINAL, np.zeros(3), FEET, load=(0.0, 0.0, 10.0))
    assert old == new
    box = (NOMINAL - 0.01, NOMINAL + 0.01, (2, 2, 2))
    with pytest.warns(DeprecationWarning, match="robot_workspace"):
        old_ws = QUAD.kinematic_workspace(*box)
    assert np.array_equal(old_ws.inside, QUAD.robot_workspace(*box).inside)


def test_the_static_workspace_holds_the_actual_weight_against_cvxpy():
    """On Fig. 4's grid, each pose's least and largest factors on the weight against cvxpy's, and
    `held` against `distribute_forces` at the actual weight: a margin of at least 1 is not enough
    where the least factor exceeds 1 (the 1 N least normal force near a tripod's edge)."""
    sw = QUAD.static_workspace(NOMINAL - [0.1, 0.1, 0.0], NOMINAL + [0.1, 0.1, 0.0], (49, 49, 1))
    lo, hi, held = sw.least_loads, sw.margins, sw.held
    light = np.isfinite(lo) & (lo > 1.0 + 1e-6) & (hi >= 1.0)
    assert np.all(light[:, 1:].sum(axis=0) > 0), light.sum(axis=0)
    assert not np.any(held & light)
    rng = np.random.default_rng(5)
    picks = [(i, k) for i, k in zip(*np.nonzero(light))]
    others = np.argwhere(sw.reachable[:, None] & np.isfinite(hi) & ~light)
    picks += [tuple(x) for x in others[rng.choice(len(others), 12, replace=False)]]
    for i, k in picks:
        stance = tuple(name == "all" or name != f"no {leg}" for leg in LEGS for name in [sw.stances[k]])
        res = QUAD.distribute_forces(sw.positions[i], np.zeros(3), FEET, stance=stance)
        assert res.feasible == held[i, k], (sw.positions[i], sw.stances[k], lo[i, k], hi[i, k])
        if light[i, k]:
            assert res.infeasibility.startswith("the load is below the least that can be held")
        least = solve_cvxpy(res.problem, "exact", least_load=True)[0]
        largest = solve_cvxpy(res.problem, "exact", largest_load=True)[0]
        assert lo[i, k] == pytest.approx(least, rel=1e-5, abs=1e-6)
        assert hi[i, k] == pytest.approx(largest, rel=1e-5)
