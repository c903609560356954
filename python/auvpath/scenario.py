"""Scenarios: load, validate and build a 2-D path-following run.

A scenario is a TOML file (read with :mod:`tomllib`), the name of a bundled
scenario, or an equivalent ``dict``. It is validated on load: unknown sections
and keys are rejected, every value is type-checked (``true`` is not a number),
and every rejection is a :class:`~auvpath.errors.ConfigError` whose ``key`` is
the path-qualified key (``"controller.psi_a"``) and whose message names the key
and the allowed type or range. Ranges are checked by the Rust constructors
(one source of truth); their errors are re-raised here with the section prefix.

Format
------
All quantities are SI; **angles are radians** (``psi_a``, ``heading``, ``psi``).

.. code-block:: toml

    name = "my_run"              # optional; default: the file name or bundled name
    description = "..."          # optional

    [vehicle]                    # optional
    model = "infante"            # the only 2-D model (default)
    # any parameter override (default: the Infante preset of PARAMETERS.md,
    # see auvpath.Infante.defaults()):
    # m, Iz, X_udot, Y_vdot, N_rdot, X_uu, X_vv, Y_v, Y_vv, Y_r, N_v, N_vv, N_r
    # (Y_vv is Y_v|v|, N_vv is N_v|v|)

    [path]                       # required; one of
    kind = "line"                #   start = [x, y] (m), heading (rad)
    # kind = "circle"            #   center = [x, y] (m), radius (m), clockwise = false
    # kind = "polynomial"        #   x = [a0, ..., an], y = [b0, ..., bn]
    # kind = "waypoints"         #   points = [[x, y], ...] (m), quintic C4 spline

    [controller]                 # optional
    kind = "dynamic"             # "dynamic" (LS07 Prop. 2) or "kinematic" (LS07 Prop. 1)
    u_d = 1.0                    # desired surge speed, m/s
    k1 = 1.0                     # heading-error gain, 1/s
    k2 = 1.0                     # virtual-target gain, 1/s
    k3 = 1.0                     # yaw-rate error gain, 1/s        (dynamic only)
    k4 = 1.0                     # surge-speed error gain, 1/s     (dynamic only)
    k5 = 1.0                     # backstepping coupling, 1/s^2    (dynamic only)
    k_delta = 1.0                # approach-angle gain, 1/m
    psi_a = 0.7853981633974483   # approach angle, rad, in (0, pi/2)

    [controller.model]           # optional: the controller's own model parameters,
    # m = 2000.0                 # same keys as [vehicle], applied on top of the plant's

    [initial]                    # optional
    x = 0.0                      # m
    y = 0.0                      # m
    psi = 0.0                    # yaw psi_B, rad
    u = 1.0                      # surge, m/s (default: controller.u_d)
    v = 0.0                      # sway, m/s
    r = 0.0                      # yaw rate, rad/s
    mu = 0.0                     # initial virtual-target parameter

    [simulation]                 # optional
    dt = 0.01                    # control period, s (> 0)
    duration = 100.0             # s (>= dt; rounded to whole periods)
    substeps = 1                 # RK4 steps per control period (integer >= 1)

Defaults
--------
- ``[vehicle]``: ``model = "infante"`` with the PARAMETERS.md preset.
- ``[path]``: required, no default. ``clockwise = false`` for a circle.
- ``[controller]``: ``kind = "dynamic"``, ``u_d = 1`` m/s, ``k1 = ... = k5 = 1``,
  ``k_delta = 1``, ``psi_a = pi/4`` (LS07 Table III). The kinematic controller
  uses only ``u_d, k1, k2, k_delta, psi_a``; giving it ``k3``, ``k4`` or ``k5``
  is an error. ``[controller.model]`` defaults to the plant's parameters.
- ``[initial]``: ``x = y = psi = v = r = mu = 0``, ``u = controller.u_d``.
  The vehicle must move at the start (``u`` and ``v`` not both 0).
- ``[simulation]``: ``dt = 0.01`` s, ``duration = 100`` s, ``substeps = 1``.

The validated, defaults-filled configuration (:meth:`Scenario.to_dict`) is
itself a valid scenario: loading it again gives an equal :class:`Scenario`.
"""

from __future__ import annotations

