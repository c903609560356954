"""Plotting under the Agg backend: every function returns a figure, draws into
given axes, and save_figures writes non-empty PNGs."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import auvpath
import matplotlib.pyplot as plt
import numpy as np
import pytest
from auvpath import Result, plotting
from matplotlib.figure import Figure

FUNCTIONS = [
    plotting.plot_trajectory,
    plotting.plot_errors,
    plotting.plot_heading,
    plotting.plot_velocities,
    plotting.plot_controls,
]


@pytest.fixture(scope="module")
def result():
    return auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 5.0})


@pytest.fixture(scope="module")
def kinematic_result():
    return auvpath.simulate("ls07_kinematic", **{"simulation.duration": 5.0})


def bare_result(n=50):
    """A result without a scenario (no path to draw, no u_d)."""
    t = np.arange(n) * 0.1
    arrays = {name: np.sin(t + i) for i, name in enumerate(auvpath._core.COLUMNS_2D)}
    arrays["t"] = t
    return Result(arrays)


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_returns_a_figure(function, result):
    fig = function(result)
    assert isinstance(fig, Figure)
    assert fig.axes
    for ax in fig.axes:
        assert ax.get_ylabel()  # every panel is labelled with a unit
        assert "[" in ax.get_ylabel()
    assert "ls07_fig3_6" in fig.axes[0].get_title()


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_draws_into_a_given_axes(function, result):
    fig, ax = plt.subplots()
    assert function(result, ax=ax) is fig
    assert ax.lines


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_without_scenario(function):
    assert isinstance(function(bare_result()), Figure)


def test_trajectory_draws_the_path_from_the_core(result):
    fig = plotting.plot_trajectory(result)
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert {"path", "vehicle", "start"} <= set(labels)
    path_line = ax.lines[labels.index("path")]
    xy = np.column_stack(path_line.get_data())
    mu = np.linspace(result.mu.min(), result.mu.max(), 50)
    expected = result.scenario.build().path.sample(mu)
    # the drawn path passes through the core's samples over the run's mu range
    distance = np.min(np.linalg.norm(xy[:, None, :] - expected[None, :, :], axis=2), axis=0)
    assert distance.max() < 0.5
    assert ax.get_aspect() == 1.0


def test_errors_has_a_log_panel(result):
    fig = plotting.plot_errors(result)
    assert len(fig.axes) == 2
    assert fig.axes[1].get_yscale() == "log"


def test_velocities_marks_u_d(result):
    fig = plotting.plot_velocities(result)
    labels = [line.get_label() for line in fig.axes[0].lines]
    assert "u_d" in labels


def test_kinematic_controls_are_annotated(kinematic_result):
    fig = plotting.plot_controls(kinematic_result)
    assert any("kinematic" in text.get_text() for text in fig.axes[0].texts)


def test_plot_all(result):
    fig = plotting.plot_all(result)
    assert isinstance(fig, Figure)
    assert len(fig.axes) >= 6


@pytest.mark.parametrize("kind", ["all", "trajectory", "errors", "heading", "velocities", "controls"])
def test_result_plot(kind, result):
    assert isinstance(result.plot(kind), Figure)


def test_result_plot_unknown_kind(result):
    with pytest.raises(ValueError, match="unknown plot kind"):
        result.plot("nope")


def test_save_figures(tmp_path, result):
    paths = plotting.save_figures(result, tmp_path / "figs")
    assert [p.name for p in paths] == ["trajectory.png", "errors.png", "heading.png", "velocities.png", "controls.png"]
    for p in paths:
        assert p.stat().st_size > 1000
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not plt.get_fignums()  # closed after saving


def test_empty_failed_result_still_plots(tmp_path, short_toml):
    failed = auvpath.simulate(short_toml, initial={"u": 1e-9})
    assert len(failed) == 0
    assert len(plotting.save_figures(failed, tmp_path)) == 5


# ------------------------------------------------ robust controller's estimates


@pytest.fixture(scope="module")
def robust_result():
    return auvpath.simulate("lj08_fig7_14_robust", **{"simulation.duration": 30.0})


ESTIMATE_FUNCTIONS = [plotting.plot_q_hat, plotting.plot_p_hat, plotting.plot_d_hat]


@pytest.mark.parametrize("function", ESTIMATE_FUNCTIONS, ids=lambda f: f.__name__)
def test_estimate_plots(function, robust_result):
    fig = function(robust_result)
    assert isinstance(fig, Figure)
    assert "lj08_fig7_14_robust" in fig.axes[0].get_title()
    for ax in fig.axes:
        assert "[" in ax.get_ylabel()
        labels = [line.get_label() for line in ax.lines]
        assert any(label.startswith("true") for label in labels), labels
        estimate = ax.lines[0]
        assert len(estimate.get_xdata()) == len(robust_result) and estimate.get_linewidth() <= 1.0


def test_q_hat_is_a_step_plot_with_bounds_and_true_q(robust_result):
    fig = plotting.plot_q_hat(robust_result)
    assert len(fig.axes) == 3
    true = robust_result.scenario.parameter_groups()["q"]
    for i, ax in enumerate(fig.axes):
        estimate = ax.lines[0]
        assert estimate.get_drawstyle() == "steps-post"
        assert f"{robust_result.switches[i]} switches" in estimate.get_label()
        levels = {float(line.get_ydata()[0]) for line in ax.lines[1:]}
        assert set(robust_result.scenario[f"controller.q{i + 1}"]) | {true[i]} == levels


def test_p_hat_is_normalised_by_the_true_values(robust_result):
    fig = plotting.plot_p_hat(robust_result)
    (ax,) = fig.axes
    assert len(ax.lines) == 8  # seven estimates and the true value (1)
    true = robust_result.scenario.parameter_groups()["p"]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), robust_result.p_hat[:, 0] / true[0])
    assert list(ax.lines[-1].get_ydata()) == [1.0, 1.0]


def test_d_hat_panels_show_the_true_values(robust_result):
    fig = plotting.plot_d_hat(robust_result)
    true = robust_result.scenario.parameter_groups()["d"]
    for i, ax in enumerate(fig.axes):
        np.testing.assert_array_equal(ax.lines[0].get_ydata(), robust_result.d_hat[:, i])
        assert float(ax.lines[1].get_ydata()[0]) == true[i]


@pytest.mark.parametrize("function", ESTIMATE_FUNCTIONS, ids=lambda f: f.__name__)
def test_estimate_plots_into_one_axes_normalise(function, robust_result):
    fig, ax = plt.subplots()
    assert function(robust_result, ax=ax) is fig
    assert ax.get_ylabel().startswith("estimate / true value")


def test_estimate_plots_need_the_estimates(result):
    for function in ESTIMATE_FUNCTIONS:
        with pytest.raises(ValueError, match="robust"):
            function(result)


def test_estimate_plot_without_scenario(robust_result):
    bare = Result(robust_result.arrays)  # no scenario: no true values, divided by the initial values
    fig = plotting.plot_p_hat(bare)
    assert fig.axes[0].get_ylabel().startswith("estimate / initial value")
    assert isinstance(plotting.plot_q_hat(bare), Figure)


def test_controls_show_every_sample_thin_with_a_zoom(robust_result):
    fig = plotting.plot_controls(robust_result)
    for ax in fig.axes:
        line = ax.lines[0]
        assert len(line.get_xdata()) == len(robust_result) and line.get_linewidth() <= 1.0
        (inset,) = ax.child_axes
        assert inset.lines[0].get_xdata()[0] >= robust_result.t[-1] - 5.0
    assert not plotting.plot_controls(robust_result, zoom=0).axes[0].child_axes


@pytest.mark.parametrize("kind", ["q_hat", "p_hat", "d_hat", "all"])
def test_result_plot_estimates(kind, robust_result):
    fig = robust_result.plot(kind)
    assert isinstance(fig, Figure)
    if kind == "all":
        assert len(fig.axes) >= 9


def test_save_figures_adds_the_estimates(tmp_path, robust_result):
    paths = plotting.save_figures(robust_result, tmp_path)
    assert [p.name for p in paths][-3:] == ["p_hat.png", "q_hat.png", "d_hat.png"]
    assert len(paths) == 8 and all(p.stat().st_size > 1000 for p in paths)
    assert not plt.get_fignums()


# ----------------------------------------------------------------------- 3-D

FUNCTIONS_3D = [
    plotting.plot_trajectory3d,
    plotting.plot_projections,
    plotting.plot_errors3d,
    plotting.plot_velocities3d,
    plotting.plot_controls3d,
    plotting.plot_adaptive,
]


@pytest.fixture(scope="module")
def case2():
    """Z21 Case 2 through the sudden disturbance (100-105 s)."""
    return auvpath.simulate("z21_case2_practical", **{"simulation.duration": 110.0})


@pytest.fixture(scope="module")
def fsmc():
    return auvpath.simulate("z21_case2_fsmc", **{"simulation.duration": 10.0})


@pytest.mark.parametrize("function", FUNCTIONS_3D, ids=lambda f: f.__name__)
def test_3d_plots_return_labelled_figures(function, case2):
    fig = function(case2)
    assert isinstance(fig, Figure)
    assert "z21_case2_practical" in fig.axes[0].get_title()
    for ax in fig.axes:
        assert "[" in ax.get_ylabel()  # every panel is labelled with a unit


@pytest.mark.parametrize("function", FUNCTIONS_3D, ids=lambda f: f.__name__)
def test_3d_plots_without_scenario_and_reject_2d(function, case2, result):
    assert isinstance(function(Result(case2.arrays)), Figure)
    with pytest.raises(ValueError, match="3-D"):
        function(result)


def test_trajectory3d_draws_the_path_with_depth_down(case2):
    fig = plotting.plot_trajectory3d(case2)
    (ax,) = fig.axes
    assert ax.name == "3d" and ax.zaxis_inverted()
    labels = [line.get_label() for line in ax.lines]
    assert {"path", "vehicle", "start", "end"} <= set(labels)
    x, y, z = ax.lines[labels.index("path")].get_data_3d()
    expected = case2.scenario.build().path.sample(np.array([case2.varpi[-1]]))[0]
    assert np.min(np.linalg.norm(np.column_stack([x, y, z]) - expected, axis=1)) < 0.5
    np.testing.assert_array_equal(ax.lines[labels.index("vehicle")].get_data_3d()[2], case2.z)
    _, ax2 = plt.subplots()
    with pytest.raises(ValueError, match="3-D Axes"):
        plotting.plot_trajectory3d(case2, ax=ax2)


def test_projections_plan_and_elevation(case2):
    fig = plotting.plot_projections(case2)
    plan, elevation = fig.axes
    assert plan.get_ylabel() == "y [m]" and not plan.yaxis_inverted()
    assert elevation.get_ylabel().startswith("z [m]") and elevation.yaxis_inverted()
    assert plan.get_aspect() == 1.0  # the helix's plan is a circle


def test_errors3d_marks_threshold_and_sudden_window(case2):
    fig = plotting.plot_errors3d(case2)
    lin, log = fig.axes
    assert log.get_yscale() == "log"
    assert any(line.get_label() == "0.5 m" for line in log.lines)
    assert "sudden disturbance" in [p.get_label() for p in lin.patches]


def test_controls3d_draw_the_limits_and_both_signals(case2):
    fig = plotting.plot_controls3d(case2)
    limits = [case2.scenario[f"vehicle.{k}"] for k in ("tau_u_max", "tau_q_max", "tau_r_max")]
    for ax, lim, name in zip(fig.axes, limits, ("tau_u", "tau_q", "tau_r"), strict=True):
        levels = sorted(float(line.get_ydata()[0]) for line in ax.lines if line.get_linestyle() == "--")
        assert levels == [-lim, lim]
        commanded, applied = ax.lines[0], ax.lines[1]
        np.testing.assert_array_equal(commanded.get_ydata(), getattr(case2, name))
        np.testing.assert_array_equal(applied.get_ydata(), getattr(case2, f"{name}_applied"))
        assert commanded.get_linewidth() <= 1.0
    # tau_r is commanded beyond 1.6 x the limit in the transient: clipped from view, peak in the legend
    assert fig.axes[2].get_ylim() == pytest.approx((-1.6 * limits[2], 1.6 * limits[2]))
    assert "peak" in fig.axes[2].lines[0].get_label()


def test_adaptive_fuzzy_grid_and_fsmc_rho(case2, fsmc):
    fig = plotting.plot_adaptive(case2)
    assert len(fig.axes) == 9
    g_panel = fig.axes[6]
    assert any("projection" in line.get_label() for line in g_panel.lines)
    np.testing.assert_array_equal(g_panel.lines[0].get_ydata(), case2.g_hat[:, 0])
    fig = plotting.plot_adaptive(fsmc)
    assert len(fig.axes) == 3
    np.testing.assert_array_equal(fig.axes[1].lines[0].get_ydata(), fsmc.rho[:, 1])


def test_adaptive_escaping_g_hat_on_a_log_scale():
    paper = auvpath.simulate("z21_case1_a_paper")
    fig = plotting.plot_adaptive(paper)
    assert fig.axes[7].get_yscale() == "log"  # g-hat of the pitch channel reaches ~1e118
    assert any("non_finite_estimate" in t.get_text() for t in plotting.plot_controls3d(paper).axes[0].texts)


def test_3d_plots_draw_into_given_axes(case2):
    fig, axes = plt.subplots(2, 2)
    assert plotting.plot_velocities3d(case2, ax=list(axes.ravel())) is fig
    assert all(ax.lines for ax in axes.ravel())
    fig, ax = plt.subplots()
    assert plotting.plot_controls3d(case2, ax=ax) is fig and len(ax.lines) == 4


@pytest.mark.parametrize(
    "kind", ["all", "trajectory3d", "projections", "errors3d", "velocities", "controls", "adaptive"]
)
def test_result_plot_3d(kind, case2):
    assert isinstance(case2.plot(kind), Figure)


def test_save_figures_3d(tmp_path, case2):
    paths = plotting.save_figures(case2, tmp_path / "figs")
    assert [p.name for p in paths] == [
        "trajectory3d.png",
        "projections.png",
        "errors3d.png",
        "velocities.png",
        "controls.png",
        "adaptive.png",
    ]
    assert all(p.stat().st_size > 1000 for p in paths)
    assert not plt.get_fignums()


def test_empty_failed_3d_result_still_plots(tmp_path):
    failed = auvpath.simulate("z21_case1_a_practical", initial={"theta": 1.55})  # beyond the 1.5 rad pitch limit
    assert failed.status == "pitch_beyond_limit" and len(failed) == 0
    assert len(plotting.save_figures(failed, tmp_path)) == 6
