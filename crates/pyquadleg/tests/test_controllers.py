"""The controllers as Python objects: their laws against the equations written here in
numpy, batches against single steps, the guard's flags, and bad input."""

import numpy as np
import pytest

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
KP, KD = np.array([30.0, 30.0, 10.0]), np.array([0.7, 0.7, 0.12])
RNG = np.random.default_rng(7)


def states(n):
    q = RNG.uniform([-1.0, -1.0, 0.3], [1.0, 1.0, 2.5], (n, 3))
    qd = RNG.uniform(-3, 3, (n, 3))
    q_des = q + RNG.uniform(-0.2, 0.2, (n, 3))
    qd_des = RNG.uniform(-1, 1, (n, 3))
    qdd_des = RNG.uniform(-5, 5, (n, 3))
    return q, qd, q_des, qd_des, qdd_des


def test_pd_is_equation_30_and_a_batch_is_its_rows():
    pd = ql.Controller(LEG, "pd", kp=KP, kd=KD)
    q, qd, q_des, qd_des, _ = states(50)
    out = pd.torque(q, qd, q_des, qd_des)
    assert out.torque.shape == (50, 3) and len(out.fault) == 50
    assert np.allclose(out.torque, KP * (q_des - q) + KD * (qd_des - qd), rtol=0, atol=1e-12)
    assert out.fault == [None] * 50 and not out.saturated.any() and not out.reference_clamped.any()
    for i in (0, 17, 49):
        one = pd.torque(q[i], qd[i], q_des[i], qd_des[i])
        assert np.array_equal(one.torque, out.torque[i])
        assert one.fault is None and one.saturated is False and one.reference_clamped is False
    # A (3,) reference stands for every row.
    held = pd.torque(q, qd, q_des[0])
    assert np.allclose(held.torque, KP * (q_des[0] - q) - KD * qd, rtol=0, atol=1e-12)


def test_model_based_laws_against_the_leg():
    q, qd, q_des, qd_des, qdd_des = states(20)
    gravity = ql.Controller(LEG, "pd_gravity", kp=KP, kd=KD).torque(q, qd, q_des, qd_des)
    expected = KP * (q_des - q) + KD * (qd_des - qd) + LEG.gravity_torque(q)
    assert np.allclose(gravity.torque, expected, rtol=0, atol=1e-12)
    simplified = ql.Controller(LEG, "pd_gravity", model="simplified", kp=KP, kd=KD).torque(q, qd, q_des, qd_des)
    assert np.allclose(simplified.torque, KP * (q_des - q) + KD * (qd_des - qd), rtol=0, atol=1e-12)
    # Computed torque: u = D (q̈_d + Kp e + Kd ė) + C q̇ + G, i.e. the inverse dynamics.
    ct = ql.Controller(LEG, "computed_torque")
    kp, kd = np.array([900.0] * 3), np.array([60.0] * 3)  # the kind's defaults (1/s², 1/s)
    out = ct.torque(q, qd, q_des, qd_des, qdd_des)
    wanted = qdd_des + kp * (q_des - q) + kd * (qd_des - qd)
    assert np.allclose(out.torque, LEG.inverse_dynamics(q, qd, wanted), rtol=1e-12, atol=1e-9)


def test_stance_impedance_holds_its_ground_force():
    """At rest on the reference with gravity compensation, the torque is the statics of the
    ground force asked for: u = G − Jᵀ F_d (``Leg.static_torque``)."""
    q = np.radians([0.0, 20.0, 80.0])
    demand = np.array([3.0, -2.0, -40.0])
    c = ql.Controller.impedance(LEG, [2000.0] * 3, [50.0] * 3, foot_force=-demand)
    out = c.torque(q, np.zeros(3), q)
    assert np.allclose(out.torque, LEG.static_torque(q, demand), rtol=1e-12, atol=1e-12)
    # Off the reference: the spring, Jᵀ K (p_d − p).
    q_off = q + [0.0, 0.01, -0.02]
    spring = ql.Controller.impedance(LEG, [2000.0, 1000.0, 3000.0], [0.0] * 3, feedforward="gravity",
                                     model="simplified").torque(q_off, np.zeros(3), q)
    jacobian = LEG.jacobian(q_off)
    p_error = LEG.forward_kinematics(q) - LEG.forward_kinematics(q_off)
    assert np.allclose(spring.torque, jacobian.T @ (np.array([2000.0, 1000.0, 3000.0]) * p_error), atol=1e-12)


def test_impedance_toward_a_foot_reference_is_the_law_written_in_numpy():
    """u = Jᵀ [F_ff + K (p_d − p) + B (v_d − J q̇)] + G(q), with the foot reference given in H."""
    k, b, f_ff = np.array([2000.0, 1000.0, 3000.0]), np.array([40.0, 50.0, 60.0]), np.array([1.0, -2.0, 30.0])
    q, qd, _, _, _ = states(40)
    p_d = LEG.forward_kinematics(q) + RNG.uniform(-0.01, 0.01, (40, 3))
    v_d = RNG.uniform(-0.2, 0.2, (40, 3))
    for model, gravity in [("full", True), ("simplified", False)]:
        c = ql.Controller.impedance(LEG, k, b, model=model, foot_force=f_ff)
        out = c.torque_toward_foot(q, qd, p_d, v_d)
        j = LEG.jacobian(q)
        force = f_ff + k * (p_d - LEG.forward_kinematics(q)) + b * (v_d - np.einsum("nij,nj->ni", j, qd))
        expected = np.einsum("nji,nj->ni", j, force) + (LEG.gravity_torque(q) if gravity else 0.0)
        np.testing.assert_allclose(out.torque, expected, rtol=1e-12, atol=1e-10)
        assert out.fault == [None] * 40
        # A row at a time: the same as the batch's row.
        one = c.torque_toward_foot(q[3], qd[3], p_d[3])
        assert np.array_equal(one.torque, c.torque_toward_foot(q[3:4], qd[3:4], p_d[3:4], np.zeros((1, 3))).torque[0])
    bad = c.torque_toward_foot(q[0], qd[0], [np.nan, 0.0, 0.0])
    assert bad.fault == "non_finite_reference"
    with pytest.raises(ql.ArgumentError, match="^foot_position is for an impedance"):
        ql.Controller(LEG, "pd", kp=KP, kd=KD).torque_toward_foot(q[0], qd[0], p_d[0])