import copy
import math
import numbers
import re
import tomllib
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

from auvpath import _core
from auvpath.errors import ConfigError

__all__ = [
    "DEFAULT_SCENARIO",
    "Built",
    "Scenario",
    "bundled_scenarios",
    "load_scenario",
    "scenario_path",
]

#: The scenario run when none is named: LS07 Fig. 3-6.
DEFAULT_SCENARIO = "ls07_fig3_6"

_SECTIONS = ("vehicle", "path", "controller", "initial", "simulation")
_TOP_KEYS = ("name", "description")
_VEHICLE_MODELS = ("infante",)
_CONTROLLER_KINDS = ("dynamic", "kinematic")

#: Gains each controller kind uses.
_CONTROLLER_GAINS: dict[str, tuple[str, ...]] = {
    "kinematic": ("u_d", "k1", "k2", "k_delta", "psi_a"),
    "dynamic": ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta", "psi_a"),
}
#: LS07 Table III.
_GAIN_DEFAULTS: dict[str, float] = {
    "u_d": 1.0,
    "k1": 1.0,
    "k2": 1.0,
    "k3": 1.0,
    "k4": 1.0,
    "k5": 1.0,
    "k_delta": 1.0,
    "psi_a": math.pi / 4,
}
_INITIAL_KEYS = ("x", "y", "psi", "u", "v", "r", "mu")
_SIMULATION_DEFAULTS: dict[str, Any] = {"dt": 0.01, "duration": 100.0, "substeps": 1}


# --------------------------------------------------------------------------
# value checkers: (qualified key, value) -> normalised value, or ConfigError


