"""Benchmark of auvpath.sweep: the numbers of issue 11 (a script, not a timed test).

Build the extension in release first (``maturin develop --release``), then::

    python tools/bench_sweep.py                 # threads, overhead, Dask (about a minute)
    python tools/bench_sweep.py --lj08 10000    # the 10,000-run LJ08 Monte Carlo
    python tools/bench_sweep.py --memory 100000 # peak memory of a metrics-only sweep

Measures, on the LJ08 misestimated-model scenario (150 s at dt = 0.01 s):

- runs per second in-process with 1 and 2 threads (target: 2 threads >= 1.8x);
- the sweep's overhead per run over the bare Rust run (``_core.simulate_2d``
  of the same, already built, scenario; target <= 5 %);
- ``--lj08 N``: N runs of the LJ08 Monte Carlo design, wall time against
  N x one run's time / cores (target <= 1.1);
- Dask ``LocalCluster(2 workers)`` against in-process at the automatic chunk
  size (target >= 0.85);
- ``--memory N``: the peak resident memory of an N-run metrics-only sweep of
  a short scenario (the LJ08 one cut to 5 s; target < 500 MB for
  100,000 runs).
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time

from auvpath import _core, load_scenario, sweep

SCENARIO = "lj08_fig7_14_misestimated"
METRICS = ["rms_y1_last_half", "rms_u_error_last_half"]


def bare_run_seconds(repeat: int) -> float:
    """Best of ``repeat`` bare Rust runs (built once, no Python per run)."""
    sc = load_scenario(SCENARIO)
    b = sc.build()
    s = sc["simulation"]
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        _core.simulate_2d(b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"])  # type: ignore[arg-type]
        best = min(best, time.perf_counter() - t)
    return best


def timed(**kw: object) -> float:
    t = time.perf_counter()
    sweep.run(SCENARIO, progress=False, metrics=METRICS, **kw)  # type: ignore[arg-type]
    return time.perf_counter() - t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=128, help="runs of the thread / overhead / Dask measurements")
    parser.add_argument("--lj08", type=int, default=0, metavar="N", help="also run N runs of the LJ08 Monte Carlo")
    parser.add_argument("--memory", type=int, default=0, metavar="N", help="also an N-run metrics-only sweep")
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args(argv)
    cores = os.cpu_count() or 1
    mc = sweep.load_study("lj08_mc_dynamic")
    design = sweep.sample(mc.space, args.n, method="sobol", seed=mc.seed)
    one = bare_run_seconds(5)
    print(f"bare Rust run ({SCENARIO}, 15,000 ticks): {one * 1e3:.2f} ms")
    t1 = timed(design=design, threads=1)
    t2 = timed(design=design, threads=2)
    print(f"in-process, {args.n} runs: 1 thread {args.n / t1:.1f} runs/s, 2 threads {args.n / t2:.1f} runs/s")
    print(f"  2 threads / 1 thread = {t1 / t2:.2f}x (target >= 1.8)")
    print(f"  overhead per run over the bare run (1 thread) = {(t1 / args.n / one - 1) * 100:.1f} % (target <= 5 %)")
    if not args.no_dask:
        from distributed import Client, LocalCluster

        auto = timed(design=design)
        with (
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
            Client(cluster) as client,
        ):
            client.submit(sum, [1]).result()  # workers up
            td = timed(design=design, executor=client.get_executor())
        print(f"Dask LocalCluster(2 workers): {args.n / td:.1f} runs/s, in-process auto {args.n / auto:.1f} runs/s")
        print(f"  Dask / in-process = {auto / td:.2f} (target >= 0.85)")
    if args.lj08:
        big = mc.design() if args.lj08 == mc.n else sweep.sample(mc.space, args.lj08, method="sobol", seed=mc.seed)
        t = timed(design=big)
        ideal = args.lj08 * one / cores
        print(f"LJ08 Monte Carlo, {args.lj08} runs: {t:.1f} s; N x one run / cores = {ideal:.1f} s")
        print(f"  ratio = {t / ideal:.2f} (target <= 1.1)")
    if args.memory:
        design = sweep.sample({"controller.k1": (0.5, 2.0), "initial.y": (-10.0, 10.0)}, args.memory, method="random")
        t = time.perf_counter()
        short = load_scenario(SCENARIO, **{"simulation.duration": 5.0})
        sweep.run(short, design, metrics=METRICS, progress=False)
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(
            f"{args.memory}-run metrics-only sweep: {time.perf_counter() - t:.0f} s, peak RSS {peak:.0f} MB (target < 500)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
