"""Scenarios: load, validate and build a 2-D or 3-D path-following run.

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
    model = "infante"            # "infante" (SPEC section 1, default) or "infante_rich"
    # any parameter override (default: the Infante preset of PARAMETERS.md,
    # see auvpath.Infante.defaults()):
    # m, Iz, X_udot, Y_vdot, N_rdot, X_uu, X_vv, Y_v, Y_vv, Y_r, N_v, N_vv, N_r
    # (Y_vv is Y_v|v|, N_vv is N_v|v|)
    # model = "infante_rich" only: the unmodelled terms of auvpath.InfanteRich
    # munk = 150.0               # Munk yaw moment munk*u*v, kg (placeholder)
    # N_rr = -500.0              # quadratic yaw damping N_rr*r|r|, kg m^2 (placeholder)
    # surge_coriolis = true      # surge Coriolis term m_v v r on/off

    [path]                       # required; one of
    kind = "line"                #   start = [x, y] (m), heading (rad)
    # kind = "circle"            #   center = [x, y] (m), radius (m), clockwise = false
    # kind = "polynomial"        #   x = [a0, ..., an], y = [b0, ..., bn]
    # kind = "waypoints"         #   points = [[x, y], ...] (m), quintic C4 spline

    [controller]                 # optional
    kind = "dynamic"             # "dynamic" (LS07 Prop. 2), "kinematic" (LS07 Prop. 1)
                                 # or "robust" (LJ08, SPEC section 6; options below)
    u_d = 1.0                    # desired surge speed, m/s
    k1 = 1.0                     # heading-error gain, 1/s
    k2 = 1.0                     # virtual-target gain, 1/s
    k3 = 1.0                     # yaw-rate error gain, 1/s        (dynamic only)
    k4 = 1.0                     # surge-speed error gain, 1/s     (dynamic only)
    k5 = 1.0                     # backstepping coupling, 1/s^2    (dynamic only)
    k_delta = 1.0                # approach-angle gain, 1/m
    psi_a = 0.7853981633974483   # approach angle, rad, in (0, pi/2)

    [controller.model]           # optional: the controller's own model parameters,
    # m = 2000.0                 # the 13 Infante keys of [vehicle], applied on top of the
                                 # plant's (a plain Infante set, also for "infante_rich")

    [controller.model_error]     # optional: the controller's parameters as relative
    # m = 0.3                    # errors of the plant's: m_controller = vehicle.m*(1 + 0.3);
                                 # same keys, each e > -1; a key may not be in both tables

    # kind = "robust" only (defaults: the binding's, see "Robust controller" below)
    # q1 = [-0.1051, -0.0526]    # switching bounds [lo, hi] of q1 = Y_v/m_v
    # q2 = [-0.2534, -0.0676]    #                              q2 = Y_v|v|/m_v
    # q3 = [0.5, 0.7]            #                              q3 = m_ur/m_v (hi < 1)
    # q1_rel = [-0.3, 0.3]       # instead of q1: [q1_model*(1 + a), q1_model*(1 + b)] sorted,
                                 # q1_model of the controller's model (likewise q2_rel, q3_rel)
    # lambda_p = 30.0            # adaptation gains of p-hat: one number or 7 (>= 0)
    # lambda_d = 100.0           # adaptation gains of d-hat: one number or 3 (>= 0)
    # variant = "paper"          # "paper" (LJ08) or "lyapunov" (cancels the cross term)
    # q3_rule = "derived"        # "derived" or "lj08_printed" (eq. 28 as printed)
    # switching = true           # false: q-hat fixed at the controller model's q
    # dwell_time = 0.0           # shortest time between two switches of one q-hat, s
    # hysteresis = 0.0           # band on the switching functions: one number or 3
    # projection = false         # true: clamp p-hat, d-hat to intervals:
    # p_bounds = [[lo, hi], ...] #   7 intervals for p-hat, each containing its initial value
    # d_bounds = [[lo, hi], ...] #   3 intervals for d-hat
    # projection_margin = 2.0    #   or x > 0: [v/(1+x), v*(1+x)] around each initial
                                 #   estimate v for the bounds not given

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
- ``[vehicle]``: ``model = "infante"`` with the PARAMETERS.md preset; for
  ``"infante_rich"`` also ``munk``, ``N_rr``, ``surge_coriolis`` from
  :class:`auvpath.InfanteRich` (placeholder values, PARAMETERS.md [G]).
- ``[path]``: required, no default. ``clockwise = false`` for a circle.
- ``[controller]``: ``kind = "dynamic"``, ``u_d = 1`` m/s, ``k1 = ... = k5 = 1``,
  ``k_delta = 1``, ``psi_a = pi/4`` (LS07 Table III). The kinematic controller
  uses only ``u_d, k1, k2, k_delta, psi_a``; giving it ``k3``, ``k4`` or ``k5``
  is an error. ``[controller.model]`` defaults to the plant's parameters
  (the 13 Infante ones), ``[controller.model_error]`` to none. In the
  normalised configuration (:meth:`Scenario.to_dict`) ``controller.model``
  holds the parameters *not* stated as errors and ``controller.model_error``
  the errors, so it round-trips; the controller's effective model is
  ``Scenario.build().model``.
- ``kind = "robust"``: the gains as for ``"dynamic"``; ``q1``, ``q2``, ``q3``
  the LJ08 bounds ``[-0.1051, -0.0526]``, ``[-0.2534, -0.0676]``,
  ``[0.5, 0.7]``; ``lambda_p = 30`` (x7), ``lambda_d = 100`` (x3) (chosen in
  auv-core, LJ08 Table V not recovered); ``variant = "paper"``,
  ``q3_rule = "derived"``, ``switching = true``, ``dwell_time = 0``,
  ``hysteresis = 0`` (x3), ``projection = false``. Bounds ``q_i`` that do
  not contain the controller model's own ``q_i`` raise an
  :class:`~auvpath.errors.AuvPathWarning` (allowed, usually a typo). With
  ``projection = true`` give ``p_bounds`` and ``d_bounds``, or
  ``projection_margin = x`` for the ones not given: the interval
  ``[v/(1+x), v(1+x)]`` (sorted) around each initial estimate ``v`` (the
  controller model's p and d, :meth:`auvpath.RobustController.p_of`).
  Bounds and margin are rejected when ``projection = false``.
- ``[initial]``: ``x = y = psi = v = r = mu = 0``, ``u = controller.u_d``.
  The vehicle must move at the start (``u`` and ``v`` not both 0).
- ``[simulation]``: ``dt = 0.01`` s, ``duration = 100`` s, ``substeps = 1``.

3-D scenarios (Z21)
-------------------
A scenario is 3-D when ``vehicle.model = "do_pan"`` (the 5-DOF Do & Pan AUV,
SPEC section 7); it then takes the 3-D paths, controllers, ``[disturbance]``
and initial state below, and rejects the 2-D ones (and a 2-D scenario rejects
these) with a ConfigError naming the key.

.. code-block:: toml

    [vehicle]
    model = "do_pan"             # any override of auvpath.DoPan.defaults():
    # m11, m22, m33, m55, m66 (kg, kg m^2), d11, d22, d33, d55, d66 (kg/s, kg m^2/s),
    # d_u2, d_v2, d_w2 (kg/m, |v|v terms), d_v3, d_w3 (kg s/m^2, v^3 terms),
    # W (N), GM_L (m; 0.1 is a placeholder), tau_u_max (N), tau_q_max, tau_r_max (N m)

    [path]                       # required; one of
    kind = "line3d"              #   start = [x, y, z], direction = [dx, dy, dz] (non-zero);
                                 #   varpi = arc length from start
    # kind = "helix"             #   radius (> 0), c (!= 0), z0, dz, center = [x, y] ([0, 0]):
                                 #   x = cx + R cos(c varpi), y = cy + R sin(c varpi), z = z0 + dz varpi
    # kind = "waypoints3d"       #   points = [[x, y, z], ...], quintic C4 spline, varpi = chord length

    [controller]
    kind = "fuzzy"               # "fuzzy" (Z21 adaptive fuzzy, SPEC section 9, default) or
                                 # "fsmc" (fuzzy sliding-mode baseline, SPEC section 10)
    config = "practical"         # "practical" (the working design), "practical_si" (issue 4's
                                 # SI design; fuzzy only) or "paper" (Z21 as printed)
    # kinematic layer (both kinds; SPEC section 8), defaults of the config:
    # u_d = 4.0 (m/s), k1 = 0.5, k2 = 1.0, k3 = 1.5 (1/s), psi_a = pi/2, theta_a = pi/3
    # (rad, in (0, pi/2]), k_psi = 0.8, k_theta = 0.5 (1/m), gamma (m^2: 20 practical, 1 paper),
    # rate_limit (rad/s: 0.4 practical, 0 = none paper), cos_theta_e (true practical),
    # flow_rates = "filtered" | "imu", t_f = 0.1 (s, filtered only), pitch_limit = 1.5 (rad)
    # kind = "fuzzy": k4, k5, k6 (practical: 1.8, 12.3, 12.3 1/s; practical_si and paper: 2000 N s/m,
    # 5e4, 5e4 N m s), zeta_xiu, zeta_Du, zeta_gu, zeta_xiq, zeta_Dq, zeta_gq, zeta_xir, zeta_Dr,
    # zeta_gr (Z21 section 4; practical: zeta_xi* = 2), g0 (1 practical, 0.1 otherwise), D0 = 0,
    # span = [2, 0.5, 0.5] (one number or 3, per channel u, q, r), units = "si" | "acceleration"
    # (acceleration practical, si otherwise); practical and practical_si: boundary (tanh layer, one
    # number or 3: 0.1 / 0.05), g_max (1.5 / 1.0); practical only: dead_zone = [0.01, 0.005, 0.005]
    # kind = "fsmc": k1f = 0.5, k2f = 0.1, k3f = 0.5, k4f = 0.1, k5f = 0.8, k6f = 0.5,
    # zeta_uf = 1.0, zeta_qf = 0.5, zeta_rf = 0.2, span = [2, 0.5, 0.5], t_fd = 0.1 (s)
    # [controller.model] / [controller.model_error]: as in 2-D, the DoPan keys (the FSMC's
    # nominal model; the fuzzy controller's inertia scale with units = "acceleration")

    [disturbance]                # optional; default kind = "none"
    kind = "z21"                 # Z21 eq. 42; sudden = true adds the 100-105 s extra
    # kind = "current"           #   velocity = [vx, vy, vz], inertial NED, m/s
    # kind = "series"            #   t = [t0, t1, ...] (s, increasing),
                                 #   values = [[tau_du, tau_dv, tau_dw, tau_dq, tau_dr], ...]

    [initial]                    # x, y, z (m), theta, psi (rad), u, v, w (m/s), q, r (rad/s),
    x = 10.0                     # varpi; all 0 but u = controller.u_d; |theta| < pi/2;
    varpi = 10.0                 # u, v, w not all 0

The 3-D defaults are the Rust core's presets (written out in
``auvpath._scenario3d`` so that :meth:`Scenario.to_dict` shows every
effective value; a test pins them to the binding).

The validated, defaults-filled configuration (:meth:`Scenario.to_dict`) is
itself a valid scenario: loading it again gives an equal :class:`Scenario`.
"""

