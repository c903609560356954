"""The scenario format, declared once: pydantic v2 models, one per section.

Every key, its type, its default and the ranges only the format has are
declared here; every default and preset comes from the core
(:func:`auvpath._core.presets`), so no number is written twice. The Rust
constructors check the ranges of the physics (gains > 0, ψ_a ∈ (0, π/2),
q3 < 1, projection intervals containing the initial estimates, …): one source
of truth, for firmware as for Python (:mod:`auvpath.scenario.build` reports
their errors under the scenario keys).

Sections are selected by a discriminator: the whole scenario by
``vehicle.model`` (``"do_pan"``: 3-D, else 2-D), ``[vehicle]`` by ``model``,
``[path]``, ``[controller]`` and ``[disturbance]`` by ``kind`` (a 3-D
controller by ``kind`` and ``config``). A new controller, path or
disturbance is one model and one entry in its union (:func:`tagged`); a new
section is one field of :class:`Scenario2D` / :class:`Scenario3D`.

Cross-field rules are validators of the section they belong to (``q_i`` or
``q_i_rel``, the projection keys, ``t_f`` only with filtered rates, a
parameter in ``[controller.model]`` or ``[controller.model_error]``, the
kinematic controller only on the Infante plant, ``duration >= dt``); the
cross-section defaults (``[controller.model]`` from ``[vehicle]``,
``initial.u`` from ``controller.u_d``) are filled by the scenario's validator.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Annotated, Any, ClassVar, Literal, Union, get_args

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    Tag,
    WithJsonSchema,
    create_model,
    model_validator,
)
from pydantic.json_schema import SkipJsonSchema

from auvpath import _core
from auvpath.scenario.fields import (
    Boolean,
    Coefficients,
    Interval,
    Number,
    NumberOrNumbers,
    Numbers,
    Point2,
    Point3,
    Points2,
    Points3,
    String,
    choice,
    fail,
    finite,
    integer,
    intervals,
    matrix,
    number,
    rows,
    show,
    vector,
    windows,
)

#: The core's defaults and presets (see :func:`auvpath._core.presets`).
PRESETS: dict[str, dict[str, Any]] = _core.presets()
_VEHICLES = PRESETS["vehicle"]
_CONTROLLERS = PRESETS["controller"]
_LS07 = _CONTROLLERS["ls07"]
_ROBUST = _CONTROLLERS["robust"]
_LOS = _CONTROLLERS["los"]
_LOS3 = _CONTROLLERS["los3"]

#: The vehicle model of the 3-D scenarios.
VEHICLE_3D = "do_pan"
#: The 6-DOF vehicle models (open-loop runs).
VEHICLES_6DOF = ("remus100", "custom")
INFANTE_KEYS: tuple[str, ...] = tuple(_core.Infante.PARAMETER_NAMES)
DO_PAN_KEYS: tuple[str, ...] = tuple(_core.DoPan.PARAMETER_NAMES)
#: The terms of the richer plant besides the Infante parameters.
RICH_KEYS = ("munk", "N_rr", "surge_coriolis")
Q_NAMES = ("q1", "q2", "q3")


class Section(BaseModel):
    """A table of the scenario: unknown keys rejected, values normalised."""

    # defer_build: the validators are built on the first validation, not at import
    model_config = ConfigDict(extra="forbid", protected_namespaces=(), validate_default=False, defer_build=True)

    #: Appended to "unknown key" ("for a line path").
    what: ClassVar[str] = ""
    #: The section's name in "missing; required for a {noun}" messages.
    noun: ClassVar[str] = ""

    @classmethod
    def allowed_keys(cls) -> tuple[str, ...]:
        return tuple(cls.model_fields)

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        """The message (after the key) for a key this section does not have."""
        return f": unknown key{cls.what}; allowed keys: {', '.join(cls.allowed_keys())}"

    @classmethod
    def missing_key(cls, key: str) -> str:
        """The message (after the key) for a required key that is absent."""
        keys = [k for k in cls.allowed_keys() if k != "kind"]
        return f": missing; required for a {cls.noun} (keys: {', '.join(keys)})"


def selected(model: type[BaseModel], selector: str) -> str:
    """The value of the selector (``kind``, ``config``) a union member is for."""
    return str(get_args(model.model_fields[selector].annotation)[0])


def _field(default: Any, description: str) -> Any:
    return Field(default, description=description)


# ------------------------------------------------------------------ tagged unions


def tagged(
    section: str,
    selector: str,
    members: Mapping[str, Any],
    *,
    default: str | None = None,
    elsewhere: Callable[[str], str | None] = lambda kind: None,
    tag: Callable[[Mapping[str, Any], str], str | None] | None = None,
    tag_error: Callable[[Mapping[str, Any], str], Exception] | None = None,
) -> Any:
    """A union of section models chosen by the key ``selector`` (``kind``,
    ``model``), ``default`` when it is absent.

    The members are tagged ``"=section:kind"`` (the error converter recognises
    the tags in error locations and drops them from the dotted key). A value
    that selects no member goes to a member that only rejects it, with the
    message naming the selector: missing, wrong type, unknown (``elsewhere``
    gives the message for a kind of the other dimension), or, for members
    chosen by more than the selector (``tag`` maps the value to a member's
    name, or None), what ``tag_error`` says.
    """
    allowed = ", ".join(repr(k) for k in dict.fromkeys(m.split("/")[0] for m in members))

    def choose(value: Any) -> str:
        if not isinstance(value, Mapping):
            return f"={section}:!"
        kind = value.get(selector, default)
        if not isinstance(kind, str):
            return f"={section}:!"
        if tag is not None:
            found = tag(value, kind)
            return f"={section}:{found}" if found is not None else f"={section}:!"
        return f"={section}:{kind}" if kind in members else f"={section}:!"

    def reject(value: Any) -> Any:
        if not isinstance(value, Mapping):
            raise fail(f" = {show(value)}: wrong type {type(value).__name__}, expected a table")
        if selector not in value and default is None:
            raise fail(f": missing; required, allowed {allowed}", at=f".{selector}")
        kind = value.get(selector, default)
        if not isinstance(kind, str):
            raise fail(f" = {show(kind)}: wrong type {type(kind).__name__}, expected a string", at=f".{selector}")
        message = elsewhere(kind)
        if message is not None:
            raise fail(f" = {kind!r}: {message}", at=f".{selector}")
        if tag_error is not None and kind in {m.split("/")[0] for m in members}:
            raise tag_error(value, kind)
        raise fail(f" = {kind!r}: unknown, allowed {allowed}", at=f".{selector}")

    options = [Annotated[model, Tag(f"={section}:{name}")] for name, model in members.items()]
    options.append(SkipJsonSchema[Annotated[Any, PlainValidator(reject), Tag(f"={section}:!")]])  # type: ignore[misc]
    for name, model in members.items():
        TAGGED[f"={section}:{name}"] = model
    return Annotated[Union[tuple(options)], Discriminator(choose)]  # noqa: UP007


#: Tag -> section model (for the error converter).
TAGGED: dict[str, type[Section]] = {}


# ------------------------------------------------------------------ vehicle

# Units and roles (SPEC section 1: d_u = -X_uu u^2 - X_vv v^2, d_v = -Y_v u v - Y_vv v|v|,
# d_r = -N_v u v - N_vv v|v| - N_r u r; m_u = m - X_udot, m_v = m - Y_vdot,
# m_r = Iz - N_rdot, m_ur = m - Y_r); values: PARAMETERS.md
_INFANTE_DOC = {
    "m": "mass, kg",
    "Iz": "yaw moment of inertia, kg m^2",
    "X_udot": "added mass in surge, kg (m_u = m - X_udot)",
    "Y_vdot": "added mass in sway, kg (m_v = m - Y_vdot)",
    "N_rdot": "added inertia in yaw, kg m^2 (m_r = Iz - N_rdot)",
    "X_uu": "surge drag coefficient of u^2, kg/m",
    "X_vv": "surge drag coefficient of v^2, kg/m",
    "Y_v": "sway damping coefficient of u v, kg/m",
    "Y_vv": "sway damping coefficient of v|v| (Y_v|v|), kg/m",
    "Y_r": "sway coupling to yaw rate, kg (m_ur = m - Y_r)",
    "N_v": "yaw moment coefficient of u v, kg",
    "N_vv": "yaw moment coefficient of v|v| (N_v|v|), kg",
    "N_r": "yaw damping coefficient of u r, kg m",
}
_DO_PAN_DOC = {
    "GM_L": "longitudinal metacentric height, m (0.1 is a placeholder)",
    "W": "weight, N",
    "tau_u_max": "surge force limit, N",
    "tau_q_max": "pitch moment limit, N m",
    "tau_r_max": "yaw moment limit, N m",
}


def _params(preset: Mapping[str, Any], docs: Mapping[str, str]) -> dict[str, Any]:
    return {
        key: (Boolean if isinstance(value, bool) else Number, _field(value, docs.get(key, "")))
        for key, value in preset.items()
    }


def _limit(what: str) -> Any:
    return _field(None, f"{what} (SPEC section 13), applied plant-side; absent: none")


def _vehicle_file_field() -> Any:
    return _field(
        None,
        "a vehicle file (TOML, the keys of this table at its top level), relative to the scenario "
        "file; read by the loader, the scenario's own keys override it",
    )


class _Vehicle2(Section):
    what = ""
    file: String | None = _vehicle_file_field()
    F_max: number(gt=0.0) | None = _limit("surge force limit |F| <= F_max, N")
    Gamma_max: number(gt=0.0) | None = _limit("yaw torque limit |Gamma| <= Gamma_max, N m")
    F_rate_max: number(gt=0.0) | None = _limit("surge force rate limit, N/s")
    Gamma_rate_max: number(gt=0.0) | None = _limit("yaw torque rate limit, N m/s")

    def limits(self) -> list[float] | None:
        """(F_max, Gamma_max, F_rate_max, Gamma_rate_max) with inf for none, or
        None when no limit is given."""
        values = [self.F_max, self.Gamma_max, self.F_rate_max, self.Gamma_rate_max]
        if all(v is None for v in values):
            return None
        return [math.inf if v is None else float(v) for v in values]

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        if key in RICH_KEYS and key not in cls.model_fields:
            return (
                ": only for the richer plant (model = 'infante_rich'), not model = 'infante'; "
                "set vehicle.model or remove it"
            )
        return super().unknown_key(key, value)


InfanteVehicle = create_model(
    "InfanteVehicle",
    __base__=_Vehicle2,
    __doc__="The Infante AUV (SPEC section 1), the PARAMETERS.md preset; any parameter overridden.",
    model=(Literal["infante"], _field("infante", "vehicle model")),
    **_params(_VEHICLES["infante"], _INFANTE_DOC),
)
_RICH_DOC = {
    "munk": "Munk yaw moment munk*u*v, kg (placeholder)",
    "N_rr": "quadratic yaw damping N_rr*r|r|, kg m^2 (placeholder)",
    "surge_coriolis": "surge Coriolis term m_v v r on/off",
}
InfanteRichVehicle = create_model(
    "InfanteRichVehicle",
    __base__=_Vehicle2,
    __doc__="The Infante model plus unmodelled terms that no controller models (LJ08 section III-D).",
    model=(Literal["infante_rich"], _field(..., "vehicle model")),
    **_params(_VEHICLES["infante_rich"], {**_INFANTE_DOC, **_RICH_DOC}),
)


class _Vehicle3(Section):
    what = " for model = 'do_pan'"
    file: String | None = _vehicle_file_field()


DoPanVehicle = create_model(
    "DoPanVehicle",
    __base__=_Vehicle3,
    __doc__="The 5-DOF Do & Pan AUV of Z21 (SPEC section 7) with its actuator limits; any parameter overridden.",
    model=(Literal["do_pan"], _field(..., "vehicle model: the 3-D vehicle")),
    **_params(_VEHICLES["do_pan"], _DO_PAN_DOC),
)
TAGGED["=vehicle:do_pan"] = DoPanVehicle

Vehicle2 = tagged(
    "vehicle",
    "model",
    {"infante": InfanteVehicle, "infante_rich": InfanteRichVehicle},
    default="infante",
    elsewhere=lambda m: None,
)

# ------------------------------------------------------------------ paths


class _Kinded(Section):
    """A section whose ``kind`` selects its keys (``[path]``, ``[disturbance]``)."""

    #: The section's noun ("path") and the kind's name ("line") in messages.
    section_noun: ClassVar[str] = ""
    noun_kind: ClassVar[str] = ""

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        keys = ", ".join(cls.allowed_keys())
        return f": unknown key for a {cls.noun_kind} {cls.section_noun}; allowed keys: {keys}"

    @classmethod
    def missing_key(cls, key: str) -> str:
        keys = [k for k in cls.allowed_keys() if k != "kind"]
        return f": missing; required for a {cls.noun_kind} {cls.section_noun} (keys: {', '.join(keys)})"


class _Path(_Kinded):
    section_noun = "path"


class LinePath(_Path):
    """Straight line through ``start`` with ``heading``; mu = arc length from ``start``."""

    noun_kind = "line"
    kind: Literal["line"]
    start: Point2 = Field(description="a point [x, y] on the line, m")
    heading: Number = Field(description="direction of travel, rad")


class CirclePath(_Path):
    """Circle; mu = arc length from center + radius (1, 0), counter-clockwise unless ``clockwise``."""

    noun_kind = "circle"
    kind: Literal["circle"]
    center: Point2 = Field(description="[x, y], m")
    radius: Number = Field(description="m (> 0)")
    clockwise: Boolean = _field(False, "direction of travel")


class PolynomialPath(_Path):
    """x(mu) = sum x[i] mu^i, y(mu) = sum y[i] mu^i."""

    noun_kind = "polynomial"
    kind: Literal["polynomial"]
    x: Coefficients = Field(description="coefficients [a0, ..., an] of x(mu)")
    y: Coefficients = Field(description="coefficients [b0, ..., bn] of y(mu)")


class WaypointsPath(_Path):
    """Quintic C4 spline through the waypoints; mu = cumulative chord length."""

    noun_kind = "waypoints"
    kind: Literal["waypoints"]
    points: Points2 = Field(description="waypoints [[x, y], ...], m")


class Line3Path(_Path):
    """3-D straight line; varpi = arc length from ``start``."""

    noun_kind = "line3d"
    kind: Literal["line3d"]
    start: Point3 = Field(description="[x, y, z], m")
    direction: Point3 = Field(description="[dx, dy, dz] (non-zero)")


class HelixPath(_Path):
    """x = cx + R cos(c varpi), y = cy + R sin(c varpi), z = z0 + dz varpi."""

    noun_kind = "helix"
    kind: Literal["helix"]
    radius: Number = Field(description="R, m (> 0)")
    c: Number = Field(description="angular rate per unit varpi (!= 0)")
    z0: Number = Field(description="depth at varpi = 0, m")
    dz: Number = Field(description="depth per unit varpi")
    center: Point2 = _field([0.0, 0.0], "[cx, cy], m")


class Waypoints3Path(_Path):
    """Quintic C4 spline through 3-D waypoints; varpi = cumulative chord length."""

    noun_kind = "waypoints3d"
    kind: Literal["waypoints3d"]
    points: Points3 = Field(description="waypoints [[x, y, z], ...], m")


class Polyline3Path(_Path):
    """Straight legs between 3-D waypoints (MSS's waypoint missions); varpi = arc length. The 3-D
    LOS controller's target moves to the next leg when the vehicle is within ``switch_radius`` of
    the next waypoint (MSS's R_switch) or passes the leg's end."""

    noun_kind = "polyline3d"
    kind: Literal["polyline3d"]
    points: Points3 = Field(description="waypoints [[x, y, z], ...], m (no vertical leg)")
    switch_radius: Number = _field(
        0.0, "R_switch, m, in [0, the shortest leg): the next leg starts inside it (0: at the leg's end)"
    )


PATHS_2D: dict[str, type[_Path]] = {
    "line": LinePath,
    "circle": CirclePath,
    "polynomial": PolynomialPath,
    "waypoints": WaypointsPath,
}
PATHS_3D: dict[str, type[_Path]] = {
    "line3d": Line3Path,
    "helix": HelixPath,
    "waypoints3d": Waypoints3Path,
    "polyline3d": Polyline3Path,
}


def _kinds(kinds: Mapping[str, Any]) -> str:
    return ", ".join(repr(k) for k in kinds)


Path2 = tagged(
    "path",
    "kind",
    PATHS_2D,
    elsewhere=lambda k: (
        f"a 3-D path, for the 3-D vehicle (vehicle.model = 'do_pan'); the 2-D paths are {_kinds(PATHS_2D)}"
        if k in PATHS_3D
        else None
    ),
)
Path3 = tagged(
    "path",
    "kind",
    PATHS_3D,
    elsewhere=lambda k: (
        f"a 2-D path, but vehicle.model = 'do_pan' is the 3-D vehicle; the 3-D paths are {_kinds(PATHS_3D)}"
        if k in PATHS_2D
        else None
    ),
)

# ------------------------------------------------------------------ controller model tables


def _model_tables(name: str, keys: tuple[str, ...], model: str) -> tuple[type[Section], type[Section]]:
    """``[controller.model]`` (the parameters, default: the plant's) and
    ``[controller.model_error]`` (relative errors e > -1 of the plant's)."""
    table = create_model(
        f"{name}Model",
        __base__=Section,
        __doc__="The controller's own model parameters (default: the plant's).",
        model=(choice(model), _field(model, "model of the parameters")),
        **{k: (Number | None, _field(None, "default: the plant's value")) for k in keys},
    )
    errors = create_model(
        f"{name}ModelError",
        __base__=Section,
        __doc__="The controller's parameters as relative errors e of the plant's: value = vehicle value * (1 + e).",
        **{
            k: (
                number(gt=-1.0, note=f" (the controller's value is vehicle.{k} * (1 + e))") | None,
                _field(None, "relative error, > -1"),
            )
            for k in keys
        },
    )
    return table, errors


InfanteModel, InfanteModelError = _model_tables("Infante", INFANTE_KEYS, "infante")
DoPanModel, DoPanModelError = _model_tables("DoPan", DO_PAN_KEYS, "do_pan")


class _Controller(Section):
    """The parts every controller has: its own model, given or as errors."""

    @model_validator(mode="after")
    def _model_or_error(self) -> Any:
        model, errors = self.model, self.model_error  # type: ignore[attr-defined]
        for key in errors.model_fields_set:
            if key in model.model_fields_set:
                raise fail(
                    f": controller.model.{key} is given as well; state the controller's {key} either as a value "
                    f"([controller.model]) or as a relative error of the plant's ([controller.model_error]), not both",
                    at=f".model_error.{key}",
                )
        return self

    def fill_model(self, vehicle: Mapping[str, Any]) -> None:
        """``[controller.model]``: the plant's values where neither a value nor an error is given."""
        model, errors = self.model, self.model_error  # type: ignore[attr-defined]
        for key in type(model).model_fields:
            if key != "model" and getattr(model, key) is None and getattr(errors, key) is None:
                setattr(model, key, vehicle[key])


# ------------------------------------------------------------------ 2-D controllers

_GAIN_DOC = {
    "u_d": "desired surge speed, m/s",
    "k1": "heading-error gain, 1/s",
    "k2": "virtual-target gain, 1/s",
    "k3": "yaw-rate error gain, 1/s",
    "k4": "surge-speed error gain, 1/s",
    "k5": "backstepping coupling, 1/s^2",
    "k_delta": "approach-angle gain, 1/m",
    "psi_a": "approach angle, rad, in (0, pi/2)",
}


def _gain(key: str) -> Any:
    return _field(_LS07[key], f"{_GAIN_DOC[key]} (LS07 Table III)")


class _Controller2(_Controller):
    model: InfanteModel = Field(default_factory=InfanteModel, description="the controller's own model")  # type: ignore[valid-type]
    model_error: InfanteModelError = Field(  # type: ignore[valid-type]
        default_factory=InfanteModelError, description="relative errors of the plant's parameters"
    )

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        kind = selected(cls, "kind")
        gains = [k for k in cls.allowed_keys() if k in _GAIN_DOC]
        if key in _GAIN_DOC:
            return f": not used by the {kind} controller (it uses {', '.join(gains)}); remove it"
        if key in RobustController.model_fields and key not in cls.model_fields:
            return (
                f": an option of the robust controller, not used by the {kind} controller; "
                f"set controller.kind = 'robust' or remove it"
            )
        return super().unknown_key(key, value)


_VELOCITY_DOC = (
    "the kinematic layer's velocity: 'water' (DVL water-track) or 'ground' (DVL bottom-lock / GNSS; "
    "the kinetic layer stays water-relative)"
)


_VELOCITY_DOC_3D = (
    "the kinematic layer's velocity in a current: 'water' (DVL water-track) or 'ground' (the 5-DOF "
    "state's velocity over ground: DVL bottom-lock / GNSS); the kinetic layer stays water-relative"
)


class KinematicController(_Controller2):
    """LS07 Prop. 1: the kinematic (yaw-rate) law; u and r commanded directly."""

    kind: Literal["kinematic"]
    u_d: Number = _gain("u_d")
    k1: Number = _gain("k1")
    k2: Number = _gain("k2")
    k_delta: Number = _gain("k_delta")
    psi_a: Number = _gain("psi_a")
    velocity: choice("water", "ground") = _field("water", _VELOCITY_DOC)


class DynamicController(_Controller2):
    """LS07 Prop. 2: dynamic backstepping, forces (F, Gamma)."""

    kind: Literal["dynamic"] = "dynamic"
    u_d: Number = _gain("u_d")
    k1: Number = _gain("k1")
    k2: Number = _gain("k2")
    k3: Number = _gain("k3")
    k4: Number = _gain("k4")
    k5: Number = _gain("k5")
    k_delta: Number = _gain("k_delta")
    psi_a: Number = _gain("psi_a")
    velocity: choice("water", "ground") = _field("water", _VELOCITY_DOC)


def _q_doc(q: str) -> str:
    return f"switching bounds [lo, hi] of {q} (default {_ROBUST[q]}, LJ08 section IV)"


class RobustController(DynamicController):
    """LJ08 section III-D: the hybrid adaptive/switching controller (SPEC section 6)."""

    kind: Literal["robust"]  # type: ignore[assignment]
    q1: Interval | None = Field(None, description=_q_doc("q1"), json_schema_extra={"default": _ROBUST["q1"]})
    q1_rel: Interval | None = _field(None, "instead of q1: [q1_model (1 + a), q1_model (1 + b)], sorted")
    q2: Interval | None = Field(None, description=_q_doc("q2"), json_schema_extra={"default": _ROBUST["q2"]})
    q2_rel: Interval | None = _field(None, "instead of q2: relative to the controller model's q2")
    q3: Interval | None = Field(None, description=_q_doc("q3"), json_schema_extra={"default": _ROBUST["q3"]})
    q3_rel: Interval | None = _field(None, "instead of q3: relative to the controller model's q3")
    lambda_p: vector(7) = _field(_ROBUST["lambda_p"], "adaptation gains of p-hat: one number or 7 (>= 0)")
    lambda_d: vector(3) = _field(_ROBUST["lambda_d"], "adaptation gains of d-hat: one number or 3 (>= 0)")
    variant: choice("paper", "lyapunov") = _field(_ROBUST["variant"], "'lyapunov' cancels the cross term")
    q3_rule: choice("derived", "lj08_printed") = _field(_ROBUST["q3_rule"], "'lj08_printed': eq. 28 as printed")
    switching: Boolean = _field(_ROBUST["switching"], "false: q-hat fixed at the controller model's q")
    dwell_time: Number = _field(_ROBUST["dwell_time"], "shortest time between two switches of one q-hat, s")
    hysteresis: vector(3) = _field(_ROBUST["hysteresis"], "band on the switching functions: one number or 3")
    projection: Boolean = _field(_ROBUST["projection"], "clamp p-hat, d-hat to intervals")
    anti_windup: Boolean = _field(
        _ROBUST["anti_windup"],
        "freeze p-hat (d-hat) while Gamma (F) is saturated by the vehicle's limits; false: unprotected",
    )
    p_bounds: intervals(7) | None = _field(None, "7 intervals for p-hat, each containing its initial value")
    d_bounds: intervals(3) | None = _field(None, "3 intervals for d-hat")
    projection_margin: number(gt=0.0) | None = _field(
        None, "x > 0: [v/(1+x), v(1+x)] around each initial estimate v, for the bounds not given"
    )

    @model_validator(mode="after")
    def _options(self) -> RobustController:
        for q in Q_NAMES:
            rel = f"{q}_rel"
            if getattr(self, q) is not None and getattr(self, rel) is not None:
                raise fail(
                    f": controller.{q} is given as well; give the bounds of {q} either explicitly ({q} = [lo, hi]) "
                    f"or relative to the controller model ({rel} = [a, b]), not both",
                    at=f".{rel}",
                )
            if getattr(self, rel) is None and getattr(self, q) is None:
                setattr(self, q, list(_ROBUST[q]))
        given = [k for k in ("p_bounds", "d_bounds", "projection_margin") if getattr(self, k) is not None]
        if not self.projection:
            if given:
                raise fail(
                    ": used only with projection = true (projection is off); "
                    "set controller.projection = true or remove it",
                    at=f".{given[0]}",
                )
            return self
        missing = [k for k in ("p_bounds", "d_bounds") if getattr(self, k) is None]
        if missing and self.projection_margin is None:
            raise fail(
                f": missing; projection = true needs {' and '.join(missing)} or projection_margin = x "
                f"(the intervals [v/(1+x), v(1+x)] around the initial estimates)",
                at=".projection_margin",
            )
        if not missing and self.projection_margin is not None:
            raise fail(": unused, p_bounds and d_bounds are both given; remove it", at=".projection_margin")
        return self


def _los(key: str, doc: str) -> Any:
    return _field(_LOS[key], doc)


class LosController(_Controller2):
    """SPEC section 12: line-of-sight guidance (PLOS, ILOS, ALOS; Fossen 2021 ch. 12) at the
    virtual target of SPEC section 3, a feedback-linearising yaw PID on the controller model
    and the surge law of LS07 (F = m_u (-k4 (u - u_d)) + d_u)."""

    kind: Literal["los"]
    guidance: choice("plos", "ilos", "alos") = _los("guidance", "the LOS law")
    form: choice("heading", "course") = _los(
        "form", "PLOS only: 'heading' ignores the sideslip, 'course' subtracts the measured beta"
    )
    lookahead: Number = _los("lookahead", "lookahead distance Delta, m (about 2 vehicle lengths)")
    kappa: Number = _los("kappa", "ILOS integral gain kappa")
    gamma: Number = _los("gamma", "ALOS adaptation gain gamma, 1/m^2 (MSS's gamma is gamma U)")
    beta_max: Number = _los("beta_max", "ALOS bound on |beta-hat|, rad, in (0, pi/2) (20 deg, MSS)")
    k_psi: Number = _los("k_psi", "yaw autopilot heading gain, 1/s^2")
    k_r: Number = _los("k_r", "yaw autopilot yaw-rate gain, 1/s")
    k_i: Number = _los("k_i", "yaw autopilot integral gain, 1/s^3 (>= 0)")
    rate_filter: Number = _los("rate_filter", "time constant of the filtered derivative r_d-dot, s (0: difference)")
    u_d: Number = _los("u_d", "desired surge speed, m/s")
    k4: Number = _los("k4", "surge-speed error gain, 1/s (LS07)")
    k2: Number = _los("k2", "virtual-target gain, 1/s (SPEC section 3)")


CONTROLLERS_2D: dict[str, type[_Controller2]] = {
    "dynamic": DynamicController,
    "kinematic": KinematicController,
    "robust": RobustController,
    "los": LosController,
}

# ------------------------------------------------------------------ 3-D controllers

#: The type and meaning of every 3-D controller key; the defaults are the
#: presets of each configuration (``_core.presets()["controller"]["fuzzy"]``).
_KEYS_3D: dict[str, tuple[Any, str]] = {
    "u_d": (Number, "desired surge speed, m/s"),
    "k1": (Number, "along-track gain, 1/s"),
    "k2": (Number, "pitch-channel gain, 1/s"),
    "k3": (Number, "yaw-channel gain, 1/s"),
    "psi_a": (Number, "approach angle in yaw, rad, in (0, pi/2]"),
    "theta_a": (Number, "approach angle in pitch, rad, in (0, pi/2]"),
    "k_psi": (Number, "approach-angle gain in yaw, 1/m"),
    "k_theta": (Number, "approach-angle gain in pitch, 1/m"),
    "gamma": (Number, "position weight in V1, m^2"),
    "rate_limit": (Number, "bound on the flight-path-rate part of q_d, r_d, rad/s (0: none)"),
    "cos_theta_e": (Boolean, "cos(theta_e) on the y_e cross term (exact cancellation in V1-dot)"),
    "flow_rates": (choice("filtered", "imu"), "alpha-dot, beta-dot filtered or from the IMU"),
    "t_f": (Number, "time constant of the filtered flow-angle rates, s (filtered only)"),
    "pitch_limit": (Number, "|theta| at which the run stops, rad, in (0, pi/2)"),
    **{f"k{i}": (Number, f"kinetic gain of channel {c}") for i, c in zip((4, 5, 6), "uqr", strict=True)},
    **{f"zeta_{a}{c}": (Number, f"adaptation gain zeta_{a} of channel {c}") for c in "uqr" for a in ("xi", "D", "g")},
    "boundary": (vector(3), "tanh boundary layer epsilon per channel u, q, r: one number or 3"),
    "g_max": (Number, "upper bound of the projected g-hat"),
    "dead_zone": (
        vector(3),
        "dead zone delta of the adaptation per channel u, q, r (m/s, rad/s, rad/s; 0: none): one number or 3",
    ),
    "g0": (vector(3), "initial g-hat per channel: one number or 3"),
    "D0": (vector(3), "initial D-hat per channel: one number or 3"),
    "span": (vector(3), "fuzzy input span per channel: one number or 3"),
    "units": (choice("si", "acceleration"), "units of the kinetic gains"),
    **{f"k{i}f": (Number, f"FSMC gain k{i}f") for i in range(1, 7)},
    **{f"zeta_{c}f": (Number, f"FSMC switching gain of channel {c}") for c in "uqr"},
    "t_fd": (Number, "time constant of the FSMC's filtered derivatives, s"),
}
#: The configurations of each 3-D controller kind, as the core publishes them
#: (``practical_si`` is a fuzzy law: the FSMC's config selects only its kinematic layer).
CONFIGS_3D: dict[str, tuple[str, ...]] = {kind: tuple(_CONTROLLERS[kind]) for kind in ("fuzzy", "fsmc")}
#: The configuration of a 3-D controller without ``config``.
DEFAULT_CONFIG_3D = "practical"
#: What each fuzzy configuration's law is (in messages rejecting another configuration's key).
_FUZZY_LAWS = {
    "practical": "the certainty-equivalent law in acceleration units",
    "practical_si": "issue 4's boundary-layer law in SI units, adapting on the whole error",
    "paper": "the law as printed: sign() and an unbounded g-hat",
}


class _Controller3(_Controller):
    model: DoPanModel = Field(default_factory=DoPanModel, description="the controller's own (nominal) model")  # type: ignore[valid-type]
    model_error: DoPanModelError = Field(  # type: ignore[valid-type]
        default_factory=DoPanModelError, description="relative errors of the plant's parameters"
    )

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        kind = selected(cls, "kind")
        config = selected(cls, "config")
        other = "fsmc" if kind == "fuzzy" else "fuzzy"
        users = [c for c, preset in _CONTROLLERS[kind].items() if key in preset]
        if users and key not in cls.model_fields:
            law = f" ({_FUZZY_LAWS[config]})" if kind == "fuzzy" and config in _FUZZY_LAWS else ""
            return (
                f": an option of {' or '.join(f'config = {c!r}' for c in users)}, "
                f"not of config = {config!r}{law}; remove it"
            )
        if any(key in preset for preset in _CONTROLLERS[other].values()) and key not in cls.model_fields:
            return (
                f": a gain of the {other} controller, not used by the {kind} controller; "
                f"set controller.kind = {other!r} or remove it"
            )
        return f": unknown key for the {kind} controller; allowed keys: {', '.join(cls.allowed_keys())}"

    @model_validator(mode="after")
    def _flow_rates(self) -> Any:
        if self.flow_rates == "imu":  # type: ignore[attr-defined]
            if "t_f" in self.model_fields_set:
                raise fail(
                    ": the time constant of the filtered flow-angle rates, unused with flow_rates = 'imu' "
                    "(exact rates from the IMU); remove it",
                    at=".t_f",
                )
            self.t_f = None  # type: ignore[attr-defined]
        return self


def _controller3(kind: str, config: str) -> type[_Controller3]:
    preset = _CONTROLLERS[kind][config]
    law = "Z21's adaptive fuzzy controller (SPEC section 9)" if kind == "fuzzy" else "the fuzzy SMC baseline"
    fields: dict[str, Any] = {
        # a selector has a default only where the discriminator has one (so that
        # exactly one member of the JSON Schema's oneOf matches a document)
        "kind": (Literal[kind], _field(kind if kind == "fuzzy" else ..., "controller kind (default 'fuzzy')")),
        "config": (
            Literal[config],
            _field(
                config if config == DEFAULT_CONFIG_3D else ..., f"the core's preset (default {DEFAULT_CONFIG_3D!r})"
            ),
        ),
    }
    for key, value in preset.items():
        kind_of, doc = _KEYS_3D[key]
        optional = key == "t_f"  # dropped with flow_rates = "imu"
        fields[key] = (kind_of | None if optional else kind_of, _field(value, doc))
    fields["velocity"] = (choice("water", "ground"), _field("water", _VELOCITY_DOC_3D))
    return create_model(  # type: ignore[no-any-return]
        f"{kind.capitalize()}{config.capitalize()}Controller",
        __base__=_Controller3,
        __doc__=f"{law}, config = {config!r}: defaults are the core's preset.",
        **fields,
    )


def _los3(key: str, doc: str) -> Any:
    return _field(_LOS3[key], doc)


class Los3Controller(_Controller):
    """SPEC section 12: 3-D line-of-sight guidance (ALOS, Fossen & Aguiar 2024; ILOS in both
    planes) at the virtual target of SPEC section 8, with feedback-linearising pitch and yaw PIDs
    and a surge law on the controller's nominal model (SPEC section 7 rows); the integrals do not
    advance while their torque saturates. Defaults: ``auv_core::control::Los3Config::DEFAULT``."""

    what = " for the 3-D LOS controller"
    kind: Literal["los"]
    guidance: choice("alos", "ilos") = _los3("guidance", "the 3-D LOS law (PLOS is 2-D only)")
    lookahead_h: Number = _los3("lookahead_h", "horizontal lookahead Delta_h, m (about 3 Do & Pan lengths)")
    lookahead_v: Number = _los3("lookahead_v", "vertical lookahead Delta_v, m")
    gamma_h: Number = _los3("gamma_h", "ALOS adaptation gain gamma_h of beta-hat_c, 1/(m s)")
    gamma_v: Number = _los3("gamma_v", "ALOS adaptation gain gamma_v of alpha-hat_c, 1/(m s)")
    kappa_h: Number = _los3("kappa_h", "ILOS integral gain kappa_h (horizontal)")
    kappa_v: Number = _los3("kappa_v", "ILOS integral gain kappa_v (vertical)")
    projection_bound: Number = _los3(
        "projection_bound",
        "ALOS projection bound M on abs(beta-hat_c), abs(alpha-hat_c), rad, in (0, pi/2) (20 deg, MSS)",
    )
    projection_margin: Number = _los3(
        "projection_margin", "margin epsilon of the projection (M-hat = M + epsilon), rad"
    )
    k_psi: Number = _los3("k_psi", "yaw autopilot heading gain, 1/s^2")
    k_r: Number = _los3("k_r", "yaw autopilot yaw-rate gain, 1/s")
    k_i_psi: Number = _los3("k_i_psi", "yaw autopilot integral gain, 1/s^3 (>= 0)")
    k_theta: Number = _los3("k_theta", "pitch autopilot pitch gain, 1/s^2")
    k_q: Number = _los3("k_q", "pitch autopilot pitch-rate gain, 1/s")
    k_i_theta: Number = _los3("k_i_theta", "pitch autopilot integral gain, 1/s^3 (>= 0)")
    u_d: Number = _los3("u_d", "desired surge speed, m/s (Z21)")
    k_u: Number = _los3("k_u", "surge-speed error gain, 1/s")
    k_s: Number = _los3("k_s", "virtual-target gain, 1/s (Z21's k1, SPEC section 8)")
    rate_filter: Number = _los3(
        "rate_filter", "time constant of the filtered derivatives r_d-dot, q_d-dot, s (0: difference)"
    )
    model: DoPanModel = Field(default_factory=DoPanModel, description="the controller's own (nominal) model")  # type: ignore[valid-type]
    model_error: DoPanModelError = Field(  # type: ignore[valid-type]
        default_factory=DoPanModelError, description="relative errors of the plant's parameters"
    )


#: The key of the 3-D LOS controller in :data:`CONTROLLERS_3D` (``kind/config`` with no
#: config; its tag differs from the 2-D LOS controller's, ``"=controller:los"``).
LOS_3D = "los/"
CONTROLLERS_3D: dict[str, type[_Controller]] = {
    **{f"{kind}/{config}": _controller3(kind, config) for kind, configs in CONFIGS_3D.items() for config in configs},
    LOS_3D: Los3Controller,
}
KINDS_3D = ("fuzzy", "fsmc", "los")


def _config_tag(value: Mapping[str, Any], kind: str) -> str | None:
    if kind == "los":  # no config: one model
        return LOS_3D
    config = value.get("config", DEFAULT_CONFIG_3D)
    key = f"{kind}/{config}"
    return key if key in CONTROLLERS_3D else None


def _config_error(value: Mapping[str, Any], kind: str) -> Exception:
    config = value.get("config")
    if not isinstance(config, str):
        return fail(f" = {show(config)}: wrong type {type(config).__name__}, expected a string", at=".config")
    allowed = ", ".join(repr(c) for c in CONFIGS_3D[kind])
    owners = [k for k, configs in CONFIGS_3D.items() if config in configs]
    if owners:  # practical_si: the fuzzy law's; the FSMC's config selects only its kinematic layer
        return fail(
            f" = {config!r}: a configuration of the {' and '.join(owners)} controller only; the {kind} "
            f"controller's config selects only its kinematic layer: allowed {allowed}",
            at=".config",
        )
    return fail(f" = {config!r}: unknown, allowed {allowed}", at=".config")


Controller2 = tagged(
    "controller",
    "kind",
    CONTROLLERS_2D,
    default="dynamic",
    elsewhere=lambda k: (
        f"a 3-D controller (Z21), for vehicle.model = 'do_pan'; the 2-D controllers are {_kinds(CONTROLLERS_2D)}"
        if k in KINDS_3D and k not in CONTROLLERS_2D
        else None
    ),
)
Controller3 = tagged(
    "controller",
    "kind",
    CONTROLLERS_3D,
    default="fuzzy",
    elsewhere=lambda k: (
        f"a 2-D controller, but vehicle.model = 'do_pan' is the 3-D vehicle; the 3-D controllers are "
        f"{', '.join(repr(k) for k in KINDS_3D)}"
        if k in CONTROLLERS_2D and k not in KINDS_3D
        else None
    ),
    tag=_config_tag,
    tag_error=_config_error,
)

# ------------------------------------------------------------------ disturbance


class _Disturbance(_Kinded):
    section_noun = "disturbance"


class NoDisturbance(_Disturbance):
    """No disturbance."""

    noun_kind = "none"
    kind: Literal["none"] = "none"


class Z21Disturbance(_Disturbance):
    """Z21 eq. 42, applied by the plant."""

    noun_kind = "z21"
    kind: Literal["z21"]
    sudden: Boolean = _field(False, "add the 100-105 s sudden extra")


class CurrentDisturbance(_Disturbance):
    """A constant ocean current."""

    noun_kind = "current"
    kind: Literal["current"]
    velocity: Point3 = Field(description="[vx, vy, vz], inertial NED, m/s")


class SeriesDisturbance(_Disturbance):
    """A time series of the five generalised disturbance forces, linearly interpolated."""

    noun_kind = "series"
    kind: Literal["series"]
    t: Numbers = Field(description="times, s (increasing)")
    values: rows(5) = Field(description="[[tau_du, tau_dv, tau_dw, tau_dq, tau_dr], ...] at each time")


class CurrentSeriesDisturbance(_Disturbance):
    """An ocean current sampled over time, linearly interpolated (held outside the range)."""

    noun_kind = "current_series"
    kind: Literal["current_series"]
    t: Numbers = Field(description="times, s (increasing)")
    velocity: rows(3) = Field(description="[[vx, vy, vz], ...] inertial NED, m/s, at each time")


DISTURBANCES: dict[str, type[_Disturbance]] = {
    "none": NoDisturbance,
    "z21": Z21Disturbance,
    "current": CurrentDisturbance,
    "series": SeriesDisturbance,
    "current_series": CurrentSeriesDisturbance,
}
Disturbance = tagged(
    "disturbance",
    "kind",
    DISTURBANCES,
    elsewhere=lambda k: None,
)


class Current2Disturbance(_Disturbance):
    """A constant ocean current in the plane (SPEC section 13): the plant's u, v stay
    water-relative, the kinematics add the current."""

    noun_kind = "current"
    kind: Literal["current"]
    velocity: Point2 = Field(description="[vx, vy], inertial frame, m/s")


class CurrentSeries2Disturbance(_Disturbance):
    """An ocean current in the plane sampled over time, linearly interpolated (held outside the range)."""

    noun_kind = "current_series"
    kind: Literal["current_series"]
    t: Numbers = Field(description="times, s (increasing)")
    velocity: rows(2) = Field(description="[[vx, vy], ...] inertial frame, m/s, at each time")


#: The 2-D disturbances (members named ``kind/2d``: the 3-D section has its own ``current``).
DISTURBANCES_2D: dict[str, type[_Disturbance]] = {
    "none/2d": NoDisturbance,
    "current/2d": Current2Disturbance,
    "current_series/2d": CurrentSeries2Disturbance,
}
Disturbance2 = tagged(
    "disturbance",
    "kind",
    DISTURBANCES_2D,
    default="none",
    elsewhere=lambda k: (
        "a disturbance of the 3-D plant only (vehicle.model = 'do_pan'); the 2-D disturbances are "
        "'none', 'current', 'current_series'"
        if k in DISTURBANCES
        else None
    ),
    tag=lambda value, kind: f"{kind}/2d" if f"{kind}/2d" in DISTURBANCES_2D else None,
)

# ------------------------------------------------------------------ initial state, simulation


class Initial2(Section):
    """The initial state of a 2-D run."""

    what = " for a 2-D scenario (3-D keys need vehicle.model = 'do_pan')"
    x: Number = _field(0.0, "m")
    y: Number = _field(0.0, "m")
    psi: Number = _field(0.0, "yaw psi_B, rad")
    u: Number | None = Field(None, description="surge, m/s (default: controller.u_d)")
    v: Number = _field(0.0, "sway, m/s")
    r: Number = _field(0.0, "yaw rate, rad/s")
    mu: Number = _field(0.0, "initial virtual-target parameter")


def _pitch(value: Any) -> float:
    theta = finite(value)
    if not abs(theta) < math.pi / 2 - 1e-9:
        raise fail(f" = {theta}: out of range, allowed (-pi/2, pi/2) (the Euler kinematics are singular at +-pi/2)")
    return theta


def _substeps(value: Any) -> int:
    n = integer(value)
    if n < 1:
        raise fail(f" = {n}: out of range, allowed integer >= 1")
    return n


def _seed(value: Any) -> int:
    n = integer(value)
    if not 0 <= n < 2**64:
        raise fail(f" = {n}: out of range, allowed integer in [0, 2^64)")
    return n


class Initial3(Section):
    """The initial state of a 3-D run."""

    what = " for a 3-D scenario (vehicle.model = 'do_pan')"
    x: Number = _field(0.0, "m")
    y: Number = _field(0.0, "m")
    z: Number = _field(0.0, "depth, m")
    theta: Annotated[
        Any,
        PlainValidator(_pitch),
        WithJsonSchema({"type": "number", "exclusiveMinimum": -math.pi / 2, "exclusiveMaximum": math.pi / 2}),
    ] = _field(0.0, "pitch, rad, in (-pi/2, pi/2)")
    psi: Number = _field(0.0, "yaw, rad")
    u: Number | None = Field(None, description="surge, m/s (default: controller.u_d)")
    v: Number = _field(0.0, "sway, m/s")
    w: Number = _field(0.0, "heave, m/s")
    q: Number = _field(0.0, "pitch rate, rad/s")
    r: Number = _field(0.0, "yaw rate, rad/s")
    varpi: Number = _field(0.0, "initial path parameter")


class Simulation(Section):
    """The fixed-rate loop."""

    dt: number(gt=0.0, unit=" s") = _field(0.01, "control period, s")
    duration: Number = _field(100.0, "s (>= dt; rounded to whole periods)")
    substeps: Annotated[Any, PlainValidator(_substeps), WithJsonSchema({"type": "integer", "minimum": 1})] = _field(
        1, "RK4 steps per control period (integer >= 1)"
    )
    seed: Annotated[
        Any, PlainValidator(_seed), WithJsonSchema({"type": "integer", "minimum": 0, "maximum": 2**64 - 1})
    ] = _field(0, "the one seed of the run: every random element draws from it (sensor noise, dropouts)")

    @model_validator(mode="after")
    def _duration(self) -> Simulation:
        if not self.duration >= self.dt:
            raise fail(f" = {self.duration}: out of range, allowed [dt, inf) s with dt = {self.dt} s", at=".duration")
        return self


# ------------------------------------------------------------------ realistic conditions

#: The 2-D state, in the order of the noise list.
STATE_KEYS_2D = ("x", "y", "psi", "u", "v", "r")
#: The 3-D (5-DOF Do & Pan) state, in the order of the noise list.
STATE_KEYS_3D = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")
_MAX_LATENCY = PRESETS["sensors"]["max_latency"]
_MAX_OUTAGES = PRESETS["sensors"]["max_outages"]
_FAULTS = PRESETS["faults"]


def _noise_in(keys: tuple[str, ...], value: Any) -> list[float]:
    """Standard deviations in the order of ``keys``, or a table by state name (others 0)."""
    if isinstance(value, Mapping):
        out = [0.0] * len(keys)
        for key, v in value.items():
            if key not in keys:
                raise fail(f".{key}: unknown state; allowed: {', '.join(keys)}")
            out[keys.index(key)] = finite(v)
    else:
        if isinstance(value, (str, bytes)) or not isinstance(value, list | tuple):
            raise fail(f" = {show(value)}: expected a list of {len(keys)} numbers or a table by state name")
        if len(value) != len(keys):
            raise fail(f": has {len(value)} entries, expected {len(keys)} ({', '.join(keys)})")
        out = [finite(v) for v in value]
    for key, v in zip(keys, out, strict=True):
        if not v >= 0.0:
            raise fail(f".{key} = {v}: out of range, allowed [0, inf) (a standard deviation)")
    return out


def _noise(value: Any) -> list[float]:
    """The 2-D noise: ``[x, y, psi, u, v, r]`` or a table by state name."""
    return _noise_in(STATE_KEYS_2D, value)


def _noise3(value: Any) -> list[float]:
    """The 3-D noise: the ten 5-DOF states ``[x, y, z, theta, psi, u, v, w, q, r]`` or a table."""
    return _noise_in(STATE_KEYS_3D, value)


def _noise_schema(keys: tuple[str, ...]) -> dict[str, Any]:
    n = len(keys)
    return {
        "anyOf": [
            {"type": "array", "items": {"type": "number", "minimum": 0}, "minItems": n, "maxItems": n},
            {
                "type": "object",
                "properties": {k: {"type": "number", "minimum": 0} for k in keys},
                "additionalProperties": False,
            },
        ]
    }


def _latency(value: Any) -> int:
    n = integer(value)
    if not 0 <= n <= _MAX_LATENCY:
        raise fail(f" = {n}: out of range, allowed integer in [0, {_MAX_LATENCY}] ticks")
    return n


def _probability(value: Any) -> float:
    p = finite(value)
    if not 0.0 <= p <= 1.0:
        raise fail(f" = {p}: out of range, allowed [0, 1]")
    return p


class Sensors2(Section):
    """What the controller sees (SPEC section 13): the state with Gaussian noise,
    a latency and dropouts, drawn from simulation.seed. Metrics use the true state."""

    noise: Annotated[Any, PlainValidator(_noise), WithJsonSchema(_noise_schema(STATE_KEYS_2D))] = _field(
        [0.0] * 6, "noise std devs [x, y, psi, u, v, r] (m, m, rad, m/s, m/s, rad/s) or a table by state name"
    )
    latency: Annotated[
        Any, PlainValidator(_latency), WithJsonSchema({"type": "integer", "minimum": 0, "maximum": _MAX_LATENCY})
    ] = _field(0, "ticks between the state and its measurement")
    dropout: Annotated[
        Any, PlainValidator(_probability), WithJsonSchema({"type": "number", "minimum": 0, "maximum": 1})
    ] = _field(0.0, "probability that a tick has no measurement")
    outages: windows(_MAX_OUTAGES) = _field(
        [],
        "scheduled outages [[start, end], ...] s: no measurement while start <= t < end "
        f"(at most {_MAX_OUTAGES} windows; end may be inf), beside the random dropouts",
    )


class Faults(Section):
    """The fault policy of the controller (docs/realistic.md)."""

    timeout: number(gt=0.0, unit=" s") = _field(
        _FAULTS["timeout"], "no valid measurement for longer than this, s: the safe command (status stale)"
    )
    gap_limit: number(gt=0.0, unit=" s") = _field(
        _FAULTS["gap_limit"], "a gap longer than this, s: integrators reset, target re-initialised (recovered)"
    )
    safe_command: vector(2) = _field([0.0, 0.0], "the command when stale: (F, Gamma), or (u, r) for the kinematic law")


class Sensors3(Sensors2):
    """What a 3-D controller sees (SPEC section 13): the ten 5-DOF states with Gaussian noise,
    a latency and dropouts, drawn from simulation.seed. Metrics use the true state."""

    noise: Annotated[Any, PlainValidator(_noise3), WithJsonSchema(_noise_schema(STATE_KEYS_3D))] = _field(
        [0.0] * 10,
        "noise std devs [x, y, z, theta, psi, u, v, w, q, r] (m, m, m, rad, rad, m/s, m/s, m/s, rad/s, rad/s) "
        "or a table by state name",
    )


class Faults3(Faults):
    """The fault policy of a 3-D controller (docs/realistic.md)."""

    safe_command: vector(3) = _field([0.0, 0.0, 0.0], "the command when stale: (tau_u, tau_q, tau_r)")


# ------------------------------------------------------------------ 6-DOF open-loop scenarios


class Remus100Vehicle(Section):
    """The REMUS 100 of MSS ``remus100.m`` (6-DOF, Allen, Vorus & Prestero 2000 calibration)
    with its propeller, rudder and stern planes (docs: Vehicles)."""

    what = " for model = 'remus100'"
    model: Literal["remus100"] = _field(..., "vehicle model: the 6-DOF REMUS 100")
    current: Point3 = _field([0.0, 0.0, 0.0], "constant current [north, east, down], NED, m/s")


_REMUS = _core.Remus100().params()


class LiftDragCoefficients(Section):
    """Hull lift and drag in the vertical plane (Beard & McLain; docs: Vehicles):
    CL = cl_alpha alpha, CD = cd0 + CL^2/(pi oswald aspect_ratio), force 1/2 rho U^2 area C."""

    noun = "hull lift and drag (vehicle.lift_drag)"
    what = " for vehicle.lift_drag"
    area: Number = _field(..., "reference area S, m^2 (>= 0; 0: no lift and drag)")
    cd0: Number = _field(..., "parasitic drag coefficient at alpha = 0 (>= 0)")
    cl_alpha: Number = _field(..., "lift-curve slope, 1/rad (>= 0)")
    aspect_ratio: Number = _field(..., "aspect ratio b^2/S (> 0)")
    oswald: Number = _field(..., "Oswald efficiency of the induced drag (> 0)")


class CrossFlowCoefficients(Section):
    """Cross-flow drag by strips along the hull (Fossen 2021 section 6.5; docs: Vehicles)."""

    noun = "cross-flow drag (vehicle.cross_flow)"
    what = " for vehicle.cross_flow"
    length: Number = _field(..., "hull length L, m (> 0), centred on the body origin")
    diameter: Number = _field(..., "hull diameter d (the strips' height), m (> 0)")
    strips: Annotated[Any, PlainValidator(integer), WithJsonSchema({"type": "integer"})] = _field(
        20, "number of strips, 1 ... 1000"
    )
    rule: choice("midpoint", "stations") = _field(  # type: ignore[valid-type]
        "midpoint", "'midpoint': strip midpoints; 'stations': MSS's strips + 1 end-weighted stations"
    )
    cd: Annotated[
        Any,
        PlainValidator(lambda v: v if v == "cylinder" else finite(v)),
        WithJsonSchema({"anyOf": [{"type": "number"}, {"const": "cylinder"}]}),
    ] = _field(..., "the strips' drag coefficient (>= 0), or 'cylinder': C_d(Re) of DNV-RP-C205 (MSS)")
    re_length: Number | None = _field(None, "for cd = 'cylinder': the length in Re, m (> 0; MSS: the hull length)")
    viscosity: Number | None = _field(None, "for cd = 'cylinder': kinematic viscosity, m^2/s (> 0; MSS: 1e-6)")

    @model_validator(mode="after")
    def _cylinder(self) -> CrossFlowCoefficients:
        for key in ("re_length", "viscosity"):
            if self.cd == "cylinder" and getattr(self, key) is None:
                raise fail(": missing; required with cd = 'cylinder'", at=f".{key}")
            if self.cd != "cylinder" and getattr(self, key) is not None:
                raise fail(
                    ": only with cd = 'cylinder' (a constant cd needs no Reynolds number); remove it", at=f".{key}"
                )
        return self


class PropellerCoefficients(Section):
    """A fixed-pitch propeller with K_T, K_Q linear in the advance number J (docs: Vehicles)."""

    noun = "propeller (vehicle.propeller)"
    what = " for vehicle.propeller"
    diameter: Number = _field(..., "propeller diameter D_p, m (> 0)")
    kt0: Number = _field(..., "thrust coefficient K_T at J = 0 (>= 0)")
    kt_max: Number = _field(..., "K_T at J = j_max")
    kq0: Number = _field(..., "torque coefficient K_Q at J = 0 (>= 0)")
    kq_max: Number = _field(..., "K_Q at J = j_max")
    j_max: Number = _field(..., "advance number of the linear fits' second point (> 0)")
    advance_factor: Number = _field(1.0, "V_a = advance_factor U_r (1 - wake fraction), in (0, 1]")
    thrust_deduction: Number = _field(0.0, "thrust deduction t, in [0, 1): thrust (1 - t) X_p")
    roll_fraction: Number = _field(0.0, "fraction of the propeller torque applied as roll moment, [0, 1]")
    rpm_max: Number = _field(..., "|rpm| limit (> 0)")


class FinCoefficients(Section):
    """A rudder and stern planes: lift 1/2 rho U^2 A CL_delta delta, drag ~ delta^2 (docs: Vehicles)."""

    noun = "rudder and stern planes (vehicle.fins)"
    what = " for vehicle.fins"
    rudder_area: Number = _field(..., "rudder area A_r, m^2 (>= 0)")
    rudder_cl: Number = _field(..., "rudder lift slope CL_delta_r, 1/rad (>= 0)")
    rudder_x: Number = _field(..., "rudder position x_r from the body origin, m (< 0: aft)")
    stern_area: Number = _field(..., "stern-plane area A_s, m^2 (>= 0)")
    stern_cl: Number = _field(..., "stern-plane lift slope CL_delta_s, 1/rad (>= 0)")
    stern_x: Number = _field(..., "stern-plane position x_s from the body origin, m")
    delta_max: Number = _field(..., "deflection limit, rad, in (0, pi/2)")


#: The keys of a custom vehicle the core's 6-DOF model consumes (besides model, file, current).
CUSTOM_KEYS = tuple(_REMUS)


class CustomVehicle(Section):
    """Your own 6-DOF vehicle in Fossen's matrix form with a propeller, rudder and stern planes:
    every coefficient inline, or read from ``file`` (a TOML file of these keys, validated the same
    way; the scenario's own keys override it). The core checks the ranges (M = M_RB + M_A
    symmetric positive definite, ...). docs: Vehicles, "Enter your own vehicle"."""

    noun = "custom vehicle (model = 'custom')"
    what = " for model = 'custom'"
    model: Literal["custom"] = _field(..., "vehicle model: a 6-DOF vehicle of your own")
    file: String | None = _vehicle_file_field()
    current: Point3 = _field([0.0, 0.0, 0.0], "constant current [north, east, down], NED, m/s")
    rho: Number = _field(..., "water density, kg/m^3 (> 0)")
    mass: Number = _field(..., "rigid-body mass m, kg (> 0)")
    inertia: Point3 = _field(..., "principal moments of inertia about the CG [I_x, I_y, I_z], kg m^2 (> 0)")
    r_g: Point3 = _field([0.0, 0.0, 0.0], "centre of gravity from the body origin, m")
    r_b: Point3 = _field([0.0, 0.0, 0.0], "centre of buoyancy from the body origin, m")
    weight: Number = _field(..., "weight W = m g, N (>= 0)")
    buoyancy: Number = _field(..., "buoyancy B, N (>= 0)")
    added_mass: matrix(6) = _field(  # type: ignore[valid-type]
        [0.0] * 6, "added mass M_A: 6 rows of 6 (symmetric) or its diagonal, kg, kg m, kg m^2"
    )
    ca_mask: matrix(6) = _field(  # type: ignore[valid-type]
        [[1.0] * 6 for _ in range(6)], "entries of C_A kept (1) or dropped (0), symmetric (6 rows of 6)"
    )
    linear_damping: vector(6) = _field(0.0, "linear damping diag(D), >= 0 (kg/s, kg m^2/s)")
    surge_damping_decay: Number = _field(0.0, "k in D_11 exp(-k U_r), s/m (>= 0)")
    quadratic_damping: vector(6) = _field(0.0, "quadratic damping d_i |nu_i| nu_i, >= 0")
    max_pitch: Number = _field(
        _REMUS["max_pitch"], "|theta| at which the run stops (Euler kinematics), rad, in (0, pi/2)"
    )
    lift_drag: LiftDragCoefficients | None = _field(None, "hull lift and drag; absent: none")
    cross_flow: CrossFlowCoefficients | None = _field(None, "cross-flow drag; absent: none")
    propeller: PropellerCoefficients = _field(..., "the propeller")
    fins: FinCoefficients = _field(..., "the rudder and stern planes")


Vehicle6 = tagged(
    "vehicle",
    "model",
    {"remus100": Remus100Vehicle, "custom": CustomVehicle},
)


class OpenLoopController(Section):
    """Open-loop actuator commands: constant (numbers), or a time series (``t`` and lists of the
    same length, linearly interpolated, held outside); the plant saturates them."""

    what = " for kind = 'open_loop'"
    kind: Literal["open_loop"] = _field("open_loop", "controller kind")
    rpm: NumberOrNumbers = _field(0.0, "propeller speed, rpm (limit 1525)")
    delta_r: NumberOrNumbers = _field(0.0, "rudder angle, rad (limit 20 deg = 0.349 rad; > 0 turns to starboard)")
    delta_s: NumberOrNumbers = _field(0.0, "stern-plane angle, rad (limit 0.349 rad; > 0 pitches nose down)")
    t: Numbers | None = _field(None, "sample times of a time series, s (increasing)")

    @model_validator(mode="after")
    def _series(self) -> OpenLoopController:
        channels = ("rpm", "delta_r", "delta_s")
        if self.t is None:
            for key in channels:
                if isinstance(getattr(self, key), list):
                    raise fail(": a list needs the sample times controller.t; give a number or add t", at=f".{key}")
            return self
        for key in channels:
            value = getattr(self, key)
            if isinstance(value, list) and len(value) != len(self.t):
                raise fail(f": has {len(value)} entries, controller.t has {len(self.t)}", at=f".{key}")
        return self


class Actuators6(Section):
    """Actuator dynamics of a 6-DOF vehicle, plant side (docs: Vehicles, "Actuator dynamics"):
    first-order lags with rate limits after the rpm and deflection limits. Absent: the static
    actuators (the command acts at once, clamped)."""

    what = " for a 6-DOF scenario"
    rpm_time_constant: number(ge=0.0, unit=" s") = _field(0.0, "propeller speed time constant T_n, s (0: none)")
    rpm_rate_limit: number(gt=0.0) | None = _field(
        None, "propeller speed rate limit, rpm/s (absent: none; needs T_n > 0)"
    )
    fin_time_constant: number(ge=0.0, unit=" s") = _field(
        0.0, "rudder and stern-plane time constant T_delta, s (0: none)"
    )
    fin_rate_limit: number(gt=0.0) | None = _field(
        None, "rudder and stern-plane rate limit, rad/s (absent: none; needs T_delta > 0)"
    )
    initial: vector(3) = _field(
        [0.0, 0.0, 0.0], "actuator positions at t = 0 [rpm, delta_r, delta_s] (rpm, rad), clamped to the limits"
    )


class Initial6(Section):
    """The initial state of a 6-DOF run (velocities over ground, body axes)."""

    what = " for a 6-DOF scenario (vehicle.model = 'remus100')"
    x: Number = _field(0.0, "north, m")
    y: Number = _field(0.0, "east, m")
    z: Number = _field(0.0, "depth, m")
    phi: Number = _field(0.0, "roll, rad")
    theta: Annotated[
        Any,
        PlainValidator(_pitch),
        WithJsonSchema({"type": "number", "exclusiveMinimum": -math.pi / 2, "exclusiveMaximum": math.pi / 2}),
    ] = _field(0.0, "pitch, rad")
    psi: Number = _field(0.0, "yaw, rad")
    u: Number = _field(0.0, "surge, m/s")
    v: Number = _field(0.0, "sway, m/s")
    w: Number = _field(0.0, "heave, m/s")
    p: Number = _field(0.0, "roll rate, rad/s")
    q: Number = _field(0.0, "pitch rate, rad/s")
    r: Number = _field(0.0, "yaw rate, rad/s")


STATE_KEYS_6DOF = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


# ------------------------------------------------------------------ scenarios

TOP_KEYS = ("name", "description")
SECTIONS = ("vehicle", "path", "controller", "disturbance", "initial", "simulation", "sensors", "faults", "actuators")


class _Scenario(Section):
    # (the loader always sets it: the file or bundled name when the input has none)
    name: String | None = Field(None, description="scenario name (default: the file or bundled name)")
    description: String = _field("", "free text")

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        what = "section" if isinstance(value, Mapping) else "key"
        return f": unknown {what}; allowed sections: {', '.join(SECTIONS)}; top-level keys: {', '.join(TOP_KEYS)}"

    @classmethod
    def missing_key(cls, key: str) -> str:
        kinds = PATHS_2D if cls is Scenario2D else PATHS_3D
        return f": missing section [path]; required, with kind = {_kinds(kinds)}"

    def _fill(self) -> None:
        vehicle = self.vehicle.model_dump()  # type: ignore[attr-defined]
        self.controller.fill_model(vehicle)  # type: ignore[attr-defined]
        if self.initial.u is None:  # type: ignore[attr-defined]
            self.initial.u = self.controller.u_d  # type: ignore[attr-defined]


class Scenario2D(_Scenario):
    """A 2-D scenario: the Infante AUV (LS07, LJ08)."""

    vehicle: Vehicle2 = Field(default_factory=InfanteVehicle, description="the plant")
    path: Path2 = Field(description="the path to follow")
    controller: Controller2 = Field(default_factory=DynamicController, description="the controller")
    disturbance: Disturbance2 = Field(
        default_factory=NoDisturbance, description="the ocean current (the 2-D plants have no other disturbance)"
    )
    initial: Initial2 = Field(default_factory=Initial2, description="the initial state")
    simulation: Simulation = Field(default_factory=Simulation, description="the fixed-rate loop")
    sensors: Sensors2 | None = Field(None, description="noisy, delayed, dropping measurements (absent: the state)")
    faults: Faults | None = Field(
        None, description="the fault policy (absent: the defaults, when a realistic section is given)"
    )

    @model_validator(mode="after")
    def _cross(self) -> Scenario2D:
        if self.controller.kind == "kinematic" and self.vehicle.model != "infante":
            raise fail(
                f" = 'kinematic': the kinematic controller commands u and r directly and drives "
                f"vehicle.model = 'infante' only, not {self.vehicle.model!r}; use kind = 'dynamic' or 'robust'",
                at="controller.kind",
            )
        if self.controller.kind == "kinematic" and self.vehicle.limits() is not None:  # type: ignore[attr-defined]
            given = next(
                k
                for k in ("F_max", "Gamma_max", "F_rate_max", "Gamma_rate_max")
                if getattr(self.vehicle, k) is not None
            )
            raise fail(
                ": the kinematic controller commands u and r directly; actuator limits apply to the "
                "force-driven controllers (kind = 'dynamic' or 'robust'); remove it",
                at=f"vehicle.{given}",
            )
        _gap_after_tick(self.faults, self.simulation)
        self._fill()
        return self


def _gap_after_tick(faults: Faults | None, simulation: Simulation) -> None:
    """A gap is time without a valid measurement, and a measured tick is
    already ``simulation.dt`` after the last one: a ``gap_limit`` below dt
    would make every tick a gap (status ``recovered``, the target
    re-projected and the integrators reset at every tick)."""
    if faults is not None and faults.gap_limit < simulation.dt:
        raise fail(
            f" = {faults.gap_limit}: shorter than one tick (simulation.dt = {simulation.dt}), so every "
            "tick would count as a gap; allowed: gap_limit >= simulation.dt",
            at="faults.gap_limit",
        )


def _legs_need_los(path: Any, controller: Any) -> None:
    """Straight legs (``path.kind = "polyline3d"``) only for the 3-D LOS controller."""
    if path.kind == "polyline3d" and controller.kind != "los":
        raise fail(
            f" = 'polyline3d': straight legs have a tangent that jumps at each waypoint, and the "
            f"{controller.kind} controller's Serret-Frenet guidance needs continuous c1, c2 "
            "(SPEC section 8); use kind = 'waypoints3d' (the spline through the same waypoints) "
            "or controller.kind = 'los'",
            at="path.kind",
        )


class Scenario3D(_Scenario):
    """A 3-D scenario: the 5-DOF Do & Pan AUV (Z21)."""

    vehicle: DoPanVehicle = Field(description="the plant: vehicle.model = 'do_pan'")  # type: ignore[valid-type]
    path: Path3 = Field(description="the path to follow")
    controller: Controller3 = Field(
        default_factory=CONTROLLERS_3D[f"fuzzy/{DEFAULT_CONFIG_3D}"], description="the controller"
    )
    disturbance: Disturbance = Field(default_factory=NoDisturbance, description="applied by the plant")
    initial: Initial3 = Field(default_factory=Initial3, description="the initial state")
    simulation: Simulation = Field(default_factory=Simulation, description="the fixed-rate loop")
    sensors: Sensors3 | None = Field(None, description="noisy, delayed, dropping measurements (absent: the state)")
    faults: Faults3 | None = Field(None, description="the fault policy (absent: the defaults, when [sensors] is given)")

    @model_validator(mode="after")
    def _cross(self) -> Scenario3D:
        _legs_need_los(self.path, self.controller)
        _gap_after_tick(self.faults, self.simulation)
        self._fill()
        return self


class Scenario6DOF(_Scenario):
    """A 6-DOF open-loop scenario: the REMUS 100 under actuator commands (manoeuvring tests)."""

    vehicle: Vehicle6 = Field(description="the plant: vehicle.model = 'remus100' or 'custom'")
    controller: OpenLoopController = Field(default_factory=OpenLoopController, description="the actuator commands")
    initial: Initial6 = Field(default_factory=Initial6, description="the initial state")
    simulation: Simulation = Field(default_factory=Simulation, description="the fixed-rate loop")
    actuators: Actuators6 | None = Field(None, description="actuator dynamics (absent: static actuators)")

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        if key in ("path", "disturbance"):
            return (
                f": not a section of open-loop 6-DOF scenarios (vehicle.model = 'remus100'); "
                f"the current is vehicle.current; remove [{key}]"
            )
        return super().unknown_key(key, value)


# ------------------------------------------------------------------ steered 6-DOF scenarios

#: The REMUS 100 depth/pitch autopilot gains of the core (``DepthGains::REMUS100``).
_AUTOPILOT = PRESETS["autopilot"]
#: The 2-D controllers that steer the REMUS 100 (through the allocation (F, Gamma) -> (rpm, delta_r)).
STEERING_KINDS = ("dynamic", "robust", "los")
STEERED_SECTIONS = ("vehicle", "path", "controller", "autopilot", "initial", "simulation", "actuators")


class SteeredRemus100Vehicle(Remus100Vehicle):
    """The REMUS 100 steered by a 2-D controller: the plant integrated is the full 6-DOF
    vehicle or its horizontal-plane reduction (Infante form) with the same actuators."""

    plant: choice("six_dof", "reduced") = _field(
        "six_dof", "the plant: 'six_dof' (the full vehicle) or 'reduced' (its Infante-form reduction, z held)"
    )


class Autopilot(Section):
    """The depth/pitch autopilot on the stern planes (docs: Vehicles): an outer depth loop with
    integral and anti-windup commanding the pitch theta_d, an inner pitch PD on delta_s."""

    enabled: Boolean = _field(True, "false: delta_s = 0 (no depth control; a negative control)")
    depth: Number | None = _field(None, "depth set-point z_d, m (NED, down positive; default: initial.z)")
    k_z: Number = _field(_AUTOPILOT["k_z"], "depth-error gain, rad/m (>= 0)")
    k_zi: Number = _field(_AUTOPILOT["k_zi"], "depth integral gain, rad/(m s) (>= 0)")
    theta_max: Number = _field(_AUTOPILOT["theta_max"], "pitch-reference limit, rad, in (0, pi/2)")
    k_theta: Number = _field(_AUTOPILOT["k_theta"], "pitch-error gain (>= 0)")
    k_q: Number = _field(_AUTOPILOT["k_q"], "pitch-rate gain, s (>= 0)")


class InitialSteered(Initial6):
    """The initial state of a steered 6-DOF run (velocities over ground, body axes)."""

    u: Number | None = Field(None, description="surge, m/s (default: controller.u_d)")
    mu: Number = _field(0.0, "initial virtual-target parameter")


def design_params(vehicle: Mapping[str, Any], u_d: float) -> dict[str, float]:
    """The Infante parameters of the REMUS 100's design model at ``u_d`` (the core's
    reduction, ``InfanteExtended::design_model``): the default ``[controller.model]``."""
    if not (math.isfinite(u_d) and u_d > 0.0):
        raise fail(
            f" = {u_d}: out of range, allowed > 0 (the design speed of the REMUS 100's reduction)", at="controller.u_d"
        )
    plant = _core.Remus100(current=vehicle["current"])
    return dict(_core.remus100_design_params(plant, u_d))


def _static_on_reduced(plant: str, actuators: Actuators6 | None) -> None:
    if actuators is not None and plant == "reduced":
        raise fail(
            ": the reduced plant has static actuators; remove [actuators] or set vehicle.plant = 'six_dof'",
            at="actuators",
        )


class ScenarioSteered(_Scenario):
    """The REMUS 100 steered at constant depth by a 2-D controller (dynamic, robust, LOS) designed
    on its Infante-form reduction, through the allocation (F, Gamma) -> (rpm, delta_r) and the
    depth autopilot on the stern planes."""

    vehicle: SteeredRemus100Vehicle = Field(description="the plant: vehicle.model = 'remus100'")
    path: Path2 = Field(description="the 2-D path to follow (at the autopilot's depth)")
    controller: Controller2 = Field(description="the 2-D controller: kind = 'dynamic', 'robust' or 'los'")
    autopilot: Autopilot = Field(default_factory=Autopilot, description="the depth/pitch autopilot")
    initial: InitialSteered = Field(default_factory=InitialSteered, description="the initial state")
    simulation: Simulation = Field(default_factory=Simulation, description="the fixed-rate loop")
    actuators: Actuators6 | None = Field(
        None, description="actuator dynamics (absent: static actuators; the full 6-DOF plant only)"
    )

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        if key in ("disturbance", "sensors", "faults"):
            return (
                f": not a section of steered REMUS 100 scenarios (vehicle.model = 'remus100' with a 2-D "
                f"controller); the current is vehicle.current; remove [{key}]"
            )
        what = "section" if isinstance(value, Mapping) else "key"
        return (
            f": unknown {what}; allowed sections: {', '.join(STEERED_SECTIONS)}; top-level keys: {', '.join(TOP_KEYS)}"
        )

    @classmethod
    def missing_key(cls, key: str) -> str:
        if key == "controller":
            return f": missing section [controller]; required, with kind = {', '.join(repr(k) for k in STEERING_KINDS)}"
        return f": missing section [path]; required, with kind = {_kinds(PATHS_2D)}"

    @model_validator(mode="after")
    def _cross(self) -> ScenarioSteered:
        _static_on_reduced(self.vehicle.plant, self.actuators)
        if self.controller.kind not in STEERING_KINDS:
            raise fail(
                f" = {self.controller.kind!r}: the REMUS 100 is steered through the allocation of (F, Gamma); "
                f"allowed {', '.join(repr(k) for k in STEERING_KINDS)} (or 'open_loop' for actuator commands)",
                at="controller.kind",
            )
        if getattr(self.controller, "velocity", "water") != "water":
            raise fail(
                " = 'ground': the steered REMUS 100 runs with the water-relative velocity only",
                at="controller.velocity",
            )
        self.controller.fill_model(design_params(self.vehicle.model_dump(), self.controller.u_d))
        if self.initial.u is None:
            self.initial.u = self.controller.u_d
        if self.autopilot.depth is None:
            self.autopilot.depth = self.initial.z
        return self


# ------------------------------------------------------------------ 3-D steered 6-DOF scenarios

#: The 3-D controllers that steer the REMUS 100 (through the allocation (tau_u, tau_q, tau_r) ->
#: (rpm, delta_s, delta_r)).
STEERING_KINDS_3D = KINDS_3D
STEERED3_SECTIONS = ("vehicle", "path", "controller", "initial", "simulation", "actuators")


class InitialSteered3(Initial6):
    """The initial state of a 3-D steered 6-DOF run (velocities over ground, body axes)."""

    u: Number | None = Field(None, description="surge, m/s (default: controller.u_d)")
    varpi: Number = _field(0.0, "initial path parameter")


def design_params3(vehicle: Mapping[str, Any], u_d: float) -> dict[str, float]:
    """The Do & Pan parameters of the REMUS 100's 5-DOF design model at ``u_d`` (the core's
    reduction ``remus100_do_pan``, with the actuators' limits at ``u_d``): the default
    ``[controller.model]`` of a 3-D controller steering it."""
    if not (math.isfinite(u_d) and u_d > 0.0):
        raise fail(
            f" = {u_d}: out of range, allowed > 0 (the design speed of the REMUS 100's reduction)", at="controller.u_d"
        )
    plant = _core.Remus100(current=vehicle["current"])
    return dict(_core.remus100_do_pan_params(plant, u_d))


class ScenarioSteered3(_Scenario):
    """The REMUS 100 steered in 3-D by a 5-DOF controller (fuzzy, FSMC, 3-D LOS) designed on its
    Do & Pan-form reduction, through the allocation (tau_u, tau_q, tau_r) -> (rpm, delta_s, delta_r);
    roll left to the vehicle's passive stability."""

    vehicle: SteeredRemus100Vehicle = Field(description="the plant: vehicle.model = 'remus100'")
    path: Path3 = Field(description="the 3-D path to follow")
    controller: Controller3 = Field(description="the 3-D controller: kind = 'fuzzy', 'fsmc' or 'los'")
    initial: InitialSteered3 = Field(default_factory=InitialSteered3, description="the initial state")
    simulation: Simulation = Field(default_factory=Simulation, description="the fixed-rate loop")
    actuators: Actuators6 | None = Field(
        None, description="actuator dynamics (absent: static actuators; the full 6-DOF plant only)"
    )

    @classmethod
    def unknown_key(cls, key: str, value: Any) -> str:
        if key in ("disturbance", "sensors", "faults", "autopilot"):
            why = (
                "the 3-D controller commands the pitch moment itself (no depth autopilot)"
                if key == "autopilot"
                else "the current is vehicle.current"
            )
            return (
                f": not a section of 3-D steered REMUS 100 scenarios (vehicle.model = 'remus100' with a 3-D "
                f"controller); {why}; remove [{key}]"
            )
        what = "section" if isinstance(value, Mapping) else "key"
        return (
            f": unknown {what}; allowed sections: {', '.join(STEERED3_SECTIONS)}; top-level keys: {', '.join(TOP_KEYS)}"
        )

    @classmethod
    def missing_key(cls, key: str) -> str:
        if key == "controller":
            return f": missing section [controller]; required, with kind = {_kinds(dict.fromkeys(KINDS_3D))}"
        return f": missing section [path]; required, with kind = {_kinds(PATHS_3D)}"

    @model_validator(mode="after")
    def _cross(self) -> ScenarioSteered3:
        _legs_need_los(self.path, self.controller)
        _static_on_reduced(self.vehicle.plant, self.actuators)
        self.controller.fill_model(design_params3(self.vehicle.model_dump(), self.controller.u_d))  # type: ignore[attr-defined]
        if self.initial.u is None:
            self.initial.u = self.controller.u_d  # type: ignore[attr-defined]
        return self


TAGGED["=2d"] = Scenario2D
TAGGED["=3d"] = Scenario3D
TAGGED["=6dof"] = Scenario6DOF
TAGGED["=steer"] = ScenarioSteered
TAGGED["=steer3"] = ScenarioSteered3


def is_steered3(data: Mapping[str, Any]) -> bool:
    """A 6-DOF scenario (raw or normalised dict) steered by a 3-D controller: ``fuzzy`` or
    ``fsmc`` (3-D only), or ``los`` on a 3-D path (on a 2-D path: the 2-D LOS controller)."""
    controller, path = data.get("controller"), data.get("path")
    kind = controller.get("kind") if isinstance(controller, Mapping) else None
    path_kind = path.get("kind") if isinstance(path, Mapping) else None
    return kind in ("fuzzy", "fsmc") or (kind == "los" and path_kind in PATHS_3D)


def _dimension(value: Any) -> str:
    vehicle = value.get("vehicle") if isinstance(value, Mapping) else None
    model = vehicle.get("model") if isinstance(vehicle, Mapping) else None
    if model in VEHICLES_6DOF:
        controller = value.get("controller")
        kind = controller.get("kind", "open_loop") if isinstance(controller, Mapping) else "open_loop"
        if kind == "open_loop":
            return "=6dof"
        return "=steer3" if is_steered3(value) else "=steer"
    return "=3d" if model == VEHICLE_3D else "=2d"


#: The whole scenario format.
Scenario = Annotated[
    Union[  # noqa: UP007
        Annotated[Scenario2D, Tag("=2d")],
        Annotated[Scenario3D, Tag("=3d")],
        Annotated[Scenario6DOF, Tag("=6dof")],
        Annotated[ScenarioSteered, Tag("=steer")],
        Annotated[ScenarioSteered3, Tag("=steer3")],
    ],
    Discriminator(_dimension),
]
