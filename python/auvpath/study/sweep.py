"""Sweeps and Monte Carlo studies: many runs of one scenario, on every core
of this machine or on any :class:`concurrent.futures.Executor` (process
pools, Dask, Ray, mpi4py).

A study is a base scenario and a *design*: a table of overrides, one row per
run, one column per dotted scenario key (:func:`sample` draws one from a
space). :func:`run` runs it in chunks; each chunk is one call of the Rust
batch kernel (``_core.simulate_batch_2d``: a rayon pool, GIL released), and
gives one row per run — its design values, its seed, its status and its
metrics. A run that fails (an override out of range, a divergence) is a row
with its status and message, not an exception.

Seeds: one root ``seed``; run ``i`` gets ``SeedSequence(seed,
spawn_key=(i,))`` as its ``simulation.seed``, so a table does not depend on
the chunk size, the thread count or the engine, and :meth:`SweepResult.rerun`
gives run ``i`` again exactly.

Needs the ``[sweep]`` extra (pandas, scipy, tqdm, pyarrow).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import json
import math
import os
import typing
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from auvpath import _core
from auvpath.errors import AuvPathWarning, ConfigError, SimulationError
from auvpath.results import DEFAULT_THRESHOLD, Result
from auvpath.results.result import METRIC_ORDER_2D
from auvpath.scenario import Scenario, load_scenario, schema
from auvpath.scenario.build import Parts, build, warn_unbracketed
from auvpath.sim import realistic_options, run_built, simulate

__all__ = [
    "RayExecutor",
    "Record",
    "Study",
    "SweepResult",
    "auto_chunk_size",
    "bundled_studies",
    "default_metrics",
    "evaluate",
    "load_study",
    "run",
    "run_seed",
    "sample",
    "summary_table",
    "write_outputs",
]

METHODS = ("sobol", "lhs", "random", "grid")
#: Columns of every table, besides the design's and the metrics.
FIXED_COLUMNS = ("run_id", "seed", "status", "message")
#: Aimed-at work per chunk (s) of the automatic chunk size, and the memory a
#: chunk's arrays may take before metrics reduce them (bytes).
CHUNK_SECONDS = 1.0
CHUNK_BYTES = 64 * 2**20
#: Rough cost of one tick of a 2-D run in the release core (s), for the
#: automatic chunk size only (measured by tools/bench_sweep.py).
TICK_SECONDS = 0.35e-6


# ---------------------------------------------------------------- designs


def _entry(key: str, spec: Any, base: Scenario | None) -> tuple[str, Any]:
    """A space entry as ("range", lo, hi) or ("values", list)."""
    if isinstance(spec, list):
        if not spec:
            raise ConfigError(f"space[{key!r}]: an empty list of values", key=key)
        return ("values", list(spec))
    if isinstance(spec, tuple) and len(spec) == 3 and spec[0] == "rel":
        if base is None:
            raise ConfigError(
                f"space[{key!r}] = {spec!r}: a relative range needs the base scenario (sample(..., scenario=...))",
                key=key,
            )
        value = _lookup(base.to_dict(), key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"space[{key!r}]: the base value {value!r} is not a number", key=key)
        lo, hi = float(spec[1]) * value, float(spec[2]) * value
        return ("range", min(lo, hi), max(lo, hi))
    if isinstance(spec, tuple) and len(spec) == 2:
        lo, hi = float(spec[0]), float(spec[1])
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise ConfigError(f"space[{key!r}] = {spec!r}: expected finite lo <= hi", key=key)
        return ("range", lo, hi)
    raise ConfigError(f"space[{key!r}] = {spec!r}: expected (lo, hi), ('rel', lo, hi) or a list of values", key=key)


def _lookup(config: Mapping[str, Any], key: str) -> Any:
    node: Any = config
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(f"{key}: not a key of the base scenario", key=key)
        node = node[part]
    return node


def sample(
    space: Mapping[str, Any],
    n: int,
    method: str = "sobol",
    seed: int = 0,
    scenario: str | Path | Mapping[str, Any] | Scenario | None = None,
) -> pd.DataFrame:
    """A design: ``n`` rows of overrides drawn from ``space``.

    Parameters
    ----------
    space:
        Dotted scenario key → ``(lo, hi)`` (absolute), ``("rel", lo, hi)``
        (factors of the base scenario's value; needs ``scenario``) or a list
        of values (a grid axis; in the other methods a categorical choice).
    n:
        Runs (``"grid"``: points per range axis; the rows are the product of
        the axes).
    method:
        ``"sobol"`` (scrambled, ``scipy.stats.qmc.Sobol``; a power-of-two
        ``n`` keeps its balance), ``"lhs"`` (``qmc.LatinHypercube``),
        ``"random"`` (uniform) or ``"grid"``.
    seed:
        The seed of the draw.
    """
    from scipy.stats import qmc

    if method not in METHODS:
        raise ConfigError(f"method = {method!r}: allowed {', '.join(METHODS)}", key="method")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ConfigError(f"n = {n!r}: out of range, allowed integer >= 1", key="n")
    base = None if scenario is None else load_scenario(scenario)
    entries = [(k, _entry(k, v, base)) for k, v in space.items()]
    if not entries:
        raise ConfigError("space: no keys", key="space")
    if method == "grid":
        axes = []
        for _, e in entries:
            axes.append(e[1] if e[0] == "values" else list(np.linspace(e[1], e[2], int(n))))
        mesh = np.meshgrid(*[np.arange(len(a)) for a in axes], indexing="ij")
        columns = {k: [axes[j][i] for i in mesh[j].ravel()] for j, (k, _) in enumerate(entries)}
        return pd.DataFrame(columns)
    d = len(entries)
    rng = np.random.default_rng(seed)
    if method == "sobol":
        with warnings.catch_warnings():
            # n not a power of two: documented above, not an error.
            warnings.filterwarnings("ignore", message=".*balance properties.*")
            unit = qmc.Sobol(d, scramble=True, rng=rng).random(int(n))
    elif method == "lhs":
        unit = qmc.LatinHypercube(d, rng=rng).random(int(n))
    else:
        unit = rng.random((int(n), d))
    columns = {}
    for j, (k, e) in enumerate(entries):
        u = unit[:, j]
        if e[0] == "values":
            idx = np.minimum((u * len(e[1])).astype(int), len(e[1]) - 1)
            columns[k] = [e[1][i] for i in idx]
        else:
            columns[k] = e[1] + u * (e[2] - e[1])
    return pd.DataFrame(columns)


def run_seed(seed: int, run_id: int) -> int:
    """The seed of run ``run_id``: the first 63 bits of
    ``SeedSequence(seed, spawn_key=(run_id,))`` (an ``int64``: a TOML and
    Parquet integer)."""
    state = np.random.SeedSequence(int(seed), spawn_key=(int(run_id),)).generate_state(1, np.uint64)[0]
    return int(state >> np.uint64(1))


# ---------------------------------------------------------------- records


@dataclass(frozen=True)
class Record:
    """Arrays kept per run for :attr:`SweepResult.traces`: ``keys`` (names of
    the :class:`~auvpath.Result` arrays, 1-D), every ``every``-th sample."""

    keys: tuple[str, ...]
    every: int = 1

    def __init__(self, keys: Iterable[str] | str, every: int = 1) -> None:
        keys = (keys,) if isinstance(keys, str) else tuple(keys)
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ConfigError(f"every = {every!r}: out of range, allowed integer >= 1", key="record.every")
        object.__setattr__(self, "keys", keys)
        object.__setattr__(self, "every", every)


def _record(record: Record | Iterable[str] | str | None) -> Record | None:
    if record is None or isinstance(record, Record):
        return record
    return Record(record)


# ---------------------------------------------------------------- one chunk


@dataclass
class _Task:
    """What a worker needs for one chunk (pickled to it)."""

    #: The validated, defaults-filled base scenario (``Scenario.to_dict()``).
    scenario: dict[str, Any]
    run_ids: list[int]
    #: The chunk's rows of the design (its overrides: :attr:`rows`).
    design: pd.DataFrame
    #: The root seed (its runs' seeds: :attr:`seeds`).
    seed: int
    metrics: list[str]
    record: Record | None
    threads: int | None
    on_error: str
    #: Per row: its overrides may be patched into ``scenario`` directly
    #: (checked by :func:`_fast_rows`), else the row is validated in full.
    fast: list[bool] | None = None
    #: The overrides and the seed of each run, filled by :meth:`open` in
    #: the worker (not in the driving process, where they would be serial
    #: work before the first chunk starts).
    rows: list[dict[str, Any]] = field(default_factory=list)
    seeds: list[int] = field(default_factory=list)

    def open(self) -> None:
        self.rows = _design_rows(self.design)
        self.seeds = [run_seed(self.seed, i) for i in self.run_ids]


@dataclass
class _ChunkOut:
    rows: list[dict[str, Any]]
    traces: dict[str, np.ndarray] | None = None
    lengths: list[int] = field(default_factory=list)


def _native(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    return value


def _patch(data: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` with the dotted ``overrides`` set (the tables on their paths
    copied, the rest shared: ``data`` is not changed)."""
    out = dict(data)
    copied: set[int] = set()
    for key, value in overrides.items():
        *parents, last = key.split(".")
        node = out
        for part in parents:
            child = node[part]
            if id(child) not in copied:
                child = dict(child)
                copied.add(id(child))
                node[part] = child
            node = child
        node[last] = value
    return out


class _Run:
    """One run of a chunk, set up: its configuration (validated), its core
    objects, and the notes of its set-up."""

    __slots__ = ("built", "data", "failure", "note", "scenario")

    def __init__(self) -> None:
        self.data: dict[str, Any] | None = None
        self.scenario: Scenario | None = None
        self.built: Any = None
        self.failure: tuple[str, str] | None = None
        self.note = ""

    @property
    def dimension(self) -> int:
        assert self.data is not None
        model = self.data["vehicle"]["model"]
        return 6 if model in schema.VEHICLES_6DOF else 3 if model == schema.VEHICLE_3D else 2


def _set_up(task: _Task, i: int, parts: Parts | None = None) -> _Run:
    """Run ``i`` of ``task``: its overrides patched into the validated base
    (a fast row: the Rust constructors of :func:`build` check the ranges the
    core has; the plant, current and path of sections no override changes
    are the chunk's ``parts``), or validated in full."""
    run = _Run()
    row = {**task.rows[i], "simulation.seed": task.seeds[i]}
    try:
        # A run's warnings (q bounds that miss a misestimated model's q, ...)
        # go to its message: a sweep of 1,000 runs does not print 1,000 of them.
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", AuvPathWarning)
            if task.fast is not None and task.fast[i]:
                # numbers of the schema: as its validator normalises them
                over = {k: float(v) for k, v in task.rows[i].items()}
                data = run.data = _patch(task.scenario, {**over, "simulation.seed": task.seeds[i]})
                run.built = build(data, parts)
                if run.dimension == 2:  # as Scenario() does
                    warn_unbracketed(data["controller"], run.built.model)
            else:
                run.scenario = load_scenario(task.scenario, **row)
                run.built = run.scenario.build()
                run.data = run.scenario.to_dict()
        texts = [str(w.message) for w in caught if issubclass(w.category, AuvPathWarning)]
        for w in caught:
            if not issubclass(w.category, AuvPathWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if texts:
            run.note = "warning: " + "; ".join(dict.fromkeys(texts))
    except ConfigError as e:
        if task.on_error == "raise":
            raise
        run.failure = ("config_error", str(e))
        run.data = None
    return run


#: Sections whose own validator compares numeric values (``duration >= dt``):
#: their keys are always validated in full.
_CROSS_CHECKED = ("simulation.dt", "simulation.duration")


def _number_bounds(node: Any, key: str) -> dict[str, Any] | None:
    """The JSON Schema of the plain number field ``key`` of the validated
    model ``node`` (``{"type": "number", "minimum"/"exclusiveMinimum": ...}``),
    or None if it is not one (a table, a list, a string, a selector)."""
    from pydantic import BaseModel, WithJsonSchema

    *parents, last = key.split(".")
    for part in parents:
        node = getattr(node, part, None)
        if not isinstance(node, BaseModel):
            return None
    info = type(node).model_fields.get(last)
    if info is None:
        return None
    metadata = list(info.metadata)
    for arg in typing.get_args(info.annotation):  # ``number(...) | None``
        metadata.extend(getattr(arg, "__metadata__", ()))
    for item in metadata:
        if isinstance(item, WithJsonSchema) and isinstance(item.json_schema, dict):
            js = item.json_schema
            if js.get("type") == "number" and set(js) <= {"type", "minimum", "exclusiveMinimum"}:
                return js
    return None


def _fast_rows(base: Scenario, frame: pd.DataFrame) -> list[bool] | None:
    """Which rows may patch their overrides into the validated base instead
    of validating a whole scenario each (the sweep's per-run cost).

    The base is validated once; each design column once, vectorised: it must
    be a plain number field of the schema (its own bounds checked on the
    whole column here; the ranges the core has are checked by the Rust
    constructors of each run's build) whose value nothing else derives from
    — checked by validating the base with every column at a value other
    than the base's, in full, and comparing with the patched base (a key another
    default follows, such as ``controller.u_d`` for a defaulted
    ``initial.u``, or a vehicle parameter for a defaulted controller model,
    differs and makes the design slow). A row with a value outside the schema's bounds is validated
    in full (its error is the schema's). None: no row is fast."""
    if base.dimension != 2 or realistic_options(base) or len(frame) == 0:
        return None
    from auvpath.scenario.load import _adapter

    data = base.to_dict()
    model = _adapter().validate_python(data)
    good = np.ones(len(frame), dtype=bool)
    # Per column, a probe value other than the base's (a value a derived
    # default copies shows only when it differs from the base's).
    probe: dict[str, float] = {}
    for key in frame.columns:
        col = frame[key]
        js = None if key in _CROSS_CHECKED else _number_bounds(model, str(key))
        if js is None or col.dtype.kind not in "fi":
            return None
        v = col.to_numpy(dtype=np.float64)
        ok = np.isfinite(v)
        if "minimum" in js:
            ok &= v >= js["minimum"]
        if "exclusiveMinimum" in js:
            ok &= v > js["exclusiveMinimum"]
        good &= ok
        if not ok.any():
            return None
        try:
            current = _lookup(data, str(key))
        except ConfigError:  # not in the base (an optional key): no value
            current = None
        candidates = [float(x) for x in (v[ok].max(), v[ok].min()) if float(x) != current]
        probe[str(key)] = candidates[0] if candidates else float(v[ok][0])
    if not good.any():
        return None
    # All columns in one probe; if the core rejects that combination, one
    # probe per column (a probe the core rejects says nothing: skipped).
    probes = [probe] if len(probe) == 1 else [probe, *({k: x} for k, x in probe.items())]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AuvPathWarning)
        for i, one in enumerate(probes):
            try:
                full = load_scenario(base, **one).to_dict()
            except ConfigError:
                continue  # the core's range: the runs' builds report it
            if full != _patch(data, one):
                return None
            if i == 0:
                break
    return [bool(g) for g in good]


def _batch_arrays(out: Mapping[str, Any], j: int) -> dict[str, Any]:
    """Run ``j``'s arrays of a batch output (views)."""
    off = out["offsets"]
    a, b = int(off[j]), int(off[j + 1])
    d: dict[str, Any] = {k: out[k][a:b] for k in _core.COLUMNS_2D}
    if out["switches"][j] is not None:
        for k in ("q_hat", "p_hat", "d_hat"):
            d[k] = out[k][a:b]
    if out["los"][j]:
        d["psi_d"] = out["psi_d"][a:b]
        d["r_d"] = out["r_d"][a:b]
        name = out["los_estimate_name"][j]
        if name is not None:
            d[name] = out["los_estimate"][a:b]
    return d


def _batch(task: _Task, runs: Sequence[_Run], which: list[int]) -> dict[str, Any]:
    """The batch kernel on the runs ``which`` (2-D, plain loop): metrics in
    Rust; the arrays only when the chunk records some."""
    datas = [runs[i].data for i in which]
    builts = [runs[i].built for i in which]
    sims = [d["simulation"] for d in datas]  # type: ignore[index]
    ctrls = [d["controller"] for d in datas]  # type: ignore[index]
    return _core.simulate_batch_2d(  # type: ignore[no-any-return]
        [b.plant for b in builts],
        [b.controller for b in builts],
        [b.initial for b in builts],
        [s["dt"] for s in sims],
        [s["duration"] for s in sims],
        [s["substeps"] for s in sims],
        threads=task.threads,
        currents=[b.current for b in builts],
        u_d=[c["u_d"] for c in ctrls],
        ilos=[(c["kappa"], c["lookahead"]) if c.get("guidance") == "ilos" else None for c in ctrls],
        threshold=DEFAULT_THRESHOLD[2],
        arrays=task.record is not None,
    )


def _kernel_metrics(out: Mapping[str, Any], j: int, cols: Mapping[str, list[Any]]) -> dict[str, Any]:
    """Run ``j``'s metrics from the kernel's columns (as ``Result.metrics()``)."""
    m: dict[str, Any] = {}
    for k in METRIC_ORDER_2D:
        v = cols[k][j]
        if k in _core.METRIC_FLAGS_2D:
            m[k] = None if math.isnan(v) else bool(v)
        else:
            m[k] = None if math.isnan(v) else v
    switches = out["switches"][j]
    m["samples"] = int(out["samples"][j])
    m["switches"] = None if switches is None else sum(switches)
    m["psi_wraps"] = out["psi_wraps"][j]
    return m


def _run_chunk(task: _Task) -> _ChunkOut:
    """Run one chunk (module level: executors pickle it by name)."""
    task.open()
    n = len(task.run_ids)
    parts = Parts()
    runs = [_set_up(task, i, parts) for i in range(n)]
    # The batch kernel runs the plain 2-D loop; a run with actuator limits,
    # sensors or a fault policy (SPEC section 13) takes the realistic loop of
    # simulate(), one by one, like the 3-D runs.
    extras: dict[int, dict[str, Any]] = {}
    for i, r in enumerate(runs):
        if r.data is not None and r.dimension == 2:
            extras[i] = realistic_options(r.data)
    batch = [i for i, opts in extras.items() if not opts]
    # Per run: (status, message, metrics, arrays or None).
    done: dict[int, tuple[str, str, dict[str, Any], Mapping[str, Any] | None]] = {}
    if batch:
        out = _batch(task, runs, batch)
        cols = {k: v.tolist() for k, v in out["metrics"].items()}
        for j, i in enumerate(batch):
            arrays = _batch_arrays(out, j) if task.record is not None else None
            done[i] = (out["status"][j], out["message"][j], _kernel_metrics(out, j, cols), arrays)
    for i, r in enumerate(runs):
        if r.data is None or i in done:
            continue
        if r.scenario is None:  # a fast row off the batch kernel: Result needs the Scenario
            r.scenario = load_scenario(task.scenario, **task.rows[i], **{"simulation.seed": task.seeds[i]})
        sc = r.scenario
        result = run_built(sc, r.built, extras.get(i, {}))
        m = result.metrics_3d() if result.dimension == 3 else result.metrics()
        done[i] = (result.status, result.message, m, result.arrays)
    rows = []
    keep = task.record
    traces: dict[str, list[np.ndarray]] = {k: [] for k in keep.keys} if keep else {}
    lengths = []
    for i in range(n):
        r = runs[i]
        arrays: Mapping[str, Any] | None = None
        if r.failure is not None:
            status, message = r.failure
            metric_values: dict[str, Any] = dict.fromkeys(task.metrics)
        else:
            status, message, m, arrays = done[i]
            if r.note:
                message = f"{message}; {r.note}" if message else r.note
            if status != "ok" and task.on_error == "raise":
                raise SimulationError(f"run {task.run_ids[i]}: {message}", status)
            metric_values = {k: m.get(k) for k in task.metrics}
        row = {"run_id": task.run_ids[i], **task.rows[i], "seed": task.seeds[i], "status": status, "message": message}
        row.update(metric_values)
        rows.append(row)
        if keep:
            length = 0
            for k in keep.keys:
                if arrays is None:
                    values = np.empty(0)
                else:
                    if k not in arrays:
                        raise ConfigError(f"record: {k!r} is not an array of the runs", key="record")
                    values = np.asarray(arrays[k])[:: keep.every]
                    if values.ndim != 1:
                        raise ConfigError(f"record: {k!r} is not a 1-D array", key="record")
                traces[k].append(np.asarray(values, dtype=np.float64))
                length = len(values)
            lengths.append(length)
    stacked = None
    if keep:
        width = max(lengths, default=0)
        stacked = {}
        for k, values_list in traces.items():
            block = np.full((n, width), np.nan)
            for i, v in enumerate(values_list):
                block[i, : len(v)] = v
            stacked[k] = block
    return _ChunkOut(rows=rows, traces=stacked, lengths=lengths)


# ---------------------------------------------------------------- tables


def _table(rows: list[dict[str, Any]], design_columns: Sequence[str], metrics: Sequence[str]) -> pd.DataFrame:
    """The table of a sweep from its rows (any order): sorted by run_id, the
    columns in a fixed order, dtypes from the values (the same table
    whatever the chunking)."""
    rows = sorted(rows, key=lambda r: int(r["run_id"]))
    order = ["run_id", *design_columns, "seed", "status", "message", *metrics]
    data: dict[str, Any] = {}
    for col in order:
        values = [_native(r.get(col)) for r in rows]
        present = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
        if col in ("run_id", "seed"):
            data[col] = np.array(values, dtype=np.int64)
        elif col in ("status", "message"):
            data[col] = pd.array([str(v) for v in values], dtype="string")
        elif present and all(isinstance(v, bool) for v in present):
            data[col] = pd.array(values, dtype="boolean")
        elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
            data[col] = np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
        else:
            data[col] = pd.array([None if v is None else v for v in values], dtype=object)
    return pd.DataFrame(data, columns=order)


def _design(design: Any) -> pd.DataFrame:
    if isinstance(design, pd.DataFrame):
        frame = design.reset_index(drop=True)
    elif isinstance(design, Mapping):
        frame = pd.DataFrame(dict(design))
    else:
        frame = pd.DataFrame(list(design))
    for col in frame.columns:
        if not isinstance(col, str) or not col or col in FIXED_COLUMNS:
            raise ConfigError(f"design column {col!r}: expected a dotted scenario key", key="design")
    return frame


def _design_rows(frame: pd.DataFrame) -> list[dict[str, Any]]:
    return [{k: _native(v) for k, v in row.items()} for row in frame.to_dict("records")]


def default_metrics(scenario: Scenario) -> list[str]:
    """The scalar metrics of ``scenario``'s runs (the keys of
    :meth:`Result.metrics`, or ``metrics_3d`` in 3-D, besides ``status``)."""
    dt = scenario["simulation"]["dt"]
    probe = simulate(scenario, **{"simulation.duration": dt})
    m = probe.metrics_3d() if probe.dimension == 3 else probe.metrics()
    return [k for k, v in m.items() if k != "status" and not isinstance(v, (list, tuple, dict))]


# ---------------------------------------------------------------- results


class SweepResult:
    """The outcome of :func:`run`: the table (:attr:`table`), the recorded
    traces (:attr:`traces`) and the means to rerun any run in full."""

    def __init__(
        self,
        scenario: Scenario,
        design: pd.DataFrame,
        table: pd.DataFrame,
        seed: int,
        traces: Any = None,
    ) -> None:
        self.scenario = scenario
        self.design = design
        self.table = table
        self.seed = seed
        self._traces = traces

    @property
    def traces(self) -> Any:
        """An :class:`xarray.Dataset` with dims ``(run, time)`` of the recorded
        keys (``None`` without ``record``); a failed run's missing samples are
        NaN. ``time`` is the base scenario's ``dt`` times the decimation."""
        return self._traces

    @property
    def failures(self) -> pd.DataFrame:
        """The rows whose status is not ``"ok"``."""
        return self.table[self.table["status"] != "ok"]

    def overrides(self, i: int) -> dict[str, Any]:
        """Run ``i``'s overrides, with its ``simulation.seed``."""
        row = _design_rows(self.design.iloc[[i]])[0]
        return {**row, "simulation.seed": int(self.table["seed"].iloc[i])}

    def rerun(self, i: int) -> Result:
        """Run ``i`` again alone, as a full :class:`~auvpath.Result`: the same
        arrays and metrics as the sweep's run ``i``."""
        return simulate(self.scenario, **self.overrides(i))

    def plot(self, metric: str, by: str | Sequence[str] | None = None) -> Any:
        """A figure of ``metric``: its histogram and ECDF (``by=None``), a
        scatter against one design column, or a heat map (a grid design) /
        coloured scatter against two."""
        import matplotlib.pyplot as plt

        ok = self.table[self.table["status"] == "ok"]
        values = pd.to_numeric(ok[metric], errors="coerce").to_numpy(dtype=float)
        if by is None:
            fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
            finite = values[np.isfinite(values)]
            ax1.hist(finite, bins=max(5, min(50, int(np.sqrt(max(len(finite), 1))))))
            ax1.set_xlabel(metric)
            ax1.set_ylabel("runs")
            xs = np.sort(finite)
            ax2.step(xs, np.arange(1, len(xs) + 1) / max(len(xs), 1), where="post")
            ax2.set_xlabel(metric)
            ax2.set_ylabel("ECDF")
            failed = len(self.table) - len(ok)
            fig.suptitle(f"{metric}: {len(ok)} runs ok, {failed} failed")
            fig.tight_layout()
            return fig
        cols = [by] if isinstance(by, str) else list(by)
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        if len(cols) == 1:
            ax.scatter(ok[cols[0]], values, s=12)
            ax.set_xlabel(cols[0])
            ax.set_ylabel(metric)
        elif len(cols) == 2:
            a, b = cols
            grid = ok.assign(_v=values).pivot_table(index=b, columns=a, values="_v", aggfunc="mean")
            if grid.size == len(ok) and grid.notna().all().all():
                mesh = ax.pcolormesh(
                    grid.columns.to_numpy(float), grid.index.to_numpy(float), grid.to_numpy(), shading="nearest"
                )
            else:
                mesh = ax.scatter(ok[a], ok[b], c=values, s=14)
            fig.colorbar(mesh, ax=ax, label=metric)
            ax.set_xlabel(a)
            ax.set_ylabel(b)
        else:
            raise ValueError("plot: by is one design column or two")
        fig.tight_layout()
        return fig


# ---------------------------------------------------------------- running


def _workers(executor: Any) -> int:
    """How many workers an executor has (a guess when it does not say)."""
    for attr in ("_max_workers", "num_workers"):
        value = getattr(executor, attr, None)
        if isinstance(value, int) and value > 0:
            return value
    client = getattr(executor, "_client", None)
    if client is not None:
        with contextlib.suppress(Exception):  # any client failure: fall back to the cores
            return max(1, sum(client.nthreads().values()))
    return os.cpu_count() or 1


def auto_chunk_size(scenario: Scenario, n: int, workers: int, recording: bool = True) -> int:
    """About :data:`CHUNK_SECONDS` of one core's work per chunk (from the run's ticks),
    at most :data:`CHUNK_BYTES` of arrays when the runs record (``recording``:
    a sweep with ``record``; a metrics-only run records nothing), and at least
    four chunks per worker when there are enough runs."""
    sim = scenario["simulation"]
    ticks = max(1, round(sim["duration"] / sim["dt"])) * sim["substeps"]
    per_run = ticks * TICK_SECONDS
    size = max(1, int(CHUNK_SECONDS / per_run))
    if recording:
        size = min(size, max(1, CHUNK_BYTES // ((ticks + 1) * 8 * 31)))
    return max(1, min(size, math.ceil(n / (4 * max(1, workers)))))


def _hash(value: Any) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True, default=str).encode()).hexdigest()


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("auvpath")
    except metadata.PackageNotFoundError:  # running from a source tree
        return "0+unknown"


#: The Zarr store of a sweep's traces, in its ``out`` directory.
TRACES_STORE = "traces.zarr"
#: Samples per Zarr chunk along ``time``.
TRACE_CHUNK_SAMPLES = 4096


def _zarr() -> Any:
    try:
        import zarr
    except ImportError:
        raise ImportError(
            "sweep.run(record=..., out=...): the traces of a sweep with an out directory are written to a "
            "Zarr store, which needs zarr (pip install 'auvpath[zarr]'); without out= they are kept in memory"
        ) from None
    return zarr


def _trace_array(zarr: Any, group: Any, key: str, n: int, rows: int) -> Any:
    """A ``(run, time)`` float64 array of ``n`` runs, no samples yet (it grows
    along ``time``), NaN-filled, chunked by ``rows`` runs (the sweep's chunk)."""
    chunks = (max(1, min(rows, n)), TRACE_CHUNK_SAMPLES)
    if int(zarr.__version__.split(".")[0]) >= 3:
        return group.create_array(
            key, shape=(n, 0), chunks=chunks, dtype="float64", fill_value=np.nan, dimension_names=("run", "time")
        )
    array = group.create_dataset(key, shape=(n, 0), chunks=chunks, dtype="float64", fill_value=np.nan)
    array.attrs["_ARRAY_DIMENSIONS"] = ["run", "time"]
    return array


class _Store:
    """``out=dir``: a manifest, one Parquet part per finished chunk (written
    then renamed: whole or absent) and, with records, the traces in one Zarr
    store (``traces.zarr``: one ``(run, time)`` array per key, NaN where
    nothing was written). A chunk's traces are written before its part, by
    the one process that drives the sweep, and Zarr writes each storage
    chunk whole (a temporary file renamed): a part that exists has its
    traces, and a chunk that is run again after a stop rewrites the same
    values."""

    def __init__(
        self, root: Path, manifest: dict[str, Any], resume: bool, record: Record | None = None, n: int = 0, rows: int = 1
    ) -> None:
        self.root = root
        self.record = record
        self.traces: Any = None
        if record is not None:
            zarr = _zarr()  # before anything is written: a clear error if missing
        root.mkdir(parents=True, exist_ok=True)
        path = root / "manifest.json"
        if path.exists():
            old = json.loads(path.read_text(encoding="utf-8"))
            if not resume:
                raise ConfigError(
                    f"out = {str(root)!r}: holds a sweep; pass resume=True or another directory", key="out"
                )
            diff = [k for k in manifest if old.get(k) != manifest[k]]
            if diff:
                raise ConfigError(
                    f"out = {str(root)!r}: its manifest does not match this sweep ({', '.join(diff)} differ); "
                    "resume only the same scenario, design, seed, metrics, records and version",
                    key="out",
                )
        else:
            tmp = root / "manifest.json.tmp"
            tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True), encoding="utf-8")
            tmp.replace(path)
        if record is not None:
            where = str(root / TRACES_STORE)
            if (root / TRACES_STORE).exists():
                self.traces = zarr.open_group(where, mode="r+")
            else:
                group = zarr.open_group(where, mode="w")
                for k in record.keys:
                    _trace_array(zarr, group, k, n, rows)
                self.traces = group

    def parts(self) -> list[Path]:
        return sorted((self.root / "parts").glob("part-*.parquet"))

    def load(self) -> list[dict[str, Any]]:
        rows: list[dict[str, Any]] = []
        for part in self.parts():
            frame = pd.read_parquet(part)
            rows.extend({k: _from_parquet(v) for k, v in r.items()} for r in frame.to_dict("records"))
        return rows

    def write_traces(self, out: _ChunkOut) -> None:
        """The chunk's traces into the Zarr arrays, at its runs' rows."""
        assert out.traces is not None and self.traces is not None
        ids = [int(r["run_id"]) for r in out.rows]
        for k, block in out.traces.items():
            array = self.traces[k]
            width = block.shape[1]
            if width > array.shape[1]:
                array.resize((array.shape[0], width))
            j = 0
            while j < len(ids):  # runs of consecutive run ids: one slice each
                e = j + 1
                while e < len(ids) and ids[e] == ids[e - 1] + 1:
                    e += 1
                array[ids[j] : ids[e - 1] + 1, :width] = block[j:e]
                j = e

    def dataset(self, table: pd.DataFrame, keep: Record, base: Scenario) -> Any:
        """The traces as an :class:`xarray.Dataset` backed by the Zarr store
        (read lazily, with dask)."""
        import xarray as xr

        ds = xr.open_zarr(str(self.root / TRACES_STORE), consolidated=False)
        width = ds.sizes.get("time", 0)
        dt = base["simulation"]["dt"] * keep.every
        return ds.assign_coords(
            run=np.arange(ds.sizes["run"]),
            time=np.arange(width) * dt,
            status=("run", table["status"].to_numpy(dtype=object)),
        )

    def write(self, index: int, out: _ChunkOut, columns: Sequence[str]) -> None:
        parts = self.root / "parts"
        parts.mkdir(exist_ok=True)
        first = int(out.rows[0]["run_id"])
        name = f"part-{first:09d}-{index:06d}"
        frame = pd.DataFrame([{c: _native(r.get(c)) for c in columns} for r in out.rows], columns=list(columns))
        for c in frame.columns:
            if frame[c].dtype == object:
                frame[c] = frame[c].map(
                    lambda v: v if v is None or isinstance(v, (bool, int, float, str)) else json.dumps(v)
                )
        if out.traces is not None:
            self.write_traces(out)
        tmp = parts / f"{name}.parquet.tmp"
        frame.to_parquet(tmp, index=False)
        tmp.replace(parts / f"{name}.parquet")