def _show(value: Any) -> str:
    """A value as the user wrote it (TOML spelling for booleans)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _wrong_type(key: str, value: Any, expected: str) -> ConfigError:
    note = " (a boolean is not a number)" if isinstance(value, bool) and "number" in expected else ""
    return ConfigError(
        f"{key} = {_show(value)}: wrong type {type(value).__name__}{note}, expected {expected}",
        key=key,
    )


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _wrong_type(key, value, "a finite number")
    result = float(value)
    if not math.isfinite(result):
        raise ConfigError(f"{key} = {_show(value)}: not finite, expected a finite number", key=key)
    return result


def _integer(key: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise _wrong_type(key, value, "an integer")
    return int(value)


def _string(key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _wrong_type(key, value, "a string")
    return value


def _boolean(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise _wrong_type(key, value, "a boolean (true or false)")
    return value


def _sequence(key: str, value: Any, expected: str) -> list[Any]:
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
        raise _wrong_type(key, value, expected)
    return list(value)


def _point(key: str, value: Any) -> list[float]:
    expected = "a point [x, y] of two numbers"
    items = _sequence(key, value, expected)
    if len(items) != 2:
        raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _coefficients(key: str, value: Any) -> list[float]:
    expected = "a non-empty list of coefficients [c0, c1, ...]"
    items = _sequence(key, value, expected)
    if not items:
        raise ConfigError(f"{key}: empty, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _points(key: str, value: Any) -> list[list[float]]:
    items = _sequence(key, value, "a list of points [[x, y], ...]")
    return [_point(f"{key}[{i}]", p) for i, p in enumerate(items)]


def _choice(allowed: tuple[str, ...]) -> Callable[[str, Any], str]:
    def check(key: str, value: Any) -> str:
        text = _string(key, value)
        if text not in allowed:
            names = ", ".join(repr(a) for a in allowed)
            raise ConfigError(f"{key} = {text!r}: unknown, allowed {names}", key=key)
        return text

    return check


_Checker = Callable[[str, Any], Any]

#: Keys of each path kind (all required unless in _PATH_DEFAULTS).
_PATH_KEYS: dict[str, dict[str, _Checker]] = {
    "line": {"start": _point, "heading": _number},
    "circle": {"center": _point, "radius": _number, "clockwise": _boolean},
    "polynomial": {"x": _coefficients, "y": _coefficients},
    "waypoints": {"points": _points},
}
_PATH_DEFAULTS: dict[str, dict[str, Any]] = {"circle": {"clockwise": False}}


# --------------------------------------------------------------------------
# section validation


def _table(key: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _wrong_type(key, value, "a table")
    return value


def _reject_unknown(prefix: str, table: Mapping[str, Any], allowed: tuple[str, ...], what: str = "") -> None:
    for key in table:
        if key not in allowed:
            qualified = f"{prefix}.{key}" if prefix else str(key)
            raise ConfigError(
                f"{qualified}: unknown key{what}; allowed keys: {', '.join(allowed)}",
                key=qualified,
            )


def _model_params(prefix: str, table: Mapping[str, Any], base: Mapping[str, float]) -> dict[str, Any]:
    """``[vehicle]`` or ``[controller.model]``: model name and parameter overrides."""
    names = tuple(_core.Infante.PARAMETER_NAMES)
    _reject_unknown(prefix, table, ("model", *names))
    model = _choice(_VEHICLE_MODELS)(f"{prefix}.model", table.get("model", "infante"))
    out: dict[str, Any] = {"model": model}
    for name in names:
        out[name] = _number(f"{prefix}.{name}", table[name]) if name in table else float(base[name])
    return out


def _path(table: Mapping[str, Any] | None) -> dict[str, Any]:
    if table is None:
        raise ConfigError(
            "path: missing section [path]; required, with kind = " + ", ".join(repr(k) for k in _PATH_KEYS),
            key="path",
        )
    if "kind" not in table:
        kinds = ", ".join(repr(k) for k in _PATH_KEYS)
        raise ConfigError(f"path.kind: missing; required, allowed {kinds}", key="path.kind")
    kind = _choice(tuple(_PATH_KEYS))("path.kind", table["kind"])
    checkers = _PATH_KEYS[kind]
    _reject_unknown("path", table, ("kind", *checkers), what=f" for a {kind} path")
    out: dict[str, Any] = {"kind": kind}
    defaults = _PATH_DEFAULTS.get(kind, {})
    for key, check in checkers.items():
        if key in table:
            out[key] = check(f"path.{key}", table[key])
        elif key in defaults:
            out[key] = defaults[key]
        else:
            raise ConfigError(
                f"path.{key}: missing; required for a {kind} path (keys: {', '.join(checkers)})",
                key=f"path.{key}",
            )
    return out


def _controller(table: Mapping[str, Any], vehicle: Mapping[str, Any]) -> dict[str, Any]:
    kind = _choice(_CONTROLLER_KINDS)("controller.kind", table.get("kind", "dynamic"))
    gains = _CONTROLLER_GAINS[kind]
    for key in table:
        if key in _GAIN_DEFAULTS and key not in gains:
            raise ConfigError(
                f"controller.{key}: not used by the {kind} controller (it uses {', '.join(gains)}); remove it",
                key=f"controller.{key}",
            )
    _reject_unknown("controller", table, ("kind", *gains, "model"))
    out: dict[str, Any] = {"kind": kind}
    for key in gains:
        out[key] = _number(f"controller.{key}", table[key]) if key in table else _GAIN_DEFAULTS[key]
    model = _table("controller.model", table.get("model", {}))
    out["model"] = _model_params("controller.model", model, vehicle)
    return out


def _initial(table: Mapping[str, Any], u_d: float) -> dict[str, float]:
    _reject_unknown("initial", table, _INITIAL_KEYS)
    defaults = dict.fromkeys(_INITIAL_KEYS, 0.0)
    defaults["u"] = u_d
    return {k: _number(f"initial.{k}", table[k]) if k in table else defaults[k] for k in _INITIAL_KEYS}


def _check_moving(initial: Mapping[str, float]) -> None:
    # After the core has validated u_d > 0 (the default of initial.u).
    if initial["u"] == 0.0 and initial["v"] == 0.0:
        raise ConfigError(
            "initial.u = 0 with initial.v = 0: the vehicle must move at the start "
            "(total speed v_t > 0; the sideslip and the path angle are undefined at v_t = 0); "
            "set initial.u != 0 (default: controller.u_d)",
            key="initial.u",
        )


def _simulation(table: Mapping[str, Any]) -> dict[str, Any]:
    # The core checks these only when a run starts (simulate_2d); they are
    # checked here as well so that load_scenario / `auvpath validate` reject them.
    _reject_unknown("simulation", table, tuple(_SIMULATION_DEFAULTS))
    dt = _number("simulation.dt", table.get("dt", _SIMULATION_DEFAULTS["dt"]))
    duration = _number("simulation.duration", table.get("duration", _SIMULATION_DEFAULTS["duration"]))
    substeps = _integer("simulation.substeps", table.get("substeps", _SIMULATION_DEFAULTS["substeps"]))
    if not dt > 0:
        raise ConfigError(f"simulation.dt = {dt}: out of range, allowed (0, inf) s", key="simulation.dt")
    if not duration >= dt:
        raise ConfigError(
            f"simulation.duration = {duration}: out of range, allowed [dt, inf) s with dt = {dt} s",
            key="simulation.duration",
        )
    if substeps < 1:
        raise ConfigError(
            f"simulation.substeps = {substeps}: out of range, allowed integer >= 1",
            key="simulation.substeps",
        )
    return {"dt": dt, "duration": duration, "substeps": substeps}


def _validate(config: Mapping[str, Any], default_name: str) -> dict[str, Any]:
    """The defaults-filled, normalised configuration (no _core objects built)."""
    config = _table("scenario", config)
    for key, value in config.items():
        if key in _TOP_KEYS:
            continue
        if key not in _SECTIONS:
            what = "section" if isinstance(value, Mapping) else "key"
            raise ConfigError(
                f"{key}: unknown {what}; allowed sections: {', '.join(_SECTIONS)}; "
                f"top-level keys: {', '.join(_TOP_KEYS)}",
                key=str(key),
            )
    sections = {s: _table(s, config[s]) for s in _SECTIONS if s in config}
    vehicle = _model_params("vehicle", sections.get("vehicle", {}), _core.Infante.defaults())
    path = _path(sections.get("path"))
    controller = _controller(sections.get("controller", {}), vehicle)
    return {
        "name": _string("name", config.get("name", default_name)),
        "description": _string("description", config.get("description", "")),
        "vehicle": vehicle,
        "path": path,
        "controller": controller,
        "initial": _initial(sections.get("initial", {}), controller["u_d"]),
        "simulation": _simulation(sections.get("simulation", {})),
    }


# --------------------------------------------------------------------------
# building the _core objects


def _requalify(error: ConfigError, prefix: str, rename: Mapping[str, str] | None = None) -> ConfigError:
    """A ConfigError from a Rust constructor (bare field name) with the section prefix."""
    bare = error.key or ""
    qualified = (rename or {}).get(bare) or (f"{prefix}.{bare}" if bare else prefix)
    message = error.message
    if bare and message.startswith(bare):
        message = qualified + message[len(bare) :]
    else:
        message = f"{qualified}: {message}"
    return ConfigError(message, key=qualified)


class Built(NamedTuple):
    """The :mod:`auvpath._core` objects of a scenario (fresh on every build)."""

    plant: _core.Infante
    path: _core.Path
    controller: _core.KinematicController | _core.DynamicController
    #: (x, y, psi, u, v, r)
    initial: tuple[float, float, float, float, float, float]


def _model(section: Mapping[str, Any], prefix: str) -> _core.Infante:
    params = {name: section[name] for name in _core.Infante.PARAMETER_NAMES}
    try:
        return _core.Infante(**params)
    except ConfigError as e:
        raise _requalify(e, prefix) from None


def _build_path(section: Mapping[str, Any]) -> _core.Path:
    kind = section["kind"]
    try:
        if kind == "line":
            return _core.Line(section["start"], section["heading"])
        if kind == "circle":
            return _core.Circle(section["center"], section["radius"], section["clockwise"])
        if kind == "polynomial":
            return _core.Polynomial(section["x"], section["y"])
        return _core.Waypoints(section["points"])
    except ConfigError as e:
        raise _requalify(e, "path") from None


def _build(data: Mapping[str, Any]) -> Built:
    plant = _model(data["vehicle"], "vehicle")
    ctrl = data["controller"]
    model = _model(ctrl["model"], "controller.model")
    path = _build_path(data["path"])
    init = data["initial"]
    gains = {k: ctrl[k] for k in _CONTROLLER_GAINS[ctrl["kind"]]}
    cls = _core.DynamicController if ctrl["kind"] == "dynamic" else _core.KinematicController
    try:
        controller = cls(model, path, mu0=init["mu"], **gains)
    except ConfigError as e:
        raise _requalify(e, "controller", {"mu0": "initial.mu"}) from None
    state = (init["x"], init["y"], init["psi"], init["u"], init["v"], init["r"])
    return Built(plant, path, controller, state)


# --------------------------------------------------------------------------
# overrides


def _nest(overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Dotted keys (``"controller.k1"``) to nested dicts."""
    out: dict[str, Any] = {}
    for key, value in overrides.items():
        if not isinstance(key, str) or not key:
            raise ConfigError(f"override key {key!r}: expected a dotted key such as 'controller.k1'", key=None)
        *parents, last = key.split(".")
        node = out
        for i, part in enumerate(parents):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(
                    f"override {key}: {'.'.join(parents[: i + 1])} is given both as a value and as a table",
                    key=key,
                )
            node = child
        if isinstance(value, Mapping):
            value = _nest(value)
            if isinstance(node.get(last), dict):
                value = _merge(node[last], value)
        node[last] = value
    return out


