"""The 3-D sections of the scenario format: the 5-DOF Do & Pan AUV of Z21.

A scenario is 3-D when ``vehicle.model = "do_pan"``. This module holds the
3-D keys, their defaults and the construction of the :mod:`auvpath._core`
objects; :mod:`auvpath.scenario` dispatches to it (the format is documented
there). As for 2-D, types and shapes are checked here and ranges by the Rust
constructors, whose errors are re-raised with the section-qualified key.

The defaults below are the Rust core's presets (``Kinematic3Config::Z21`` /
``PRACTICAL``, ``FuzzyConfig::Z21`` / ``PRACTICAL_SI`` / ``PRACTICAL``,
``FsmcConfig::Z21``), written out so that the normalised configuration shows every effective
value; ``tests/test_z21.py`` pins them to the binding (a run with these
values given explicitly is bit-identical to one with the binding's presets).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

from auvpath import _core
from auvpath._checks import (
    _boolean,
    _Checker,
    _choice,
    _controller_model,
    _kind_section,
    _number,
    _numbers,
    _point,
    _point3,
    _points3,
    _reject_unknown,
    _requalify,
    _rows,
    _table,
    _vector,
)
from auvpath.errors import ConfigError

#: The 3-D vehicle model name of ``[vehicle] model``.
VEHICLE_MODEL = "do_pan"

#: Keys of each 3-D path kind (all required unless in PATH_DEFAULTS).
PATH_KEYS: dict[str, dict[str, _Checker]] = {
    "line3d": {"start": _point3, "direction": _point3},
    "helix": {"radius": _number, "c": _number, "z0": _number, "dz": _number, "center": _point},
    "waypoints3d": {"points": _points3},
}
PATH_DEFAULTS: dict[str, dict[str, Any]] = {"helix": {"center": [0.0, 0.0]}}

CONTROLLER_KINDS = ("fuzzy", "fsmc")
#: ``practical``: the certainty-equivalent fuzzy law in acceleration units;
#: ``practical_si``: issue 4's boundary-layer bound law in SI units (fuzzy only);
#: ``paper``: Z21 as printed.
CONFIGS = ("practical", "practical_si", "paper")

#: The kinematic (guidance) layer shared by both controllers (SPEC section 8).
KINEMATIC_CHECKERS: dict[str, _Checker] = {
    "u_d": _number,
    "k1": _number,
    "k2": _number,
    "k3": _number,
    "psi_a": _number,
    "theta_a": _number,
    "k_psi": _number,
    "k_theta": _number,
    "gamma": _number,
    "rate_limit": _number,
    "cos_theta_e": _boolean,
    "flow_rates": _choice(("filtered", "imu")),
    "t_f": _number,
    "pitch_limit": _number,
}
#: The adaptive fuzzy kinetic law (SPEC section 9).
FUZZY_CHECKERS: dict[str, _Checker] = {
    **{k: _number for k in ("k4", "k5", "k6")},
    **{f"zeta_{a}{c}": _number for c in "uqr" for a in ("xi", "D", "g")},
    "boundary": _vector(3),
    "g_max": _number,
    "dead_zone": _vector(3),
    "g0": _vector(3),
    "D0": _vector(3),
    "span": _vector(3),
    "units": _choice(("si", "acceleration")),
}
#: The fuzzy sliding-mode baseline (SPEC section 10).
FSMC_CHECKERS: dict[str, _Checker] = {
    **{f"k{i}f": _number for i in range(1, 7)},
    **{f"zeta_{c}f": _number for c in "uqr"},
    "span": _vector(3),
    "t_fd": _number,
}
#: Keys of the practical fuzzy laws only (the paper law is sign() with g-hat unbounded).
PRACTICAL_ONLY = ("boundary", "g_max")
#: Keys of the certainty-equivalent law (config = "practical") only.
CERTAINTY_EQUIVALENT_ONLY = ("dead_zone",)

#: Z21 section 4 (SPEC section 8): the "paper" kinematic layer. rate_limit = 0: no limit.
_KINEMATIC_Z21: dict[str, Any] = {
    "u_d": 4.0,
    "k1": 0.5,
    "k2": 1.0,
    "k3": 1.5,
    "psi_a": math.pi / 2,
    # pi/3 correctly rounded (Rust's FRAC_PI_3; math.pi / 3 is one ulp below)
    "theta_a": 1.0471975511965979,
    "k_psi": 0.8,
    "k_theta": 0.5,
    "gamma": 1.0,
    "rate_limit": 0.0,
    "cos_theta_e": False,
    "flow_rates": "filtered",
    "t_f": 0.1,
    "pitch_limit": 1.5,
}
KINEMATIC_DEFAULTS: dict[str, dict[str, Any]] = {
    "paper": _KINEMATIC_Z21,
    "practical": {**_KINEMATIC_Z21, "gamma": 20.0, "rate_limit": 0.4, "cos_theta_e": True},
}
KINEMATIC_DEFAULTS["practical_si"] = KINEMATIC_DEFAULTS["practical"]
#: Z21 section 4 adaptation gains; k4..k6, g0, D0, span are not printed by Z21
#: (auv-core's documented choices, PARAMETERS.md [G]).
_FUZZY_Z21: dict[str, Any] = {
    "k4": 2000.0,
    "k5": 5e4,
    "k6": 5e4,
    "zeta_xiu": 0.2,
    "zeta_Du": 0.2,
    "zeta_gu": 0.1,
    "zeta_xiq": 0.1,
    "zeta_Dq": 0.5,
    "zeta_gq": 0.2,
    "zeta_xir": 0.1,
    "zeta_Dr": 0.2,
    "zeta_gr": 0.2,
    "g0": [0.1, 0.1, 0.1],
    "D0": [0.0, 0.0, 0.0],
    "span": [2.0, 0.5, 0.5],
    "units": "si",
}
#: practical (FuzzyConfig::PRACTICAL; why each value: its doc comment): the
#: SI gains over the nominal inertias (k4 = 2000/m11, k5 = k6 = 5e4/m55, in
#: 1/s), zeta_xi = 2, g0 = 1 (g-hat b = the nominal inertia), g_max = 1.5,
#: boundary 0.1, dead zone [0.01 m/s, 0.005 rad/s, 0.005 rad/s].
FUZZY_DEFAULTS: dict[str, dict[str, Any]] = {
    "paper": _FUZZY_Z21,
    "practical_si": {**_FUZZY_Z21, "boundary": [0.05, 0.05, 0.05], "g_max": 1.0},
    "practical": {
        **_FUZZY_Z21,
        "k4": 1.8,
        "k5": 12.3,
        "k6": 12.3,
        "zeta_xiu": 2.0,
        "zeta_xiq": 2.0,
        "zeta_xir": 2.0,
        "g0": [1.0, 1.0, 1.0],
        "units": "acceleration",
        "boundary": [0.1, 0.1, 0.1],
        "g_max": 1.5,
        "dead_zone": [0.01, 0.005, 0.005],
    },
}
#: SPEC section 10 (Z21 section 4); span and t_fd are auv-core's choices.
FSMC_DEFAULTS: dict[str, Any] = {
    "k1f": 0.5,
    "k2f": 0.1,
    "k3f": 0.5,
    "k4f": 0.1,
    "k5f": 0.8,
    "k6f": 0.5,
    "zeta_uf": 1.0,
    "zeta_qf": 0.5,
    "zeta_rf": 0.2,
    "span": [2.0, 0.5, 0.5],
    "t_fd": 0.1,
}

DISTURBANCE_KEYS: dict[str, dict[str, _Checker]] = {
    "none": {},
    "z21": {"sudden": _boolean},
    "current": {"velocity": _point3},
    "series": {"t": _numbers, "values": _rows(5)},
}
DISTURBANCE_DEFAULTS: dict[str, dict[str, Any]] = {"z21": {"sudden": False}}

#: The state of simulate_3d, in its order, and the keys of ``[initial]``.
STATE_KEYS = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")
INITIAL_KEYS = (*STATE_KEYS, "varpi")


def controller_keys(kind: str) -> tuple[str, ...]:
    """Every key a 3-D controller kind accepts (besides ``kind``)."""
    own = FUZZY_CHECKERS if kind == "fuzzy" else FSMC_CHECKERS
    return ("config", *KINEMATIC_CHECKERS, *own, "model", "model_error")


def vehicle(table: Mapping[str, Any]) -> dict[str, Any]:
    """``[vehicle]`` of the 3-D vehicle: ``model`` and the DoPan parameters."""
    names = tuple(_core.DoPan.PARAMETER_NAMES)
    _reject_unknown("vehicle", table, ("model", *names), what=" for model = 'do_pan'")
    base = _core.DoPan.defaults()
    out: dict[str, Any] = {"model": VEHICLE_MODEL}
    for name in names:
        out[name] = _number(f"vehicle.{name}", table[name]) if name in table else float(base[name])
    return out


def controller(table: Mapping[str, Any], vehicle: Mapping[str, Any]) -> dict[str, Any]:
    """``[controller]`` of a 3-D scenario, defaults filled from the preset ``config``."""
    kind = _choice(CONTROLLER_KINDS)("controller.kind", table.get("kind", "fuzzy"))
    config = _choice(CONFIGS)("controller.config", table.get("config", "practical"))
    own, other, other_kind = (
        (FUZZY_CHECKERS, FSMC_CHECKERS, "fsmc") if kind == "fuzzy" else (FSMC_CHECKERS, FUZZY_CHECKERS, "fuzzy")
    )
    for key in table:
        if key in other and key not in own:
            raise ConfigError(
                f"controller.{key}: a gain of the {other_kind} controller, not used by the {kind} controller; "
                f"set controller.kind = {other_kind!r} or remove it",
                key=f"controller.{key}",
            )
        if kind == "fuzzy" and config == "paper" and key in PRACTICAL_ONLY:
            raise ConfigError(
                f"controller.{key}: an option of the practical laws (config = 'practical' or "
                f"'practical_si'); the paper law (config = 'paper') uses sign() and an unbounded g-hat; remove it",
                key=f"controller.{key}",
            )
        if kind == "fuzzy" and config != "practical" and key in CERTAINTY_EQUIVALENT_ONLY:
            raise ConfigError(
                f"controller.{key}: an option of the certainty-equivalent law (config = 'practical'), "
                f"not of config = {config!r}; remove it",
                key=f"controller.{key}",
            )
    if kind == "fsmc" and config == "practical_si":
        raise ConfigError(
            "controller.config = 'practical_si': a configuration of the fuzzy controller (its SI law); "
            "the fsmc's config selects only its kinematic layer: 'practical' or 'paper'",
            key="controller.config",
        )
    _reject_unknown("controller", table, ("kind", *controller_keys(kind)), what=f" for the {kind} controller")
    defaults = {**KINEMATIC_DEFAULTS[config], **(FUZZY_DEFAULTS[config] if kind == "fuzzy" else FSMC_DEFAULTS)}
    out: dict[str, Any] = {"kind": kind, "config": config}
    for key, check in {**KINEMATIC_CHECKERS, **own}.items():
        if key in table:
            out[key] = check(f"controller.{key}", table[key])
        elif key in defaults:
            out[key] = copy.deepcopy(defaults[key])
    if out["flow_rates"] == "imu":
        if "t_f" in table:
            raise ConfigError(
                "controller.t_f: the time constant of the filtered flow-angle rates, unused with "
                "flow_rates = 'imu' (exact rates from the IMU); remove it",
                key="controller.t_f",
            )
        del out["t_f"]
    model = _table("controller.model", table.get("model", {}))
    errors = _table("controller.model_error", table.get("model_error", {}))
    out["model"], out["model_error"] = _controller_model(
        model, errors, vehicle, tuple(_core.DoPan.PARAMETER_NAMES), VEHICLE_MODEL
    )
    return out


def disturbance(table: Mapping[str, Any] | None) -> dict[str, Any]:
    """``[disturbance]`` (default: none)."""
    if table is None:
        return {"kind": "none"}
    return _kind_section("disturbance", table, DISTURBANCE_KEYS, DISTURBANCE_DEFAULTS, "disturbance")


def initial(table: Mapping[str, Any], u_d: float) -> dict[str, float]:
    """``[initial]``: the 10 states and varpi; ``u`` defaults to ``u_d``."""
    _reject_unknown("initial", table, INITIAL_KEYS, what=" for a 3-D scenario (vehicle.model = 'do_pan')")
    defaults = dict.fromkeys(INITIAL_KEYS, 0.0)
    defaults["u"] = u_d
    out = {k: _number(f"initial.{k}", table[k]) if k in table else defaults[k] for k in INITIAL_KEYS}
    # simulate_3d rejects the same (with key "initial.theta"); checked here as
    # well so that load_scenario / `auvpath validate` reject it.
    if not abs(out["theta"]) < math.pi / 2 - 1e-9:
        raise ConfigError(
            f"initial.theta = {out['theta']}: out of range, allowed (-pi/2, pi/2) "
            f"(the Euler kinematics are singular at +-pi/2)",
            key="initial.theta",
        )
    if out["u"] == 0.0 and out["v"] == 0.0 and out["w"] == 0.0:
        raise ConfigError(
            "initial.u = 0 with initial.v = initial.w = 0: the vehicle must move at the start "
            "(total speed v_t > 0; the flow and path angles are undefined at v_t = 0); "
            "set initial.u != 0 (default: controller.u_d)",
            key="initial.u",
        )
    return out


# --------------------------------------------------------------------------
# building the _core objects


def _dopan(params: Mapping[str, Any], prefix: str, rename: Mapping[str, str] | None = None) -> _core.DoPan:
    try:
        return _core.DoPan(**{name: params[name] for name in _core.DoPan.PARAMETER_NAMES})
    except ConfigError as e:
        raise _requalify(e, prefix, rename) from None


def build_vehicle(section: Mapping[str, Any]) -> _core.DoPan:
    """The plant's vehicle of ``[vehicle]``."""
    return _dopan(section, "vehicle")


