"""The :mod:`auvpath._core` objects of a validated scenario.

The Rust constructors check the ranges of the physics; their errors name the
core's bare field (``"k1"``) and are re-raised under the scenario key
(``"controller.k1"``). Each object is built on its own, so a scenario with a
bad vehicle parameter and a bad gain reports both (one error per
constructor: the core stops at the first bad field of an object).

The rules that need the core's model are checked here too: q bounds that do
not bracket the controller model's q (an :class:`~auvpath.errors.AuvPathWarning`),
projection intervals that miss the initial estimates (the core's error, with
the entry named), and a vehicle that does not move at the start.
"""

from __future__ import annotations

import math
import os
import sys
import warnings
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple, TypeVar

from auvpath import _core
from auvpath.errors import AuvPathWarning, ConfigError
from auvpath.scenario.issues import combine
from auvpath.scenario.schema import (
    CUSTOM_KEYS,
    DO_PAN_KEYS,
    INFANTE_KEYS,
    Q_NAMES,
    STATE_KEYS_6DOF,
    VEHICLE_3D,
    VEHICLES_6DOF,
    is_steered3,
)

__all__ = ["PARAMETER_GROUPS", "Built", "build", "q_bounds", "requalify"]

#: Names of the entries of the robust controller's parameter groups (SPEC section 6):
#: q = (Y_v/m_v, Y_v|v|/m_v, m_ur/m_v); p = [m_r, m_r q3, m_r q1, m_r q2, N_v,
#: N_v|v|, N_r]; d = [m_u, X_uu, X_vv]. The arrays q_hat, p_hat, d_hat of a
#: robust run have these columns.
PARAMETER_GROUPS: dict[str, tuple[str, ...]] = {
    "q": ("q1", "q2", "q3"),
    "p": ("m_r", "m_r_q3", "m_r_q1", "m_r_q2", "N_v", "N_vv", "N_r"),
    "d": ("m_u", "X_uu", "X_vv"),
}


class Built(NamedTuple):
    """The :mod:`auvpath._core` objects of a scenario (fresh on every build)."""

    #: The simulated plant: ``Infante``, ``InfanteRich`` (``vehicle.model =
    #: "infante_rich"``) or, in 3-D, ``DoPanPlant`` (the vehicle with its
    #: saturation and ``[disturbance]``).
    plant: _core.Infante | _core.InfanteRich | _core.DoPanPlant | _core.Remus100
    #: None for an open-loop 6-DOF scenario
    path: _core.Path | _core.Path3 | None
    controller: (
        _core.KinematicController
        | _core.DynamicController
        | _core.RobustController
        | _core.LosController
        | _core.FuzzyController
        | _core.FsmcController
        | _core.Los3Controller
        | _core.OpenLoop
    )
    #: (x, y, psi, u, v, r); in 3-D (x, y, z, theta, psi, u, v, w, q, r); 6-DOF
    #: (x, y, z, phi, theta, psi, u, v, w, p, q, r)
    initial: tuple[float, ...]
    #: The controller's own model ([controller.model] and [controller.model_error]
    #: applied to the plant's parameters): an ``Infante``, or a ``DoPan`` in 3-D
    #: (the FSMC's and the LOS autopilots' nominal model; the fuzzy controller's inertia scale for
    #: ``units = "acceleration"``); None for an open-loop 6-DOF scenario.
    model: _core.Infante | _core.DoPan | None
    #: The ocean current of a 2-D run (``[disturbance] kind = "current"`` or
    #: ``"current_series"``), or None (still water: the bare plant). In 3-D the
    #: current is part of the plant (``DoPanPlant``).
    current: _core.Current | None = None
    #: The actuator dynamics of a 6-DOF run with ``[actuators]``, else None (static actuators).
    dynamics: _core.ActuatorDynamics | None = None
    #: The actuator positions at t = 0 (rpm, delta_r, delta_s) with ``[actuators]``.
    actuators: tuple[float, float, float] | None = None


