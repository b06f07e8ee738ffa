"""quadleg: dynamics of a quadruped robot's 3-joint leg, exact closed forms on numpy arrays.

    >>> import pyquadleg as ql
    >>> leg = ql.Leg(ql.LegParams.paper_default())
    >>> leg.mass_matrix([0.0, 0.0, 1.5707963267948966]).shape
    (3, 3)

Every method takes one state of shape (3,) or a batch of shape (N, 3) (float64, radians, SI)
and returns (3,), (3, 3), (N, 3) or (N, 3, 3) arrays; integers and booleans convert to
float64, complex, datetime, string, structured and object arrays do not. Arguments broadcast
as numpy's do: a (3,) or (1, 3) argument stands for every row of an (N, 3) one.

Every error names the argument it is about at the start of its message and in its
``argument`` attribute: :class:`ArgumentError` (a ValueError) for a wrong value (shapes, NaN or
infinite inputs, invalid parameters, unknown model names, integers out of range),
:class:`ArgumentTypeError` (a TypeError) for a wrong type, and MemoryError for a batch whose
result cannot be allocated. Long batches can be interrupted with Ctrl-C.
"""

import operator

from ._errors import ArgumentError, ArgumentTypeError
from ._pyquadleg import __version__
from ._pyquadleg import (ControlOutput, Controller, ForceDistribution, ForcePolytope, FrictionCone, Leg, LegParams, Quadruped, QuadrupedParams, Reference, StaticWorkspace,
                         Workspace, bar_inertia, force_polytope, to_mjcf, to_urdf)
from .simulation import SimulationResult, simulate
from .study import (ControllerComparison, ControllerResult, EnvelopePoint, ForceSettings, ForceStudy, MonteCarlo, MonteCarloStep, PaperStudy, Spread, StepRun,
                    StanceResult, StudyStep, SwingResult, compare_controllers, controller_costs, force_study, forward_dynamics_timing,
                    monte_carlo, monte_carlo_arrays, paper_study, paper_study_runs)
from .workspace import Table1MonteCarlo, Table1Report, table1_monte_carlo, table1_requirements

__all__ = ["__version__", "ArgumentError", "ArgumentTypeError", "ControlOutput", "Controller", "ControllerComparison",
           "ControllerResult", "EnvelopePoint", "ForceDistribution", "ForceSettings", "ForceStudy", "ForcePolytope", "FrictionCone", "Leg", "LegParams", "MonteCarlo", "MonteCarloStep",
           "PaperStudy", "Quadruped", "Spread", "StanceResult", "StudyStep", "SwingResult",
           "QuadrupedParams", "Reference", "SimulationResult", "StaticWorkspace", "StepRun", "Table1MonteCarlo", "Table1Report",
           "Workspace", "bar_inertia", "compare_controllers", "controller_costs", "force_polytope", "force_study", "forward_dynamics_timing",
           "monte_carlo", "monte_carlo_arrays", "paper_study", "paper_study_runs", "simulate", "table1_monte_carlo", "table1_requirements",
           "to_mjcf", "to_urdf"]


#: What each field of LegParams is (docs/model.md §4), as the core documents it: the
#: attributes' docstrings, which editors show. A test checks it names the schema's fields.
_FIELD_DOCS = {
    "d1": "Length of link 1 along z_H, hip yaw to hip pitch (m).",
    "a2": "Length of link 2, the thigh (m).",
    "a3": "Length of link 3, the shank (m).",
    "r2": "Distance of link 2's centre of mass from joint 2 along the link (m), in [0, a2].",
    "r3": "Distance of link 3's centre of mass from joint 3 along the link (m), in [0, a3].",
    "m1": "Mass of link 1 (kg); its centre of mass is at (0, 0, d1/2).",
    "m2": "Mass of link 2 (kg).",
    "m3": "Mass of link 3 (kg).",
    "inertia1": "Principal moments (Ixx, Iyy, Izz) of link 1 about its centre of mass (kg m²).",
    "inertia2": "Principal moments (Ixx, Iyy, Izz) of link 2 about its centre of mass (kg m²).",
    "inertia3": "Principal moments (Ixx, Iyy, Izz) of link 3 about its centre of mass (kg m²).",
    "gravity": "Gravitational acceleration in H (m/s²); (0, 0, 9.81) for a level body.",
    "armature": "Reflected rotor inertia N² J_m per joint (kg m²), added to D's diagonal.",
    "viscous": "Viscous friction coefficient b per joint (N m s/rad).",
    "coulomb": "Coulomb friction torque f_c per joint (N m).",
    "friction_smoothing": "Speed ω_s (rad/s) of the smooth Coulomb model f_c tanh(q̇/ω_s).",
    "torque_limit": "Actuator torque limit τ_max per joint (N m); inf for none.",
    "joint_lower": "Lower joint limit per joint (rad).",
    "joint_upper": "Upper joint limit per joint (rad).",
}


def _expose_fields() -> None:
    """One read-only attribute per field of the core's schema, so the field list lives in
    the Rust crate alone."""
    for name in LegParams.paper_default().to_dict():
        setattr(LegParams, name, property(operator.methodcaller("_field", name), doc=_FIELD_DOCS.get(name)))


_expose_fields()
