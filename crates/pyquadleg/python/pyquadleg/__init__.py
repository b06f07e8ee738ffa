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
from ._pyquadleg import (ControlOutput, Controller, ForceDistribution, ForcePolytope, Leg, LegParams, Quadruped, QuadrupedParams, Reference, StaticWorkspace,
                         Workspace, bar_inertia, force_polytope, to_mjcf, to_urdf)
from .simulation import SimulationResult, simulate
from .study import (ControllerComparison, ControllerResult, MonteCarlo, MonteCarloStep, PaperStudy, Spread, StepRun,
                    StudyStep, compare_controllers, controller_costs, force_study, forward_dynamics_timing,
                    monte_carlo, monte_carlo_arrays, paper_study, paper_study_runs)
from .workspace import Table1MonteCarlo, Table1Report, table1_monte_carlo, table1_requirements

__all__ = ["__version__", "ArgumentError", "ArgumentTypeError", "ControlOutput", "Controller", "ControllerComparison",
           "ControllerResult", "ForceDistribution", "ForcePolytope", "Leg", "LegParams", "MonteCarlo", "MonteCarloStep",
           "PaperStudy", "Quadruped", "Spread", "StudyStep",
           "QuadrupedParams", "Reference", "SimulationResult", "StaticWorkspace", "StepRun", "Table1MonteCarlo", "Table1Report",
           "Workspace", "bar_inertia", "compare_controllers", "controller_costs", "force_polytope", "force_study", "forward_dynamics_timing",
           "monte_carlo", "monte_carlo_arrays", "paper_study", "paper_study_runs", "simulate", "table1_monte_carlo", "table1_requirements",
           "to_mjcf", "to_urdf"]


def _expose_fields() -> None:
    """One read-only attribute per field of the core's schema, so the field list lives in
    the Rust crate alone."""
    for name in LegParams.paper_default().to_dict():
        setattr(LegParams, name, property(operator.methodcaller("_field", name)))


_expose_fields()
