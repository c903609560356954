"""auvpath.compare / `auvpath compare`: several runs, one metrics table,
overlaid figures."""

from __future__ import annotations

import doctest
import json

import matplotlib

matplotlib.use("Agg")

import auvpath
import matplotlib.pyplot as plt
import numpy as np
import pytest
from auvpath import AuvPathWarning, Comparison, compare
from auvpath.cli import main
from auvpath.comparison import COLUMNS, QUANTITIES
from matplotlib.figure import Figure

RUNS = ["lj08_fig7_14_exact", "lj08_fig7_14_misestimated", "lj08_fig7_14_robust"]
REQUESTED = [
    "settling_time",
    "rms_y1",
    "rms_u_error",
    "peak_F",
    "peak_Gamma",
    "tv_F",
    "tv_Gamma",
    "switches",
    "d_hat.m_u",
    "d_hat.X_uu",
    "d_hat.X_vv",
    "q_hat.q1",
    "q_hat.q2",
    "q_hat.q3",
    *(f"p_hat.{name}" for name in auvpath.PARAMETER_GROUPS["p"]),
]


@pytest.fixture(scope="module")
def cmp() -> Comparison:
    return compare(RUNS)


def test_compare_runs_each_scenario(cmp):
    assert isinstance(cmp, Comparison) and len(cmp) == 3
    assert cmp.labels == RUNS
    assert [r.scenario.name for r in cmp.results] == RUNS
    assert all(r.ok for r in cmp.results)
    assert "lj08_fig7_14_robust" in repr(cmp)


def test_table_has_the_requested_columns(cmp):
    rows = cmp.table()
    assert [row["run"] for row in rows] == RUNS
    for row in rows:
        assert set(REQUESTED) <= set(row)
        assert list(row)[: len(COLUMNS)] == list(COLUMNS)
        assert all(isinstance(v, (str, int, float)) or v is None for v in row.values())
    exact, _, robust = rows
    assert (exact["controller"], robust["controller"]) == ("dynamic", "robust")
    assert exact["switches"] is None and robust["switches"] == sum(cmp.results[2].switches) > 1000


def test_table_values_are_the_results_metrics(cmp):
    for row, result in zip(cmp.table(), cmp.results, strict=True):
        m = result.metrics()
        assert row["settling_time"] == m["settling_time"]
        assert row["rms_y1"] == m["rms_y1_last_half"]
        assert row["rms_u_error"] == m["rms_u_error_last_half"]
        assert row["tv_Gamma"] == m["tv_Gamma"]
        assert row["d_hat.X_uu"] == result.estimate_errors()["d"]["X_uu"]
    # TV is the sum of the absolute increments of the recorded samples
    gamma = cmp.results[2].Gamma
    assert cmp.table()[2]["tv_Gamma"] == pytest.approx(np.abs(np.diff(gamma)).sum(), rel=1e-12)


def test_total_variation_shows_the_chattering(cmp):
    """Gamma of the robust controller varies more than the exact dynamic
    controller's: over the run (measured 1.74e5 vs 1.23e5 N m, most of both
    in the transient) and above all in steady state (1348 vs 7.0 N m)."""
    exact, _, robust = cmp.table()
    assert robust["tv_Gamma"] > 1.2 * exact["tv_Gamma"]
    assert robust["tv_Gamma_last_half"] > 50 * exact["tv_Gamma_last_half"]
    assert robust["tv_F"] > exact["tv_F"]  # the misestimated start: 5820 vs 4382 N


def test_estimate_errors_in_the_table(cmp):
    exact, misestimated, robust = cmp.table()
    assert all(abs(exact[c]) < 1e-12 for c in REQUESTED if "_hat." in c)
    assert misestimated["d_hat.X_uu"] == pytest.approx(-0.5)  # the model's own error
    assert misestimated["p_hat.N_r"] == pytest.approx(-0.45)
    assert abs(robust["d_hat.X_uu"]) < 0.05  # identified