def requalify(error: ConfigError, prefix: str, rename: Mapping[str, str] | None = None) -> ConfigError:
    """A ConfigError from a Rust constructor (bare field name) with the section
    prefix (or the scenario key ``rename`` maps it to). A key the core already
    qualified (``"disturbance.t"``, ``"initial.theta"``) is kept."""
    bare = error.key or ""
    if "." in bare and bare not in (rename or {}):
        return ConfigError(error.message, key=bare)
    qualified = (rename or {}).get(bare) or (f"{prefix}.{bare}" if bare else prefix)
    message = error.message
    if bare and message.startswith(bare):
        message = qualified + message[len(bare) :]
    else:
        message = f"{qualified}: {message}"
    return ConfigError(message, key=qualified)


T = TypeVar("T")


class _Errors:
    """The problems found while building, each under its scenario key."""

    def __init__(self) -> None:
        self.found: list[tuple[str | None, str]] = []

    def attempt(self, make: Callable[[], T]) -> T | None:
        try:
            return make()
        except ConfigError as e:
            self.found.extend((err.key, err.message) for err in e.errors)
            return None

    def raise_any(self) -> None:
        if self.found:
            raise combine(self.found)


def _qualified(make: Callable[[], T], prefix: str, rename: Mapping[str, str] | None = None) -> T:
    try:
        return make()
    except ConfigError as e:
        raise requalify(e, prefix, rename) from None


# ------------------------------------------------------------------ 2-D


def _infante(params: Mapping[str, Any], prefix: str, rename: Mapping[str, str] | None = None) -> _core.Infante:
    return _qualified(lambda: _core.Infante(**{k: params[k] for k in INFANTE_KEYS}), prefix, rename)


def _controller_params(data: Mapping[str, Any], names: tuple[str, ...]) -> dict[str, float]:
    """The controller model's parameters: given, defaulted from the plant, or
    the plant's times (1 + e) for those in ``[controller.model_error]``."""
    ctrl, vehicle = data["controller"], data["vehicle"]
    errors = ctrl["model_error"]
    return {name: vehicle[name] * (1.0 + errors[name]) if name in errors else ctrl["model"][name] for name in names}


def _plant2(section: Mapping[str, Any]) -> _core.Infante | _core.InfanteRich:
    base = _infante(section, "vehicle")
    if section["model"] != "infante_rich":
        return base
    return _qualified(
        lambda: _core.InfanteRich(
            base, munk=section["munk"], N_rr=section["N_rr"], surge_coriolis=section["surge_coriolis"]
        ),
        "vehicle",
    )


def q_bounds(ctrl: Mapping[str, Any], model: _core.Infante) -> dict[str, tuple[str, list[float]]]:
    """q name -> (the key that gave its bounds, [lo, hi]); ``qi_rel = [a, b]``
    is [q_model (1 + a), q_model (1 + b)] sorted."""
    values = {"q1": model.q1, "q2": model.q2, "q3": model.q3}
    out = {}
    for q in Q_NAMES:
        if f"{q}_rel" in ctrl:
            a, b = ctrl[f"{q}_rel"]
            lo, hi = sorted((values[q] * (1.0 + a), values[q] * (1.0 + b)))
            out[q] = (f"{q}_rel", [lo, hi])
        else:
            out[q] = (q, list(ctrl[q]))
    return out


def _margin_bounds(values: list[float], margin: float) -> list[list[float]]:
    """[v/(1+x), v(1+x)] sorted, around each initial estimate v."""
    return [sorted((v / (1.0 + margin), v * (1.0 + margin))) for v in values]


_ROBUST_PASSED = ("lambda_p", "lambda_d", "variant", "q3_rule", "switching", "dwell_time", "hysteresis", "anti_windup")


def _robust_kwargs(ctrl: Mapping[str, Any], model: _core.Infante) -> tuple[dict[str, Any], dict[str, str]]:
    """Keyword arguments of ``RobustController`` and the renames of the core's
    bare field names to the scenario keys that produced them."""
    rename = {}
    kwargs: dict[str, Any] = {}
    for q, (key, bounds) in q_bounds(ctrl, model).items():
        kwargs[q] = bounds
        rename[q] = f"controller.{key}"
    for key in _ROBUST_PASSED:
        kwargs[key] = ctrl[key]
    if ctrl["projection"]:
        initial = {"p_bounds": _core.RobustController.p_of(model), "d_bounds": _core.RobustController.d_of(model)}
        for key, values in initial.items():
            if key in ctrl:
                kwargs[key] = ctrl[key]
            else:
                kwargs[key] = _margin_bounds(values, ctrl["projection_margin"])
                rename[key] = "controller.projection_margin"
    return kwargs, rename