def _from_parquet(value: Any) -> Any:
    value = _native(value)
    if isinstance(value, float) and math.isnan(value):
        return None
    if value is pd.NA:
        return None
    return value


def _progress(progress: bool | Callable[[int, int, int], Any], total: int, done: int, failed: int) -> Any:
    """The tqdm bar (or ``None``); a callable is called instead."""
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return None
        bar = tqdm(total=total, initial=done, unit="run", desc="sweep")
        bar.set_postfix(failed=failed)
        return bar
    return None


def run(
    scenario: str | Path | Mapping[str, Any] | Scenario,
    design: pd.DataFrame | Mapping[str, Sequence[Any]] | Iterable[Mapping[str, Any]],
    metrics: Sequence[str] | None = None,
    record: Record | Iterable[str] | str | None = None,
    seed: int = 0,
    executor: cf.Executor | None = None,
    chunk_size: int | str = "auto",
    threads: int | None = None,
    out: str | os.PathLike[str] | None = None,
    resume: bool = True,
    progress: bool | Callable[[int, int, int], Any] = True,
    on_error: str = "record",
) -> SweepResult:
    """Run every row of ``design`` on ``scenario``.

    Parameters
    ----------
    scenario:
        The base scenario (a :class:`~auvpath.Scenario`, a TOML path, a
        bundled name or a dict).
    design:
        One row per run, columns named by dotted scenario keys (a
        DataFrame, a dict of columns or a list of dicts; :func:`sample`).
    metrics:
        Names of :meth:`~auvpath.Result.metrics` to keep (default: all its
        scalar metrics).
    record:
        Arrays to keep per run (:class:`Record`, or names: every sample).
    seed:
        The root seed (see the module's docstring).
    executor:
        ``None``: in this process, on ``threads`` cores (all by default, or
        ``AUVPATH_NUM_THREADS``). Any :class:`concurrent.futures.Executor`
        (a ``ProcessPoolExecutor`` with the spawn context,
        ``dask.distributed.Client.get_executor()``, :class:`RayExecutor`,
        ``mpi4py.futures``): each chunk is one task of
        ``auvpath.study.sweep._run_chunk`` using ``threads`` threads (1 by
        default).
    chunk_size:
        Runs per chunk, or ``"auto"`` (about a second of work).
    out:
        A directory: manifest, one Parquet part per finished chunk and, with
        ``record``, the traces in the Zarr store ``traces.zarr`` (needs the
        ``[zarr]`` extra; :attr:`SweepResult.traces` then reads it lazily).
    resume:
        With ``out``: skip the runs whose part is there (the manifest must
        match this sweep).
    progress:
        A tqdm bar (``True``), none (``False``), or a callable
        ``progress(done, total, failed)`` called as chunks finish.
    on_error:
        ``"record"``: a failing run is a row (its status, message); ``"raise"``:
        the first failure raises.
    """
    if on_error not in ("record", "raise"):
        raise ConfigError(f"on_error = {on_error!r}: allowed 'record' or 'raise'", key="on_error")
    base = load_scenario(scenario)
    frame = _design(design)
    keep = _record(record)
    chosen = list(metrics) if metrics is not None else default_metrics(base)
    n = len(frame)
    workers = 1 if executor is None else _workers(executor)
    if chunk_size == "auto":
        size = auto_chunk_size(base, n, workers, recording=keep is not None)
    elif isinstance(chunk_size, int) and not isinstance(chunk_size, bool) and chunk_size >= 1:
        size = chunk_size
    else:
        raise ConfigError(f"chunk_size = {chunk_size!r}: allowed 'auto' or an integer >= 1", key="chunk_size")
    base_dict = base.to_dict()
    columns = ["run_id", *frame.columns, "seed", "status", "message", *chosen]
    done_rows: list[dict[str, Any]] = []
    store = None
    if out is not None:
        manifest = {
            "scenario": _hash(base_dict),
            "design": _hash(_design_rows(frame)),
            "seed": int(seed),
            "n": n,
            "metrics": chosen,
            "record": None if keep is None else {"keys": list(keep.keys), "every": keep.every},
            "version": _version(),
        }
        store = _Store(Path(out), manifest, resume, keep, n, size)
        done_rows = store.load()
    finished = {int(r["run_id"]) for r in done_rows}
    todo = [i for i in range(n) if i not in finished]
    task_threads = threads if executor is None else (threads or 1)
    fast = _fast_rows(base, frame)
    tasks = [
        _Task(
            base_dict,
            ids,
            frame.iloc[ids],
            int(seed),
            chosen,
            keep,
            task_threads,
            on_error,
            None if fast is None else [fast[i] for i in ids],
        )
        for ids in (todo[k : k + size] for k in range(0, len(todo), size))
    ]
    failed = sum(r["status"] != "ok" for r in done_rows)
    bar = _progress(progress, n, len(done_rows), failed)
    results: list[_ChunkOut] = []

    def finish(index: int, chunk: _ChunkOut) -> None:
        nonlocal failed
        if store is not None:
            store.write(index, chunk, columns)
        results.append(chunk)
        bad = sum(r["status"] != "ok" for r in chunk.rows)
        failed += bad
        if bar is not None:
            bar.update(len(chunk.rows))
            bar.set_postfix(failed=failed)
        elif callable(progress) and progress is not True:
            progress(len(done_rows) + sum(len(c.rows) for c in results), n, failed)

    try:
        if executor is None:
            # Two chunks in flight: one's Python part (scenarios, metrics; GIL)
            # overlaps the other's Rust part (the pool; no GIL). With one
            # thread, one chunk: `threads` caps the cores a sweep uses.
            flight = 1 if _core.batch_threads(threads) == 1 else 2
            with cf.ThreadPoolExecutor(flight, thread_name_prefix="auvpath-sweep") as local:
                _drive(local, tasks, flight, finish)
        else:
            _drive(executor, tasks, 4 * max(1, workers), finish)
    finally:
        if bar is not None:
            bar.close()
    all_rows = done_rows + [r for c in results for r in c.rows]
    table = _table(all_rows, list(frame.columns), chosen)
    traces = None
    if keep is not None and store is not None:
        traces = store.dataset(table, keep, base)
    elif keep is not None:
        per_run: dict[int, dict[str, np.ndarray]] = {}
        for c in results:
            assert c.traces is not None
            for j, r in enumerate(c.rows):
                per_run[int(r["run_id"])] = {k: c.traces[k][j] for k in keep.keys}
        traces = _dataset(per_run, table, keep, base)
    return SweepResult(base, frame, table, int(seed), traces)