from __future__ import annotations

import copy
import math
import os
import re
import sys
import tomllib
import warnings
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

from auvpath import _core, _scenario3d
from auvpath._checks import (
    _boolean,
    _Checker,
    _choice,
    _coefficients,
    _controller_model,
    _integer,
    _interval,
    _intervals,
    _kind_section,
    _number,
    _point,
    _points,
    _positive,
    _reject_unknown,
    _requalify,
    _string,
    _table,
    _vector,
)
from auvpath.errors import AuvPathWarning, ConfigError

__all__ = [
    "DEFAULT_SCENARIO",
    "PARAMETER_GROUPS",
    "Built",
    "Scenario",
    "bundled_scenarios",
    "load_scenario",
    "scenario_path",
]

#: The scenario run when none is named: LS07 Fig. 3-6.
DEFAULT_SCENARIO = "ls07_fig3_6"

_SECTIONS = ("vehicle", "path", "controller", "disturbance", "initial", "simulation")
_TOP_KEYS = ("name", "description")
_VEHICLE_MODELS = ("infante", "infante_rich", _scenario3d.VEHICLE_MODEL)
#: Keys of the richer plant (auvpath.InfanteRich) besides the Infante parameters.
_RICH_KEYS = ("munk", "N_rr", "surge_coriolis")
_CONTROLLER_KINDS = ("dynamic", "kinematic", "robust")

