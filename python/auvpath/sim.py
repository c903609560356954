"""Run a scenario: validate, build the core objects, simulate in Rust (2-D or 3-D)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from auvpath import _core
from auvpath.errors import ConfigError
from auvpath.results import Result
from auvpath.scenario import DEFAULT_SCENARIO, Scenario, load_scenario
from auvpath.scenario.build import requalify

__all__ = ["simulate"]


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
        (``vehicle.model = "do_pan"``) of ``_core.simulate_3d``. A run that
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
    built = sc.build()
    sim = sc["simulation"]
    try:
        if sc.dimension == 3:
            output = _core.simulate_3d(
                built.plant,  # type: ignore[arg-type]
                built.controller,  # type: ignore[arg-type]
                built.initial,
                sim["dt"],
                sim["duration"],
                sim["substeps"],
            )
        else:
            output = _core.simulate_2d(
                built.plant,  # type: ignore[arg-type]
                built.controller,  # type: ignore[arg-type]
                built.initial,
                sim["dt"],
                sim["duration"],
                sim["substeps"],
                current=built.current,
            )
    except ConfigError as e:
        raise requalify(e, "simulation") from None
    return Result.from_core(output, scenario=sc)
