"""Run every bundled scenario and compare the arrays of two builds bit for bit.

A refactor of the Python side or the bindings must not change a single bit of
any result. Dump the arrays with one build, dump them with the other, compare:

    /path/to/venv-main/bin/python tools/scenario_arrays.py dump /tmp/main.npz
    python tools/scenario_arrays.py dump /tmp/branch.npz
    python tools/scenario_arrays.py compare /tmp/main.npz /tmp/branch.npz

``dump`` stores, per bundled scenario, every array of its Result under
``<scenario>/<array>`` plus the status; ``compare`` checks that both files hold
the same scenarios and arrays with the same shapes, dtypes and bytes (NaN
payloads included) and exits 1 listing every difference. The scenarios run with
``simulation.duration`` capped by ``--duration`` (default: the full run).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def dump(out: str, duration: float | None) -> int:
    import auvpath

    arrays: dict[str, np.ndarray] = {}
    for name in auvpath.bundled_scenarios():
        sc = auvpath.load_scenario(name)
        if duration is not None and sc["simulation.duration"] > duration:
            sc = sc.with_overrides(**{"simulation.duration": duration})
        res = auvpath.simulate(sc)
        for key, value in res.arrays.items():
            arrays[f"{name}/{key}"] = np.ascontiguousarray(value)
        arrays[f"{name}/__status__"] = np.array(res.status)
        print(f"{name}: {len(res)} samples, {res.status}", file=sys.stderr)
    np.savez(out, **arrays)
    return 0


def compare(a_file: str, b_file: str) -> int:
    a, b = np.load(a_file), np.load(b_file)
    problems = [f"only in {a_file}: {k}" for k in sorted(set(a.files) - set(b.files))]
    problems += [f"only in {b_file}: {k}" for k in sorted(set(b.files) - set(a.files))]
    same = sorted(set(a.files) & set(b.files))
    for key in same:
        x, y = a[key], b[key]
        if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
            problems.append(f"{key}: differs ({x.dtype}{x.shape} vs {y.dtype}{y.shape})")
    for p in problems:
        print(p)
    scenarios = {k.split("/")[0] for k in same}
    print(f"{len(same)} arrays of {len(scenarios)} scenarios compared: {len(problems)} differences")
    return 1 if problems else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("dump", help="run every bundled scenario, save the arrays")
    d.add_argument("out")
    d.add_argument("--duration", type=float, default=None, help="cap simulation.duration (s)")
    c = sub.add_parser("compare", help="compare two dumps bit for bit")
    c.add_argument("a")
    c.add_argument("b")
    args = parser.parse_args(argv)
    if args.command == "dump":
        return dump(args.out, args.duration)
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
