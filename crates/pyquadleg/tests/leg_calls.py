"""The leg's methods and their array arguments, for the bad-input tests of test_leg.py and
test_bad_input.py: a module of its own, so that the property tests of bad input run without
Pinocchio and MuJoCo (test_leg.py is skipped without them)."""

import pyquadleg as ql

LEG = ql.Leg(ql.LegParams.paper_default())
CALLS = {
    "forward_kinematics": ("q",),
    "jacobian": ("q",),
    "mass_matrix": ("q",),
    "coriolis_matrix": ("q", "qd"),
    "gravity_torque": ("q",),
    "forward_dynamics": ("q", "qd", "tau"),
    "inverse_dynamics": ("q", "qd", "qdd"),
    "energy": ("q", "qd"),
}