#: Gains each controller kind uses.
_CONTROLLER_GAINS: dict[str, tuple[str, ...]] = {
    "kinematic": ("u_d", "k1", "k2", "k_delta", "psi_a"),
    "dynamic": ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta", "psi_a"),
    "robust": ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta", "psi_a"),
}
#: Tables of the controller's model, accepted by every kind.
_MODEL_TABLES = ("model", "model_error")
_Q_NAMES = ("q1", "q2", "q3")
#: Defaults of the robust controller's options: the binding's
#: (auvpath.RobustController). q bounds: LJ08 section IV (PARAMETERS.md);
#: lambda: auv-core DEFAULT_LAMBDA_P / DEFAULT_LAMBDA_D (LJ08 Table V is not
#: recovered; chosen on the LJ08 Fig. 7-14 scenario). A test pins these to the binding.
_ROBUST_DEFAULTS: dict[str, Any] = {
    "q1": [-0.1051, -0.0526],
    "q2": [-0.2534, -0.0676],
    "q3": [0.5, 0.7],
    "lambda_p": [30.0] * 7,
    "lambda_d": [100.0] * 3,
    "variant": "paper",
    "q3_rule": "derived",
    "switching": True,
    "dwell_time": 0.0,
    "hysteresis": [0.0] * 3,
    "projection": False,
}
#: Options of the robust controller, in the order of the normalised configuration.
_ROBUST_OPTIONS = (
    "q1",
    "q1_rel",
    "q2",
    "q2_rel",
    "q3",
    "q3_rel",
    "lambda_p",
    "lambda_d",
    "variant",
    "q3_rule",
    "switching",
    "dwell_time",
    "hysteresis",
    "projection",
    "p_bounds",
    "d_bounds",
    "projection_margin",
)


