"""Sweeps and Monte Carlo studies (``auvpath.sweep``): :func:`sample` a
design, :func:`run` it on every core or on any executor, :func:`evaluate`
for array-in, array-out tools; see :mod:`auvpath.study.sweep`. Needs the
``[sweep]`` extra (pandas, scipy, tqdm, pyarrow)."""

from __future__ import annotations

from auvpath.study.sweep import (
    RayExecutor,
    Record,
    Study,
    SweepResult,
    auto_chunk_size,
    bundled_studies,
    default_metrics,
    evaluate,
    load_study,
    run,
    run_seed,
    sample,
    summary_table,
    write_outputs,
)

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
