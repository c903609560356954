"""Command line: ``auvpath run | compare | sweep | list | validate | schema``.

Exit codes: 0 success; 1 the run failed (its outputs are still written) or an
output could not be written; 2 an invalid scenario or command line (message on
stderr).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from auvpath.errors import AuvPathError, ConfigError

__all__ = ["main"]

EXIT_OK = 0
EXIT_RUN_FAILED = 1
EXIT_CONFIG = 2


def _parser() -> argparse.ArgumentParser:
    from auvpath import DEFAULT_SCENARIO, __version__

    parser = argparse.ArgumentParser(
        prog="auvpath",
        description="Path-following control of autonomous underwater vehicles: 2-D (Infante AUV; LS07, LJ08) "
        "and 3-D (5-DOF Do & Pan AUV with saturation and disturbances; Z21).",
    )
    parser.add_argument("--version", action="version", version=f"auvpath {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser("run", help="simulate a scenario and write result.npz, metrics.json and plots")
    run.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        metavar="SCENARIO",
        help=f"a TOML file or a bundled scenario name (default: {DEFAULT_SCENARIO}; see 'auvpath list')",
    )
    run.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="output directory (default: ./auvpath-out/<scenario name>)",
    )
    run.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        dest="overrides",
        help="override a value, e.g. --set controller.k1=2 --set simulation.duration=20 "
        '(VALUE is TOML: 2, 0.5, true, "kinematic", [0, 1]); repeatable',
    )
    run.add_argument(
        "--threshold",
        type=float,
        default=None,
        metavar="M",
        help="error band for the settling time, m (default: 0.1 for 2-D scenarios, 0.5 for 3-D)",
    )

    cmp = sub.add_parser(
        "compare",
        help="run several scenarios (or one with several controller kinds); write overlaid plots and a metrics table",
        description="Run each SCENARIO (once per kind of --controllers, if given) and write one figure per "
        "quantity with all runs overlaid (2-D: trajectory, y1, s1, u, F, Gamma and the robust controller's "
        "estimates; 3-D: trajectory3d, projections, cross_track, xe, u, theta, tau_u, tau_q, tau_r) plus "
        "metrics.md and metrics.json. The scenarios must be all 2-D or all 3-D.",
    )
    cmp.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="TOML files or bundled scenario names")
    cmp.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="output directory (default: ./auvpath-out/compare)",
    )
    cmp.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        dest="overrides",
        help="override a value in every scenario (as for 'run'); repeatable",
    )
    cmp.add_argument(
        "--controllers",
        default=None,
        metavar="KIND[,KIND...]",
        help="run each scenario once per controller kind, e.g. dynamic,robust or fuzzy,fsmc (keys a kind does "
        "not use are dropped; the controller's model and model errors are kept)",
    )
    cmp.add_argument("--no-plots", action="store_true", help="write only metrics.md and metrics.json")
    cmp.add_argument(
        "--threshold",
        type=float,
        default=None,
        metavar="M",
        help="error band for the settling time, m (default: 0.1 for 2-D scenarios, 0.5 for 3-D)",
    )

    sw = sub.add_parser(
        "sweep",
        help="run a study spec (a sweep or Monte Carlo over a scenario): table.parquet, summary.csv, figures",
    )
    sw.add_argument("spec", metavar="SPEC", help="a study spec (TOML) or a bundled study name (see docs: Studies)")
    sw.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory (parts, table, figures)")
    sw.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="N spawned worker processes (default: in-process, all cores)",
    )
    sw.add_argument("--dask", default=None, metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS")
    sw.add_argument(
        "--threads",
        type=int,
        default=None,
        metavar="N",
        help="threads per chunk (default: all cores in-process, 1 per worker)",
    )
    sw.add_argument("-n", type=int, default=None, metavar="RUNS", help="override the spec's n")
    sw.add_argument("--no-resume", action="store_true", help="refuse an existing DIR instead of resuming it")
    sw.add_argument("--no-plots", action="store_true", help="do not write the figures")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")

    sub.add_parser("list", help="list the bundled scenarios")

    validate = sub.add_parser("validate", help="check a scenario without running it")
    validate.add_argument("scenario", metavar="SCENARIO", help="a TOML file or a bundled scenario name")
    schema = sub.add_parser(
        "schema", help="write the JSON Schema of the scenario format (editors validate TOML with it)"
    )
    schema.add_argument(
        "--out", type=Path, default=None, metavar="FILE", help="write it to FILE (default: standard output)"
    )

    return parser


def _parse_override(text: str) -> tuple[str, Any]:
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"--set {text!r}: expected KEY=VALUE, e.g. controller.k1=2", key=None)
    try:
        parsed = tomllib.loads(f"value = {value.strip()}")["value"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()  # a bare word: a string, e.g. --set controller.kind=kinematic
    return key, parsed


def _json_safe(value: Any) -> Any:
    """NaN and infinities to ``None`` (strict JSON has neither)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    return value