def _controller_keys(kind: str) -> tuple[str, ...]:
    """Every key a controller kind accepts (besides ``kind``)."""
    options = _ROBUST_OPTIONS if kind == "robust" else ()
    return (*_CONTROLLER_GAINS[kind], *options, *_MODEL_TABLES)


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

#: Names of the entries of the robust controller's parameter groups (SPEC section 6):
#: q = (Y_v/m_v, Y_v|v|/m_v, m_ur/m_v); p = [m_r, m_r q3, m_r q1, m_r q2, N_v,
#: N_v|v|, N_r]; d = [m_u, X_uu, X_vv]. The arrays q_hat, p_hat, d_hat of a
#: robust run have these columns.
PARAMETER_GROUPS: dict[str, tuple[str, ...]] = {
    "q": ("q1", "q2", "q3"),
    "p": ("m_r", "m_r_q3", "m_r_q1", "m_r_q2", "N_v", "N_vv", "N_r"),
    "d": ("m_u", "X_uu", "X_vv"),
}
_SIMULATION_DEFAULTS: dict[str, Any] = {"dt": 0.01, "duration": 100.0, "substeps": 1}


#: Keys of each path kind (all required unless in _PATH_DEFAULTS).
_PATH_KEYS: dict[str, dict[str, _Checker]] = {
    "line": {"start": _point, "heading": _number},
    "circle": {"center": _point, "radius": _number, "clockwise": _boolean},
    "polynomial": {"x": _coefficients, "y": _coefficients},
    "waypoints": {"points": _points},
}
_PATH_DEFAULTS: dict[str, dict[str, Any]] = {"circle": {"clockwise": False}}

#: Checkers of the robust controller's options. Ranges (lo < hi, q3 < 1,
#: lambda >= 0, bounds containing the initial estimates) are the core's.
_ROBUST_CHECKERS: dict[str, _Checker] = {
    "q1": _interval,
    "q2": _interval,
    "q3": _interval,
    "q1_rel": _interval,
    "q2_rel": _interval,
    "q3_rel": _interval,
    "lambda_p": _vector(7),
    "lambda_d": _vector(3),
    "variant": _choice(("paper", "lyapunov")),
    "q3_rule": _choice(("derived", "lj08_printed")),
    "switching": _boolean,
    "dwell_time": _number,
    "hysteresis": _vector(3),
    "projection": _boolean,
    "p_bounds": _intervals(7),
    "d_bounds": _intervals(3),
    "projection_margin": _positive,
}


# --------------------------------------------------------------------------
# section validation


def _rich_defaults() -> dict[str, Any]:
    """The binding's defaults of the richer plant's extra terms."""
    params = _core.InfanteRich(_core.Infante()).params
    return {key: params[key] for key in _RICH_KEYS}


def _vehicle(table: Mapping[str, Any]) -> dict[str, Any]:
    """``[vehicle]``: model name, the Infante parameters and, for the richer
    plant, its extra terms; or the Do & Pan parameters of the 3-D vehicle."""
    names = tuple(_core.Infante.PARAMETER_NAMES)
    model = _choice(_VEHICLE_MODELS)("vehicle.model", table.get("model", "infante"))
    if model == _scenario3d.VEHICLE_MODEL:
        return _scenario3d.vehicle(table)
    rich = model == "infante_rich"
    if not rich:
        for key in _RICH_KEYS:
            if key in table:
                raise ConfigError(
                    f"vehicle.{key}: only for the richer plant (model = 'infante_rich'), "
                    f"not model = {model!r}; set vehicle.model or remove it",
                    key=f"vehicle.{key}",
                )
    _reject_unknown("vehicle", table, ("model", *names, *(_RICH_KEYS if rich else ())))
    base = _core.Infante.defaults()
    out: dict[str, Any] = {"model": model}
    for name in names:
        out[name] = _number(f"vehicle.{name}", table[name]) if name in table else float(base[name])
    if rich:
        defaults = _rich_defaults()
        out["munk"] = _number("vehicle.munk", table.get("munk", defaults["munk"]))
        out["N_rr"] = _number("vehicle.N_rr", table.get("N_rr", defaults["N_rr"]))
        out["surge_coriolis"] = _boolean(
            "vehicle.surge_coriolis", table.get("surge_coriolis", defaults["surge_coriolis"])
        )
    return out


