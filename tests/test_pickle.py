"""Every class of `auvpath._core` pickles to an equal object (issue 11, item 4).

Objects cross to process pools, Dask and Ray workers by pickle; `__reduce__`
returns the constructor call, `__eq__` compares the Rust values (configuration
and, for controllers, the current state).
"""

from __future__ import annotations

import copy
import pickle
from collections.abc import Callable
from typing import Any

import pytest
from auvpath import _core

STATE_2D = [0.0, 3.0, 0.2, 1.0, 0.05, 0.0]
STATE_3D = [0.0, 2.0, 1.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0, 0.0]


def _line() -> _core.Line:
    return _core.Line([0.0, 0.0], 0.3)


def _line3() -> _core.Line3:
    return _core.Line3([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])


#: One non-default instance of every constructible class (and of each base
#: class through a subclass): class name → (factory, a different instance).
FACTORIES: dict[str, tuple[Callable[[], Any], Callable[[], Any]]] = {
    "Infante": (lambda: _core.Infante(m=200.0), lambda: _core.Infante(m=201.0)),
    "InfanteRich": (
        lambda: _core.InfanteRich(_core.Infante(), munk=3.0, N_rr=-2.0, surge_coriolis=False),
        lambda: _core.InfanteRich(_core.Infante(), munk=3.0, N_rr=-2.0),
    ),
    "Path": (_line, lambda: _core.Line([0.0, 0.0], 0.4)),
    "Line": (_line, lambda: _core.Line([0.0, 1.0], 0.3)),
    "Circle": (lambda: _core.Circle([1.0, 2.0], 5.0, clockwise=True), lambda: _core.Circle([1.0, 2.0], 5.0)),
    "Polynomial": (lambda: _core.Polynomial([0.0, 1.0], [0.0, 0.0, 0.1]), lambda: _core.Polynomial([0.0, 1.0], [0.0])),
    "Waypoints": (
        lambda: _core.Waypoints([[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]]),
        lambda: _core.Waypoints([[0.0, 0.0], [10.0, 0.0], [20.0, 6.0]]),
    ),
    "KinematicController": (
        lambda: _core.KinematicController(_core.Infante(), _line(), k1=0.4, mu0=1.0, velocity="ground"),
        lambda: _core.KinematicController(_core.Infante(), _line(), k1=0.4),
    ),
    "DynamicController": (
        lambda: _core.DynamicController(_core.Infante(m=190.0), _line(), k3=2.0, velocity="ground"),
        lambda: _core.DynamicController(_core.Infante(m=190.0), _line(), k3=2.0),
    ),
    "RobustController": (
        lambda: _core.RobustController(_core.Infante(), _line(), hysteresis=0.1, variant="lyapunov", dwell_time=0.2),
        lambda: _core.RobustController(_core.Infante(), _line(), hysteresis=0.1, dwell_time=0.2),
    ),
    "LosController": (
        lambda: _core.LosController(_core.Infante(), _line(), guidance="ilos", lookahead=6.0, mu0=1.0),
        lambda: _core.LosController(_core.Infante(), _line(), guidance="ilos", lookahead=6.0),
    ),
    "Current": (
        lambda: _core.Current.series([0.0, 10.0], [[0.0, 0.2], [0.1, 0.3]]),
        lambda: _core.Current.constant([0.0, 0.2]),
    ),
    "SupervisedController": (
        lambda: _core.SupervisedController(_core.DynamicController(_core.Infante(), _line(), k3=2.0), timeout=2.0),
        lambda: _core.SupervisedController(_core.DynamicController(_core.Infante(), _line(), k3=2.0)),
    ),
    "Remus100": (lambda: _core.Remus100(current=[0.2, 0.1, 0.0]), lambda: _core.Remus100()),
    "ActuatorDynamics": (
        lambda: _core.ActuatorDynamics(rpm_time_constant=1.0, fin_time_constant=0.1, fin_rate_limit=0.2),
        lambda: _core.ActuatorDynamics(),
    ),
    "OpenLoop": (
        lambda: _core.OpenLoop.series([0.0, 10.0], [[1000.0, 0.1, 0.0], [1200.0, 0.0, 0.05]]),
        lambda: _core.OpenLoop.constant(1000.0, 0.1, 0.0),
    ),
    "DoPan": (lambda: _core.DoPan(m11=210.0), lambda: _core.DoPan()),
    "Disturbance": (
        lambda: _core.Disturbance.series([0.0, 1.0], [[0.0] * 5, [1.0, 2.0, 3.0, 4.0, 5.0]]),
        lambda: _core.Disturbance.current_series([0.0, 1.0], [[0.0, 0.1, 0.0], [0.0, 0.2, 0.0]]),
    ),
    "DoPanPlant": (
        lambda: _core.DoPanPlant(_core.DoPan(), _core.Disturbance.current([0.2, 0.1, 0.0])),
        lambda: _core.DoPanPlant(_core.DoPan()),
    ),
    "Path3": (_line3, lambda: _core.Line3([0.0, 0.0, 0.0], [1.0, 1.0, 0.0])),
    "Line3": (_line3, lambda: _core.Line3([0.0, 0.0, 1.0], [1.0, 0.0, 0.0])),
    "Helix": (lambda: _core.Helix(5.0, 0.1, 0.0, 0.1, center=[1.0, 2.0]), lambda: _core.Helix(5.0, 0.1, 0.0, 0.1)),
    "Waypoints3": (
        lambda: _core.Waypoints3([[0.0, 0.0, 0.0], [10.0, 0.0, 1.0], [20.0, 5.0, 2.0]]),
        lambda: _core.Waypoints3([[0.0, 0.0, 0.0], [10.0, 0.0, 1.0], [20.0, 5.0, 3.0]]),
    ),
    "Polyline3": (
        lambda: _core.Polyline3([[0.0, 0.0, 0.0], [10.0, 0.0, 1.0], [20.0, 5.0, 2.0]], switch_radius=2.0),
        lambda: _core.Polyline3([[0.0, 0.0, 0.0], [10.0, 0.0, 1.0], [20.0, 5.0, 2.0]]),
    ),
    "FuzzyController": (
        lambda: _core.FuzzyController(_line3(), config="practical", k4=2.0, model=_core.DoPan(m11=210.0)),
        lambda: _core.FuzzyController(_line3(), config="practical", k4=2.0),
    ),
    "Los3Controller": (
        lambda: _core.Los3Controller(_core.DoPan(), _line3(), guidance="ilos", lookahead_h=12.0, varpi0=1.0),
        lambda: _core.Los3Controller(_core.DoPan(), _line3(), guidance="ilos", lookahead_h=12.0),
    ),
    "FsmcController": (
        lambda: _core.FsmcController(_core.DoPan(), _line3(), config="paper", k1f=3.0),
        lambda: _core.FsmcController(_core.DoPan(), _line3(), config="paper"),
    ),
}

