"""Compare runs: several scenarios, or one scenario with several controller kinds.

2-D and 3-D runs have their own metrics and plots (:data:`COLUMNS`,
:data:`QUANTITIES`; :data:`COLUMNS_3D`, :data:`QUANTITIES_3D`); one
comparison holds runs of one dimension.

:func:`compare` simulates each run and returns a :class:`Comparison`: the
results, a metrics table (:meth:`Comparison.table`, Markdown and JSON) and
overlaid plots of each quantity (:meth:`Comparison.plot`). The metrics are
statistics of the recorded arrays (:meth:`Result.metrics`,
:meth:`Result.estimate_errors`); no model equation is evaluated here.

Example
-------
>>> import auvpath
>>> cmp = auvpath.compare("lj08_fig7_14_robust", controllers=["dynamic", "robust"],
...                       **{"simulation.duration": 20.0})
>>> [row["run"] for row in cmp.table()]
['lj08_fig7_14_robust [dynamic]', 'lj08_fig7_14_robust [robust]']
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from auvpath.errors import ConfigError
from auvpath.plots.names import QUANTITIES, QUANTITIES_3D
from auvpath.results import DEFAULT_THRESHOLD, Result
from auvpath.scenario import PARAMETER_GROUPS, Scenario, load_scenario
from auvpath.sim import simulate

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["COLUMNS", "COLUMNS_3D", "COLUMNS_3D_CURRENT", "QUANTITIES", "QUANTITIES_3D", "Comparison", "compare"]

#: Columns of :meth:`Comparison.table` besides the estimate errors:
#: key -> (Markdown header, number format). Definitions in :meth:`Result.metrics`.
COLUMNS: dict[str, tuple[str, str]] = {
    "run": ("run", ""),
    "controller": ("controller", ""),
    "vehicle": ("vehicle", ""),
    "status": ("status", ""),
    "settling_time": ("settling time [s]", ".2f"),
    "rms_y1": ("RMS y1, last half [m]", ".3e"),
    "rms_u_error": ("RMS u − u_d, last half [m/s]", ".3e"),
    "final_u_error": ("final abs(u − u_d) [m/s]", ".3e"),
    "peak_F": ("peak abs(F) [N]", ".4g"),
    "peak_Gamma": ("peak abs(Γ) [N·m]", ".4g"),
    "tv_F": ("TV F [N]", ".4g"),
    "tv_Gamma": ("TV Γ [N·m]", ".4g"),
    "tv_F_last_half": ("TV F, last half [N]", ".4g"),
    "tv_Gamma_last_half": ("TV Γ, last half [N·m]", ".4g"),
    "switches": ("switches (q̂1+q̂2+q̂3)", "d"),
    "steady_y1": ("mean y1, last 20 % [m]", ".3e"),
    "crab_angle": ("crab angle −ψ_e, last 20 % [rad]", ".4f"),
    "crab_estimate": ("estimated crab angle [rad]", ".4f"),
}
#: Metrics of Result.metrics() behind the columns of the same meaning.
_FROM_METRICS = {
    "settling_time": "settling_time",
    "rms_y1": "rms_y1_last_half",
    "rms_u_error": "rms_u_error_last_half",
    "final_u_error": "final_u_error",
    "peak_F": "peak_F",
    "peak_Gamma": "peak_Gamma",
    "tv_F": "tv_F",
    "tv_Gamma": "tv_Gamma",
    "tv_F_last_half": "tv_F_last_half",
    "tv_Gamma_last_half": "tv_Gamma_last_half",
    "switches": "switches",
    "steady_y1": "steady_y1",
    "crab_angle": "crab_angle",
    "crab_estimate": "crab_estimate",
}
_GROUP_HEADERS = {"q": "q̂", "p": "p̂", "d": "d̂"}

#: Columns of :meth:`Comparison.table` for 3-D runs: key -> (Markdown header,
#: number format). Definitions in :meth:`Result.metrics_3d`; the key of
#: Result.metrics_3d() is the column's unless :data:`_FROM_METRICS_3D` says otherwise.
COLUMNS_3D: dict[str, tuple[str, str]] = {
    "run": ("run", ""),
    "controller": ("controller", ""),
    "config": ("config", ""),
    "dt": ("dt [s]", "g"),
    "status": ("status", ""),
    "settling_time": ("settling time [s]", ".2f"),
    "rms_cross_track": ("RMS cross-track, last 40 % [m]", ".3e"),
    "final_u_error": ("final abs(u_r − u_d) [m/s]", ".3f"),
    "max_abs_theta": ("max abs(θ) [rad]", ".3f"),
    "disturbance_peak": ("disturbance peak [m]", ".3f"),
    "recovery_time": ("recovery [s]", ".2f"),
    "saturation_tau_u": ("saturated τ_u", ".2%"),
    "saturation_tau_q": ("saturated τ_q", ".2%"),
    "saturation_tau_r": ("saturated τ_r", ".2%"),
    "tv_tau_u": ("TV τ_u [N]", ".4g"),
    "tv_tau_q": ("TV τ_q [N·m]", ".4g"),
    "tv_tau_r": ("TV τ_r [N·m]", ".4g"),
}
_FROM_METRICS_3D = {"rms_cross_track": "rms_cross_track_last_40"}
#: The second 3-D table, written when a run is in an ocean current: the steady
#: offsets, the crab angles against the LOS estimates, and the peak commands.
#: Definitions in :meth:`Result.metrics_3d` (same keys).
COLUMNS_3D_CURRENT: dict[str, tuple[str, str]] = {
    "run": ("run", ""),
    "steady_ye": ("mean y_e, last 20 % [m]", ".3e"),
    "steady_ze": ("mean z_e, last 20 % [m]", ".3e"),
    "crab_beta": ("crab angle β, last 20 % [rad]", ".5f"),
    "beta_hat": ("estimate β̂_c [rad]", ".5f"),
    "crab_alpha": ("crab angle α, last 20 % [rad]", ".2e"),
    "alpha_hat": ("estimate α̂_c [rad]", ".2e"),
    "peak_tau_u": ("peak abs(τ_u) [N]", ".4g"),
    "peak_tau_q": ("peak abs(τ_q) [N·m]", ".4g"),
    "peak_tau_r": ("peak abs(τ_r) [N·m]", ".4g"),
}


def _estimate_columns() -> list[str]:
    """``"d_hat.X_uu"`` etc.: the relative error of each final estimate."""
    return [f"{group}_hat.{name}" for group in ("d", "q", "p") for name in PARAMETER_GROUPS[group]]


class Comparison:
    """Runs compared side by side.

    Parameters
    ----------
    results:
        The runs (each with its scenario).
    labels:
        One unique label per run (default: the scenario names, made unique).
    threshold:
        Error band for the settling time, m (default 0.1 for 2-D runs, 0.5 for 3-D).

    Attributes
    ----------
    results : list of Result
    labels : list of str
    threshold : float
    dimension : int
        2 or 3 (every run has the same).
    """

    __slots__ = ("dimension", "labels", "results", "threshold")

    def __init__(
        self, results: Sequence[Result], labels: Sequence[str] | None = None, *, threshold: float | None = None
    ):
        self.results = list(results)
        if not self.results:
            raise ValueError("a comparison needs at least one run")
        dimensions = {r.dimension for r in self.results}
        if len(dimensions) > 1:
            raise ValueError(
                "a comparison holds runs of one dimension: these mix 2-D and 3-D runs (their metrics differ)"
            )
        self.dimension = dimensions.pop()
        if self.dimension == 6:
            raise ValueError("a comparison of path-following runs: 6-DOF open-loop runs have no path errors to compare")
        if threshold is None:
            threshold = DEFAULT_THRESHOLD[self.dimension]
        if labels is None:
            labels = [r.scenario.name if r.scenario is not None else f"run {i}" for i, r in enumerate(self.results)]
        if len(labels) != len(self.results):
            raise ValueError(f"{len(labels)} labels for {len(self.results)} runs")
        self.labels = _unique([str(label) for label in labels])
        if not threshold > 0:
            raise ValueError(f"threshold = {threshold}: must be > 0")
        self.threshold = float(threshold)

    def __len__(self) -> int:
        return len(self.results)

    def __repr__(self) -> str:
        return f"<Comparison of {len(self)} runs: {', '.join(self.labels)}>"

    # ----------------------------------------------------------------- table

    def table(self) -> list[dict[str, Any]]:
        """One row per run: the keys of :data:`COLUMNS` (``None`` where
        undefined, e.g. ``switches`` without switching), then the relative
        error ``final/true - 1`` of each final estimate, keyed
        ``"d_hat.m_u"``, ``"q_hat.q1"``, ``"p_hat.N_r"`` … (for a controller
        without adaptation: of its model's constant value; see
        :meth:`Result.estimate_errors`). Values are plain Python types.

        3-D runs: the keys of :data:`COLUMNS_3D` and :data:`COLUMNS_3D_CURRENT`, ``current``
        (whether the run is in an ocean current: then the Markdown has the second table)
        and ``message`` (no estimate errors)."""
        if self.dimension == 3:
            return self._table3()
        rows = []
        for label, result in zip(self.labels, self.results, strict=True):
            metrics = result.metrics(threshold=self.threshold)
            sc = result.scenario
            row: dict[str, Any] = {
                "run": label,
                "controller": sc["controller.kind"] if sc is not None else None,
                "vehicle": sc["vehicle.model"] if sc is not None else None,
                "status": result.status,
            }
            row.update({column: metrics[key] for column, key in _FROM_METRICS.items()})
            errors = result.estimate_errors() or {}
            for column in _estimate_columns():
                group, name = column.split("_hat.")
                row[column] = errors.get(group, {}).get(name)
            rows.append(row)
        return rows

    def _table3(self) -> list[dict[str, Any]]:
        rows = []
        for label, result in zip(self.labels, self.results, strict=True):
            metrics = result.metrics_3d(threshold=self.threshold)
            sc = result.scenario
            row: dict[str, Any] = {
                "run": label,
                "controller": sc["controller.kind"] if sc is not None else None,
                "config": sc.controller_config() if sc is not None else None,
                "dt": sc["simulation.dt"] if sc is not None else None,
                "status": result.status,
            }
            for column in list(COLUMNS_3D)[5:]:
                row[column] = metrics[_FROM_METRICS_3D.get(column, column)]
            for column in list(COLUMNS_3D_CURRENT)[1:]:
                row[column] = metrics[column]
            row["current"] = sc is not None and sc["disturbance.kind"] in ("current", "current_series")
            row["message"] = result.message
            rows.append(row)
        return rows

    def _markdown3(self) -> str:
        rows = self.table()
        lines = [
            (
                f"## Performance (settling: cross-track sqrt(y_e² + z_e²) and abs(x_e) < {self.threshold:g} m; "
                f"TV = Σ|τ[k+1] − τ[k]| of the commanded τ)"
            ),
            "",
            *_markdown_table([header for header, _ in COLUMNS_3D.values()], rows, list(COLUMNS_3D), _format_metric_3d),
            "",
            (
                "Settling time: before the onset of the Z21 sudden disturbance (100 s) when it is on; disturbance "
                f"peak: the largest cross-track error from 100 s on; recovery: from 100 s until it is below "
                f"{self.threshold:g} m for good. Saturated: share of samples whose commanded value is beyond the "
                "limit (the applied value is clipped)."
            ),
        ]
        if any(row["current"] for row in rows):
            lines += [
                "",
                "## Under a current (steady state: the last 20 % of the run)",
                "",
                *_markdown_table(
                    [header for header, _ in COLUMNS_3D_CURRENT.values()],
                    rows,
                    list(COLUMNS_3D_CURRENT),
                    _format_metric_3d_current,
                ),
                "",
                (
                    "Crab angles: the flow angles β, α of SPEC §8 from the (over-ground) state, on a straight line "
                    "ψ_p − ψ and θ − θ_p (a fuzzy or FSMC run with controller.velocity = 'water': those of the "
                    "velocity through the water its kinematic layer uses, the sideslip and angle of attack); "
                    "estimates: the LOS controller's final β̂_c, α̂_c (ILOS: the angles "
                    "atan(κ y_int/Δ), atan(κ z_int/Δ) its integrators supply)."
                ),
            ]
        failed = [row for row in rows if row["status"] != "ok"]
        if failed:
            lines += ["", "Failed runs (their metrics cover the samples before the failure):", ""]
            lines += [f"- {row['run']}: {row['status']}: {row['message']}" for row in failed]
        return "\n".join(lines) + "\n"

    def to_markdown(self) -> str:
        """The table as Markdown: performance, then the final estimates' relative errors
        (3-D runs: performance and the failures' messages)."""
        if self.dimension == 3:
            return self._markdown3()
        rows = self.table()
        lines = [
            f"## Performance (settling: abs(y1), abs(s1) < {self.threshold:g} m; TV = Σ|x[k+1] − x[k]|)",
            "",
            *_markdown_table([header for header, _ in COLUMNS.values()], rows, list(COLUMNS), _format_metric),
            "",
            "## Final estimates vs true values, relative error final/true − 1",
            "",
        ]
        estimate_columns = _estimate_columns()
        headers = ["run"] + [f"{_GROUP_HEADERS[c.split('_hat.')[0]]} {c.split('_hat.')[1]}" for c in estimate_columns]
        lines += _markdown_table(headers, rows, ["run", *estimate_columns], _format_error)
        lines += [
            "",
            (
                "True values: the plant's (for vehicle model infante_rich, its modelled part). For a controller "
                "without adaptation the 'estimate' is its model's constant value."
            ),
        ]
        return "\n".join(lines) + "\n"

    def to_json(self) -> str:
        """The table (:meth:`table`), the threshold and each run's configuration
        as strict JSON (NaN and infinities as ``null``)."""
        document = {
            "threshold": self.threshold,
            "runs": self.table(),
            "configs": {
                label: (r.scenario.to_dict() if r.scenario is not None else None)
                for label, r in zip(self.labels, self.results, strict=True)
            },
        }
        return json.dumps(_json_safe(document), indent=2, allow_nan=False) + "\n"

    # ------------------------------------------------------------------ plots

    def quantities(self) -> list[str]:
        """The quantities of :data:`QUANTITIES` (:data:`QUANTITIES_3D`) this comparison can plot."""
        if self.dimension == 3:
            return list(QUANTITIES_3D)
        return [q for q in QUANTITIES if not q.endswith("_hat") or any(q in r.arrays and len(r) for r in self.results)]

    def plot(self, quantity: str, ax: Any = None) -> Figure:
        """All runs overlaid in one figure of ``quantity`` (see :data:`QUANTITIES`);
        imports matplotlib. ``ax``: Axes (or a sequence of them) to draw into."""
        from auvpath import plots as plotting

        return plotting.plot_comparison(self, quantity, ax=ax)

    def save(self, out_dir: str | os.PathLike[str], *, plots: bool = True, dpi: int = 120) -> list[Path]:
        """Write ``metrics.md``, ``metrics.json`` and (``plots``) one PNG per
        quantity (``trajectory.png``, ``y1.png``, ``s1.png``, ``u.png``,
        ``F.png``, ``Gamma.png`` and, when present, ``q_hat.png``,
        ``p_hat.png``, ``d_hat.png``; 3-D: ``<quantity>.png`` for each of
        :data:`QUANTITIES_3D`) into ``out_dir``; returns the paths."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written = [out / "metrics.md", out / "metrics.json"]
        written[0].write_text(self.to_markdown(), encoding="utf-8")
        written[1].write_text(self.to_json(), encoding="utf-8")
        if plots:
            import matplotlib.pyplot as plt

            for quantity in self.quantities():
                fig = self.plot(quantity)
                try:
                    path = out / f"{quantity}.png"
                    fig.savefig(path, dpi=dpi)
                    written.append(path)
                finally:
                    plt.close(fig)
        return written


def _unique(labels: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for label in labels:
        n = seen.get(label, 0) + 1
        seen[label] = n
        out.append(label if n == 1 else f"{label} #{n}")
    return out


def _formatter(columns: Mapping[str, tuple[str, str]]) -> Callable[[str, Any], str]:
    """A cell formatter using the number formats of ``columns``."""

    def fmt(key: str, value: Any) -> str:
        if value is None:
            return "n/a"
        spec = columns[key][1]
        if not spec or isinstance(value, str):
            return str(value)
        return format(value, spec)

    return fmt


_format_metric = _formatter(COLUMNS)
_format_metric_3d = _formatter(COLUMNS_3D)
_format_metric_3d_current = _formatter(COLUMNS_3D_CURRENT)


def _format_error(key: str, value: Any) -> str:
    if key == "run":
        return str(value)
    return "n/a" if value is None else f"{100.0 * value:+.2f} %"


def _markdown_table(headers: list[str], rows: list[dict[str, Any]], keys: list[str], fmt: Any) -> list[str]:
    def escape(text: str) -> str:
        return text.replace("|", "\\|")

    lines = ["| " + " | ".join(escape(h) for h in headers) + " |", "|" + "---|" * len(headers)]
    for row in rows:
        lines.append("| " + " | ".join(escape(fmt(key, row[key])) for key in keys) + " |")
    return lines


def _json_safe(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_safe(v) for v in value]
    return value


_Source = str | os.PathLike[str] | Mapping[str, Any] | Scenario


def compare(
    scenarios: _Source | Sequence[_Source],
    /,
    *,
    controllers: str | Sequence[str] | None = None,
    labels: Sequence[str] | None = None,
    threshold: float | None = None,
    **overrides: Any,
) -> Comparison:
    """Simulate several runs and compare them.

    Parameters
    ----------
    scenarios:
        One scenario or a sequence of them (bundled names, TOML paths, dicts
        or :class:`Scenario` objects, as for :func:`auvpath.simulate`).
    controllers:
        Controller kinds (``["dynamic", "robust"]`` or ``"dynamic,robust"``;
        3-D: ``"fuzzy,fsmc"``):
        each scenario is run once per kind (``controller.kind`` overridden;
        the keys the kind does not use are dropped, the controller's model
        and model errors are kept). Default: each scenario as it is.
    labels:
        One label per run (default: the scenario name, with ``[kind]`` when
        ``controllers`` is given).
    threshold:
        Error band for the settling time, m (default 0.1 for 2-D runs, 0.5 for 3-D).
    **overrides:
        Changes applied to every scenario, dotted or nested as in
        :func:`auvpath.simulate` (``**{"simulation.duration": 50.0}``).

    Raises
    ------
    ConfigError
        A scenario, override or controller kind is invalid.
    """
    sources: list[_Source]
    if isinstance(scenarios, (str, os.PathLike, Mapping, Scenario)):
        sources = [scenarios]
    else:
        sources = list(scenarios)
    if not sources:
        raise ValueError("compare() needs at least one scenario")
    kinds: list[str | None]
    if controllers is None:
        kinds = [None]
    else:
        kinds = [k.strip() for k in controllers.split(",")] if isinstance(controllers, str) else list(controllers)
        if not kinds:
            raise ValueError("controllers: give at least one controller kind")
    runs: list[Scenario] = []
    names: list[str] = []
    for source in sources:
        base = load_scenario(source, **overrides)  # type: ignore[arg-type]
        for kind in kinds:
            runs.append(base if kind is None else base.with_overrides(controller={"kind": kind}))
            names.append(base.name if kind is None else f"{base.name} [{kind}]")
    dimensions = {sc.dimension for sc in runs}
    if len(dimensions) > 1:
        described = ", ".join(f"{sc.name} ({sc.dimension}-D)" for sc in runs)
        raise ConfigError(
            f"compare: the runs mix 2-D and 3-D scenarios ({described}); compare runs of one dimension", key=None
        )
    if dimensions == {6}:
        raise ConfigError(
            "compare: path-following runs only; 6-DOF open-loop scenarios (vehicle.model = 'remus100') "
            "have no path errors to compare",
            key=None,
        )
    results = [simulate(sc) for sc in runs]
    return Comparison(results, labels if labels is not None else names, threshold=threshold)