def _path(table: Mapping[str, Any] | None, dimension: int) -> dict[str, Any]:
    if table is None:
        kinds = ", ".join(repr(k) for k in (_PATH_KEYS if dimension == 2 else _scenario3d.PATH_KEYS))
        raise ConfigError(f"path: missing section [path]; required, with kind = {kinds}", key="path")
    kind = table.get("kind")
    if dimension == 2 and kind in _scenario3d.PATH_KEYS:
        raise ConfigError(
            f"path.kind = {kind!r}: a 3-D path, for the 3-D vehicle (vehicle.model = 'do_pan'); "
            f"the 2-D paths are {', '.join(repr(k) for k in _PATH_KEYS)}",
            key="path.kind",
        )
    if dimension == 3 and kind in _PATH_KEYS:
        raise ConfigError(
            f"path.kind = {kind!r}: a 2-D path, but vehicle.model = 'do_pan' is the 3-D vehicle; "
            f"the 3-D paths are {', '.join(repr(k) for k in _scenario3d.PATH_KEYS)}",
            key="path.kind",
        )
    keys, defaults = (
        (_PATH_KEYS, _PATH_DEFAULTS) if dimension == 2 else (_scenario3d.PATH_KEYS, _scenario3d.PATH_DEFAULTS)
    )
    return _kind_section("path", table, keys, defaults, "path")


def _robust_options(table: Mapping[str, Any]) -> dict[str, Any]:
    """The options of ``kind = "robust"``, checked for type and shape, defaults filled."""
    out: dict[str, Any] = {}
    for q in _Q_NAMES:
        if q in table and f"{q}_rel" in table:
            raise ConfigError(
                f"controller.{q}_rel: controller.{q} is given as well; give the bounds of {q} either "
                f"explicitly ({q} = [lo, hi]) or relative to the controller model ({q}_rel = [a, b]), not both",
                key=f"controller.{q}_rel",
            )
        name = f"{q}_rel" if f"{q}_rel" in table else q
        out[name] = _interval(f"controller.{name}", table[name]) if name in table else list(_ROBUST_DEFAULTS[q])
    for key in ("lambda_p", "lambda_d", "variant", "q3_rule", "switching", "dwell_time", "hysteresis", "projection"):
        default = copy.deepcopy(_ROBUST_DEFAULTS[key])
        out[key] = _ROBUST_CHECKERS[key](f"controller.{key}", table[key]) if key in table else default
    given = [key for key in ("p_bounds", "d_bounds", "projection_margin") if key in table]
    if not out["projection"]:
        if given:
            raise ConfigError(
                f"controller.{given[0]}: used only with projection = true (projection is off); "
                f"set controller.projection = true or remove it",
                key=f"controller.{given[0]}",
            )
        return out
    for key in given:
        out[key] = _ROBUST_CHECKERS[key](f"controller.{key}", table[key])
    missing = [key for key in ("p_bounds", "d_bounds") if key not in out]
    if missing and "projection_margin" not in out:
        raise ConfigError(
            f"controller.projection_margin: missing; projection = true needs {' and '.join(missing)} "
            f"or projection_margin = x (the intervals [v/(1+x), v(1+x)] around the initial estimates)",
            key="controller.projection_margin",
        )
    if not missing and "projection_margin" in out:
        raise ConfigError(
            "controller.projection_margin: unused, p_bounds and d_bounds are both given; remove it",
            key="controller.projection_margin",
        )
    return out


def _controller(table: Mapping[str, Any], vehicle: Mapping[str, Any]) -> dict[str, Any]:
    three_d = vehicle["model"] == _scenario3d.VEHICLE_MODEL
    kind = table.get("kind")
    if three_d and kind in _CONTROLLER_KINDS:
        raise ConfigError(
            f"controller.kind = {kind!r}: a 2-D controller, but vehicle.model = 'do_pan' is the 3-D vehicle; "
            f"the 3-D controllers are {', '.join(repr(k) for k in _scenario3d.CONTROLLER_KINDS)}",
            key="controller.kind",
        )
    if not three_d and kind in _scenario3d.CONTROLLER_KINDS:
        raise ConfigError(
            f"controller.kind = {kind!r}: a 3-D controller (Z21), for vehicle.model = 'do_pan', not "
            f"{vehicle['model']!r}; the 2-D controllers are {', '.join(repr(k) for k in _CONTROLLER_KINDS)}",
            key="controller.kind",
        )
    if three_d:
        return _scenario3d.controller(table, vehicle)
    kind = _choice(_CONTROLLER_KINDS)("controller.kind", table.get("kind", "dynamic"))
    gains = _CONTROLLER_GAINS[kind]
    accepted = _controller_keys(kind)
    for key in table:
        if key in _GAIN_DEFAULTS and key not in gains:
            raise ConfigError(
                f"controller.{key}: not used by the {kind} controller (it uses {', '.join(gains)}); remove it",
                key=f"controller.{key}",
            )
        if key in _ROBUST_OPTIONS and key not in accepted:
            raise ConfigError(
                f"controller.{key}: an option of the robust controller, not used by the {kind} controller; "
                f"set controller.kind = 'robust' or remove it",
                key=f"controller.{key}",
            )
    _reject_unknown("controller", table, ("kind", *accepted))
    out: dict[str, Any] = {"kind": kind}
    for key in gains:
        out[key] = _number(f"controller.{key}", table[key]) if key in table else _GAIN_DEFAULTS[key]
    if kind == "robust":
        out.update(_robust_options(table))
    model = _table("controller.model", table.get("model", {}))
    errors = _table("controller.model_error", table.get("model_error", {}))
    out["model"], out["model_error"] = _controller_model(
        model, errors, vehicle, tuple(_core.Infante.PARAMETER_NAMES), "infante"
    )
    return out