EXPORTED = sorted(name for name in dir(_core) if isinstance(getattr(_core, name), type))


def test_every_exported_class_has_a_case():
    assert EXPORTED, "no classes found in _core"
    assert set(EXPORTED) == set(FACTORIES), "a _core class without a pickle case (or a stale case)"


@pytest.mark.parametrize("name", EXPORTED)
@pytest.mark.parametrize("protocol", [2, pickle.HIGHEST_PROTOCOL])
def test_pickles_to_an_equal_object(name: str, protocol: int):
    make, other = FACTORIES[name]
    obj = make()
    assert isinstance(obj, getattr(_core, name))
    back = pickle.loads(pickle.dumps(obj, protocol=protocol))
    assert type(back) is type(obj)
    assert back == obj
    assert copy.deepcopy(obj) == obj
    # Negative control: equality sees the difference a pickle would lose.
    assert other() != obj
    assert back != other()


def test_a_pickled_controller_steps_identically():
    for name, state in [("RobustController", STATE_2D), ("FuzzyController", STATE_3D)]:
        a = FACTORIES[name][0]()
        b = pickle.loads(pickle.dumps(a))
        for _ in range(20):
            assert a.step(state, 0.05) == b.step(state, 0.05)
        assert a == b


def test_a_stepped_controller_refuses_to_pickle_until_reset():
    c = FACTORIES["DynamicController"][0]()
    fresh = pickle.loads(pickle.dumps(c))
    c.step(STATE_2D, 0.1)
    assert c != fresh
    with pytest.raises(TypeError, match="initial state only"):
        pickle.dumps(c)
    c.reset()
    assert pickle.loads(pickle.dumps(c)) == fresh
