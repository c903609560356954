"""The command line, called through main([...])."""

from __future__ import annotations

import json
import math

import auvpath
import numpy as np
import pytest
from auvpath import Result
from auvpath.cli import main

PNGS = ["trajectory.png", "errors.png", "heading.png", "velocities.png", "controls.png"]


def test_list(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in auvpath.bundled_scenarios():
        assert name in out
    assert "LS07 Fig. 3-6" in out
    assert "(default)" in out


def test_validate_bundled_and_file(capsys, short_toml):
    assert main(["validate", "ls07_fig3_6"]) == 0
    assert capsys.readouterr().out.startswith("ok: ls07_fig3_6")
    assert main(["validate", str(short_toml)]) == 0
    assert "ok: short_line" in capsys.readouterr().out


def test_validate_bad(capsys, write_toml):
    bad = write_toml('[path]\nkind = "line"\nstart = [0, 0]\nheading = 0\n[controller]\npsi_a = 2.0\n')
    assert main(["validate", str(bad)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "controller.psi_a" in captured.err and "(0, pi/2)" in captured.err


@pytest.mark.parametrize("argv", [["validate", "no_such_scenario"], ["validate", "missing.toml"], ["run", "nope"]])
def test_unknown_scenario_exit_2(capsys, argv):
    assert main(argv) == 2
    assert "auvpath: error:" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys):
    assert main([]) == 2
    assert main(["fly"]) == 2
    assert main(["run", "ls07_fig3_6", "--set", "no-equals-sign"]) == 2
    capsys.readouterr()


def test_help_exits_0(capsys):
    assert main(["--help"]) == 0
    assert "run" in capsys.readouterr().out


def test_run_writes_outputs(tmp_path, capsys, short_toml):
    out = tmp_path / "out"
    assert main(["run", str(short_toml), "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "short_line" in stdout and "settling time" in stdout and "ok" in stdout.splitlines()[1]
    for name in ["result.npz", "metrics.json", *PNGS]:
        assert (out / name).stat().st_size > 0, name
    report = json.loads((out / "metrics.json").read_text())
    assert report["status"] == "ok" and report["scenario"] == "short_line"
    assert set(report["metrics"]) >= {"settling_time", "final_y1", "peak_Gamma", "denominators_positive"}
    assert report["config"]["simulation"]["duration"] == 3.0
    result = Result.from_npz(out / "result.npz")
    assert len(result) == 301 and result.scenario.name == "short_line"
    assert report["metrics"]["final_y1"] == pytest.approx(result.metrics()["final_y1"])


def test_run_bundled_with_overrides_and_no_plots(tmp_path, capsys):
    out = tmp_path / "o"
    argv = [
        "run",
        "ls07_fig3_6",
        "--out",
        str(out),
        "--no-plots",
        "--set",
        "simulation.duration=2",
        "--set",
        "controller.kind=kinematic",
        "--set",
        "controller.k1=2",
    ]
    assert main(argv) == 0
    capsys.readouterr()
    assert not list(out.glob("*.png"))
    sc = Result.from_npz(out / "result.npz").scenario
    assert sc["controller.kind"] == "kinematic" and sc["controller.k1"] == 2.0
    assert sc["simulation.duration"] == 2.0


def test_run_bad_override_exit_2(tmp_path, capsys):
    assert main(["run", "ls07_fig3_6", "--out", str(tmp_path), "--set", "controller.k1=true"]) == 2
    assert "controller.k1" in capsys.readouterr().err
    assert not (tmp_path / "result.npz").exists()


def test_run_default_out_dir(tmp_path, monkeypatch, capsys, short_toml):
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(short_toml), "--no-plots"]) == 0
    capsys.readouterr()
    assert (tmp_path / "auvpath-out" / "short_line" / "metrics.json").is_file()


def test_failed_run_exit_1_still_writes(tmp_path, capsys, short_toml):
    out = tmp_path / "failed"
    assert main(["run", str(short_toml), "--out", str(out), "--set", "initial.u=1e-9"]) == 1
    captured = capsys.readouterr()
    assert "speed_too_low" in captured.err
    report = json.loads((out / "metrics.json").read_text())
    assert report["status"] == "speed_too_low"
    assert report["metrics"]["settling_time"] is None
    for name in ["result.npz", *PNGS]:
        assert (out / name).is_file()
    assert not Result.from_npz(out / "result.npz").ok


def test_module_entry_point(tmp_path):
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "auvpath", "validate", "circle_centre"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("ok: circle_centre")


def test_metrics_json_is_strict_json(tmp_path, capsys, short_toml, monkeypatch):
    """NaN would make metrics.json unreadable to strict parsers: a metric that
    is not finite is written as null (the run's metrics are made NaN and
    infinite here, since a completed run has none)."""
    real = Result.metrics

    def metrics(self, *args, **kwargs):
        m = real(self, *args, **kwargs)
        m["final_y1"], m["peak_F"] = math.nan, -math.inf
        return m

    monkeypatch.setattr(Result, "metrics", metrics)
    out = tmp_path / "x"
    assert main(["run", str(short_toml), "--out", str(out), "--no-plots"]) == 0
    capsys.readouterr()
    text = (out / "metrics.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    report = json.loads(text)
    assert report["metrics"]["final_y1"] is None and report["metrics"]["peak_F"] is None
    assert report["metrics"]["samples"] == 301
    np.testing.assert_allclose(report["config"]["path"]["start"], [0.0, 0.0])