def _initial(table: Mapping[str, Any], u_d: float) -> dict[str, float]:
    _reject_unknown(
        "initial", table, _INITIAL_KEYS, what=" for a 2-D scenario (3-D keys need vehicle.model = 'do_pan')"
    )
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
    vehicle = _vehicle(sections.get("vehicle", {}))
    dimension = 3 if vehicle["model"] == _scenario3d.VEHICLE_MODEL else 2
    path = _path(sections.get("path"), dimension)
    controller = _controller(sections.get("controller", {}), vehicle)
    if dimension == 3:
        return {
            "name": _string("name", config.get("name", default_name)),
            "description": _string("description", config.get("description", "")),
            "vehicle": vehicle,
            "path": path,
            "controller": controller,
            "disturbance": _scenario3d.disturbance(sections.get("disturbance")),
            "initial": _scenario3d.initial(sections.get("initial", {}), controller["u_d"]),
            "simulation": _simulation(sections.get("simulation", {})),
        }
    if "disturbance" in sections:
        raise ConfigError(
            f"disturbance: a section of 3-D scenarios (vehicle.model = 'do_pan'); the 2-D plant "
            f"{vehicle['model']!r} has no disturbance model; remove it",
            key="disturbance",
        )
    if controller["kind"] == "kinematic" and vehicle["model"] != "infante":
        raise ConfigError(
            f"controller.kind = 'kinematic': the kinematic controller commands u and r directly and "
            f"drives vehicle.model = 'infante' only, not {vehicle['model']!r}; use kind = 'dynamic' or 'robust'",
            key="controller.kind",
        )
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


class Built(NamedTuple):
    """The :mod:`auvpath._core` objects of a scenario (fresh on every build)."""

    #: The simulated plant: ``Infante``, ``InfanteRich`` (``vehicle.model =
    #: "infante_rich"``) or, in 3-D, ``DoPanPlant`` (the vehicle with its
    #: saturation and ``[disturbance]``).
    plant: _core.Infante | _core.InfanteRich | _core.DoPanPlant
    path: _core.Path | _core.Path3
    controller: (
        _core.KinematicController
        | _core.DynamicController
        | _core.RobustController
        | _core.FuzzyController
        | _core.FsmcController
    )
    #: (x, y, psi, u, v, r); in 3-D (x, y, z, theta, psi, u, v, w, q, r)
    initial: tuple[float, ...]
    #: The controller's own model ([controller.model] and [controller.model_error]
    #: applied to the plant's parameters): an ``Infante``, or a ``DoPan`` in 3-D
    #: (the FSMC's nominal model; the fuzzy controller's inertia scale for
    #: ``units = "acceleration"``).
    model: _core.Infante | _core.DoPan


def _model(params: Mapping[str, Any], prefix: str, rename: Mapping[str, str] | None = None) -> _core.Infante:
    try:
        return _core.Infante(**{name: params[name] for name in _core.Infante.PARAMETER_NAMES})
    except ConfigError as e:
        raise _requalify(e, prefix, rename) from None


def _controller_params(data: Mapping[str, Any]) -> dict[str, float]:
    """The controller model's 13 parameters: given, defaulted from the plant,
    or the plant's times (1 + e) for those in ``[controller.model_error]``."""
    ctrl, vehicle = data["controller"], data["vehicle"]
    errors = ctrl["model_error"]
    return {
        name: vehicle[name] * (1.0 + errors[name]) if name in errors else ctrl["model"][name]
        for name in _core.Infante.PARAMETER_NAMES
    }


def _plant(section: Mapping[str, Any]) -> _core.Infante | _core.InfanteRich:
    base = _model(section, "vehicle")
    if section["model"] != "infante_rich":
        return base
    try:
        return _core.InfanteRich(
            base, munk=section["munk"], N_rr=section["N_rr"], surge_coriolis=section["surge_coriolis"]
        )
    except ConfigError as e:
        raise _requalify(e, "vehicle") from None