def _kind_keys(section: str, kind: Any) -> tuple[str, ...] | None:
    if section == "path" and kind in _PATH_KEYS:
        return ("kind", *_PATH_KEYS[kind])
    if section == "controller" and kind in _CONTROLLER_GAINS:
        return ("kind", *_CONTROLLER_GAINS[kind], "model")
    return None


def _merge(base: Mapping[str, Any], over: Mapping[str, Any], section: str = "") -> dict[str, Any]:
    """``base`` updated by ``over``: tables merge, other values replace.

    When ``over`` changes the ``kind`` of ``path`` or ``controller``, the keys
    of ``base`` the new kind does not accept are dropped (keys given in
    ``over`` itself are kept, and rejected by validation if wrong).
    """
    out = copy.deepcopy(dict(base))
    if "kind" in over and over["kind"] != out.get("kind"):
        keep = _kind_keys(section, over["kind"])
        if keep is not None:
            out = {k: v for k, v in out.items() if k in keep}
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(out[key], value, section=key if not section else f"{section}.{key}")
        else:
            out[key] = copy.deepcopy(value)
    return out


# --------------------------------------------------------------------------
# the Scenario object


class Scenario:
    """A validated, defaults-filled scenario.

    Create one with :func:`load_scenario` (a TOML path, a bundled name or a
    dict) or directly from a dict: ``Scenario({"path": {...}, ...})``.
    Validation builds the :mod:`auvpath._core` objects once, so a
    ``Scenario`` that exists is one that :func:`auvpath.simulate` can run.

    Parameters
    ----------
    config:
        The scenario as nested dicts (the TOML structure).
    source:
        Where it came from (a file path or ``"bundled:<name>"``), for messages.
    default_name:
        ``name`` when ``config`` has none.

    Raises
    ------
    ConfigError
        Any invalid section, key, type or value; ``.key`` is path-qualified.
    """

    __slots__ = ("_data", "_raw", "_source")

    def __init__(self, config: Mapping[str, Any], *, source: str | None = None, default_name: str = "scenario") -> None:
        raw = copy.deepcopy(dict(_table("scenario", config)))
        data = _validate(raw, default_name)
        _build(data)  # the Rust constructors validate the ranges
        _check_moving(data["initial"])
        if "name" not in raw:
            raw["name"] = data["name"]
        self._raw = raw
        self._data = data
        self._source = source

    @property
    def name(self) -> str:
        """Scenario name (``name`` key, else the file or bundled name)."""
        return str(self._data["name"])

    @property
    def description(self) -> str:
        """Free-text description ("" if none)."""
        return str(self._data["description"])

    @property
    def source(self) -> str | None:
        """File path or ``"bundled:<name>"`` the scenario was read from, else ``None``."""
        return self._source

    def to_dict(self) -> dict[str, Any]:
        """The validated configuration with every default filled in (a deep copy).

        It is a valid scenario itself (JSON- and TOML-compatible values only).
        """
        return copy.deepcopy(self._data)

    def __getitem__(self, dotted: str) -> Any:
        """A value by dotted key, e.g. ``s["controller.k1"]`` (a copy for tables)."""
        node: Any = self._data
        for part in dotted.split("."):
            if not isinstance(node, Mapping) or part not in node:
                raise KeyError(dotted)
            node = node[part]
        return copy.deepcopy(node)

    def with_overrides(self, overrides: Mapping[str, Any] | None = None, /, **dotted: Any) -> Scenario:
        """A new scenario with some values changed.

        Keys are dotted (``s.with_overrides(**{"controller.k1": 2.0})``) or
        nested (``s.with_overrides(controller={"k1": 2.0})``); both forms may
        be mixed. Overrides apply to the scenario as it was given (so a
        changed ``vehicle`` parameter still reaches a defaulted
        ``[controller.model]``, and a defaulted ``initial.u`` follows a new
        ``controller.u_d``). Changing ``path.kind`` or ``controller.kind``
        drops the given keys the new kind does not use.

        Raises
        ------
        ConfigError
            If the result is not a valid scenario.
        """
        changes = _nest({**(overrides or {}), **dotted})
        return Scenario(_merge(self._raw, changes), source=self._source)

    def build(self) -> Built:
        """Fresh :mod:`auvpath._core` objects: plant, path, controller, initial state.

        The controller is stateful (its virtual-target parameter starts at
        ``initial.mu``); each call returns new objects.
        """
        return _build(self._data)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        d = self._data
        sim = d["simulation"]
        return (
            f"<Scenario {self.name!r}: {d['controller']['kind']} controller, {d['path']['kind']} path, "
            f"{sim['duration']:g} s at dt = {sim['dt']:g} s>"
        )


