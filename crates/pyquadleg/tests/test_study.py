"""The paper's study from Python: the same numbers as leg-sim's CLI, and figures that are not blank."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pyquadleg as ql
from pyquadleg.__main__ import main

ROOT = Path(__file__).resolve().parents[3]


def test_paper_study_matches_the_cli(tmp_path):
    subprocess.run(["cargo", "run", "--quiet", "-p", "leg-sim", "--", "reproduce", "--out", str(tmp_path)],
                   cwd=ROOT, check=True, capture_output=True)
    cli = json.loads((tmp_path / "summary.json").read_text())
    ours = ql.paper_study()
    # The same document, value for value (tuples here are JSON's arrays, and JSON's null
    # for an unlimited torque is inf here).
    cli["params"]["torque_limit"] = [float("inf") if t is None else t for t in cli["params"]["torque_limit"]]
    assert json.loads(json.dumps(ours.to_dict())) == cli
    assert ql.PaperStudy.from_dict(ours.to_dict()) == ours
    assert len(ours["steps"]) == 6 and "timing" not in ours
    assert set(json.loads((tmp_path / "timing.json").read_text())) == {"full_ns", "simplified_ns", "saving_percent"}
    # simulate() from Python against the CLI's CSV of manoeuvre 2, step 1 (degrees, 10 digits).
    csv = np.loadtxt(tmp_path / "manoeuvre2_step1.csv", delimiter=",", skiprows=1)
    leg = ql.Leg(ql.LegParams.paper_default())
    start = np.radians(csv[0, 1:4])
    result = ql.simulate(leg, start, np.radians(csv[0, 7:10]), 1.0, cli["kp"], cli["kd"])
    assert np.allclose(np.degrees(result.q), csv[:, 1:4], rtol=1e-8, atol=1e-8)


def test_runs_have_one_sample_per_tick_and_settle_on_the_prediction():
    summary, markdown, runs = ql.paper_study_runs()
    assert "| 3 | 2 |" in markdown
    assert [(r.manoeuvre, r.step) for r in runs] == [(1, 1), (1, 2), (2, 1), (2, 2), (3, 1), (3, 2)]
    for run, step in zip(runs, summary["steps"]):
        assert run.t.shape == (1001,) and run.q_full.shape == (1001, 3)
        end = np.degrees(run.q_full[-1] - run.q_simplified[-1])
        assert np.allclose(end, step["steady_state_diff_deg"], atol=1e-9)
        assert np.allclose(end, step["predicted_steady_state_diff_deg"], atol=0.01)


def test_reproduce_writes_figures_that_are_not_blank(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib.image as mpimg

    assert main(["reproduce", "--out", str(tmp_path)]) == 0
    names = [f"fig{n:02d}.png" for n in range(5, 11)] + ["difference.png", "controllers.png", "fig03_workspace.png",
                                                         "fig04_static_workspace.png", "force_polytope.png",
                                                         "actuator_sizing.png"]
    for name in names:
        image = mpimg.imread(tmp_path / name)
        assert image.shape[0] > 400 and image.shape[1] > 400, name
        # A blank canvas is one colour; curves, axes and labels make many.
        assert image[..., :3].std() > 0.05, name
        assert len(np.unique(image[..., :3].reshape(-1, 3), axis=0)) > 50, name
    assert json.loads((tmp_path / "summary.json").read_text())["steps"][0]["manoeuvre"] == 1
    assert (tmp_path / "summary.md").read_text().startswith("# The paper's study")
    table1 = json.loads((tmp_path / "table1.json").read_text())
    assert len(table1["requirements"]) == 6 and len(table1["sizing"]) == 3


def test_unwritable_output_is_exit_code_2(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["reproduce", "--out", str(blocker / "sub")]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_simulate_reproduces_the_study_run():
    summary, _, runs = ql.paper_study_runs()
    leg = ql.Leg(ql.LegParams.paper_default())
    run = runs[2]  # manoeuvre 2, step 1
    result = ql.simulate(leg, run.q_full[0], run.q_des[0], 1.0, summary["kp"], summary["kd"])
    assert result.t.shape == (1001,) and result.q.shape == (1001, 3)
    assert np.array_equal(result.q, run.q_full)
    # The study's settled start has a residual q̇ below 1e-10 rad/s, which simulate() starts
    # at zero: torques differ by Kd q̇ ~ 1e-17 N m, below what moves q by one ulp.
    assert np.allclose(result.tau, run.tau_full, rtol=0, atol=1e-15)
    simplified = ql.simulate(leg, run.q_simplified[0], run.q_des[0], 1.0, summary["kp"], summary["kd"],
                             plant="simplified")
    assert np.array_equal(simplified.q, run.q_simplified)


def test_simulate_with_a_reference_per_tick_and_model_based_control():
    leg = ql.Leg(ql.LegParams.paper_default())
    t = np.arange(501) / 1000.0
    s = np.clip(t / 0.4, 0, 1)
    profile = s**3 * (10 - 15 * s + 6 * s**2)
    q_des = np.array([0.0, 0.0, 1.5]) + np.outer(profile, [0.3, 0.2, -0.2])
    pd = ql.simulate(leg, q_des[0], q_des, 0.5, [30, 30, 10], [0.7, 0.7, 0.12])
    gravity = ql.simulate(leg, q_des[0], q_des, 0.5, [30, 30, 10], [0.7, 0.7, 0.12], controller="pd_gravity")
    assert np.array_equal(pd.q_des, q_des)
    assert np.abs(gravity.q[-1] - q_des[-1]).max() < np.abs(pd.q[-1] - q_des[-1]).max()


@pytest.mark.parametrize("keywords, named", [
    ({"q0": [0, 0]}, "q0"), ({"q_des": np.zeros((7, 3))}, "q_des"), ({"kp": [30, -1, 10]}, "kp"),
    ({"kd": [0.7, np.nan, 0.1]}, "kd"), ({"duration": -1.0}, "duration"), ({"rate": 0.0}, "rate"),
    ({"plant": "approx"}, "plant"), ({"internal_model": "x"}, "internal_model"),
    ({"controller": "pid"}, "controller"), ({"qd0": [np.inf, 0, 0]}, "qd0"),
    ({"substeps": 0}, "substeps"), ({"substeps": -3}, "substeps"), ({"duration": 1e12}, "ticks"),
])
def test_simulate_bad_input(keywords, named):
    arguments = dict(q0=[0.0, 0.0, 1.5], q_des=[0.1, 0.0, 1.5], duration=0.1, kp=[30, 30, 10], kd=[0.7, 0.7, 0.12])
    arguments.update(keywords)
    leg = ql.Leg(ql.LegParams.paper_default())
    with pytest.raises(ValueError, match=named):
        ql.simulate(leg, **arguments)


def test_monte_carlo_is_reproducible_and_spreads():
    a = ql.monte_carlo(4, seed=11)
    b = ql.monte_carlo(4, seed=11)
    assert a == b and a["samples"] == 4 and len(a["steps"]) == 6
    pitch = a["steps"][2]["steady_state_diff_deg"][1]
    assert pitch["p5"] <= pitch["mean"] <= pitch["p95"] and pitch["p5"] < pitch["p95"]
    for samples in (0, -5):
        with pytest.raises(ValueError, match="samples"):
            ql.monte_carlo(samples, seed=1)
    with pytest.raises(ValueError, match="seed"):
        ql.monte_carlo(2, seed=-1)


def test_feedforward_gets_the_whole_sampled_reference():
    # A smooth move sampled per tick: without q̇_d and q̈_d the model terms of feed-forward
    # and computed torque would vanish and they would track no better than PD + gravity.
    leg = ql.Leg(ql.LegParams.paper_default())
    t = np.linspace(0.0, 1.0, 1001)
    s = np.clip(t / 0.5, 0.0, 1.0)
    profile = s**3 * (10 - 15 * s + 6 * s**2)
    start, end = np.array([0.0, 0.0, 1.5]), np.array([0.6, 0.5, 1.0])
    q_des = start + np.outer(profile, end - start)
    def error(controller, kp=(30, 30, 10), kd=(0.7, 0.7, 0.12), **kw):
        run = ql.simulate(leg, start, q_des, 1.0, kp, kd, controller=controller, **kw)
        return np.sqrt(np.mean(np.sum((run.q - q_des) ** 2, axis=1)))
    gravity = error("pd_gravity")
    feedforward = error("feedforward")
    assert feedforward < 0.1 * gravity, (feedforward, gravity)
    # Derivatives given explicitly (exact ones of the profile) agree with the derived ones.
    ds = np.where(t < 0.5, 30 * s**2 * (1 - s) ** 2 / 0.5, 0.0)
    dds = np.where(t < 0.5, 60 * s * (1 - s) * (1 - 2 * s) / 0.25, 0.0)
    exact = error("feedforward", qd_des=np.outer(ds, end - start), qdd_des=np.outer(dds, end - start))
    assert abs(exact - feedforward) < 0.05 * feedforward
    assert error("computed_torque", kp=[900] * 3, kd=[60] * 3) < 0.1 * gravity


def test_controllers_comparison_from_python():
    comparison = ql.compare_controllers()
    assert len(comparison["results"]) == 28
    gait = {(r["controller"], r["internal_model"]): r["rms_error_deg"] for r in comparison["results"] if r["task"] == "gait"}
    assert gait[("feedforward", "full")] < 0.1 * gait[("feedforward", "simplified")]


def test_the_studies_take_any_leg_and_gains():
    heavy = ql.Leg(ql.LegParams(m2=1.8, m3=1.0))
    paper = ql.paper_study()
    heavier = ql.paper_study(heavy)
    stiffer = ql.paper_study(kp=[60.0, 60.0, 20.0])
    pitch = lambda study: study["steps"][2]["steady_state_diff_deg"][1]  # manoeuvre 2, step 1
    # The full model sags under gravity by about G / K_p: twice the mass, about twice the
    # sag; twice the stiffness, about half. Each against the study's own equilibrium solve.
    assert 1.7 < pitch(heavier) / pitch(paper) < 2.3
    assert 0.4 < pitch(stiffer) / pitch(paper) < 0.6
    for study in (heavier, stiffer):
        step = study["steps"][2]
        assert step["steady_state_diff_deg"][1] == pytest.approx(step["predicted_steady_state_diff_deg"][1], rel=0.02)
    assert heavier["params"]["m2"] == 1.8 and tuple(stiffer["kp"]) == (60.0, 60.0, 20.0)
    with pytest.raises(ValueError, match="kp"):
        ql.paper_study(kp=[30.0, 0.0, 10.0])
    with pytest.raises(TypeError, match="leg"):
        ql.paper_study("paper")
    comparison = ql.compare_controllers(heavy)
    gravity = {(r["controller"], r["internal_model"], r["task"]): r["rms_error_deg"] for r in comparison["results"]}
    assert gravity[("pd_gravity", "full", "gait")] < gravity[("pd_gravity", "simplified", "gait")]


def test_monte_carlo_returns_its_samples_and_legs():
    summary, legs, metrics = ql.monte_carlo(6, seed=3, return_samples=True)
    assert summary == ql.monte_carlo(6, seed=3)
    assert len(legs) == len(metrics) == 6 and all(len(m) == 6 for m in metrics)
    paper = ql.LegParams.paper_default()
    for leg in legs:
        assert isinstance(leg, ql.LegParams)
        for field in ("a2", "a3", "m2", "m3"):
            assert abs(getattr(leg, field) / getattr(paper, field) - 1) <= 0.1 + 1e-12
    # The summary is the samples' statistics: its mean is their mean.
    values = np.array([m[2]["steady_state_diff_deg"][1] for m in metrics])
    assert summary["steps"][2]["steady_state_diff_deg"][1]["mean"] == pytest.approx(values.mean(), rel=1e-12)
    # Each drawn leg's own study gives that sample's metrics.
    again = ql.paper_study(ql.Leg(legs[4]))
    assert again["steps"][2]["steady_state_diff_deg"][1] == pytest.approx(values[4], rel=1e-12)


def test_plotting_leaves_the_backend_and_draws_into_given_axes(tmp_path):
    pytest.importorskip("matplotlib")
    import subprocess
    import sys

    # Importing the plotting module, and plotting, keeps the backend the user chose.
    code = ("import matplotlib; matplotlib.use('svg'); import pyquadleg as ql; from pyquadleg import plotting; "
            "_, _, runs = ql.paper_study_runs(); plotting.plot_step(runs[0]); print(matplotlib.get_backend())")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "svg"
    import matplotlib.pyplot as plt
    from pyquadleg import plotting

    _, _, runs = ql.paper_study_runs()
    fig, axes = plt.subplots(3, 1)
    returned = plotting.plot_step(runs[2], ax=axes)
    assert returned is fig and all(len(ax.lines) == 3 for ax in axes)
    fig2, ax = plt.subplots()
    assert plotting.plot_controllers(ql.compare_controllers(), ax=ax) is fig2 and len(ax.patches) > 0
    path = tmp_path / "difference.png"
    plotting.plot_difference(runs, path)
    assert path.stat().st_size > 10_000
    plt.close("all")


def test_results_convert_to_dicts_and_tables():
    leg = ql.Leg(ql.LegParams.paper_default())
    run = ql.simulate(leg, [0.0, 0.0, 1.5], [0.2, 0.1, 1.4], 0.05, [30, 30, 10], [0.7, 0.7, 0.12],
                      ground={"depth": 0.3})
    d = run.to_dict()
    assert set(d) == {"t", "q", "qd", "tau", "q_des", "contact_force"}
    again = ql.SimulationResult(**d)
    assert all(np.array_equal(getattr(again, k), v) for k, v in d.items())
    assert "contact_force" not in ql.simulate(leg, [0.0, 0.0, 1.5], [0.2, 0.1, 1.4], 0.05,
                                               [30, 30, 10], [0.7, 0.7, 0.12]).to_dict()
    from pyquadleg.simulation import columns

    table = columns(d)
    assert list(table)[:4] == ["t", "q1", "q2", "q3"] and np.array_equal(table["tau2"], run.tau[:, 1])
    _, _, runs = ql.paper_study_runs()
    step = runs[0].to_dict()
    assert ql.StepRun(**step).manoeuvre == 1 and step["q_full"].shape[1] == 3
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            run.to_dataframe()
    else:
        frame = run.to_dataframe()
        assert frame.shape == (len(run.t), 1 + 5 * 3) and np.array_equal(frame["q3"], run.q[:, 2])
        assert runs[0].to_dataframe().shape[0] == len(runs[0].t)


def test_study_results_are_typed_and_read_as_their_documents():
    study = ql.paper_study()
    assert isinstance(study, ql.PaperStudy) and isinstance(study.steps[2], ql.StudyStep)
    # The attribute and the document's key are the same value.
    step = study.steps[2]
    assert (step.manoeuvre, step.step) == (2, 1)
    assert study["steps"][2]["steady_state_diff_deg"] == step.steady_state_diff_deg
    assert set(study) == {"params", "kp", "kd", "control_rate_hz", "steps"} and len(step) == 8
    with pytest.raises(KeyError):
        study["summary"]
    # Round trips through the document, which is plain dicts and tuples (JSON-ready).
    document = study.to_dict()
    assert type(document["steps"]) is list and type(document["steps"][0]) is dict
    assert ql.PaperStudy.from_dict(json.loads(json.dumps(document))).steps[0].manoeuvre == 1
    mc = ql.monte_carlo(3, seed=5)
    assert isinstance(mc.steps[0].max_abs_diff_deg[1], ql.Spread)
    spread = mc.steps[2].steady_state_diff_deg[1]
    assert spread.p5 <= spread.mean <= spread.p95
    assert ql.MonteCarlo.from_dict(mc.to_dict()) == mc and mc == ql.monte_carlo(3, seed=5)
    assert mc != ql.monte_carlo(3, seed=6)
    comparison = ql.compare_controllers()
    assert all(isinstance(r, ql.ControllerResult) for r in comparison.results)
    assert ql.ControllerComparison.from_dict(comparison.to_dict()) == comparison
    best = min(comparison.results, key=lambda r: r.rms_error_deg)
    assert best.internal_model == "full"
    try:
        import pandas  # noqa: F401
    except ImportError:
        for result in (study, mc, comparison):
            with pytest.raises(ImportError, match="pandas"):
                result.to_dataframe()
    else:
        assert study.to_dataframe().shape == (6, 2 + 6 * 3)
        assert comparison.to_dataframe().shape == (len(comparison.results), 6)
        assert len(mc.to_dataframe()) > 6


def test_monte_carlo_samples_come_as_arrays():
    summary, legs, metrics = ql.monte_carlo(5, seed=9, return_samples=True)
    arrays = ql.monte_carlo_arrays(legs, metrics)
    assert arrays["params.m2"].shape == (5,) and arrays["params.inertia2"].shape == (5, 3)
    assert arrays["steady_state_diff_deg"].shape == (5, 6, 3)
    assert [leg.a3 for leg in legs] == list(arrays["params.a3"])
    assert arrays["max_abs_diff_deg"][3, 2, 1] == metrics[3][2].max_abs_diff_deg[1]
    # A joint a step does not move has no lag: NaN in the array, None in the step.
    assert np.isnan(arrays["lag_ms"][0, 0, 1]) and metrics[0][0].lag_ms[1] is None
    # The summary's mean is the arrays' mean.
    mean = summary.steps[4].steady_state_diff_deg[2].mean
    assert mean == pytest.approx(arrays["steady_state_diff_deg"][:, 4, 2].mean(), rel=1e-12)
