"""Scenarios: load a TOML file, a bundled name or a dict; validate it against
the schema; build the core objects.

The format is :mod:`auvpath.scenario.schema` (its JSON Schema:
:func:`auvpath.scenario_schema`; the documentation's "Scenario format" page
is generated from it). Every rejection is a :class:`~auvpath.errors.ConfigError`
whose ``key`` is the dotted key of the first problem (``"controller.psi_a"``),
whose message names every problem with its key and the allowed type or range,
and whose ``errors`` lists them one by one. Validation has two passes: the
schema (every key, type, shape and the format's own rules, all problems at
once), then the core constructors (the ranges of the physics, one problem per
constructor), so a :class:`Scenario` that exists is one
:func:`auvpath.simulate` can run.

The validated, defaults-filled configuration (:meth:`Scenario.to_dict`) is
itself a valid scenario: loading it again gives an equal :class:`Scenario`.
"""

from __future__ import annotations

import copy
import functools
import re
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter, ValidationError

from auvpath import _core
from auvpath.errors import ConfigError
from auvpath.scenario import schema
from auvpath.scenario.build import Built, build, warn_unbracketed
from auvpath.scenario.build import _infante as _model
from auvpath.scenario.fields import show
from auvpath.scenario.issues import combine, problems

__all__ = ["DEFAULT_SCENARIO", "Scenario", "bundled_scenarios", "load_scenario", "scenario_path", "validate"]

#: The scenario run when none is named: LS07 Fig. 3-6.
DEFAULT_SCENARIO = "ls07_fig3_6"


@functools.cache
def _adapter() -> TypeAdapter[Any]:
    """The validator of the whole format (built on first use, not at import)."""
    return TypeAdapter(schema.Scenario)


def _vehicle_file(config: Mapping[str, Any], base: Path) -> tuple[dict[str, Any], Path | None]:
    """``config`` with ``vehicle.file`` read: the file's table (the keys of
    ``[vehicle]`` at its top level) under the scenario's own ``[vehicle]``
    keys, ``file`` removed; the file's path (None without one). ``model``
    defaults to ``"custom"`` in a vehicle file."""
    out = dict(config)
    vehicle = out.get("vehicle")
    if not isinstance(vehicle, Mapping) or "file" not in vehicle:
        return out, None
    name = vehicle["file"]
    if not isinstance(name, str):
        raise ConfigError(
            f"vehicle.file = {show(name)}: wrong type {type(name).__name__}, expected a string (a path)",
            key="vehicle.file",
        )
    path = Path(name) if Path(name).is_absolute() else base / name
    try:
        with path.open("rb") as f:
            table = tomllib.load(f)
    except OSError:
        raise ConfigError(
            f"vehicle.file = {name!r}: vehicle file not found ({path}; relative to the scenario file's directory)",
            key="vehicle.file",
        ) from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"vehicle.file = {name!r}: invalid TOML: {e}", key="vehicle.file") from None
    if "file" in table:
        raise ConfigError(
            f"vehicle.file = {name!r}: a vehicle file cannot name another file (key 'file')", key="vehicle.file"
        )
    table.setdefault("model", "custom")
    out["vehicle"] = _merge(table, {k: v for k, v in vehicle.items() if k != "file"})
    return out, path


def _noted(error: ConfigError, path: Path, inline: Mapping[str, Any]) -> ConfigError:
    """``error`` with the vehicle file named after each problem of a
    ``vehicle.`` key the file gave (not one the scenario gave itself)."""

    def from_file(key: str | None) -> bool:
        if not key or not key.startswith("vehicle."):
            return False
        return re.split(r"[.\[]", key[len("vehicle.") :])[0] not in inline

    return combine(
        [(e.key, f"{e.message} (vehicle file {path})" if from_file(e.key) else e.message) for e in error.errors]
    )


def _inline(config: Mapping[str, Any]) -> Mapping[str, Any]:
    vehicle = config.get("vehicle")
    return vehicle if isinstance(vehicle, Mapping) else {}


def _base_dir(source: str | None) -> Path:
    """The directory a scenario's relative paths start from."""
    if source is None:
        return Path.cwd()
    if source.startswith("bundled:"):
        return Path(str(_scenario_dir()))
    return Path(source).parent