def _fmt(value: Any, unit: str = "", spec: str = ".4g") -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    return f"{value:{spec}}{' ' + unit if unit else ''}"


def _summary3(result: Any, m: dict[str, Any], threshold: float) -> str:
    sc = result.scenario
    saturation = ", ".join(
        f"{100 * m[f'saturation_{c}']:.2f} %" if m[f"saturation_{c}"] is not None else "n/a"
        for c in ("tau_u", "tau_q", "tau_r")
    )
    rows = [
        (
            "scenario",
            (
                f"{sc.name} ({sc['controller.kind']} controller, {sc.controller_config()} configuration, "
                f"{sc['path.kind']} path)"
            ),
        ),
        ("status", result.status + (f": {result.message}" if result.message else "")),
        ("samples", f"{len(result)}" + (f" (t = 0 .. {result.t[-1]:g} s)" if len(result) else "")),
        ("settling time", f"{_fmt(m['settling_time'], 's')} (cross-track and |x_e| < {threshold:g} m)"),
        ("final x_e/y_e/z_e", ", ".join(_fmt(m[k], "m", ".3e") for k in ("final_xe", "final_ye", "final_ze"))),
        ("rms cross-track", f"{_fmt(m['rms_cross_track_last_40'], 'm', '.3e')} (last 40 %)"),
        ("final |u_r - u_d|", _fmt(m["final_u_error"], "m/s", ".3e")),
        ("max |theta|", _fmt(m["max_abs_theta"], "rad", ".3f")),
        ("disturbance", f"peak {_fmt(m['disturbance_peak'], 'm', '.3f')}, recovery {_fmt(m['recovery_time'], 's')}"),
        ("saturated", f"{saturation} (tau_u, tau_q, tau_r commanded beyond the limit)"),
        (
            "peak commanded",
            ", ".join(_fmt(m[f"peak_{c}"], u) for c, u in (("tau_u", "N"), ("tau_q", "N m"), ("tau_r", "N m"))),
        ),
    ]
    return "\n".join(f"{label:<18} {value}" for label, value in rows)


def _summary6(result: Any, metrics: dict[str, Any]) -> str:
    sc = result.scenario
    m = metrics
    rows = [
        ("scenario", f"{sc.name} ({sc['vehicle.model']}, open loop)"),
        ("status", result.status + (f": {result.message}" if result.message else "")),
        ("samples", f"{len(result)}" + (f" (t = 0 .. {result.t[-1]:g} s)" if len(result) else "")),
        ("steady speed", _fmt(m["steady_speed"], "m/s", ".4f")),
        ("turning diameter", _fmt(m["turning_diameter"], "m", ".2f")),
        ("max |phi|, |theta|", f"{_fmt(m['max_abs_roll'], 'rad', '.3f')}, {_fmt(m['max_abs_pitch'], 'rad', '.3f')}"),
        ("saturated share", _fmt(m["saturated_share"], "", ".3f")),
    ]
    return "\n".join(f"{label:<18} {value}" for label, value in rows)


