"""Benchmark of auvpath.sweep: every number of issue 11's "Numbers" section (a script, not a timed test).

Build the extension in release first (``maturin develop --release``), then::

    python tools/bench_sweep.py --quick          # development scale (about two minutes)
    python tools/bench_sweep.py                  # full scale (10,000 LJ08 runs, 100,000-run memory)
    python tools/bench_sweep.py --json out.json  # also write the numbers as JSON
    python tools/bench_sweep.py --write-doc docs/studies.md   # measure, then update the doc's table
    python tools/bench_sweep.py --check-doc docs/studies.md --from out.json  # check the doc's table

The scenario is LJ08's misestimated model (``lj08_fig7_14_misestimated``:
150 s at dt = 0.01 s, 15,001 samples, the dynamic controller), the design
the LJ08 Monte Carlo's (``lj08_mc_dynamic``: the 13 parameters of the
controller's model misestimated within +-50 %, Sobol), the metrics that
study's. The quantities:

``bare_run_ms``
    One bare Rust run: ``_core.simulate_2d`` (the single-run binding) on the
    already built objects of each design row, one after the other on one
    thread, the total divided by the runs (best of the repetitions).
``runs_per_s_1``, ``runs_per_s_2``, ``speedup_2_threads``
    ``sweep.run(..., threads=1)`` and ``threads=2`` in-process, whole calls
    (validation, seeds, the table), on the same design; the speed-up is
    their time ratio (target >= 1.8 on 2 cores).
``overhead_per_run_pct``
    ``100 (T_sweep / T_bare - 1)``: the whole ``sweep.run(threads=1)`` of the
    N design rows (batch kernel, metrics in Rust) against the N bare runs of
    the same rows above — the same runs, the sweep against the single-run
    binding, per run, both on one thread (target <= 5 %).
``overhead_cpu_pct``
    The same ratio of the process CPU times (``time.process_time``: every
    thread of this process) of the two: on a loaded machine the wall time
    of either includes waiting for a core, the CPU time does not.
``lj08_ratio``
    ``lj08_runs`` runs of the design on every core (``threads`` default,
    automatic chunk size) against ``lj08_runs x bare_run / cores``
    (target <= 1.1; 10,000 runs at full scale).
``python_part_pct``
    The share of a chunk's time that is not its batch-kernel call (the
    overrides, the core objects, the seeds, the metrics' rows): one
    automatic-size chunk of the LJ08 design run by the worker function on
    one thread, ``100 (T_chunk - T_kernel) / T_chunk`` (best of the
    repetitions). On every core this part runs beside the pool's threads
    and adds to the wall time what it takes of a core.
``machine_scaling``
    What the machine itself gives two runs at once, with no sweep: two
    processes start the same bare loop (the ``runs`` rows, one thread each)
    at the same instant; ``2 x`` the one-process time over the slower of
    the two. A sweep's 2-thread speed-up cannot exceed it; on a VM whose two
    cores share a physical core or a busy host it drops well below 2, and
    the speed-up and the LJ08 ratio with it.
``dask_ratio``
    In-process throughput at the automatic chunk size against a Dask
    ``LocalCluster(n_workers=2, threads_per_worker=1, processes=True)``'s
    (``client.get_executor()``, the cluster started before the timing):
    Dask's runs/s over in-process's (target >= 0.85).
``peak_rss_mb``
    The peak resident memory (``ru_maxrss``) of a fresh Python process that
    runs a ``memory_runs``-run metrics-only sweep (the scenario cut to 5 s;
    two design columns) (target < 500 MB for 100,000 runs).

Times are the best of ``--repeat`` repetitions, interleaved: each
repetition times the bare runs, the 1- and 2-thread sweeps, the two
processes of ``machine_scaling`` and the LJ08 Monte Carlo in turn, so that
a ratio's two sides are the best the machine gave each within the same
minutes. The machine's
load average (``os.getloadavg``) is recorded before and after: on a shared
machine the ratios are what to look at, and the integrator re-measures on
an idle one.

``--check-doc FILE`` checks the table between the ``sweep-bench`` markers
of FILE against the numbers (``--from FILE.json``, or a fresh measurement):
run counts exactly, the other values within ``--tolerance`` (relative;
default 0 with ``--from``, 0.25 for a fresh measurement), and each target's
met / not met must agree. ``--write-doc FILE`` rewrites that table (with
the date, the command and the load).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import re
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

SCENARIO = "lj08_fig7_14_misestimated"
STUDY = "lj08_mc_dynamic"
MARK = "sweep-bench"

#: (key, label, unit, format, target as (op, bound) or None).
ROWS: list[tuple[str, str, str, str, tuple[str, float] | None]] = [
    ("bare_run_ms", "bare Rust run (150 s, dt = 0.01 s)", "ms", "{:.2f}", None),
    ("runs", "runs of the thread and overhead measurements", "", "{:d}", None),
    ("runs_per_s_1", "in-process, 1 thread", "runs/s", "{:.1f}", None),
    ("runs_per_s_2", "in-process, 2 threads", "runs/s", "{:.1f}", None),
    ("speedup_2_threads", "2 threads / 1 thread", "x", "{:.2f}", (">=", 1.8)),
    ("overhead_per_run_pct", "sweep overhead per run over the bare run", "%", "{:.1f}", ("<=", 5.0)),
    ("overhead_cpu_pct", "the same in process CPU time", "%", "{:.1f}", ("<=", 5.0)),
    ("lj08_runs", "LJ08 Monte Carlo runs", "", "{:d}", None),
    ("lj08_wall_s", "LJ08 Monte Carlo, wall time", "s", "{:.1f}", None),
    ("lj08_ideal_s", "runs x bare run / cores", "s", "{:.1f}", None),
    ("lj08_ratio", "LJ08 wall / ideal", "x", "{:.2f}", ("<=", 1.1)),
    ("python_part_pct", "a chunk's time outside its batch-kernel call", "%", "{:.1f}", None),
    ("machine_scaling", "the machine: two bare single-thread processes at once", "x", "{:.2f}", None),
    ("dask_runs", "runs of the Dask measurement", "", "{:d}", None),
    ("inprocess_runs_per_s", "in-process, automatic chunk size", "runs/s", "{:.1f}", None),
    ("dask_runs_per_s", "Dask LocalCluster, 2 workers", "runs/s", "{:.1f}", None),
    ("dask_ratio", "Dask / in-process", "x", "{:.2f}", (">=", 0.85)),
    ("memory_runs", "metrics-only sweep runs (5 s each)", "", "{:d}", None),
    ("peak_rss_mb", "its peak resident memory", "MB", "{:.0f}", ("<", 500.0)),
]
COUNTS = ("runs", "lj08_runs", "dask_runs", "memory_runs")

MEMORY_CHILD = textwrap.dedent(
    """
    import resource, sys
    from auvpath import load_scenario, sweep
    n = int(sys.argv[1])
    design = sweep.sample({"controller.k1": (0.5, 2.0), "initial.y": (-10.0, 10.0)}, n, method="random")
    short = load_scenario(%r, **{"simulation.duration": 5.0})
    res = sweep.run(short, design, metrics=%r, progress=False)
    assert len(res.table) == n
    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    """
)

#: One of the two processes of ``machine_scaling``: builds the design's first
#: ``n`` runs, waits for the common start time, times the bare loop.
SCALING_CHILD = textwrap.dedent(
    """
    import sys, time
    from auvpath import _core, load_scenario, sweep
    n, start = int(sys.argv[1]), float(sys.argv[2])
    study = sweep.load_study(%r)
    base = load_scenario(%r)
    design = sweep.sample(study.space, n, method="sobol", seed=study.seed)
    built = [load_scenario(base, **row).build() for row in design.to_dict("records")]
    s = base["simulation"]
    while time.time() < start:
        time.sleep(0.001)
    t = time.perf_counter()
    for b in built:
        _core.simulate_2d(b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"])
    print(time.perf_counter() - t)
    """
)


def python_part(base: Any, design: Any, metrics: list[str]) -> float:
    """One automatic-size chunk of ``design`` through the worker function on
    one thread: the share (%) of its time outside the batch-kernel call."""
    import copy

    from auvpath.study import sweep as impl

    size = impl.auto_chunk_size(base, len(design), 1, recording=False)
    rows = design.iloc[:size]
    task = impl._Task(
        scenario=base.to_dict(),
        run_ids=list(range(size)),
        design=rows,
        seed=0,
        metrics=metrics,
        record=None,
        threads=1,
        on_error="record",
        fast=impl._fast_rows(base, rows),
    )
    kernel = impl._batch
    spent = [0.0]

    def timed(*a: Any, **k: Any) -> Any:
        t = time.perf_counter()
        try:
            return kernel(*a, **k)
        finally:
            spent[0] += time.perf_counter() - t

    impl._batch = timed
    try:
        t = time.perf_counter()
        impl._run_chunk(copy.deepcopy(task))
        total = time.perf_counter() - t
    finally:
        impl._batch = kernel
    return 100.0 * (total - spent[0]) / total


def two_processes(n: int) -> float:
    """The slower of two processes' bare loops over ``n`` runs, started together (s)."""
    child = SCALING_CHILD % (STUDY, SCENARIO)
    start = time.time() + 6.0  # both import and build before it
    procs = [
        subprocess.Popen([sys.executable, "-c", child, str(n), repr(start)], stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    times = []
    for p in procs:
        text, _ = p.communicate()
        if p.returncode != 0:
            raise SystemExit(f"machine_scaling: a child process failed ({p.returncode})")
        times.append(float(text.strip().splitlines()[-1]))
    if time.time() < start:
        raise SystemExit("machine_scaling: the children finished before their start time")
    return max(times)


def show(fmt: str, value: float) -> str:
    return fmt.format(int(value) if fmt == "{:d}" else value)


def met(value: float, target: tuple[str, float]) -> bool:
    op, bound = target
    return {">=": value >= bound, "<=": value <= bound, "<": value < bound}[op]


def measure(args: argparse.Namespace) -> dict[str, Any]:
    from auvpath import _core, load_scenario, sweep

    study = sweep.load_study(STUDY)
    metrics = study.metrics
    base = load_scenario(SCENARIO)
    cores = os.cpu_count() or 1
    out: dict[str, Any] = {"cores": cores, "load_before": os.getloadavg()[0]}

    cpu: dict[str, float] = {}

    def best(fn: Any, repeat: int, name: str = "") -> float:
        times = []
        for _ in range(repeat):
            c = time.process_time()
            t = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t)
            if name:
                cpu[name] = min(cpu.get(name, float("inf")), time.process_time() - c)
        return min(times)

    n = args.runs
    design = sweep.sample(study.space, n, method="sobol", seed=study.seed)
    # The bare runs: the same rows, built beforehand (not timed).
    built = []
    for row in design.to_dict("records"):
        b = load_scenario(base, **row).build()
        built.append(b)
    s = base["simulation"]

    def bare() -> None:
        for b in built:
            _core.simulate_2d(b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"])

    def swept(threads: int | None, **kw: Any) -> Any:
        return lambda: sweep.run(base, design, metrics=metrics, threads=threads, progress=False, **kw)

    big = sweep.sample(study.space, args.lj08, method="sobol", seed=study.seed)
    t_bare, t1, t2, t_pair, t_big, py_part = (float("inf"),) * 6
    for _ in range(args.repeat):  # interleaved: the load changes slowly
        t_bare = min(t_bare, best(bare, 1, "bare"))
        t1 = min(t1, best(swept(1), 1, "sweep"))
        t2 = min(t2, best(swept(2), 1))
        t_pair = min(t_pair, two_processes(n))
        py_part = min(py_part, python_part(base, big, metrics))
        t_big = min(t_big, best(lambda: sweep.run(base, big, metrics=metrics, progress=False), 1))
        log(f"repetition: bare {t_bare / n * 1e3:.2f} ms/run, LJ08 {t_big:.1f} s (best so far)")
    one = t_bare / n
    out.update(
        bare_run_ms=one * 1e3,
        runs=n,
        runs_per_s_1=n / t1,
        runs_per_s_2=n / t2,
        speedup_2_threads=t1 / t2,
        overhead_per_run_pct=(t1 / t_bare - 1.0) * 100.0,
        overhead_cpu_pct=(cpu["sweep"] / cpu["bare"] - 1.0) * 100.0,
    )
    log(f"bare {one * 1e3:.2f} ms/run; 1 thread {n / t1:.1f} runs/s; 2 threads {n / t2:.1f} runs/s")

    t = t_big
    ideal = args.lj08 * one / cores
    out.update(lj08_runs=args.lj08, lj08_wall_s=t, lj08_ideal_s=ideal, lj08_ratio=t / ideal)
    out.update(python_part_pct=py_part, machine_scaling=2.0 * t_bare / t_pair)
    log(
        f"LJ08 {args.lj08} runs: {t:.1f} s, ideal {ideal:.1f} s; the machine's 2-process scaling {2 * t_bare / t_pair:.2f}"
    )

    from distributed import Client, LocalCluster

    dn = args.dask
    dd = sweep.sample(study.space, dn, method="sobol", seed=study.seed + 1)
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        client.submit(sum, [1]).result()  # workers up
        ex = client.get_executor()
        sweep.run(base, dd.iloc[:4], metrics=metrics, progress=False, executor=ex)  # imports in the workers
        t_in, t_dask = float("inf"), float("inf")
        for _ in range(args.repeat):
            t_in = min(t_in, best(lambda: sweep.run(base, dd, metrics=metrics, progress=False), 1))
            t_dask = min(t_dask, best(lambda: sweep.run(base, dd, metrics=metrics, progress=False, executor=ex), 1))
    out.update(dask_runs=dn, inprocess_runs_per_s=dn / t_in, dask_runs_per_s=dn / t_dask, dask_ratio=t_in / t_dask)
    log(f"Dask {dn / t_dask:.1f} runs/s, in-process {dn / t_in:.1f} runs/s")

    child = MEMORY_CHILD % (SCENARIO, metrics)
    done = subprocess.run([sys.executable, "-c", child, str(args.memory)], check=True, capture_output=True, text=True)
    out.update(memory_runs=args.memory, peak_rss_mb=float(done.stdout.strip().splitlines()[-1]))
    log(f"{args.memory}-run metrics-only sweep: peak RSS {out['peak_rss_mb']:.0f} MB")
    out["load_after"] = os.getloadavg()[0]
    out["date"] = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    return out


def log(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def table(results: dict[str, Any]) -> str:
    lines = ["| quantity | value | unit | target | met |", "|---|---|---|---|---|"]
    for key, label, unit, fmt, target in ROWS:
        value = results[key]
        cell = show(fmt, value)
        goal = "" if target is None else f"{target[0]} {target[1]:g}"
        ok = "" if target is None else ("yes" if met(value, target) else "no")
        lines.append(f"| {label} (`{key}`) | {cell} | {unit} | {goal} | {ok} |")
    return "\n".join(lines)


def block(results: dict[str, Any], command: str) -> str:
    head = (
        f"Measured {results['date']} on {results['cores']} cores with `{command}`; "
        f"load average {results['load_before']:.1f} before, {results['load_after']:.1f} after."
    )
    return f"<!-- {MARK} -->\n{head}\n\n{table(results)}\n<!-- /{MARK} -->"


def read_doc(path: Path) -> tuple[str, re.Match[str] | None]:
    text = path.read_text(encoding="utf-8")
    return text, re.search(rf"<!-- {MARK} -->\n(.*?)<!-- /{MARK} -->", text, re.DOTALL)


def parse_doc(path: Path) -> dict[str, tuple[str, str]] | None:
    """The documented table: key -> (value cell, met cell); None without a block."""
    _, m = read_doc(path)
    if m is None:
        return None
    doc: dict[str, tuple[str, str]] = {}
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        key = re.search(r"\(`(\w+)`\)$", cells[0]) if cells else None
        if key and len(cells) == 5:
            doc[key.group(1)] = (cells[1], cells[4])
    return doc


def check_doc(path: Path, results: dict[str, Any], tolerance: float) -> list[str]:
    doc = parse_doc(path)
    if doc is None:
        return [f"{path}: no <!-- {MARK} --> block"]
    problems = []
    for key, _, _, fmt, target in ROWS:
        if key not in doc:
            problems.append(f"{path}: no row for {key}")
            continue
        cell, ok = doc[key]
        want = results[key]
        value = float(cell)
        if key in COUNTS:
            good = value == want
        else:
            shown = float(show(fmt, want))
            good = abs(value - shown) <= tolerance * abs(shown) + 1e-12 or value == shown
        if not good:
            problems.append(f"{path}: {key}: documented {cell}, measured {show(fmt, want)}")
        if target is not None and ok != ("yes" if met(want, target) else "no"):
            problems.append(f"{path}: {key}: documented met = {ok!r}, measured {want:g} vs {target}")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="development scale (fewer runs)")
    parser.add_argument("--runs", type=int, help="runs of the thread / overhead measurements (256; quick 64)")
    parser.add_argument("--lj08", type=int, help="runs of the LJ08 Monte Carlo (10,000; quick 1,000)")
    parser.add_argument("--dask", type=int, help="runs of the Dask comparison (1,000; quick 256)")
    parser.add_argument("--memory", type=int, help="runs of the metrics-only sweep (100,000; quick 20,000)")
    parser.add_argument("--repeat", type=int, default=3, help="repetitions (the best is kept)")
    parser.add_argument("--json", type=Path, help="write the numbers as JSON")
    parser.add_argument("--from", dest="source", type=Path, help="read the numbers from JSON instead of measuring")
    parser.add_argument("--check-doc", type=Path, help="check the sweep-bench table of this Markdown file")
    parser.add_argument("--write-doc", type=Path, help="rewrite the sweep-bench table of this Markdown file")
    parser.add_argument("--tolerance", type=float, help="relative tolerance of --check-doc")
    args = parser.parse_args(argv)
    scale = {"runs": (256, 64), "lj08": (10_000, 1_000), "dask": (1_000, 256), "memory": (100_000, 20_000)}
    for key, (full, quick) in scale.items():
        if getattr(args, key) is None:
            setattr(args, key, quick if args.quick else full)
    if args.source:
        results = json.loads(args.source.read_text(encoding="utf-8"))
    else:
        results = measure(args)
        given = list(argv if argv is not None else sys.argv[1:])
        kept = []
        while given:  # the command as run, without where its outputs went
            a = given.pop(0)
            if a in ("--write-doc", "--json", "--check-doc"):
                given = given[1:]
            elif not a.startswith(("--write-doc=", "--json=", "--check-doc=")):
                kept.append(a)
        results["command"] = " ".join(["python tools/bench_sweep.py", *kept])
    print(table(results))
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    if args.write_doc:
        text, m = read_doc(args.write_doc)
        new = block(results, results.get("command", "python tools/bench_sweep.py").strip())
        if m is None:
            raise SystemExit(f"{args.write_doc}: no <!-- {MARK} --> block to rewrite")
        args.write_doc.write_text(text[: m.start()] + new + text[m.end() :], encoding="utf-8")
    problems: list[str] = []
    if args.check_doc:
        tol = args.tolerance if args.tolerance is not None else (0.0 if args.source else 0.25)
        problems = check_doc(args.check_doc, results, tol)
    for p in problems:
        log("FAIL: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