def _explain_bounds(error: ConfigError, kwargs: Mapping[str, Any], model: _core.Infante) -> ConfigError:
    """Name the projection interval that does not contain its initial estimate
    (the core reports the field only)."""
    if error.key not in ("p_bounds", "d_bounds") or error.key not in kwargs:
        return error
    initial = (_core.RobustController.p_of if error.key == "p_bounds" else _core.RobustController.d_of)(model)
    for i, ((lo, hi), v) in enumerate(zip(kwargs[error.key], initial, strict=True)):
        if not lo <= v <= hi:
            names = PARAMETER_GROUPS[error.key[0]]
            return ConfigError(
                f"{error.message} (entry {i}, {names[i]}: [{lo:g}, {hi:g}] does not contain "
                f"the initial estimate {v:g} of the controller's model)",
                key=error.key,
            )
    return error


def _path2(section: Mapping[str, Any]) -> _core.Path:
    kind = section["kind"]

    def make() -> _core.Path:
        if kind == "line":
            return _core.Line(section["start"], section["heading"])
        if kind == "circle":
            return _core.Circle(section["center"], section["radius"], section["clockwise"])
        if kind == "polynomial":
            return _core.Polynomial(section["x"], section["y"])
        return _core.Waypoints(section["points"])

    return _qualified(make, "path")


_CONTROLLERS_2D: dict[str, Callable[..., Any]] = {
    "kinematic": _core.KinematicController,
    "dynamic": _core.DynamicController,
    "robust": _core.RobustController,
    "los": _core.LosController,
}
#: The gains each 2-D kind passes to its class.
_GAINS_2D = {
    "kinematic": ("u_d", "k1", "k2", "k_delta", "psi_a", "velocity"),
    "dynamic": ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta", "psi_a", "velocity"),
    "robust": ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta", "psi_a", "velocity"),
    "los": (
        "guidance",
        "form",
        "lookahead",
        "kappa",
        "gamma",
        "beta_max",
        "k_psi",
        "k_r",
        "k_i",
        "rate_filter",
        "u_d",
        "k4",
        "k2",
    ),
}


def _controller2(data: Mapping[str, Any], model: _core.Infante, path: _core.Path) -> Any:
    ctrl = data["controller"]
    kwargs: dict[str, Any] = {k: ctrl[k] for k in _GAINS_2D[ctrl["kind"]]}
    rename = {"mu0": "initial.mu"}
    if ctrl["kind"] == "robust":
        options, more = _robust_kwargs(ctrl, model)
        kwargs.update(options)
        rename.update(more)
    try:
        return _CONTROLLERS_2D[ctrl["kind"]](model, path, mu0=data["initial"]["mu"], **kwargs)
    except ConfigError as e:
        raise requalify(_explain_bounds(e, kwargs, model), "controller", rename) from None


def _model2(data: Mapping[str, Any]) -> _core.Infante:
    stated = {name: f"controller.model_error.{name}" for name in data["controller"]["model_error"]}
    return _infante(_controller_params(data, INFANTE_KEYS), "controller.model", stated)


def _moving(initial: Mapping[str, float], three_d: bool) -> None:
    if three_d and initial["u"] == 0.0 and initial["v"] == 0.0 and initial["w"] == 0.0:
        raise ConfigError(
            "initial.u = 0 with initial.v = initial.w = 0: the vehicle must move at the start "
            "(total speed v_t > 0; the flow and path angles are undefined at v_t = 0); "
            "set initial.u != 0 (default: controller.u_d)",
            key="initial.u",
        )
    if not three_d and initial["u"] == 0.0 and initial["v"] == 0.0:
        raise ConfigError(
            "initial.u = 0 with initial.v = 0: the vehicle must move at the start "
            "(total speed v_t > 0; the sideslip and the path angle are undefined at v_t = 0); "
            "set initial.u != 0 (default: controller.u_d)",
            key="initial.u",
        )