def _drive(executor: cf.Executor, tasks: list[_Task], limit: int, finish: Callable[[int, _ChunkOut], None]) -> None:
    """Submit the chunks, at most ``limit`` in flight; ``finish`` each as it completes."""
    pending: dict[cf.Future[_ChunkOut], int] = {}
    queue = list(enumerate(tasks))
    try:
        while queue or pending:
            while queue and len(pending) < limit:
                index, task = queue.pop(0)
                pending[executor.submit(_run_chunk, task)] = index
            complete, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
            for fut in complete:
                index = pending.pop(fut)
                finish(index, fut.result())
    finally:
        for fut in pending:
            fut.cancel()


def _dataset(per_run: Mapping[int, Mapping[str, np.ndarray]], table: pd.DataFrame, keep: Record, base: Scenario) -> Any:
    import xarray as xr

    ids = [int(i) for i in table["run_id"]]
    width = max((len(v) for r in per_run.values() for v in r.values()), default=0)
    data = {}
    for k in keep.keys:
        block = np.full((len(ids), width), np.nan)
        for row, i in enumerate(ids):
            v = np.asarray(per_run[i][k])
            v = v[:width]
            block[row, : len(v)] = v
        data[k] = (("run", "time"), block)
    dt = base["simulation"]["dt"] * keep.every
    return xr.Dataset(
        data,
        coords={"run": ids, "time": np.arange(width) * dt, "status": ("run", table["status"].to_numpy(dtype=object))},
    )


