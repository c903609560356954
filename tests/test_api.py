"""The package surface: exports, version, import hygiene."""

from __future__ import annotations

import subprocess
import sys

import auvpath
from auvpath import _core


def test_public_names():
    for name in [
        "simulate",
        "load_scenario",
        "Scenario",
        "Result",
        "bundled_scenarios",
        "scenario_path",
        "AuvPathError",
        "ConfigError",
        "SimulationError",
        "__version__",
    ]:
        assert hasattr(auvpath, name), name
    assert set(auvpath.__all__) <= set(dir(auvpath))


def test_core_classes_reexported():
    for name in ["Infante", "Line", "Circle", "Polynomial", "Waypoints", "KinematicController", "DynamicController"]:
        assert getattr(auvpath, name) is getattr(_core, name)


def test_core_3d_classes_reexported():
    names = ["DoPan", "DoPanPlant", "Disturbance", "Line3", "Helix", "Waypoints3", "FuzzyController", "FsmcController"]
    for name in names:
        assert getattr(auvpath, name) is getattr(_core, name)
        assert name in auvpath.__all__


def test_error_hierarchy():
    assert issubclass(auvpath.ConfigError, auvpath.AuvPathError)
    assert issubclass(auvpath.ConfigError, ValueError)
    assert issubclass(auvpath.SimulationError, auvpath.AuvPathError)


def test_version_is_a_string():
    assert isinstance(auvpath.__version__, str) and auvpath.__version__


def test_import_does_not_import_matplotlib():
    code = "import sys, auvpath; auvpath.load_scenario('ls07_fig3_6'); assert 'matplotlib' not in sys.modules"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr


def test_core_errors_are_the_package_classes():
    import pytest

    with pytest.raises(auvpath.ConfigError) as info:
        auvpath.Circle([0.0, 0.0], 0.0)
    assert info.value.key == "radius"


def test_simulate_from_threads_matches_sequential():
    """simulate() releases the GIL in the core; concurrent runs stay independent."""
    from concurrent.futures import ThreadPoolExecutor

    import numpy as np

    gains = [0.5, 1.0, 2.0, 3.0]

    def run(k1):
        return auvpath.simulate("ls07_fig3_6", **{"controller.k1": k1, "simulation.duration": 20.0})

    sequential = [run(k1) for k1 in gains]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(run, gains))
    for a, b in zip(sequential, threaded, strict=True):
        np.testing.assert_array_equal(a.y1, b.y1)
    assert not np.array_equal(sequential[0].y1, sequential[-1].y1)