def _current2(section: Mapping[str, Any]) -> _core.Current | None:
    kind = section["kind"]

    def make() -> _core.Current | None:
        if kind == "current":
            return _core.Current.constant(section["velocity"])
        if kind == "current_series":
            return _core.Current.series(section["t"], section["velocity"])
        return None

    return _qualified(make, "disturbance")


class Parts:
    """Core objects already built, by the scenario section they come from:
    for many builds of one base (a sweep's chunk). A run's overrides are
    patched into copies of the sections they change, the others are the
    base's own dicts, so a section that *is* (identity) the one an object
    was built from gives that object again — the core objects are frozen,
    and building one is a function of its section alone."""

    def __init__(self) -> None:
        self._made: dict[str, tuple[Mapping[str, Any], Any]] = {}

    def get(self, name: str, section: Mapping[str, Any], make: Callable[[Mapping[str, Any]], T]) -> T:
        hit = self._made.get(name)
        if hit is not None and hit[0] is section:
            return hit[1]  # type: ignore[no-any-return]
        made = make(section)
        self._made[name] = (section, made)
        return made


def _part(parts: Parts | None, name: str, data: Mapping[str, Any], make: Callable[[Mapping[str, Any]], T]) -> T:
    return make(data[name]) if parts is None else parts.get(name, data[name], make)


def _build2(data: Mapping[str, Any], errors: _Errors, parts: Parts | None = None) -> Built | None:
    plant = errors.attempt(lambda: _part(parts, "vehicle", data, _plant2))
    current = errors.attempt(lambda: _part(parts, "disturbance", data, _current2))
    model = errors.attempt(lambda: _model2(data))
    path = errors.attempt(lambda: _part(parts, "path", data, _path2))
    controller = None
    if model is not None and path is not None:
        controller = errors.attempt(lambda: _controller2(data, model, path))
    if controller is not None:
        errors.attempt(lambda: _moving(data["initial"], three_d=False))
    if plant is None or model is None or path is None or controller is None:
        return None
    init = data["initial"]
    state = (init["x"], init["y"], init["psi"], init["u"], init["v"], init["r"])
    return Built(plant, path, controller, state, model, current)


# ------------------------------------------------------------------ 3-D

#: The state of simulate_3d, in its order.
STATE_KEYS_3D = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")


def _dopan(params: Mapping[str, Any], prefix: str, rename: Mapping[str, str] | None = None) -> _core.DoPan:
    return _qualified(lambda: _core.DoPan(**{k: params[k] for k in DO_PAN_KEYS}), prefix, rename)


def _disturbance(section: Mapping[str, Any]) -> _core.Disturbance:
    kind = section["kind"]

    def make() -> _core.Disturbance:
        if kind == "z21":
            return _core.Disturbance.z21(section["sudden"])
        if kind == "current":
            return _core.Disturbance.current(section["velocity"])
        if kind == "series":
            return _core.Disturbance.series(section["t"], section["values"])
        if kind == "current_series":
            return _core.Disturbance.current_series(section["t"], section["velocity"])
        return _core.Disturbance.none()

    return _qualified(make, "disturbance")


def _path3(section: Mapping[str, Any]) -> _core.Path3:
    kind = section["kind"]

    def make() -> _core.Path3:
        if kind == "line3d":
            return _core.Line3(section["start"], section["direction"])
        if kind == "helix":
            s = section
            return _core.Helix(s["radius"], s["c"], s["z0"], s["dz"], center=s["center"])
        if kind == "polyline3d":
            return _core.Polyline3(section["points"], switch_radius=section["switch_radius"])
        return _core.Waypoints3(section["points"])

    return _qualified(make, "path")


#: The keys of a 3-D controller section that are not keyword arguments of its class.
_NOT_PASSED_3D = ("kind", "config", "model", "model_error")


def _controller3(data: Mapping[str, Any], path: _core.Path3, model: _core.DoPan) -> Any:
    ctrl = data["controller"]
    kwargs: dict[str, Any] = {k: v for k, v in ctrl.items() if k not in _NOT_PASSED_3D}
    varpi0 = data["initial"]["varpi"]
    try:
        if ctrl["kind"] == "los":
            return _core.Los3Controller(model, path, varpi0=varpi0, **kwargs)
        if ctrl["kind"] == "fuzzy":
            return _core.FuzzyController(path, config=ctrl["config"], varpi0=varpi0, model=model, **kwargs)
        return _core.FsmcController(model, path, config=ctrl["config"], varpi0=varpi0, **kwargs)
    except ConfigError as e:
        error = requalify(e, "controller", {"varpi0": "initial.varpi"})
        if error.key == "controller.rate_limit":  # the binding reads 0 as "no limit"
            error = ConfigError(f"{error.message} (or 0: no limit)", key=error.key)
        raise error from None