def evaluate(
    scenario: str | Path | Mapping[str, Any] | Scenario,
    X: Any,
    names: Sequence[str],
    metric: str,
    **kwargs: Any,
) -> np.ndarray:
    """Array in, array out (SALib, Optuna and friends): the ``metric`` of
    each row of ``X`` (shape ``(n, len(names))``; column j sets scenario key
    ``names[j]``); NaN for a failed run. ``kwargs`` go to :func:`run`."""
    values = np.atleast_2d(np.asarray(X, dtype=float))
    if values.shape[1] != len(names):
        raise ConfigError(f"X: {values.shape[1]} columns for {len(names)} names", key="X")
    kwargs.setdefault("progress", False)
    result = run(scenario, pd.DataFrame(values, columns=list(names)), metrics=[metric], **kwargs)
    out = np.array(pd.to_numeric(result.table[metric], errors="coerce"), dtype=float)
    out[result.table["status"].to_numpy() != "ok"] = np.nan
    return out


# ---------------------------------------------------------------- Ray


class RayExecutor(cf.Executor):
    """Ray as a :class:`concurrent.futures.Executor` (Ray has none): each
    ``submit`` is one ``ray.remote`` task, its ``ObjectRef`` as a future.
    Needs ``ray`` (the ``[ray]`` extra) and an initialised Ray
    (``ray.init(...)``, or ``address`` here)."""

    def __init__(self, address: str | None = None, num_cpus: float = 1.0, **init: Any) -> None:
        import ray

        if not ray.is_initialized():
            ray.init(address=address, **init)
        self._ray = ray
        self._num_cpus = num_cpus
        self._remote: dict[Any, Any] = {}
        self._max_workers = max(1, int(ray.available_resources().get("CPU", 1)))

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future[Any]:
        remote = self._remote.get(fn)
        if remote is None:
            remote = self._remote[fn] = self._ray.remote(num_cpus=self._num_cpus)(fn)
        return remote.remote(*args, **kwargs).future()  # type: ignore[no-any-return]

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._remote.clear()