# --------------------------------------------------------------------------
# loading


def _scenario_dir() -> Any:
    return resources.files("auvpath").joinpath("scenarios")


def _bundled_names() -> list[str]:
    return sorted(p.name[: -len(".toml")] for p in _scenario_dir().iterdir() if p.name.endswith(".toml"))


def scenario_path(name: str) -> Path:
    """The file of the bundled scenario ``name``.

    Raises
    ------
    ConfigError
        If there is no bundled scenario of that name.
    """
    names = _bundled_names()
    if name not in names:
        raise ConfigError(f"unknown scenario {name!r}; bundled scenarios: {', '.join(names)}", key=None)
    return Path(str(_scenario_dir().joinpath(f"{name}.toml")))


def bundled_scenarios() -> dict[str, str]:
    """Bundled scenario names mapped to their descriptions, sorted by name."""
    out = {}
    for name in _bundled_names():
        with scenario_path(name).open("rb") as f:
            out[name] = str(tomllib.load(f).get("description", ""))
    return out


def _read_toml(path: Path) -> dict[str, Any]:
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{path}: scenario file not found", key=None) from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: invalid TOML: {e}", key=None) from None


_NAME = re.compile(r"^[A-Za-z0-9_\-]+$")


def load_scenario(source: str | Path | Mapping[str, Any] | Scenario, /, **overrides: Any) -> Scenario:
    """Load and validate a scenario.

    Parameters
    ----------
    source:
        A TOML file path, the name of a bundled scenario (see
        :func:`bundled_scenarios`), a dict of the same structure, or a
        :class:`Scenario`. A string is read as a file when it names an
        existing file or ends in ``.toml``, else as a bundled name.
    **overrides:
        Changes applied on top, as in :meth:`Scenario.with_overrides`
        (``**{"controller.k1": 2.0}`` or ``controller={"k1": 2.0}``).

    Raises
    ------
    ConfigError
        Unknown scenario name, missing or unreadable file, invalid TOML, or
        any invalid value (``.key`` names it, e.g. ``"controller.psi_a"``).
    """
    if isinstance(source, Scenario):
        scenario = source
    elif isinstance(source, Mapping):
        scenario = Scenario(source)
    elif isinstance(source, (str, Path)):
        text = str(source)
        path = Path(source)
        if isinstance(source, str) and _NAME.match(text) and not path.is_file():
            scenario = Scenario(_read_toml(scenario_path(text)), source=f"bundled:{text}", default_name=text)
        else:
            scenario = Scenario(_read_toml(path), source=str(path), default_name=path.stem)
    else:
        raise TypeError(
            f"load_scenario() expects a path, a bundled scenario name, a dict or a Scenario, "
            f"not {type(source).__name__}"
        )
    return scenario.with_overrides(**overrides) if overrides else scenario