def _model3(data: Mapping[str, Any]) -> _core.DoPan:
    stated = {name: f"controller.model_error.{name}" for name in data["controller"]["model_error"]}
    return _dopan(_controller_params(data, DO_PAN_KEYS), "controller.model", stated)


def _build3(data: Mapping[str, Any], errors: _Errors) -> Built | None:
    vehicle = errors.attempt(lambda: _dopan(data["vehicle"], "vehicle"))
    disturbance = errors.attempt(lambda: _disturbance(data["disturbance"]))
    plant = None
    if vehicle is not None and disturbance is not None:
        plant = errors.attempt(lambda: _qualified(lambda: _core.DoPanPlant(vehicle, disturbance), "vehicle"))
    model = errors.attempt(lambda: _model3(data))
    path = errors.attempt(lambda: _path3(data["path"]))
    controller = None
    if model is not None and path is not None:
        controller = errors.attempt(lambda: _controller3(data, path, model))
    errors.attempt(lambda: _moving(data["initial"], three_d=True))
    if plant is None or model is None or path is None or controller is None:
        return None
    return Built(plant, path, controller, tuple(data["initial"][k] for k in STATE_KEYS_3D), model)


def _openloop(ctrl: Mapping[str, Any]) -> _core.OpenLoop:
    if ctrl.get("t") is None:
        return _core.OpenLoop.constant(ctrl["rpm"], ctrl["delta_r"], ctrl["delta_s"])
    channels = [
        v if isinstance(v, list) else [v] * len(ctrl["t"]) for v in (ctrl["rpm"], ctrl["delta_r"], ctrl["delta_s"])
    ]
    return _core.OpenLoop.series(ctrl["t"], [list(row) for row in zip(*channels, strict=True)])


#: Core field names that are not the scenario's key under ``vehicle.``.
_VEHICLE6_RENAME = {f"inertia.{axis}": f"vehicle.inertia[{i}]" for i, axis in enumerate("xyz")}


def _vehicle6(section: Mapping[str, Any]) -> _core.Remus100:
    """The REMUS 100 preset, or a custom vehicle from its coefficients (the
    core checks every range; its field names become ``vehicle.<field>``)."""
    if section["model"] == "remus100":
        return _core.Remus100(current=section["current"])
    params = {key: section[key] for key in CUSTOM_KEYS if key in section}
    try:
        return _core.Remus100(current=section["current"], params=params)
    except ConfigError as e:
        bare = e.key or ""
        if bare.startswith("vehicle."):
            raise
        key = _VEHICLE6_RENAME.get(bare, f"vehicle.{bare}")
        message = key + e.message[len(bare) :] if e.message.startswith(bare) else f"{key}: {e.message}"
        raise ConfigError(message, key=key) from None


def _build_steered(data: Mapping[str, Any], errors: _Errors, three: bool) -> Built | None:
    """A controller on the REMUS 100: its model, ``[controller.model_error]`` included,
    relative to the design model of the reduction at u_d — the Infante form for a 2-D
    controller (``design_params``), the 5-DOF Do & Pan form for a 3-D one
    (``design_params3``) — as a 2-D or 3-D plant's."""
    plant = errors.attempt(lambda: _vehicle6(data["vehicle"]))
    section = data.get("actuators")
    dynamics = _dynamics(data, errors)
    if plant is None or (section is not None and dynamics is None):
        return None
    reduce = _core.remus100_do_pan_params if three else _core.remus100_design_params
    design = dict(data, vehicle=reduce(plant, data["controller"]["u_d"]))
    # (the model, path and controller of one dimension: 2-D or 3-D together)
    model: Any = errors.attempt(lambda: _model3(design) if three else _model2(design))
    path: Any = errors.attempt(lambda: _path3(data["path"]) if three else _path2(data["path"]))
    controller = None
    if model is not None and path is not None:
        controller = errors.attempt(
            lambda: _controller3(design, path, model) if three else _controller2(design, model, path)
        )
    if model is None or path is None or controller is None:
        return None
    initial = tuple(data["initial"][k] for k in STATE_KEYS_6DOF)
    positions = None if section is None else tuple(section["initial"])
    return Built(plant, path, controller, initial, model, dynamics=dynamics, actuators=positions)  # type: ignore[arg-type]