def test_markdown(cmp):
    text = cmp.to_markdown()
    lines = text.splitlines()
    tables = [i for i, line in enumerate(lines) if line.startswith("| run |")]
    assert len(tables) == 2
    for start in tables:
        header = lines[start]
        body = lines[start + 2 : start + 2 + len(RUNS)]
        assert lines[start + 1].startswith("|---|")
        assert [line.split(" | ")[0].strip("| ") for line in body] == RUNS
        columns = header.count(" | ")
        assert all(line.count(" | ") == columns for line in body)
    assert "settling time [s]" in text and "TV Γ [N·m]" in text and "d̂ X_uu" in text
    assert "n/a" in text  # no switches for the dynamic runs


def test_json(cmp):
    document = json.loads(cmp.to_json())
    assert document["threshold"] == 0.1
    assert [run["run"] for run in document["runs"]] == RUNS
    assert document["runs"] == json.loads(json.dumps(cmp.table()))
    assert document["configs"]["lj08_fig7_14_robust"]["controller"]["kind"] == "robust"


def test_one_scenario_several_controllers():
    cmp = compare("lj08_fig7_14_robust", controllers="dynamic,robust", **{"simulation.duration": 30.0})
    assert cmp.labels == ["lj08_fig7_14_robust [dynamic]", "lj08_fig7_14_robust [robust]"]
    assert [r.scenario["controller.kind"] for r in cmp.results] == ["dynamic", "robust"]
    assert all(r.scenario["simulation.duration"] == 30.0 for r in cmp.results)
    # the dynamic run keeps the misestimated model: it is lj08_fig7_14_misestimated
    same = auvpath.simulate("lj08_fig7_14_misestimated", simulation={"duration": 30.0})
    np.testing.assert_array_equal(cmp.results[0].y1, same.y1)
    listed = compare(["lj08_fig7_14_robust"], controllers=["dynamic", "robust"], simulation={"duration": 30.0})
    np.testing.assert_array_equal(listed.results[1].Gamma, cmp.results[1].Gamma)


def test_labels_and_duplicates():
    cmp = compare(["lj08_fig7_14_exact", "lj08_fig7_14_exact"], simulation={"duration": 1.0})
    assert cmp.labels == ["lj08_fig7_14_exact", "lj08_fig7_14_exact #2"]
    named = compare(["lj08_fig7_14_exact"], labels=["mine"], simulation={"duration": 1.0})
    assert named.labels == ["mine"] and named.table()[0]["run"] == "mine"
    with pytest.raises(ValueError, match="labels"):
        compare(["lj08_fig7_14_exact"], labels=["a", "b"], simulation={"duration": 1.0})
    with pytest.raises(ValueError):
        compare([])


def test_bad_controller_kind_is_a_config_error():
    with pytest.raises(auvpath.ConfigError) as info:
        compare("lj08_fig7_14_exact", controllers=["fuzzy"])
    assert info.value.key == "controller.kind"


def test_robust_on_the_misestimated_model_with_lj08_bounds_warns():
    with pytest.warns(AuvPathWarning, match="controller.q1"):
        compare("lj08_fig7_14_misestimated", controllers=["robust"], simulation={"duration": 1.0})


@pytest.mark.parametrize("quantity", QUANTITIES)
def test_plot_each_quantity(cmp, quantity):
    fig = cmp.plot(quantity)
    assert isinstance(fig, Figure)
    main_axes = [ax for ax in fig.axes if ax.get_visible() and ax.get_ylabel()]
    labels = {line.get_label() for ax in main_axes for line in ax.lines}
    expected = ["lj08_fig7_14_robust"] if quantity.endswith("_hat") else RUNS
    assert set(expected) <= labels
    for ax in main_axes:
        assert "[" in ax.get_ylabel()
    if quantity in ("F", "Gamma"):  # full resolution, thin, with the steady-state inset
        line = next(line for line in main_axes[0].lines if line.get_label() == "lj08_fig7_14_robust")
        assert len(line.get_xdata()) == len(cmp.results[2]) and line.get_linewidth() <= 1.0
        assert len(main_axes[0].child_axes) == 1  # the inset of the last 5 s
    if quantity == "y1":
        assert fig.axes[1].get_yscale() == "log"
    plt.close(fig)