def validate(config: Any, default_name: str = "scenario", *, base: Path | None = None) -> dict[str, Any]:
    """The normalised, defaults-filled configuration of ``config`` (no core
    object built). ``vehicle.file`` is read relative to ``base`` (default:
    the working directory) and its keys inlined.

    Raises
    ------
    ConfigError
        Every problem the schema finds.
    """
    if not isinstance(config, Mapping):
        raise ConfigError(
            f"scenario = {show(config)}: wrong type {type(config).__name__}, expected a table", key="scenario"
        )
    raw, path = _vehicle_file(config, Path.cwd() if base is None else base)
    try:
        return _validate(raw, default_name)
    except ConfigError as e:
        raise (e if path is None else _noted(e, path, _inline(config))) from None


def _validate(raw: dict[str, Any], default_name: str) -> dict[str, Any]:
    raw.setdefault("name", default_name)
    try:
        model = _adapter().validate_python(raw)
    except ValidationError as e:
        raise combine(problems(e)) from None
    return model.model_dump(exclude_none=True)  # type: ignore[no-any-return]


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
_ALTERNATIVES = {**{q: f"{q}_rel" for q in schema.Q_NAMES}, **{f"{q}_rel": q for q in schema.Q_NAMES}}
#: The key of a section that selects which other keys it accepts.
_DISCRIMINATORS = {"path": "kind", "controller": "kind", "vehicle": "model", "disturbance": "kind"}


def _kind_keys(section: str, kind: Any) -> tuple[str, ...] | None:
    """The keys a section accepts when its selector is ``kind`` (from the schema)."""
    models: tuple[type[schema.Section], ...] = ()
    if section == "path":
        found = {**schema.PATHS_2D, **schema.PATHS_3D}.get(kind)
        models = (found,) if found else ()
    elif section == "controller":
        if kind in schema.CONTROLLERS_2D:
            models = (schema.CONTROLLERS_2D[kind],)
        else:
            models = tuple(m for key, m in schema.CONTROLLERS_3D.items() if key.split("/")[0] == kind)
    elif section == "disturbance":
        found = schema.DISTURBANCES.get(kind)
        models = (found,) if found else ()
    elif section == "vehicle":
        found = schema.TAGGED.get(f"=vehicle:{kind}")
        models = (found,) if found else ()
    if not models:
        return None
    return tuple(dict.fromkeys(k for m in models for k in m.allowed_keys()))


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
        base = _base_dir(source)
        data = validate(config, default_name, base=base)
        raw = copy.deepcopy(dict(config))
        try:
            built = build(data)  # the Rust constructors validate the ranges
        except ConfigError as e:
            _, path = _vehicle_file(config, base)
            raise (e if path is None else _noted(e, path, _inline(config))) from None
        if data["vehicle"]["model"] not in (schema.VEHICLE_3D, *schema.VEHICLES_6DOF):
            warn_unbracketed(data["controller"], built.model)  # type: ignore[arg-type]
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
        """6 for a 6-DOF vehicle (``vehicle.model = "remus100"``), 3 for the 5-DOF vehicle
        (``"do_pan"``), else 2."""
        model = self._data["vehicle"]["model"]
        return 6 if model in schema.VEHICLES_6DOF else 3 if model == schema.VEHICLE_3D else 2

    def controller_config(self) -> str | None:
        """What configures a 3-D controller: ``controller.config`` of the fuzzy and FSMC
        controllers, ``controller.guidance`` of the LOS controller; ``None`` in 2-D."""
        if self.dimension != 3:
            return None
        ctrl = self._data["controller"]
        return str(ctrl["guidance"] if ctrl["kind"] == "los" else ctrl["config"])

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
        if self.dimension != 2:
            raise ValueError("parameter_groups: the q, p, d groups belong to the 2-D Infante model")
        if of == "vehicle":
            model = _model(self._data["vehicle"], "vehicle")
        elif of == "controller":
            built = build(self._data).model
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
        return build(self._data)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        d = self._data
        sim = d["simulation"]
        if self.dimension == 6:
            return (
                f"<Scenario {self.name!r}: {d['vehicle']['model']} open loop, "
                f"{sim['duration']:g} s at dt = {sim['dt']:g} s>"
            )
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