def _dynamics(data: Mapping[str, Any], errors: _Errors) -> _core.ActuatorDynamics | None:
    """The ``[actuators]`` dynamics (checked against the RK4 step), or None without the section."""
    section = data.get("actuators")
    dynamics = None
    if section is not None:
        limits = {k: section.get(k, math.inf) for k in ("rpm_rate_limit", "fin_rate_limit")}
        times = {k: section[k] for k in ("rpm_time_constant", "fin_time_constant")}
        dynamics = errors.attempt(lambda: _qualified(lambda: _core.ActuatorDynamics(**times, **limits), "actuators"))
        sim = data["simulation"]
        if dynamics is not None:
            made = dynamics
            errors.attempt(lambda: _qualified(lambda: made.check_step(sim["dt"] / sim["substeps"]), "actuators"))
    return dynamics


def _build6(data: Mapping[str, Any], errors: _Errors) -> Built | None:
    if data["controller"]["kind"] != "open_loop":
        return _build_steered(data, errors, three=is_steered3(data))
    plant = errors.attempt(lambda: _vehicle6(data["vehicle"]))
    controller = errors.attempt(lambda: _qualified(lambda: _openloop(data["controller"]), "controller"))
    section = data.get("actuators")
    dynamics = _dynamics(data, errors)
    if plant is None or controller is None or (section is not None and dynamics is None):
        return None
    initial = tuple(data["initial"][k] for k in STATE_KEYS_6DOF)
    if section is None:
        return Built(plant, None, controller, initial, None)
    positions = (section["initial"][0], section["initial"][1], section["initial"][2])
    return Built(plant, None, controller, initial, None, dynamics=dynamics, actuators=positions)


def build(data: Mapping[str, Any], parts: Parts | None = None) -> Built:
    """The core objects of a validated scenario (its normalised dict);
    ``parts``: the 2-D plant, current and path reused across the builds of
    one base (see :class:`Parts`).

    Raises
    ------
    ConfigError
        Every constructor's rejection, under the scenario keys.
    """
    errors = _Errors()
    model = data["vehicle"]["model"]
    if model in VEHICLES_6DOF or model == VEHICLE_3D:
        built = (_build6 if model in VEHICLES_6DOF else _build3)(data, errors)
    else:
        built = _build2(data, errors, parts)
    errors.raise_any()
    assert built is not None
    return built


# ------------------------------------------------------------------ warnings


def _warn(message: str) -> None:
    """An AuvPathWarning attributed to the first caller outside this package."""
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    frame = sys._getframe(0)
    level = 1
    while frame.f_back is not None and os.path.abspath(frame.f_code.co_filename).startswith(package):
        frame = frame.f_back
        level += 1
    warnings.warn(message, AuvPathWarning, stacklevel=level)


def warn_unbracketed(ctrl: Mapping[str, Any], model: _core.Infante) -> None:
    """Warn for switching bounds that do not contain the controller model's own q."""
    if ctrl["kind"] != "robust":
        return
    values = {"q1": model.q1, "q2": model.q2, "q3": model.q3}
    meaning = {"q1": "Y_v/m_v", "q2": "Y_v|v|/m_v", "q3": "m_ur/m_v"}
    for q, (key, (lo, hi)) in q_bounds(ctrl, model).items():
        if not lo <= values[q] <= hi:
            given = f"{ctrl[key]} -> [{lo:.6g}, {hi:.6g}]" if key.endswith("_rel") else f"[{lo:g}, {hi:g}]"
            _warn(
                f"controller.{key} = {given} does not contain the controller model's {q} = "
                f"{values[q]:.6g} ({meaning[q]}); the switching law assumes bounds that bracket the "
                f"true {q} (a typo?)"
            )