def _q_bounds(ctrl: Mapping[str, Any], model: _core.Infante) -> dict[str, tuple[str, list[float]]]:
    """q name -> (the key that gave its bounds, [lo, hi]); ``qi_rel = [a, b]``
    is [q_model (1 + a), q_model (1 + b)] sorted."""
    values = {"q1": model.q1, "q2": model.q2, "q3": model.q3}
    out = {}
    for q in _Q_NAMES:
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


def _robust_kwargs(ctrl: Mapping[str, Any], model: _core.Infante) -> tuple[dict[str, Any], dict[str, str]]:
    """Keyword arguments of ``RobustController`` and the renames of the core's
    bare field names to the scenario keys that produced them."""
    rename = {}
    kwargs: dict[str, Any] = {}
    for q, (key, bounds) in _q_bounds(ctrl, model).items():
        kwargs[q] = bounds
        rename[q] = f"controller.{key}"
    for key in ("lambda_p", "lambda_d", "variant", "q3_rule", "switching", "dwell_time", "hysteresis"):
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


def _warn(message: str) -> None:
    """An AuvPathWarning attributed to the first caller outside this package."""
    package = os.path.dirname(os.path.abspath(__file__))
    frame = sys._getframe(0)
    level = 1
    while frame.f_back is not None and os.path.abspath(frame.f_code.co_filename).startswith(package):
        frame = frame.f_back
        level += 1
    warnings.warn(message, AuvPathWarning, stacklevel=level)


def _warn_unbracketed(ctrl: Mapping[str, Any], model: _core.Infante) -> None:
    """Warn for switching bounds that do not contain the controller model's own q."""
    if ctrl["kind"] != "robust":
        return
    values = {"q1": model.q1, "q2": model.q2, "q3": model.q3}
    meaning = {"q1": "Y_v/m_v", "q2": "Y_v|v|/m_v", "q3": "m_ur/m_v"}
    for q, (key, (lo, hi)) in _q_bounds(ctrl, model).items():
        if not lo <= values[q] <= hi:
            given = f"{ctrl[key]} -> [{lo:.6g}, {hi:.6g}]" if key.endswith("_rel") else f"[{lo:g}, {hi:g}]"
            _warn(
                f"controller.{key} = {given} does not contain the controller model's {q} = "
                f"{values[q]:.6g} ({meaning[q]}); the switching law assumes bounds that bracket the "
                f"true {q} (a typo?)"
            )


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


_CONTROLLER_CLASSES: dict[str, Callable[..., Any]] = {
    "kinematic": _core.KinematicController,
    "dynamic": _core.DynamicController,
    "robust": _core.RobustController,
}


def _build3(data: Mapping[str, Any]) -> Built:
    vehicle = _scenario3d.build_vehicle(data["vehicle"])
    disturbance = _scenario3d.build_disturbance(data["disturbance"])
    plant = _core.DoPanPlant(vehicle, disturbance)
    model = _scenario3d.build_model(data)
    path = _scenario3d.build_path(data["path"])
    controller = _scenario3d.build_controller(data, path, model)
    return Built(plant, path, controller, _scenario3d.build_initial(data["initial"]), model)


def _build(data: Mapping[str, Any]) -> Built:
    if data["vehicle"]["model"] == _scenario3d.VEHICLE_MODEL:
        return _build3(data)
    plant = _plant(data["vehicle"])
    ctrl = data["controller"]
    stated = {name: f"controller.model_error.{name}" for name in ctrl["model_error"]}
    model = _model(_controller_params(data), "controller.model", stated)
    path = _build_path(data["path"])
    init = data["initial"]
    kwargs: dict[str, Any] = {k: ctrl[k] for k in _CONTROLLER_GAINS[ctrl["kind"]]}
    rename = {"mu0": "initial.mu"}
    if ctrl["kind"] == "robust":
        options, more = _robust_kwargs(ctrl, model)
        kwargs.update(options)
        rename.update(more)
    try:
        controller = _CONTROLLER_CLASSES[ctrl["kind"]](model, path, mu0=init["mu"], **kwargs)
    except ConfigError as e:
        raise _requalify(_explain_bounds(e, kwargs, model), "controller", rename) from None
    state = (init["x"], init["y"], init["psi"], init["u"], init["v"], init["r"])
    return Built(plant, path, controller, state, model)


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


#: Controller keys that replace each other in overrides.
_ALTERNATIVES = {**{q: f"{q}_rel" for q in _Q_NAMES}, **{f"{q}_rel": q for q in _Q_NAMES}}
#: The key of a section that selects which other keys it accepts.
_DISCRIMINATORS = {"path": "kind", "controller": "kind", "vehicle": "model", "disturbance": "kind"}