def test_the_guards_flags_come_through():
    limited = ql.Leg(ql.LegParams(torque_limit=[1.0, 1.0, 1.0], joint_lower=[-1.0, -1.0, 0.0],
                                  joint_upper=[1.0, 1.0, 2.5]))
    pd = ql.Controller(limited, "pd", kp=KP, kd=KD)
    q = np.array([[0.0, 0.0, 1.0], [np.nan, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    qd = np.array([[0.0, 0.0, 0.0], [0.5, -0.5, 1.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    q_des = np.array([[0.01, 0.0, 1.0], [0.0, 0.0, 1.0], [0.9, 0.0, 1.0], [3.0, 0.0, 1.0]])
    out = pd.torque(q, qd, q_des)
    assert out.fault == [None, "non_finite_state", None, None]
    # The faulted row is pure damping −K_d q̇ within the limits.
    assert np.allclose(out.torque[1], np.clip(-KD * qd[1], -1, 1))
    assert out.saturated.tolist() == [False, False, True, True]
    assert out.reference_clamped.tolist() == [False, False, False, True]
    assert np.all(np.abs(out.torque) <= 1.0)
    nan_reference = pd.torque(q[0], qd[0], q_des[0], qdd_des=[0.0, np.inf, 0.0])
    assert nan_reference.fault == "non_finite_reference"


@pytest.mark.parametrize("make, named", [
    (lambda: ql.Controller(LEG, "pid"), "kind"),
    (lambda: ql.Controller(LEG, "pd", model="approx"), "model"),
    (lambda: ql.Controller(LEG, "pd", kp=[30.0, -1.0, 10.0]), "kp"),
    (lambda: ql.Controller(LEG, "pd", kd=[0.7, 0.7]), "kd"),
    (lambda: ql.Controller("leg"), "leg"),
    (lambda: ql.Controller.impedance(LEG, [1.0, -1.0, 1.0], [1.0] * 3), "stiffness"),
    (lambda: ql.Controller.impedance(LEG, [1.0] * 3, [1.0, np.nan, 1.0]), "damping"),
    (lambda: ql.Controller.impedance(LEG, [1.0] * 3, [1.0] * 3, feedforward="none"), "feedforward"),
    (lambda: ql.Controller.impedance(LEG, [1.0] * 3, [1.0] * 3, foot_force=[0.0, np.inf, 0.0]), "foot_force"),
    (lambda: ql.Controller(LEG).torque(np.zeros((4, 3)), np.zeros((5, 3)), np.zeros(3)), "qd"),
    (lambda: ql.Controller(LEG).torque(np.zeros(2), np.zeros(3), np.zeros(3)), "q"),
])
def test_bad_input_names_the_argument(make, named):
    with pytest.raises((ValueError, TypeError), match=named):
        make()


def test_repr_says_what_it_is():
    assert repr(ql.Controller(LEG, "pd_gravity", model="simplified")).startswith(
        "Controller(kind=\"pd_gravity\", model=\"simplified\"")
    assert "impedance" in repr(ql.Controller.impedance(LEG, [1.0] * 3, [1.0] * 3))
    assert "torque=" in repr(ql.Controller(LEG).torque(np.zeros(3), np.zeros(3), np.zeros(3)))


def test_controllers_and_references_pickle_and_copy_to_the_same_law():
    import copy
    import pickle

    q, qd, q_des, qd_des, qdd_des = states(5)
    for c in (ql.Controller(LEG, "computed_torque", model="simplified", kp=[900.0] * 3, kd=[60.0] * 3),
              ql.Controller(LEG, "pd"),
              ql.Controller.impedance(LEG, [2000.0, 1000.0, 3000.0], [40.0] * 3, model="simplified",
                                      feedforward="inverse_dynamics", foot_force=[1.0, 2.0, 3.0])):
        for again in (pickle.loads(pickle.dumps(c)), copy.deepcopy(c), copy.copy(c)):
            assert repr(again) == repr(c)
            assert np.array_equal(again.torque(q, qd, q_des, qd_des, qdd_des).torque,
                                  c.torque(q, qd, q_des, qd_des, qdd_des).torque)
    for r in (ql.Reference.step([0.1, 0.2, 1.0]), ql.Reference.minimum_jerk([0, 0, 1], [1, 0.5, 1.2], 0.4, start=0.1),
              ql.Reference.waypoints([0.0, 0.3, 0.5], [[0, 0, 1], [0.2, 0.1, 1.1], [0, 0, 1]])):
        assert pickle.loads(pickle.dumps(r)) == r and copy.deepcopy(r) == r
        t = np.linspace(0, 0.6, 13)
        assert all(np.array_equal(a, b) for a, b in zip(pickle.loads(pickle.dumps(r)).at(t), r.at(t)))
