"""Benchmark of the scenario schema (a benchmark script, not a test).

1. Validating each bundled scenario: the schema pass alone
   (``auvpath.scenario.load.validate`` of the parsed TOML: every key, type,
   default and rule) and the whole ``Scenario(dict)`` (the schema, then the core
   constructors that check the ranges and build the objects); the worst
   bundled scenario's median is reported. Budget: 1 ms.
2. ``auvpath.simulate`` of a 30 000-tick scenario (``ls07_fig3_6`` at 300 s),
   here and, with ``--against PYTHON`` (the interpreter of another
   environment, e.g. one with main's build installed), there: each
   measurement is the best of 5 calls in a fresh process, the processes of the
   two builds alternate so that both see the same machine load, and the ratio
   of the medians (and of the minima) is reported. Budget: this build not
   slower than the other by more than 5 %.

Run: ``python tools/bench_scenario.py [--against /path/to/venv/bin/python] [--repeat 15]``.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import subprocess
import sys
import time
import timeit
import tomllib

SIMULATE = """
import time, auvpath
sc = auvpath.load_scenario("ls07_fig3_6", **{"simulation.duration": 300.0})
auvpath.simulate(sc)
best = float("inf")
for _ in range(5):
    t0 = time.perf_counter()
    res = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 300.0})
    best = min(best, time.perf_counter() - t0)
assert len(res) == 30001, len(res)
print(best)
"""


def validation(repeat: int) -> None:
    import auvpath
    from auvpath.scenario.load import validate

    worst_schema = worst_full = (0.0, "")
    for name in auvpath.bundled_scenarios():
        with auvpath.scenario_path(name).open("rb") as f:
            config = tomllib.load(f)
        n = 200
        schema = min(timeit.repeat(lambda c=config: validate(copy.deepcopy(c)), number=n, repeat=repeat)) / n
        full = min(timeit.repeat(lambda c=config: auvpath.Scenario(c), number=n, repeat=repeat)) / n
        worst_schema = max(worst_schema, (schema, name))
        worst_full = max(worst_full, (full, name))
    print(f"schema pass, worst bundled scenario     {worst_schema[0] * 1e3:7.3f} ms ({worst_schema[1]}; budget 1 ms)")
    print(f"Scenario(dict) (schema + core objects)  {worst_full[0] * 1e3:7.3f} ms ({worst_full[1]}; budget 1 ms)")


def simulate_time(python: str) -> float:
    out = subprocess.run([python, "-c", SIMULATE], check=True, capture_output=True, text=True)
    return float(out.stdout.strip())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", default=None, metavar="PYTHON", help="interpreter of the build to compare with")
    parser.add_argument("--repeat", type=int, default=15, help="runs of each simulate measurement (default 15)")
    args = parser.parse_args(argv)
    validation(repeat=5)
    here, there = [], []
    for _ in range(args.repeat):
        here.append(simulate_time(sys.executable))
        if args.against:
            there.append(simulate_time(args.against))
        time.sleep(0.05)
    h, hmin = statistics.median(here), min(here)
    print(
        f"auvpath.simulate, 30 000 ticks (this)   {h * 1e3:7.2f} ms median, {hmin * 1e3:7.2f} ms min of {args.repeat}"
    )
    if there:
        t, tmin = statistics.median(there), min(there)
        print(
            f"auvpath.simulate, 30 000 ticks (other)  {t * 1e3:7.2f} ms median, {tmin * 1e3:7.2f} ms min ({args.against})"
        )
        print(f"ratio this/other                        {h / t:7.3f} median, {hmin / tmin:7.3f} min (budget <= 1.05)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
