"""auvpath.sweep: designs, the batch kernel, seeds, executors, resume (issue 11).

Tiny runs (2 s at dt = 0.05 s) keep the executor matrix to seconds.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import os
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from auvpath import ConfigError, SimulationError, _core, load_scenario, simulate, sweep
from auvpath.study import sweep as impl

BASE = {
    "name": "tiny",
    "path": {"kind": "line", "start": [0.0, 0.0], "heading": 0.0},
    "controller": {"kind": "dynamic"},
    "initial": {"y": 5.0},
    "simulation": {"dt": 0.05, "duration": 2.0},
}
ROBUST = {**BASE, "controller": {"kind": "robust"}}
METRICS = ["final_y1", "rms_y1_last_half", "peak_F", "vt_positive", "settling_time"]


def _design(n: int = 12) -> pd.DataFrame:
    d = sweep.sample({"controller.k1": (0.5, 2.0), "initial.y": (-8.0, 8.0)}, n, method="lhs", seed=3)
    # Injected failures: an override out of range (the core's range of k1),
    # and a run that diverges in flight (k3 far too high for dt = 0.05 s).
    d.loc[4, "controller.k1"] = -1.0
    d["controller.k3"] = 1.0
    if n > 9:
        d.loc[9, "controller.k3"] = 1000.0
    return d


def _frames_equal(a: pd.DataFrame, b: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(a, b, check_exact=True)


# ---------------------------------------------------------------- designs


@pytest.mark.parametrize("method", ["sobol", "lhs", "random"])
def test_sample_is_in_the_space_and_reproducible(method):
    space = {"controller.k1": (0.5, 2.0), "initial.y": [-5.0, 0.0, 5.0]}
    d = sweep.sample(space, 16, method=method, seed=1)
    assert list(d.columns) == ["controller.k1", "initial.y"] and len(d) == 16
    assert d["controller.k1"].between(0.5, 2.0).all()
    assert set(d["initial.y"]) <= {-5.0, 0.0, 5.0}
    _frames_equal(d, sweep.sample(space, 16, method=method, seed=1))
    assert not d.equals(sweep.sample(space, 16, method=method, seed=2))


def test_sample_grid_and_relative_ranges():
    d = sweep.sample({"controller.k1": (1.0, 2.0), "initial.y": [-1.0, 1.0]}, 3, method="grid")
    assert len(d) == 6
    assert sorted(set(d["controller.k1"])) == [1.0, 1.5, 2.0]
    rel = sweep.sample({"controller.u_d": ("rel", 0.5, 1.5)}, 8, seed=0, scenario="ls07_fig3_6")
    assert rel["controller.u_d"].between(0.5, 1.5).all()  # u_d = 1 m/s in ls07_fig3_6
    rel2 = sweep.sample({"controller.u_d": ("rel", 0.5, 1.5)}, 8, seed=0, scenario="lj08_fig7_14_misestimated")
    np.testing.assert_allclose(rel2["controller.u_d"], 2.0 * rel["controller.u_d"])  # u_d = 2 m/s there


@pytest.mark.parametrize(
    "space, n, method, key",
    [
        ({"controller.k1": (2.0, 1.0)}, 4, "sobol", "controller.k1"),
        ({"controller.k1": "x"}, 4, "sobol", "controller.k1"),
        ({"controller.k1": ("rel", 0.5, 2.0)}, 4, "sobol", "controller.k1"),
        ({"controller.k1": (1.0, 2.0)}, 0, "sobol", "n"),
        ({"controller.k1": (1.0, 2.0)}, 4, "halton", "method"),
    ],
)
def test_sample_rejects_bad_input(space, n, method, key):
    with pytest.raises(ConfigError) as e:
        sweep.sample(space, n, method=method)
    assert e.value.key == key


def test_run_seeds_are_seed_sequence_spawns():
    s = np.random.SeedSequence(7, spawn_key=(5,)).generate_state(1, np.uint64)[0]
    assert sweep.run_seed(7, 5) == int(s) >> 1
    assert len({sweep.run_seed(7, i) for i in range(100)}) == 100
    assert sweep.run_seed(7, 5) != sweep.run_seed(8, 5)


# ---------------------------------------------------------------- the kernel


def _objects(config):
    sc = load_scenario(config)
    b = sc.build()
    s = sc["simulation"]
    return sc, b, s


def test_batch_kernel_runs_are_the_single_runs():
    configs = [
        BASE,
        ROBUST,
        {**BASE, "controller": {"kind": "kinematic"}},
        {**BASE, "initial": {"y": -3.0}, "simulation": {"dt": 0.02, "duration": 1.0}},
    ]
    objs = [_objects(c) for c in configs]
    out = _core.simulate_batch_2d(
        [b.plant for _, b, _ in objs],
        [b.controller for _, b, _ in objs],
        [b.initial for _, b, _ in objs],
        [s["dt"] for *_, s in objs],
        [s["duration"] for *_, s in objs],
        [s["substeps"] for *_, s in objs],
        threads=2,
    )
    off = out["offsets"]
    assert list(off) == [0, 41, 82, 123, 174]
    for j, (sc, b, s) in enumerate(objs):
        single = _core.simulate_2d(b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"])
        for k in _core.COLUMNS_2D:
            np.testing.assert_array_equal(out[k][off[j] : off[j + 1]], single[k])
        assert out["status"][j] == single["status"] == "ok"
        if "q_hat" in single:
            np.testing.assert_array_equal(out["q_hat"][off[j] : off[j + 1]], single["q_hat"])
            assert out["switches"][j] == single["switches"]
        else:
            assert out["switches"][j] is None
            assert np.isnan(out["q_hat"][off[j] : off[j + 1]]).all()


def test_batch_kernel_threads_and_failing_rows():
    _, b, s = _objects(BASE)
    n = 6
    args = ([b.plant] * n, [b.controller] * n, [b.initial] * n)
    dt = [s["dt"]] * n
    dt[2] = -1.0  # a loop setting out of range: a row, not an exception
    one = _core.simulate_batch_2d(*args, dt, [2.0] * n, [1] * n, threads=1)
    two = _core.simulate_batch_2d(*args, dt, [2.0] * n, [1] * n, threads=2)
    for k in [*_core.COLUMNS_2D, "offsets"]:
        np.testing.assert_array_equal(one[k], two[k])
    assert one["status"] == two["status"] == ["ok", "ok", "config_error", "ok", "ok", "ok"]
    assert "dt" in one["message"][2]
    with pytest.raises(ConfigError) as e:
        _core.simulate_batch_2d(*args, dt, [2.0] * n, [1] * n, threads=0)
    assert e.value.key == "threads"
    with pytest.raises(ConfigError, match="dt"):
        _core.simulate_batch_2d(*args, dt[:2], [2.0] * n, [1] * n)
    with pytest.raises(TypeError):
        _core.simulate_batch_2d([b.controller], [b.plant], [b.initial], [0.05], [1.0], [1])


def test_thread_count_from_the_environment(monkeypatch):
    monkeypatch.setenv("AUVPATH_NUM_THREADS", "3")
    assert _core.batch_threads() == 3
    assert _core.batch_threads(1) == 1
    monkeypatch.setenv("AUVPATH_NUM_THREADS", "many")
    with pytest.raises(ConfigError) as e:
        _core.batch_threads()
    assert e.value.key == "AUVPATH_NUM_THREADS"
    monkeypatch.delenv("AUVPATH_NUM_THREADS")
    assert _core.batch_threads() == os.cpu_count()


def test_a_forked_child_does_not_hang_on_the_pool():
    _, b, s = _objects(BASE)
    args = ([b.plant] * 4, [b.controller] * 4, [b.initial] * 4, [s["dt"]] * 4, [2.0] * 4, [1] * 4)
    parent = _core.simulate_batch_2d(*args, threads=2)  # the pool exists before the fork
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # fork of a multi-threaded process
        pid = os.fork()
    if pid == 0:  # the child: run a batch on a pool of its own
        try:
            child = _core.simulate_batch_2d(*args, threads=2)
            os._exit(0 if np.array_equal(child["y1"], parent["y1"]) else 1)
        finally:
            os._exit(2)
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            assert os.waitstatus_to_exitcode(status) == 0
            return
        time.sleep(0.05)
    os.kill(pid, 9)
    os.waitpid(pid, 0)
    pytest.fail("the forked child hung on the thread pool")


# ---------------------------------------------------------------- sweeps


@pytest.fixture(scope="module")
def fresh():
    return sweep.run(
        BASE, _design(), metrics=METRICS, record=sweep.Record(["y1", "F"], every=2), seed=11, progress=False
    )


def test_the_table(fresh):
    t = fresh.table
    assert list(t.columns) == [
        "run_id",
        "controller.k1",
        "initial.y",
        "controller.k3",
        "seed",
        "status",
        "message",
        *METRICS,
    ]
    assert list(t["run_id"]) == list(range(12))
    assert list(t["seed"]) == [sweep.run_seed(11, i) for i in range(12)]
    assert t.loc[4, "status"] == "config_error" and "controller.k1" in t.loc[4, "message"]
    assert np.isnan(t.loc[4, "final_y1"])
    assert t.loc[9, "status"].startswith("non_finite") and "non-finite" in t.loc[9, "message"]
    assert np.isfinite(t.loc[9, "peak_F"])  # the metrics of the samples before the failure
    ok = t.drop(index=[4, 9])
    assert (ok["status"] == "ok").all() and (ok["message"] == "").all()
    assert list(fresh.failures["run_id"]) == [4, 9]
    assert fresh.traces["y1"].shape == (12, 21)  # 41 samples, every 2nd
    np.testing.assert_allclose(fresh.traces["time"], np.arange(21) * 0.1)
    assert np.isnan(fresh.traces["y1"].sel(run=4)).all()
    assert list(fresh.traces["status"].values) == list(t["status"])


@pytest.mark.parametrize("i", [0, 7, 9])
def test_rerun_is_the_sweeps_run(fresh, i):
    r = fresh.rerun(i)
    row = fresh.table.iloc[i]
    assert r.scenario is not None and r.scenario["simulation"]["seed"] == row["seed"]
    for k in ("y1", "F"):
        kept = fresh.traces[k].sel(run=i).values
        full = getattr(r, k)[::2]
        np.testing.assert_array_equal(kept[: len(full)], full)
        assert np.isnan(kept[len(full) :]).all()  # a failed run's missing samples
    assert (len(r) < 41) == (i == 9)
    m = r.metrics()
    for k in METRICS:
        if m[k] is None:
            assert pd.isna(row[k])
        else:
            assert row[k] == m[k], k


def test_realistic_runs_take_the_realistic_loop():
    # Sensor noise and dropouts (SPEC section 13) are not in the batch
    # kernel's plain loop: such runs must be simulate()'s run with the row's
    # seed (and differ between seeds), never the noiseless loop.
    metric = "rms_y1_last_half"
    design = pd.DataFrame({"controller.k1": [1.0, 1.0, 1.2], "simulation.duration": [4.0] * 3})
    res = sweep.run("ls07_sensor_noise", design, metrics=[metric], progress=False, threads=2, seed=3)
    plain = simulate("ls07_sensor_noise", **{"simulation.duration": 4.0, "sensors.noise": [0.0] * 6})
    for i in range(3):
        row = res.table.iloc[i]
        alone = simulate(
            "ls07_sensor_noise",
            **{"simulation.duration": 4.0, "controller.k1": design["controller.k1"][i], "simulation.seed": int(row["seed"])},
        )
        assert row["status"] == "ok"
        assert row[metric] == alone.metrics()[metric]
        assert row[metric] != plain.metrics()[metric]
    assert res.table[metric][0] != res.table[metric][1]  # two seeds, two noise streams


def test_a_run_that_fails_in_flight_is_isolated():
    design = pd.DataFrame({"controller.k3": [1.0, 1000.0, 1.0]})
    res = sweep.run(BASE, design, metrics=["final_y1"], progress=False, threads=2)
    assert list(res.table["status"]) == ["ok", "non_finite_state", "ok"]
    # its neighbours are the runs alone
    alone = sweep.run(BASE, design.iloc[[0, 2]].reset_index(drop=True), metrics=["final_y1"], progress=False)
    assert list(alone.table["final_y1"]) == list(res.table["final_y1"][[0, 2]])
    with pytest.raises(SimulationError, match="run 1"):
        sweep.run(BASE, design, metrics=["final_y1"], progress=False, on_error="raise")


def test_on_error_raise_on_a_config_error():
    with pytest.raises(ConfigError):
        sweep.run(BASE, _design(), metrics=METRICS, progress=False, on_error="raise")


@pytest.mark.parametrize("chunk_size", [1, 7, "auto"])
def test_tables_do_not_depend_on_the_chunk_size(fresh, chunk_size):
    again = sweep.run(
        BASE,
        _design(),
        metrics=METRICS,
        record=sweep.Record(["y1", "F"], every=2),
        seed=11,
        chunk_size=chunk_size,
        threads=1,
        progress=False,
    )
    _frames_equal(again.table, fresh.table)
    np.testing.assert_array_equal(again.traces["y1"], fresh.traces["y1"])


def _check_executor(fresh, executor):
    again = sweep.run(BASE, _design(), metrics=METRICS, seed=11, executor=executor, chunk_size=5, progress=False)
    _frames_equal(again.table, fresh.table)


def test_thread_pool_executor(fresh):
    with cf.ThreadPoolExecutor(2) as ex:
        _check_executor(fresh, ex)


def test_spawn_process_pool_executor(fresh):
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        _check_executor(fresh, ex)


def test_dask_local_cluster(fresh):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        _check_executor(fresh, client.get_executor())


@pytest.mark.ray
def test_ray_executor(fresh):
    ray = pytest.importorskip("ray")
    if not ray.is_initialized():
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    _check_executor(fresh, sweep.RayExecutor())


# ---------------------------------------------------------------- out of core


class _Stop(Exception):
    pass


def test_resume_after_a_stop_equals_a_fresh_run(fresh, tmp_path: Path):
    pytest.importorskip("pyarrow")
    out = tmp_path / "study"
    calls = []

    def stop_after_two(done, total, failed):
        calls.append((done, total, failed))
        if len(calls) == 2:
            raise _Stop

    kw = {"metrics": METRICS, "record": sweep.Record(["y1", "F"], every=2), "seed": 11, "chunk_size": 3, "out": out}
    with pytest.raises(_Stop):
        sweep.run(BASE, _design(), progress=stop_after_two, **kw)
    assert [c[:2] for c in calls] == [(3, 12), (6, 12)]
    assert len(list((out / "parts").glob("*.parquet"))) == 2
    assert not list((out / "parts").glob("*.tmp"))
    seen = []
    resumed = sweep.run(BASE, _design(), progress=lambda d, t, f: seen.append(d), **kw)
    assert seen == [9, 12]  # only the unfinished runs ran (two chunks)
    _frames_equal(resumed.table, fresh.table)
    np.testing.assert_array_equal(resumed.traces["y1"], fresh.traces["y1"])
    # everything done: nothing runs, the same table
    _frames_equal(sweep.run(BASE, _design(), progress=False, **kw).table, fresh.table)
    with pytest.raises(ConfigError, match="seed") as e:
        sweep.run(BASE, _design(), progress=False, **{**kw, "seed": 12})
    assert e.value.key == "out"
    with pytest.raises(ConfigError, match="resume"):
        sweep.run(BASE, _design(), progress=False, resume=False, **kw)


def test_evaluate_is_array_in_array_out(fresh):
    X = fresh.design.to_numpy()
    y = sweep.evaluate(BASE, X, list(fresh.design.columns), "final_y1", seed=11)
    assert y.shape == (12,)
    expected = fresh.table["final_y1"].to_numpy(dtype=float, copy=True)
    expected[[4, 9]] = np.nan  # failed runs: NaN, not the metric of their partial samples
    np.testing.assert_array_equal(y, expected)
    assert np.isfinite(fresh.table["final_y1"][9])


def test_default_metrics_are_the_scenarios(fresh):
    res = sweep.run(BASE, _design(3), progress=False)
    m = simulate(BASE).metrics()
    expected = [k for k, v in m.items() if k != "status" and not isinstance(v, (list, tuple, dict))]
    assert list(res.table.columns[7:]) == expected


def test_plots(fresh):
    fig = fresh.plot("final_y1")
    assert len(fig.axes) == 2
    fig = fresh.plot("final_y1", by="controller.k1")
    assert len(fig.axes) == 1
    fig = fresh.plot("final_y1", by=["controller.k1", "initial.y"])
    assert len(fig.axes) == 2  # the map and its colour bar
    import matplotlib.pyplot as plt

    plt.close("all")


# ---------------------------------------------------------------- the CLI

TINY_TOML = """\
name = "tiny"
[path]
kind = "line"
start = [0.0, 0.0]
heading = 0.0
[initial]
y = 5.0
[simulation]
dt = 0.05
duration = 2.0
"""

SPEC_TOML = """\
name = "tiny_study"
scenario = "tiny.toml"
n = 6
method = "lhs"
seed = 4
metrics = ["final_y1", "peak_F"]
plots = [{ metric = "final_y1" }, { metric = "peak_F", by = "controller.k1" }]
[space]
"controller.k1" = { range = [0.5, 2.0] }
"controller.u_d" = { rel = [0.5, 1.5] }
"initial.y" = { values = [-4.0, 4.0] }
[record]
keys = ["y1"]
every = 4
"""


def test_cli_sweep_writes_the_table_summary_and_figures(tmp_path: Path):
    from auvpath.cli import main

    (tmp_path / "tiny.toml").write_text(TINY_TOML, encoding="utf-8")
    spec = tmp_path / "study.toml"
    spec.write_text(SPEC_TOML, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 0
    table = pd.read_parquet(out / "table.parquet")
    study = sweep.load_study(spec)
    direct = study.run(progress=False)
    assert list(table["run_id"]) == list(range(6))
    np.testing.assert_array_equal(table["final_y1"], direct.table["final_y1"])
    assert direct.design["controller.u_d"].between(0.5, 1.5).all()  # u_d = 1 m/s by default
    summary = pd.read_csv(out / "summary.csv", index_col="metric")
    assert summary.loc["final_y1", "count"] == 6
    assert summary.loc["final_y1", "mean"] == pytest.approx(direct.table["final_y1"].mean(), rel=1e-12)
    assert (out / "final_y1.png").stat().st_size > 0
    assert (out / "peak_F_by_controller.k1.png").stat().st_size > 0
    # again: everything is in the parts, nothing reruns, the same table
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", "--no-plots"]) == 0
    pd.testing.assert_frame_equal(pd.read_parquet(out / "table.parquet"), table)


@pytest.mark.parametrize(
    "text, key",
    [
        ('scenario = "tiny.toml"\n[space]\n"controller.k1" = [1.0, 2.0]\n', "space.controller.k1"),
        ('scenario = "tiny.toml"\nspace = {}\nsize = 3\n', "size"),
        ('[space]\n"controller.k1" = { range = [1.0, 2.0] }\n', "scenario"),
    ],
)
def test_bad_study_specs(tmp_path: Path, text, key):
    (tmp_path / "tiny.toml").write_text(TINY_TOML, encoding="utf-8")
    spec = tmp_path / "study.toml"
    spec.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as e:
        sweep.load_study(spec)
    assert e.value.key == key


@pytest.mark.parametrize("name", sweep.bundled_studies())
def test_bundled_studies_load_and_run(name):
    study = sweep.load_study(name)
    design = study.design()
    expected = {"ls07_settling_map": 49, "lj08_mc_dynamic": 1000, "lj08_mc_robust": 1000, "z21_current_sweep": 24}
    assert len(design) == expected[name]
    if name.startswith("lj08_mc"):
        # the 13 parameters, each misestimated within +-50 %
        assert design.shape[1] == 13 and design.abs().max().max() <= 0.5
        assert design.abs().max().min() > 0.45
    two = sweep.run(
        study.scenario,
        design.iloc[:2],
        metrics=study.metrics,
        seed=study.seed,
        progress=False,
    )
    assert list(two.table["status"]) == ["ok", "ok"]
    assert list(two.table.columns[-len(study.metrics or []) :]) == study.metrics


def test_the_lj08_monte_carlo_pair_shares_its_draws():
    a = sweep.load_study("lj08_mc_dynamic")
    b = sweep.load_study("lj08_mc_robust")
    _frames_equal(a.design(), b.design())
    assert a.scenario["controller.kind"] == "dynamic" and b.scenario["controller.kind"] == "robust"


@pytest.mark.parametrize("config, ticks", [("lj08_fig7_14_misestimated", 15000), (BASE, 40)])
def test_auto_chunk_size_bounds(config, ticks):
    sc = load_scenario(config)
    # about a second of work per chunk, at most 64 MB of arrays (31 channels) ...
    work = int(impl.CHUNK_SECONDS / (ticks * impl.TICK_SECONDS))
    memory = impl.CHUNK_BYTES // ((ticks + 1) * 8 * 31)
    assert sweep.auto_chunk_size(sc, 10**8, 1) == min(work, memory)
    # a metrics-only sweep records nothing: a second of work, whatever the arrays
    assert sweep.auto_chunk_size(sc, 10**8, 1, recording=False) == work
    # ... and at least four chunks per worker when there are enough runs
    for n, workers in [(100, 1), (100, 2), (1000, 8), (3, 2)]:
        size = sweep.auto_chunk_size(sc, n, workers)
        assert 1 <= size <= min(work, memory) * workers
        assert math.ceil(n / size) >= min(n, 4 * workers)


def test_batch_kernel_runs_in_a_current_and_los_are_the_single_runs():
    # The per-run current (issue 9) and the LOS controller go through the
    # batch kernel: each run equals simulate_2d alone in the same current.
    short = {"simulation.duration": 6.0}
    configs = [
        load_scenario("line_current_alos", **short),
        load_scenario("line_current_ilos", **short),
        load_scenario("line_current_dynamic_ground", **short),
        load_scenario(BASE),
    ]
    objs = [(sc, sc.build(), sc["simulation"]) for sc in configs]
    assert [b.current is not None for _, b, _ in objs] == [True, True, True, False]
    out = _core.simulate_batch_2d(
        [b.plant for _, b, _ in objs],
        [b.controller for _, b, _ in objs],
        [b.initial for _, b, _ in objs],
        [s["dt"] for *_, s in objs],
        [s["duration"] for *_, s in objs],
        [s["substeps"] for *_, s in objs],
        threads=2,
        currents=[b.current for _, b, _ in objs],
    )
    off = out["offsets"]
    assert out["los"] == [True, True, False, False]
    assert out["los_estimate_name"] == ["beta_hat", "y_int", None, None]
    for j, (_, b, s) in enumerate(objs):
        a, z = off[j], off[j + 1]
        single = _core.simulate_2d(
            b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"], current=b.current
        )
        assert out["status"][j] == single["status"] == "ok"
        for k in _core.COLUMNS_2D:
            np.testing.assert_array_equal(out[k][a:z], single[k])
        if out["los"][j]:
            for k in ("psi_d", "r_d"):
                np.testing.assert_array_equal(out[k][a:z], single[k])
            np.testing.assert_array_equal(out["los_estimate"][a:z], single[out["los_estimate_name"][j]])
        else:
            assert np.isnan(out["psi_d"][a:z]).all()
    # Negative control: without its current the ALOS run differs.
    _, b, s = objs[0]
    still = _core.simulate_2d(b.plant, b.controller, b.initial, s["dt"], s["duration"], s["substeps"])
    assert not np.array_equal(still["y"], out["y"][off[0] : off[1]])


def test_a_sweep_of_a_current_scenario_equals_simulate():
    metric = "rms_y1_last_half"
    design = pd.DataFrame({"disturbance.velocity": [[0.0, 0.2], [0.0, 0.4]], "simulation.duration": [8.0] * 2})
    res = sweep.run("line_current_alos", design, metrics=[metric, "final_y1"], progress=False, threads=2)
    for i in range(2):
        row = res.table.iloc[i]
        alone = simulate("line_current_alos", **{"simulation.duration": 8.0, "disturbance.velocity": design["disturbance.velocity"][i]})
        assert row["status"] == "ok"
        assert row[metric] == alone.metrics()[metric]
        assert row["final_y1"] == alone.metrics()["final_y1"]
    assert res.table[metric][0] != res.table[metric][1]  # the current reaches the runs


# ---------------------------------------------------------------- the override path


def test_which_rows_patch_the_validated_base():
    base = load_scenario(BASE)
    assert base["initial.u"] == base["controller.u_d"]  # a derived default
    # u_d: the defaulted initial.u follows it, so the rows are validated in full
    assert impl._fast_rows(base, pd.DataFrame({"controller.u_d": [0.8, 1.5]})) is None
    # a vehicle parameter: the defaulted controller model follows it
    assert impl._fast_rows(base, pd.DataFrame({"vehicle.m": [2000.0, 2500.0]})) is None
    # cross-checked (duration >= dt), not a number field, not a number column
    assert impl._fast_rows(base, pd.DataFrame({"simulation.dt": [0.01, 0.02]})) is None
    assert impl._fast_rows(base, pd.DataFrame({"path.start": [[0.0, 1.0]]})) is None
    assert impl._fast_rows(base, pd.DataFrame({"controller.kind": ["robust"]})) is None
    # gains and initial values: patched; the schema's own bound checked on the column
    fast = impl._fast_rows(base, pd.DataFrame({"controller.k1": [-1.0, 2.0], "initial.y": [3, 4]}))
    assert fast == [True, True]  # k1 < 0: the core's range, reported by the run's build
    mis = load_scenario("lj08_fig7_14_misestimated")
    fast = impl._fast_rows(mis, pd.DataFrame({"controller.model_error.m": [0.1, -1.5, np.nan]}))
    assert fast == [True, False, False]  # e > -1 and finite: the schema's


def test_patched_and_fully_validated_rows_give_the_same_table(monkeypatch):
    base = load_scenario("lj08_fig7_14_misestimated", **{"simulation.duration": 3.0, "simulation.dt": 0.05})
    design = pd.DataFrame(
        {
            "controller.model_error.m": [0.1, -1.5, 0.2, -0.3, 0.0],
            "controller.k1": [1.0, 1.0, -1.0, 2.0, 0.5],
            "initial.y": [1.0, 2.0, 3.0, -4.0, 0.0],
        }
    )
    kw = {"metrics": None, "record": sweep.Record(["y1", "F"]), "seed": 5, "progress": False, "chunk_size": 2}
    patched = sweep.run(base, design, **kw)
    assert impl._fast_rows(base, design) == [True, False, True, True, True]
    monkeypatch.setattr(impl, "_fast_rows", lambda base, frame: None)
    full = sweep.run(base, design, **kw)
    _frames_equal(patched.table, full.table)
    np.testing.assert_array_equal(patched.traces["y1"], full.traces["y1"])
    t = patched.table
    assert list(t["status"]) == ["ok", "config_error", "config_error", "ok", "ok"]
    assert "controller.model_error.m" in t.loc[1, "message"] and "controller.k1" in t.loc[2, "message"]
    alone = simulate(base, **patched.overrides(3)).metrics()
    for k in patched.table.columns[7:]:
        assert (pd.isna(t.loc[3, k]) and alone[k] is None) or t.loc[3, k] == alone[k], k


def test_a_chunk_builds_the_sections_no_override_changes_once():
    # build(data, parts): the plant, current and path of a section that is
    # the same dict (the patched runs share the base's untouched sections)
    # are the same frozen objects; a patched section is built again.
    from auvpath.scenario.build import Parts, build

    data = load_scenario("line_current_alos").to_dict()
    parts = Parts()
    a = build(impl._patch(data, {"controller.model_error.m": 0.1}), parts)
    b = build(impl._patch(data, {"controller.model_error.m": -0.2, "initial.y": 2.0}), parts)
    assert a.plant is b.plant and a.path is b.path and a.current is b.current
    assert a.controller is not b.controller and a.model != b.model
    c = build(impl._patch(data, {"vehicle.m": 2500.0, "disturbance.velocity": [0.1, 0.0]}), parts)
    assert c.plant is not b.plant and c.current is not b.current and c.path is b.path
    assert c.plant == build(impl._patch(data, {"vehicle.m": 2500.0})).plant != b.plant
    assert c.current == build(impl._patch(data, {"disturbance.velocity": [0.1, 0.0]})).current


# ---------------------------------------------------------------- traces in Zarr


def _kw(out: Path) -> dict:
    return {"metrics": METRICS, "record": sweep.Record(["y1", "F"], every=2), "seed": 11, "chunk_size": 3, "out": out}


def test_traces_go_to_a_zarr_store(fresh, tmp_path: Path):
    pytest.importorskip("zarr")
    out = tmp_path / "study"
    res = sweep.run(BASE, _design(), progress=False, **_kw(out))
    assert (out / "traces.zarr").is_dir() and not list((out / "parts").glob("*.npz"))
    assert res.traces["y1"].chunks is not None  # dask-backed: read from the store
    for k in ("y1", "F"):
        np.testing.assert_array_equal(res.traces[k], fresh.traces[k])
    np.testing.assert_array_equal(res.traces["time"], fresh.traces["time"])
    assert list(res.traces["status"].values) == list(fresh.traces["status"].values)
    _frames_equal(res.table, fresh.table)


def test_a_stop_between_the_traces_and_the_part_resumes_to_the_same_traces(fresh, tmp_path: Path, monkeypatch):
    pytest.importorskip("zarr")
    out = tmp_path / "study"
    write = impl._Store.write
    calls = []

    def stop_in_the_third(self, index, chunk, columns):
        calls.append(index)
        if len(calls) == 3:  # the chunk's traces written, its part not
            self.write_traces(chunk)
            raise _Stop
        write(self, index, chunk, columns)

    monkeypatch.setattr(impl._Store, "write", stop_in_the_third)
    with pytest.raises(_Stop):
        sweep.run(BASE, _design(), progress=False, threads=1, **_kw(out))
    monkeypatch.setattr(impl._Store, "write", write)
    assert len(list((out / "parts").glob("*.parquet"))) == 2
    resumed = sweep.run(BASE, _design(), progress=False, **_kw(out))
    _frames_equal(resumed.table, fresh.table)
    for k in ("y1", "F"):
        np.testing.assert_array_equal(resumed.traces[k], fresh.traces[k])


def test_records_with_out_need_zarr(tmp_path: Path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "zarr", None)  # import zarr fails
    out = tmp_path / "study"
    with pytest.raises(ImportError, match=r"auvpath\[zarr\]"):
        sweep.run(BASE, _design(), progress=False, **_kw(out))
    assert not out.exists()
    # without records the parts need no zarr
    res = sweep.run(BASE, _design(6), metrics=["final_y1"], progress=False, out=out)
    assert res.traces is None and len(res.table) == 6