def test_plot_rejects_unknown_and_absent():
    dynamic_only = compare(["lj08_fig7_14_exact"], simulation={"duration": 1.0})
    assert "q_hat" not in dynamic_only.quantities()
    with pytest.raises(ValueError, match="q_hat"):
        dynamic_only.plot("q_hat")
    with pytest.raises(ValueError, match="unknown quantity"):
        dynamic_only.plot("nope")


def test_save_writes_figures_and_tables(cmp, tmp_path):
    written = cmp.save(tmp_path / "out")
    names = [p.name for p in written]
    assert names[:2] == ["metrics.md", "metrics.json"]
    assert set(names[2:]) == {f"{q}.png" for q in QUANTITIES}
    for p in written:
        assert p.stat().st_size > 100
    assert not plt.get_fignums()
    assert (tmp_path / "out" / "metrics.md").read_text() == cmp.to_markdown()


def test_cli_compare(tmp_path, capsys):
    out = tmp_path / "cmp"
    argv = [
        "compare",
        "lj08_fig7_14_exact",
        "lj08_fig7_14_robust",
        "--out",
        str(out),
        "--set",
        "simulation.duration=30",
    ]
    assert main(argv) == 0
    stdout = capsys.readouterr().out
    assert "| lj08_fig7_14_robust |" in stdout and "wrote" in stdout
    for name in ["metrics.md", "metrics.json", "trajectory.png", "y1.png", "s1.png", "u.png", "F.png", "Gamma.png"]:
        assert (out / name).stat().st_size > 100, name
    for name in ["q_hat.png", "p_hat.png", "d_hat.png"]:
        assert (out / name).is_file(), name
    document = json.loads((out / "metrics.json").read_text())
    assert [run["run"] for run in document["runs"]] == ["lj08_fig7_14_exact", "lj08_fig7_14_robust"]
    assert document["configs"]["lj08_fig7_14_robust"]["simulation"]["duration"] == 30.0


def test_cli_compare_controllers_no_plots(tmp_path, capsys):
    out = tmp_path / "kinds"
    argv = ["compare", "lj08_fig7_14_robust", "--controllers", "dynamic,robust", "--no-plots", "--out", str(out)]
    assert main([*argv, "--set", "simulation.duration=5"]) == 0
    capsys.readouterr()
    assert not list(out.glob("*.png"))
    runs = json.loads((out / "metrics.json").read_text())["runs"]
    assert [run["controller"] for run in runs] == ["dynamic", "robust"]


def test_cli_compare_errors(tmp_path, capsys):
    assert main(["compare", "lj08_fig7_14_exact", "--controllers", "fuzzy", "--out", str(tmp_path)]) == 2
    assert "controller.kind" in capsys.readouterr().err
    assert main(["compare", "nope", "--out", str(tmp_path)]) == 2
    assert main(["compare"]) == 2  # at least one scenario
    capsys.readouterr()
    assert not (tmp_path / "metrics.md").exists()


def test_cli_compare_failed_run_exit_1(tmp_path, capsys):
    out = tmp_path / "failed"
    argv = ["compare", "lj08_fig7_14_exact", "--out", str(out), "--no-plots", "--set", "initial.u=1e-9"]
    assert main(argv) == 1
    assert "speed_too_low" in capsys.readouterr().err
    assert json.loads((out / "metrics.json").read_text())["runs"][0]["status"] == "speed_too_low"


def test_doctests():
    """The examples in the package and comparison docstrings run."""
    import auvpath.comparison

    for module in (auvpath, auvpath.comparison):
        failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert tried > 0 and failures == 0, module.__name__
