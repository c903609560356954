"""Benchmark of the Python-facing costs (a benchmark script, not a test).

- ``step()`` round trip: one ``DynamicController.step`` call, one
  ``Infante.step`` call, and the pair (one tick of a user's own loop);
- ``simulate_2d`` of 30 000 ticks, including the returned float64 arrays;
- ``auvpath.simulate`` of the same scenario (TOML parsing and validation included).

Run: ``python tools/bench_python.py`` after ``pip install .``.
Reports the median of several repeats.
"""

from __future__ import annotations

import statistics
import time
import timeit

import auvpath
from auvpath import _core

TABLE_I = ([0, 0.866, -0.02, 1e-5, 1.5e-6], [0, 0.5, -5e-4, 1e-5, 1e-7])


def per_call(stmt, number: int, repeat: int = 7) -> float:
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main() -> None:
    plant = _core.Infante()
    path = _core.Polynomial(*TABLE_I)
    ctrl = _core.DynamicController(plant, path, u_d=1.0)
    state = (-18.0, 29.0, -0.3, 0.9, 0.1, -0.2)
    cmd = (100.0, -50.0)

    def ctrl_step():
        ctrl.step(state, 0.01)
        ctrl.reset()

    t_ctrl = per_call(ctrl_step, 20000)
    t_plant = per_call(lambda: plant.step(state, cmd, 0.01), 20000)

    def loop(n=30000):
        c = _core.DynamicController(plant, path, u_d=1.0)
        s = (-20.0, 30.0, 0.0, 0.5, 0.0, 0.0)
        for _ in range(n):
            f = c.step(s, 0.01)
            s = plant.step(s, f, 0.01)

    t0 = time.perf_counter()
    loop()
    t_loop = (time.perf_counter() - t0) / 30000

    sims = []
    for _ in range(7):
        t0 = time.perf_counter()
        _core.simulate_2d(plant, ctrl, (-20.0, 30.0, 0.0, 0.5, 0.0, 0.0), 0.01, 300.0)
        sims.append(time.perf_counter() - t0)
    full = []
    for _ in range(7):
        t0 = time.perf_counter()
        auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 300.0})
        full.append(time.perf_counter() - t0)

    print(f"DynamicController.step (incl. reset)   {t_ctrl * 1e6:8.3f} us")
    print(f"Infante.step (one RK4 period)          {t_plant * 1e6:8.3f} us")
    print(f"user loop, one tick (ctrl + plant)     {t_loop * 1e6:8.3f} us")
    print(f"simulate_2d, 30 000 ticks + arrays     {statistics.median(sims) * 1e3:8.2f} ms (median of 7)")
    print(f"auvpath.simulate, 30 000 ticks         {statistics.median(full) * 1e3:8.2f} ms (median of 7)")


if __name__ == "__main__":
    main()