def _kind_keys(section: str, kind: Any) -> tuple[str, ...] | None:
    if section == "path" and kind in _PATH_KEYS:
        return ("kind", *_PATH_KEYS[kind])
    if section == "path" and kind in _scenario3d.PATH_KEYS:
        return ("kind", *_scenario3d.PATH_KEYS[kind])
    if section == "controller" and kind in _CONTROLLER_GAINS:
        return ("kind", *_controller_keys(kind))
    if section == "controller" and kind in _scenario3d.CONTROLLER_KINDS:
        return ("kind", *_scenario3d.controller_keys(kind))
    if section == "disturbance" and kind in _scenario3d.DISTURBANCE_KEYS:
        return ("kind", *_scenario3d.DISTURBANCE_KEYS[kind])
    if section == "vehicle" and kind == _scenario3d.VEHICLE_MODEL:
        return ("model", *_core.DoPan.PARAMETER_NAMES)
    if section == "vehicle" and kind in _VEHICLE_MODELS:
        rich = _RICH_KEYS if kind == "infante_rich" else ()
        return ("model", *_core.Infante.PARAMETER_NAMES, *rich)
    return None


def _merge(base: Mapping[str, Any], over: Mapping[str, Any], section: str = "") -> dict[str, Any]:
    """``base`` updated by ``over``: tables merge, other values replace.

    When ``over`` changes the ``kind`` of ``path`` or ``controller`` (or the
    ``model`` of ``vehicle``), the keys of ``base`` the new kind does not
    accept are dropped (keys given in ``over`` itself are kept, and rejected
    by validation if wrong).
    """
    out = copy.deepcopy(dict(base))
    selector = _DISCRIMINATORS.get(section)
    if selector is not None and selector in over and over[selector] != out.get(selector):
        keep = _kind_keys(section, over[selector])
        if keep is not None:
            out = {k: v for k, v in out.items() if k in keep}
    if section == "controller":
        # q_i and q_i_rel are alternatives: the one given in `over` replaces the other
        for key in over:
            other = _ALTERNATIVES.get(key)
            if other is not None and other not in over:
                out.pop(other, None)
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
        built = _build(data)  # the Rust constructors validate the ranges
        if data["vehicle"]["model"] != _scenario3d.VEHICLE_MODEL:
            _check_moving(data["initial"])
            _warn_unbracketed(data["controller"], built.model)  # type: ignore[arg-type]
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
    def dimension(self) -> int:
        """3 for the 3-D vehicle (``vehicle.model = "do_pan"``), else 2."""
        return 3 if self._data["vehicle"]["model"] == _scenario3d.VEHICLE_MODEL else 2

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
        ``controller.u_d``). Changing ``path.kind``, ``controller.kind`` or
        ``vehicle.model`` drops the given keys the new kind does not use;
        giving ``controller.q1_rel`` drops a given ``controller.q1`` (and
        vice versa, likewise for q2, q3).

        Raises
        ------
        ConfigError
            If the result is not a valid scenario.
        """
        changes = _nest({**(overrides or {}), **dotted})
        return Scenario(_merge(self._raw, changes), source=self._source)

    def parameter_groups(self, of: str = "vehicle") -> dict[str, list[float]]:
        """The parameter groups q, p, d (see :data:`PARAMETER_GROUPS`) of a model.

        Parameters
        ----------
        of:
            ``"vehicle"``: the plant's Infante parameters (the true values the
            robust controller's estimates are compared with; for the richer
            plant, those of its modelled part); ``"controller"``: the
            controller's own model (the initial estimates p-hat(0), d-hat(0)).

        Returns
        -------
        dict
            ``{"q": [q1, q2, q3], "p": [7 values], "d": [m_u, X_uu, X_vv]}``,
            computed by the core (:meth:`auvpath.RobustController.p_of`, ``d_of``).
        """
        if self.dimension == 3:
            raise ValueError("parameter_groups: the q, p, d groups belong to the 2-D Infante model")
        if of == "vehicle":
            model = _model(self._data["vehicle"], "vehicle")
        elif of == "controller":
            built = _build(self._data).model
            assert isinstance(built, _core.Infante)  # a 2-D scenario
            model = built
        else:
            raise ValueError(f"of = {of!r}: expected 'vehicle' or 'controller'")
        return {
            "q": [model.q1, model.q2, model.q3],
            "p": list(_core.RobustController.p_of(model)),
            "d": list(_core.RobustController.d_of(model)),
        }

    def build(self) -> Built:
        """Fresh :mod:`auvpath._core` objects: plant, path, controller, initial
        state and the controller's model.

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
        kind = d["controller"]["kind"] + (f" ({d['controller']['config']})" if self.dimension == 3 else "")
        return (
            f"<Scenario {self.name!r}: {kind} controller, {d['path']['kind']} path, "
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