# ---------------------------------------------------------------- study specs

#: The keys of a study spec (TOML; see docs/studies.md).
SPEC_KEYS = (
    "docs_n",
    "name",
    "description",
    "scenario",
    "set",
    "space",
    "n",
    "method",
    "seed",
    "metrics",
    "record",
    "chunk_size",
    "plots",
)


@dataclass
class Study:
    """A study spec: the base scenario (with ``set`` overrides), the space
    and its draw, the metrics, the records and the summary figures."""

    name: str
    description: str
    scenario: Scenario
    space: dict[str, Any]
    n: int
    method: str
    seed: int
    metrics: list[str] | None
    record: Record | None
    chunk_size: int | str
    plots: list[dict[str, Any]]
    #: Runs of the documentation's figure (a small ``n``), if the spec says.
    docs_n: int | None = None

    def design(self) -> pd.DataFrame:
        """The design the spec draws."""
        return sample(self.space, self.n, method=self.method, seed=self.seed, scenario=self.scenario)

    def run(self, **kwargs: Any) -> SweepResult:
        """:func:`run` of the spec (``kwargs``: executor, out, threads, …)."""
        kwargs.setdefault("chunk_size", self.chunk_size)
        return run(self.scenario, self.design(), metrics=self.metrics, record=self.record, seed=self.seed, **kwargs)


