"""Run a scenario: validate, build the core objects, simulate in Rust (2-D or 3-D)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from auvpath import _core
from auvpath.errors import ConfigError
from auvpath.results import Result
from auvpath.scenario import DEFAULT_SCENARIO, Scenario, load_scenario
from auvpath.scenario.build import Built, requalify
from auvpath.scenario.schema import is_steered3

__all__ = ["simulate"]


def _optional(sc: Scenario, key: str) -> Any:
    try:
        return sc[key]
    except KeyError:
        return None


def _sensors_and_faults(sc: Scenario) -> dict[str, Any]:
    """The ``sensors``, ``outages`` and ``faults`` keywords of both realistic
    loops (SPEC section 13) from ``[sensors]`` and ``[faults]``."""
    out: dict[str, Any] = {}
    sensors = _optional(sc, "sensors")
    if sensors is not None:
        out["sensors"] = (sensors["noise"], sensors["latency"], sensors["dropout"])
        if sensors.get("outages"):
            out["outages"] = [list(w) for w in sensors["outages"]]
    faults = _optional(sc, "faults")
    if faults is not None:
        out["faults"] = (faults["timeout"], faults["gap_limit"], faults["safe_command"])
    return out


def realistic_options(sc: Scenario) -> dict[str, Any]:
    """The realistic keywords of ``_core.simulate_2d`` (SPEC section 13): actuator
    limits from ``[vehicle]``, ``[sensors]``, ``[faults]`` and the seed; none when
    the scenario has none of them (the plain loop, bit for bit as before)."""
    vehicle = sc["vehicle"]
    keys = ("F_max", "Gamma_max", "F_rate_max", "Gamma_rate_max")
    given = [vehicle.get(k) for k in keys]
    out: dict[str, Any] = {}
    if any(v is not None for v in given):
        out["limits"] = [math.inf if v is None else v for v in given]
    out.update(_sensors_and_faults(sc))
    if out:
        out["seed"] = sc["simulation"]["seed"]
    return out


def realistic_options_3d(sc: Scenario) -> dict[str, Any]:
    """The keywords of ``_core.simulate_3d_realistic`` (SPEC section 13): ``[sensors]``,
    ``[faults]`` and the seed; none when the scenario has neither (the plain
    ``_core.simulate_3d``, bit for bit as before)."""
    out = _sensors_and_faults(sc)
    if out:
        out["seed"] = sc["simulation"]["seed"]
    return out


def autopilot_arg(sc: Scenario) -> tuple[float, ...] | None:
    """The ``autopilot`` argument of ``_core.simulate_steered``: (z_d, k_z, k_zi,
    theta_max, k_theta, k_q), or None when ``autopilot.enabled = false``."""
    ap = sc["autopilot"]
    if not ap["enabled"]:
        return None
    return tuple(ap[k] for k in ("depth", "k_z", "k_zi", "theta_max", "k_theta", "k_q"))


def steered_options(sc: Scenario, built: Any = None) -> dict[str, Any]:
    """The keywords of ``_core.simulate_steered`` / ``simulate_steered3`` (the plant, the
    depth autopilot of a 2-D controller and, with ``[actuators]``, the dynamics and initial
    positions of ``built``). A 3-D controller holds the depth itself: no autopilot."""
    out: dict[str, Any] = {"plant": sc["vehicle.plant"]}
    if not is_steered3(sc.to_dict()):
        out["autopilot"] = autopilot_arg(sc)
    if built is not None and built.dynamics is not None:
        out.update(dynamics=built.dynamics, actuators=built.actuators)
    return out


def is_steered(sc: Scenario) -> bool:
    """A 6-DOF scenario whose controller is a path-following law (2-D or 3-D, not open loop)."""
    return sc.dimension == 6 and sc["controller.kind"] != "open_loop"


def _steered(sc: Scenario, built: Any) -> Result:
    sim = sc["simulation"]
    try:
        run = _core.simulate_steered3 if is_steered3(sc.to_dict()) else _core.simulate_steered
        output = run(
            built.plant,
            built.controller,
            built.initial,
            sim["dt"],
            sim["duration"],
            sim["substeps"],
            **steered_options(sc, built),
        )
    except ConfigError as e:
        raise requalify(e, "simulation") from None
    return Result.from_core(output, scenario=sc)


def simulate(scenario: str | Path | Mapping[str, Any] | Scenario = DEFAULT_SCENARIO, /, **overrides: Any) -> Result:
    """Simulate a scenario with the Rust core (GIL released for the whole run).

    Parameters
    ----------
    scenario:
        A :class:`~auvpath.Scenario`, a TOML path, a bundled scenario name or a
        dict (see :func:`~auvpath.load_scenario`). Default: ``"ls07_fig3_6"``.
    **overrides:
        Changes applied first, dotted or nested:
        ``simulate("ls07_fig3_6", **{"controller.k1": 2.0})``,
        ``simulate("ls07_fig3_6", simulation={"duration": 20.0})``.

    Returns
    -------
    Result
        The time series (``round(duration/dt) + 1`` samples for a complete
        run): those of ``_core.simulate_2d``, or for a 3-D scenario
        (``vehicle.model = "do_pan"``) of ``_core.simulate_3d``, for a 6-DOF
        open-loop scenario (``vehicle.model = "remus100"``) of ``_core.simulate_6dof``, for the
        REMUS 100 steered by a 2-D controller (``controller.kind`` = ``"dynamic"``,
        ``"robust"``, ``"los"``) of ``_core.simulate_steered``. A run that
        fails (non-finite state or estimate, vanishing speed or denominator,
        irregular path, pitch beyond the limit) is **not** an exception: ``result.ok``
        is ``False`` and ``result.status`` / ``result.message`` say why; the
        samples up to the failure are kept.

    Raises
    ------
    ConfigError
        The scenario or an override is invalid.
    """
    sc = load_scenario(scenario, **overrides)
    return run_built(sc, sc.build())


def run_built(sc: Scenario, built: Built, options: Mapping[str, Any] | None = None) -> Result:
    """One run of a validated scenario ``sc`` already built (``sc.build()``).

    The one dispatch from a scenario to the core's loops, shared by
    `simulate` and the sweep's runs that do not go through the batch kernel:
    2-D (ideal or realistic, ``options`` = `realistic_options` by default,
    in the scenario's current), 3-D, 6-DOF, 6-DOF with actuator dynamics, and
    the REMUS 100 steered by a 2-D controller.
    """
    sim = sc["simulation"]
    if is_steered(sc):  # the REMUS 100 under a 2-D or a 3-D controller
        return _steered(sc, built)
    try:
        if built.dynamics is not None:  # a 6-DOF run with [actuators]
            output = _core.simulate_6dof_actuated(
                built.plant,  # type: ignore[arg-type]
                built.dynamics,
                built.controller,  # type: ignore[arg-type]
                built.initial,
                built.actuators,  # type: ignore[arg-type]
                sim["dt"],
                sim["duration"],
                sim["substeps"],
            )
            return Result.from_core(output, scenario=sc)
        run: Any = {2: _core.simulate_2d, 3: _core.simulate_3d, 6: _core.simulate_6dof}[sc.dimension]
        extra: dict[str, Any] = {}
        if sc.dimension == 2:
            extra = dict(realistic_options(sc) if options is None else options)
            extra["current"] = built.current
        elif sc.dimension == 3:
            extra = dict(realistic_options_3d(sc) if options is None else options)
            if extra:  # [sensors] or [faults]: the realistic 3-D loop
                run = _core.simulate_3d_realistic
        output = run(
            built.plant,  # type: ignore[arg-type]
            built.controller,  # type: ignore[arg-type]
            built.initial,
            sim["dt"],
            sim["duration"],
            sim["substeps"],
            **extra,
        )
    except ConfigError as e:
        raise requalify(e, "simulation") from None
    return Result.from_core(output, scenario=sc)
