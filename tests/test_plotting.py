"""Plotting under the Agg backend: every function returns a figure, draws into
given axes, and save_figures writes non-empty PNGs."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import auvpath  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from auvpath import Result, plotting  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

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
