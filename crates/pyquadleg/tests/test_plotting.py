"""Plotting into a user's axes draws there and leaves the rest of their figure alone; one
keyword, ``ax``, for the axes everywhere (``axes`` warns); the force polytope's plot takes a
ForcePolytope."""

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import pyquadleg as ql  # noqa: E402
from pyquadleg import plotting  # noqa: E402
from pyquadleg.study import StepRun  # noqa: E402


def a_run(manoeuvre=1, step=1):
    t = np.linspace(0.0, 1.0, 51)
    q = np.column_stack([np.sin(t), np.cos(t), t])
    return StepRun(manoeuvre=manoeuvre, step=step, t=t, q_full=q, q_simplified=q * 1.01, q_des=q * 0 + 1.0,
                   tau_full=q, tau_simplified=q)


COMPARISON = {"results": [{"task": task, "controller": c, "internal_model": m, "rms_error_deg": 1.0 + k}
                          for k, (task, c, m) in enumerate([("step", "pd", "none"), ("step", "computed_torque", "full"),
                                                            ("swing", "pd", "none"), ("swing", "computed_torque", "full")])]}


def positions(fig):
    return [tuple(ax.get_position().bounds) for ax in fig.axes]


def plots_into_some_of_the_users_axes():
    """(plot, the axes it draws into, the axes it must leave alone) of every plot that takes axes."""
    quad = ql.Quadruped(ql.QuadrupedParams.preset())
    polytope = quad.leg.force_polytope(quad.params.nominal_stance, quad.params.leg.torque_limit)

    def fig_2d(n):
        fig, grid = plt.subplots(n + 1, 1)
        return fig, list(grid[:n]), grid[n]

    def fig_3d():
        fig = plt.figure()
        mine = fig.add_subplot(1, 2, 1, projection="3d")
        return fig, mine, fig.add_subplot(1, 2, 2)

    yield "plot_step", lambda ax: plotting.plot_step(a_run(), ax=ax), fig_2d(3)
    yield "plot_difference", lambda ax: plotting.plot_difference([a_run(), a_run(2, 1)], ax=ax), fig_2d(3)
    fig, (mine, other) = plt.subplots(1, 2)
    yield "plot_controllers", lambda ax: plotting.plot_controllers(COMPARISON, ax=ax), (fig, mine, other)
    yield "plot_force_polytope", lambda ax: plotting.plot_force_polytope(polytope, ax=ax, quad=quad), fig_3d()


@pytest.mark.parametrize("name", ["plot_step", "plot_difference", "plot_controllers", "plot_force_polytope"])
def test_a_plot_into_the_users_axes_leaves_their_other_axes_where_they_were(name):
    plot, (fig, mine, other) = next((p, f) for n, p, f in plots_into_some_of_the_users_axes() if n == name)
    fig.suptitle("the user's")
    before = other.get_position().bounds
    mine_before = [a.get_position().bounds for a in np.atleast_1d(mine)]
    assert plot(mine) is fig
    assert other.get_position().bounds == before
    assert [a.get_position().bounds for a in np.atleast_1d(mine)] == mine_before
    assert fig._suptitle.get_text() == "the user's"
    assert all(a.has_data() or a.collections for a in np.atleast_1d(mine))
    plt.close("all")


def test_a_figure_of_its_own_is_laid_out():
    fig = plotting.plot_step(a_run())
    assert fig.get_suptitle().startswith("Fig. 5")
    # tight_layout moved the panels from matplotlib's default subplot grid.
    default = plt.figure().add_subplot(3, 1, 1).get_position().bounds
    assert fig.axes[0].get_position().bounds != default
    plt.close("all")


def test_the_old_axes_keyword_warns_and_still_draws():
    fig, axes = plt.subplots(3, 1)
    with pytest.warns(DeprecationWarning, match="ax="):
        assert plotting.plot_step(a_run(), axes=axes) is fig
    assert all(len(ax.lines) == 3 for ax in axes)
    with pytest.raises(TypeError), pytest.warns(DeprecationWarning):
        plotting.plot_step(a_run(), ax=axes, axes=axes)
    plt.close("all")


def test_the_force_polytope_plot_takes_a_force_polytope():
    quad = ql.Quadruped(ql.QuadrupedParams.preset())
    q = [0.1, 0.2, 1.3]
    polytope = quad.leg.force_polytope(q, [3.0, 9.0, 4.0])
    fig = plotting.plot_force_polytope(polytope)
    ax = fig.axes[0]
    drawn = np.array(ax.collections[1]._offsets3d).T  # the vertices' scatter
    assert np.allclose(np.sort(drawn, axis=0), np.sort(polytope.vertices, axis=0))
    with pytest.warns(DeprecationWarning, match="ForcePolytope"):
        old = plotting.plot_force_polytope(quad)
    nominal = quad.leg.force_polytope(quad.params.nominal_stance, quad.params.leg.torque_limit)
    assert np.allclose(np.sort(np.array(old.axes[0].collections[1]._offsets3d).T, axis=0),
                       np.sort(nominal.vertices, axis=0))
    with pytest.raises(ql.ArgumentTypeError) as info:
        plotting.plot_force_polytope([1, 2, 3])
    assert info.value.argument == "polytope"
    plt.close("all")