def build_model(data: Mapping[str, Any]) -> _core.DoPan:
    """The controller's own model: ``[controller.model]`` values, or the
    plant's parameters times (1 + e) for those in ``[controller.model_error]``."""
    ctrl, veh = data["controller"], data["vehicle"]
    errors = ctrl["model_error"]
    params = {
        name: veh[name] * (1.0 + errors[name]) if name in errors else ctrl["model"][name]
        for name in _core.DoPan.PARAMETER_NAMES
    }
    stated = {name: f"controller.model_error.{name}" for name in errors}
    return _dopan(params, "controller.model", stated)


def build_disturbance(section: Mapping[str, Any]) -> _core.Disturbance:
    kind = section["kind"]
    try:
        if kind == "z21":
            return _core.Disturbance.z21(section["sudden"])
        if kind == "current":
            return _core.Disturbance.current(section["velocity"])
        if kind == "series":
            return _core.Disturbance.series(section["t"], section["values"])
        return _core.Disturbance.none()
    except ConfigError as e:
        raise _requalify(e, "disturbance") from None


def build_path(section: Mapping[str, Any]) -> _core.Path3:
    kind = section["kind"]
    try:
        if kind == "line3d":
            return _core.Line3(section["start"], section["direction"])
        if kind == "helix":
            s = section
            return _core.Helix(s["radius"], s["c"], s["z0"], s["dz"], center=s["center"])
        return _core.Waypoints3(section["points"])
    except ConfigError as e:
        raise _requalify(e, "path") from None