def _space_entry(key: str, spec: Any) -> Any:
    if isinstance(spec, Mapping) and len(spec) == 1:
        ((kind, value),) = spec.items()
        if kind == "range" and isinstance(value, list) and len(value) == 2:
            return (value[0], value[1])
        if kind == "rel" and isinstance(value, list) and len(value) == 2:
            return ("rel", value[0], value[1])
        if kind == "values" and isinstance(value, list):
            return list(value)
    raise ConfigError(
        f"space.{key} = {spec!r}: expected {{range = [lo, hi]}}, {{rel = [lo, hi]}} or {{values = [...]}}",
        key=f"space.{key}",
    )


def bundled_studies() -> list[str]:
    """Names of the bundled study specs."""
    from importlib import resources

    root = resources.files("auvpath").joinpath("studies")
    return sorted(p.name.removesuffix(".toml") for p in root.iterdir() if p.name.endswith(".toml"))


def load_study(spec: str | os.PathLike[str] | Mapping[str, Any]) -> Study:
    """A study spec from a TOML file, a bundled study name or a dict."""
    import tomllib
    from importlib import resources

    where = None
    if isinstance(spec, Mapping):
        raw = dict(spec)
    else:
        path = Path(spec)
        if not path.exists() and str(spec) in bundled_studies():
            text = resources.files("auvpath").joinpath("studies", f"{spec}.toml").read_text(encoding="utf-8")
            raw = tomllib.loads(text)
            raw.setdefault("name", str(spec))
        else:
            try:
                raw = tomllib.loads(path.read_text(encoding="utf-8"))
            except FileNotFoundError:
                raise ConfigError(
                    f"study {str(spec)!r}: no such file or bundled study ({', '.join(bundled_studies())})", key="study"
                ) from None
            except tomllib.TOMLDecodeError as e:
                raise ConfigError(f"{spec}: invalid TOML: {e}", key="study") from None
            raw.setdefault("name", path.stem)
            where = path.parent
    unknown = sorted(set(raw) - set(SPEC_KEYS))
    if unknown:
        raise ConfigError(f"{unknown[0]}: unknown key of a study; allowed: {', '.join(SPEC_KEYS)}", key=unknown[0])
    if "scenario" not in raw or "space" not in raw:
        missing = "scenario" if "scenario" not in raw else "space"
        raise ConfigError(f"{missing}: a study needs it", key=missing)
    base_ref = raw["scenario"]
    if where is not None and isinstance(base_ref, str) and (where / base_ref).exists():
        base_ref = where / base_ref
    base = load_scenario(base_ref, **dict(raw.get("set", {})))
    space = {k: _space_entry(k, v) for k, v in dict(raw["space"]).items()}
    rec = raw.get("record")
    record = None if rec is None else Record(rec.get("keys", []), every=rec.get("every", 1))
    metrics = raw.get("metrics")
    return Study(
        name=str(raw["name"]),
        description=str(raw.get("description", "")),
        scenario=base,
        space=space,
        n=raw.get("n", 64),
        method=raw.get("method", "sobol"),
        seed=raw.get("seed", 0),
        metrics=None if metrics is None else list(metrics),
        record=record,
        chunk_size=raw.get("chunk_size", "auto"),
        plots=list(raw.get("plots", [])),
        docs_n=raw.get("docs_n"),
    )