def _summary(result: Any, metrics: dict[str, Any], threshold: float) -> str:
    if result.dimension == 3:
        return _summary3(result, metrics, threshold)
    if result.dimension == 6:
        return _summary6(result, metrics)
    sc = result.scenario
    m = metrics
    rows = [
        ("scenario", f"{sc.name} ({sc['controller.kind']} controller, {sc['path.kind']} path)"),
        ("status", result.status + (f": {result.message}" if result.message else "")),
        ("samples", f"{len(result)}" + (f" (t = 0 .. {result.t[-1]:g} s)" if len(result) else "")),
        ("settling time", f"{_fmt(m['settling_time'], 's')} (|y1|, |s1| < {threshold:g} m)"),
        ("final s1, y1", f"{_fmt(m['final_s1'], 'm', '.3e')}, {_fmt(m['final_y1'], 'm', '.3e')}"),
        ("final |u - u_d|", _fmt(m["final_u_error"], "m/s", ".3e")),
        ("rms y1, last half", _fmt(m["rms_y1_last_half"], "m", ".3e")),
        ("peak |F|, |Gamma|", f"{_fmt(m['peak_F'], 'N')}, {_fmt(m['peak_Gamma'], 'N m')}"),
        ("min v_t", f"{_fmt(m['min_vt'], 'm/s')} (positive: {_fmt(m['vt_positive'])})"),
        ("min denominator", f"{_fmt(m['min_denominator'])} (positive: {_fmt(m['denominators_positive'])})"),
    ]
    if result.switches is not None:
        rows.append(("q-hat switches", f"{m['switches']} ({', '.join(str(n) for n in result.switches)})"))
    return "\n".join(f"{label:<18} {value}" for label, value in rows)


def _check_threshold(threshold: float | None) -> None:
    if threshold is not None and not threshold > 0:
        raise ConfigError(f"--threshold = {threshold}: out of range, allowed (0, inf) m", key=None)