def build_controller(
    data: Mapping[str, Any], path: _core.Path3, model: _core.DoPan
) -> _core.FuzzyController | _core.FsmcController:
    ctrl = data["controller"]
    kind = ctrl["kind"]
    own = FUZZY_CHECKERS if kind == "fuzzy" else FSMC_CHECKERS
    kwargs: dict[str, Any] = {k: ctrl[k] for k in (*KINEMATIC_CHECKERS, *own) if k in ctrl}
    varpi0 = data["initial"]["varpi"]
    try:
        if kind == "fuzzy":
            return _core.FuzzyController(path, config=ctrl["config"], varpi0=varpi0, model=model, **kwargs)
        return _core.FsmcController(model, path, config=ctrl["config"], varpi0=varpi0, **kwargs)
    except ConfigError as e:
        error = _requalify(e, "controller", {"varpi0": "initial.varpi"})
        if error.key == "controller.rate_limit":  # the binding reads 0 as "no limit"
            error = ConfigError(f"{error.message} (or 0: no limit)", key=error.key)
        raise error from None


def build_initial(section: Mapping[str, float]) -> tuple[float, ...]:
    """(x, y, z, theta, psi, u, v, w, q, r), the state order of simulate_3d."""
    return tuple(section[k] for k in STATE_KEYS)