def write_outputs(study: Study, result: SweepResult, out: Path, plots: bool = True) -> list[Path]:
    """The table (``table.parquet``, ``summary.csv``: the metrics' statistics
    over the ok runs and the failure count) and the spec's figures."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    table = out / "table.parquet"
    result.table.to_parquet(table, index=False)
    written.append(table)
    summary = summary_table(result)
    path = out / "summary.csv"
    summary.to_csv(path)
    written.append(path)
    if plots:
        import matplotlib.pyplot as plt

        for spec in study.plots or [{"metric": m} for m in (study.metrics or [])[:2]]:
            fig = result.plot(spec["metric"], by=spec.get("by"))
            by = spec.get("by")
            suffix = "" if by is None else "_by_" + "_".join([by] if isinstance(by, str) else by)
            path = out / f"{spec['metric']}{suffix}.png".replace("/", "_")
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)
    return written


def summary_table(result: SweepResult) -> pd.DataFrame:
    """Per metric: count, mean, std, min, 5 %, 50 %, 95 %, max over the ok
    runs; and the failure rate."""
    ok = result.table[result.table["status"] == "ok"]
    metric_cols = list(result.table.columns[len(result.design.columns) + len(FIXED_COLUMNS) :])
    rows = {}
    for col in metric_cols:
        v = pd.to_numeric(
            ok[col].astype("float64", errors="ignore") if ok[col].dtype == "boolean" else ok[col], errors="coerce"
        ).dropna()
        if v.empty:
            continue
        rows[col] = {
            "count": len(v),
            "mean": v.mean(),
            "std": v.std(),
            "min": v.min(),
            "p05": v.quantile(0.05),
            "median": v.median(),
            "p95": v.quantile(0.95),
            "max": v.max(),
        }
    frame = pd.DataFrame.from_dict(rows, orient="index")
    frame.index.name = "metric"
    frame.attrs["failure_rate"] = float((result.table["status"] != "ok").mean())
    return frame