def _safe_dirname(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "scenario"


def _run(args: argparse.Namespace) -> int:
    from auvpath import load_scenario, simulate
    from auvpath.results import DEFAULT_THRESHOLD

    overrides = dict(_parse_override(text) for text in args.overrides)
    scenario = load_scenario(args.scenario, **overrides)
    _check_threshold(args.threshold)
    # (a 6-DOF open-loop run has no settling band: its metrics ignore the threshold)
    default = DEFAULT_THRESHOLD.get(scenario.dimension, DEFAULT_THRESHOLD[3])
    threshold = default if args.threshold is None else args.threshold
    out = args.out if args.out is not None else Path("auvpath-out") / _safe_dirname(scenario.name)

    result = simulate(scenario)
    metrics = result.metrics(threshold=threshold)

    out.mkdir(parents=True, exist_ok=True)
    result.to_npz(out / "result.npz")
    report = {
        "scenario": scenario.name,
        "status": result.status,
        "message": result.message,
        "fail_step": result.fail_step,
        "threshold": threshold,
        "metrics": _json_safe(metrics),
        "estimate_errors": _json_safe(result.estimate_errors()),
        "config": scenario.to_dict(),
    }
    (out / "metrics.json").write_text(json.dumps(report, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    written = [out / "result.npz", out / "metrics.json"]
    if not args.no_plots:
        import matplotlib

        matplotlib.use("Agg")
        from auvpath.plots import save_figures

        written += save_figures(result, out)

    print(_summary(result, metrics, threshold))
    print(f"{'wrote':<18} {', '.join(str(p) for p in written)}")
    if not result.ok:
        print(f"auvpath: run failed: {result.status}: {result.message}", file=sys.stderr)
        return EXIT_RUN_FAILED
    return EXIT_OK


def _compare(args: argparse.Namespace) -> int:
    from auvpath import compare

    overrides = dict(_parse_override(text) for text in args.overrides)
    _check_threshold(args.threshold)
    controllers = None
    if args.controllers is not None:
        controllers = [k.strip() for k in args.controllers.split(",") if k.strip()]
        if not controllers:
            raise ConfigError(
                f"--controllers {args.controllers!r}: expected kinds such as dynamic,robust or fuzzy,fsmc", key=None
            )
    comparison = compare(args.scenarios, controllers=controllers, threshold=args.threshold, **overrides)
    out = args.out if args.out is not None else Path("auvpath-out") / "compare"
    if not args.no_plots:
        import matplotlib

        matplotlib.use("Agg")
    written = comparison.save(out, plots=not args.no_plots)

    print(comparison.to_markdown(), end="")
    print(f"\nwrote {', '.join(str(p) for p in written)}")
    failed = [(label, r) for label, r in zip(comparison.labels, comparison.results, strict=True) if not r.ok]
    for label, r in failed:
        print(f"auvpath: run {label!r} failed: {r.status}: {r.message}", file=sys.stderr)
    return EXIT_RUN_FAILED if failed else EXIT_OK


def _list(_args: argparse.Namespace) -> int:
    from auvpath import DEFAULT_SCENARIO, bundled_scenarios

    scenarios = bundled_scenarios()
    width = max(len(name) for name in scenarios)
    for name, description in scenarios.items():
        mark = " (default)" if name == DEFAULT_SCENARIO else ""
        print(f"{name:<{width}}  {' '.join(description.split())}{mark}")
    return EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    from auvpath import load_scenario

    sc = load_scenario(args.scenario)
    sim = sc["simulation"]
    if sc.dimension == 6:
        print(f"ok: {sc.name}: {sc['vehicle.model']} open loop, {sim['duration']:g} s at dt = {sim['dt']:g} s")
        return EXIT_OK
    kind = sc["controller.kind"] + (f" ({sc.controller_config()})" if sc.dimension == 3 else "")
    print(
        f"ok: {sc.name}: {kind} controller on a {sc['path.kind']} path, {sim['duration']:g} s at dt = {sim['dt']:g} s"
    )
    return EXIT_OK


def _schema(args: argparse.Namespace) -> int:
    from auvpath.scenario.jsonschema import scenario_schema_text

    text = scenario_schema_text()
    if args.out is None:
        sys.stdout.write(text)
    else:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text, encoding="utf-8")
        print(f"wrote {args.out}")
    return EXIT_OK


def _sweep(args: argparse.Namespace) -> int:
    import concurrent.futures as cf
    import multiprocessing

    from auvpath.study import sweep

    study = sweep.load_study(args.spec)
    if args.n is not None:
        study.n = args.n
    executor: Any = None
    client = None
    if args.dask is not None and args.workers is not None:
        raise ConfigError("--dask and --workers: choose one", key="--dask")
    if args.dask is not None:
        from distributed import Client

        client = Client(args.dask)
        executor = client.get_executor()
    elif args.workers is not None:
        if args.workers < 1:
            raise ConfigError(f"--workers {args.workers}: allowed integer >= 1", key="--workers")
        executor = cf.ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        result = study.run(
            executor=executor,
            threads=args.threads,
            out=args.out,
            resume=not args.no_resume,
            progress=not args.quiet,
        )
    finally:
        if isinstance(executor, cf.ProcessPoolExecutor):
            executor.shutdown()
        if client is not None:
            client.close()
    written = sweep.write_outputs(study, result, args.out, plots=not args.no_plots)
    failed = int((result.table["status"] != "ok").sum())
    print(f"{study.name}: {len(result.table)} runs, {failed} failed")
    for path in written:
        print(f"wrote {path}")
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, usage errors
        return e.code if isinstance(e.code, int) else EXIT_CONFIG
    command = {
        "run": _run,
        "compare": _compare,
        "sweep": _sweep,
        "list": _list,
        "validate": _validate,
        "schema": _schema,
    }[args.command]
    try:
        return command(args)
    except ConfigError as e:
        print(f"auvpath: error: {e.message}", file=sys.stderr)
        return EXIT_CONFIG
    except (AuvPathError, OSError) as e:
        print(f"auvpath: error: {e}", file=sys.stderr)
        return EXIT_RUN_FAILED
