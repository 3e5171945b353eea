"""Parameter sweeps on Dask (riada/sweep.py, issue 6), with a real LocalCluster of 2
workers on small 2D dam breaks: the grid, results equal to serial runs, a rerun that
computes nothing, a failing run recorded and the sweep going on, a worker killed
mid-sweep survived, and the CLI."""

import os
import threading
import time
from pathlib import Path

import pandas as pd
import pytest

from riada.case import CaseError
from riada.sweep import load_sweep, run_point, run_sweep, start_order

CASE = Path(__file__).parents[2] / "cases" / "dam_break_2d.toml"


def write_sweep(tmp_path, axes, t_end=0.2, extra=""):
    text = f'''name = "tiny"
base = "{CASE.as_posix()}"
[set]
"run.t_end" = {t_end}
"physics.dp" = 0.04
"output.interval" = 0.05
{extra}
[axes]
{axes}
[[extract]]
name = "E_end"
column = "e_total"
[[extract]]
name = "vmax"
column = "max_v"
stat = "max"
[[extract]]
name = "E_int"
column = "e_kin"
stat = "integral"
'''
    p = tmp_path / "sweep.toml"
    p.write_text(text)
    return p


GRID = '"physics.alpha" = [0.01, 0.02]\n"physics.xsph_eps" = {from = 0.3, to = 0.5, n = 2}'


def test_grid_points_and_keys(tmp_path):
    sw = load_sweep(write_sweep(tmp_path, GRID))
    assert len(sw.points) == 4
    assert [p.values for p in sw.points] == [{"physics.alpha": a, "physics.xsph_eps": e}
                                            for a in (0.01, 0.02) for e in (0.3, 0.5)]
    assert len({p.key for p in sw.points}) == 4
    # the key is the resolved case, not the sweep: the same point spelled twice is one run
    sw2 = load_sweep(write_sweep(tmp_path, '"physics.alpha" = [0.01, 0.010]'))
    assert sw2.points[0].key == sw2.points[1].key
    log = load_sweep(write_sweep(tmp_path, '"physics.alpha" = {from = 0.01, to = 0.04, n = 3, log = true}'))
    assert [p.values["physics.alpha"] for p in log.points] == pytest.approx([0.01, 0.02, 0.04])


def test_the_dearest_runs_start_first(tmp_path):
    # cost ~ fluid volume / dp^dim * t_end / dp: smaller dp, or longer runs, start earlier
    sw = load_sweep(write_sweep(tmp_path, '"physics.dp" = [0.06, 0.04, 0.05]'))
    assert [p.cost for p in sw.points] == pytest.approx([0.6 * 0.3 * 0.2 / d**3 for d in (0.06, 0.04, 0.05)])
    prio = start_order(sw.points)
    assert sorted(sw.points, key=lambda p: -prio[p.key])[0].values["physics.dp"] == 0.04
    # and a one-worker cluster runs them in that order (each run folder's case file is its start)
    df = run_sweep(sw.path, tmp_path / "o", workers=1, progress=False)
    started = {row["physics.dp"]: (tmp_path / "o" / row["run_dir"] / "case.resolved.toml").stat().st_mtime_ns
               for _, row in df.iterrows()}
    assert sorted(started, key=started.get) == [0.04, 0.05, 0.06]


def test_an_ensemble_over_perturb_seed(tmp_path):
    # members differ only by 1e-6 m/s of initial noise: different runs, slightly different results,
    # plotted as mean and range
    path = write_sweep(tmp_path, '"physics.alpha" = [0.01, 0.02]\n"run.perturb_seed" = [1, 2]',
                       extra='"run.perturb_velocity" = 1e-6')
    df = run_sweep(path, tmp_path / "o", workers=2, progress=False)
    assert len(df) == 4 and df["key"].nunique() == 4 and (df["status"] == "finished").all()
    for _, pair in df.groupby("physics.alpha"):
        a, b = pair["E_end"]
        assert a != b and abs(a - b) < 1e-3 * abs(a)
    assert (tmp_path / "o" / "summary.png").stat().st_size > 10_000


def test_bad_sweep_files_name_what_is_wrong(tmp_path):
    with pytest.raises(CaseError, match="point 1 .*physics.alpha.*-1"):
        load_sweep(write_sweep(tmp_path, '"physics.alpha" = [0.01, -1.0]'))
    with pytest.raises(CaseError, match="axes.physics.alpha"):
        load_sweep(write_sweep(tmp_path, '"physics.alpha" = {from = 0.01, to = 0.04}'))
    with pytest.raises(CaseError, match="no_such_key|physics"):
        load_sweep(write_sweep(tmp_path, '"physics.no_such_key" = [1.0]'))


@pytest.mark.slow
def test_sweep_on_two_workers_equals_serial_runs_and_a_rerun_computes_nothing(tmp_path):
    path = write_sweep(tmp_path, GRID)
    df = run_sweep(path, tmp_path / "out", workers=2, progress=False)
    assert list(df["status"]) == ["finished"] * 4 and not df["reused"].any()
    assert (tmp_path / "out" / "results.csv").exists() and (tmp_path / "out" / "summary.png").exists()
    sw = load_sweep(path)
    extracts = [e.model_dump() for e in sw.spec.extract]
    for p, (_, row) in zip(sw.points, df.iterrows()):
        serial = run_point(p.case_path, p.overrides, str(tmp_path / "serial" / p.key), extracts, threads=1)
        for name in ("E_end", "vmax", "E_int"):
            assert row[name] == serial[name], (p.values, name)  # bit for bit: the engine is deterministic
    stamps = {p.key: (tmp_path / "out" / "runs" / p.key / "run.json").stat().st_mtime_ns for p in sw.points}
    again = run_sweep(path, tmp_path / "out", workers=2, progress=False)
    assert again["reused"].all()
    assert {p.key: (tmp_path / "out" / "runs" / p.key / "run.json").stat().st_mtime_ns for p in sw.points} == stamps
    pd.testing.assert_frame_equal(again[["E_end", "vmax", "E_int"]], df[["E_end", "vmax", "E_int"]])


@pytest.mark.slow
def test_a_failing_run_is_recorded_and_the_sweep_goes_on(tmp_path):
    # gravity along +x of 1e4 m/s^2 throws the water out of the box within a few steps
    path = write_sweep(tmp_path, '"physics.gravity" = [[0.0, -9.81], [10000.0, 0.0]]')
    df = run_sweep(path, tmp_path / "out", workers=2, progress=False)
    assert list(df["status"]) == ["finished", "failed"]
    assert "escaped" in df["error"].iloc[1]
    assert df["E_end"].iloc[0] > 0
    # it ended by itself, so a rerun of the sweep reads it (and fails it again) without running it
    failed_run = tmp_path / "out" / df["run_dir"].iloc[1] / "run.json"
    stamp = failed_run.stat().st_mtime_ns
    again = run_sweep(path, tmp_path / "out", workers=2, progress=False)
    assert list(again["status"]) == ["finished", "failed"] and "escaped" in again["error"].iloc[1]
    assert failed_run.stat().st_mtime_ns == stamp


@pytest.mark.slow
def worker_pids(client) -> dict[str, int]:
    return client.run(os.getpid, on_error="ignore")  # a dead worker does not answer


def test_a_worker_killed_mid_sweep_is_survived(tmp_path):
    from distributed import Client, LocalCluster

    path = write_sweep(tmp_path, '"physics.alpha" = [0.01, 0.012, 0.014, 0.016]', t_end=3.0)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            pids = worker_pids(client)
            killed = {}

            def kill_one():
                # kill a worker 0.3 s into its first run: the run is then mid-way, whatever the machine's speed
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline:
                    busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
                    if busy:
                        time.sleep(0.3)
                        killed["pid"] = pids[busy[0]]
                        killed["running"] = bool(client.processing().get(busy[0]))
                        os.kill(killed["pid"], 9)
                        return
                    time.sleep(0.02)

            killer = threading.Thread(target=kill_one)
            killer.start()
            df = run_sweep(path, tmp_path / "out", scheduler=cluster.scheduler_address, progress=False)
            killer.join()
            assert killed.get("running"), "the worker was not killed mid-run"
            # that worker did die (and was replaced); the scheduler may take a moment to drop it
            deadline = time.monotonic() + 20
            while killed["pid"] in worker_pids(client).values() and time.monotonic() < deadline:
                time.sleep(0.2)
            assert killed["pid"] not in worker_pids(client).values()
    assert list(df["status"]) == ["finished"] * 4, list(df.get("error", []))
    assert (df["E_end"] > 0).all()


@pytest.mark.slow
def test_the_same_sweep_file_runs_on_a_separately_started_scheduler_and_worker(tmp_path):
    """`dask scheduler` + `dask worker` as a user starts them; the sweep, unchanged, gives
    the LocalCluster's values, and a rerun reuses every run."""
    import shutil
    import socket
    import subprocess

    from distributed import Client

    dask_cli = shutil.which("dask") or pytest.skip("no dask command")
    with socket.socket() as s_:
        s_.bind(("127.0.0.1", 0))
        port = s_.getsockname()[1]
    addr = f"tcp://127.0.0.1:{port}"
    path = write_sweep(tmp_path, '"physics.alpha" = [0.01, 0.02]')
    local = run_sweep(path, tmp_path / "local", workers=2, progress=False)
    log = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([dask_cli, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--dashboard-address", ":0"], stdout=log, stderr=log)]
    try:
        procs.append(subprocess.Popen([dask_cli, "worker", addr, "--nworkers", "2", "--nthreads", "1",
                                       "--dashboard-address", ":0"], stdout=log, stderr=log, cwd=tmp_path))
        with Client(addr, timeout=60) as c:
            c.wait_for_workers(2, timeout=60)
        df = run_sweep(path, tmp_path / "remote", scheduler=addr, progress=False)
        again = run_sweep(path, tmp_path / "remote", scheduler=addr, progress=False)
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()
    assert list(df["status"]) == ["finished"] * 2, (tmp_path / "dask.log").read_text()[-3000:]
    assert list(df["E_end"]) == list(local["E_end"])  # the same numbers, bit for bit
    assert again["reused"].all()


@pytest.mark.slow
def test_cli_sweep(tmp_path):
    from typer.testing import CliRunner

    from riada.cli import app

    path = write_sweep(tmp_path, '"physics.alpha" = [0.01, 0.02]')
    r = CliRunner().invoke(app, ["sweep", str(path), "--out", str(tmp_path / "o"), "--workers", "2"])
    assert r.exit_code == 0, r.output
    assert "2 runs, 0 failed" in r.output
    assert "sweep: 2/2 done (finished)" in r.output  # not a terminal: a progress line per run
    assert len(pd.read_csv(tmp_path / "o" / "results.csv")) == 2
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "nowhere.toml"\n')
    r = CliRunner().invoke(app, ["sweep", str(bad)])
    assert r.exit_code == 2 and "nowhere.toml" in r.output


@pytest.mark.parametrize("path", sorted((Path(__file__).parents[2] / "cases" / "sweeps").glob("*.toml")),
                         ids=lambda p: p.stem)
def test_example_sweeps_load(path):
    sw = load_sweep(path)
    assert sw.points and sw.spec.extract


@pytest.mark.slow
def test_impact_and_probe_extracts(tmp_path):
    """kind = impacts and kind = probe_peak read what riada.post and probes.csv give."""
    from riada import read_run
    from riada.post import run_impacts

    case = tmp_path / "case.toml"
    case.write_text(CASE.read_text().replace("[output]", '[output]\nprobes = [{name = "S1", at = [1.59, 0.02]}]'))
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'''base = "{case.as_posix()}"
[set]
"run.t_end" = 1.0
"physics.dp" = 0.04
[axes]
"physics.alpha" = [0.02]
[[extract]]
name = "impacts"
kind = "impacts"
[[extract]]
name = "S1_peak"
kind = "probe_peak"
probe = "S1"
''')
    df = run_sweep(sweep, tmp_path / "out", workers=1, progress=False)
    r = read_run(tmp_path / "out" / df["run_dir"].iloc[0])
    assert df["impacts"].iloc[0] == run_impacts(r).count >= 1
    assert df["S1_peak"].iloc[0] == pytest.approx(r.probes["p_S1"].max()) and df["S1_peak"].iloc[0] > 0


def test_the_summary_plot_takes_an_axis_over_a_list_valued_key(tmp_path):
    """issue 21: a sweep over fluid.0.velocity (lists) crashed in the plot after its runs"""
    from types import SimpleNamespace

    import pandas as pd

    from riada.sweep import _summary_plot

    df = pd.DataFrame({"physics.alpha": [0.01, 0.02, 0.01, 0.02],
                       "fluid.0.velocity": [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 0.0]],
                       "E_end": [1.0, 2.0, 3.0, 4.0], "status": ["finished"] * 4})
    sweep = SimpleNamespace(spec=SimpleNamespace(extract=[SimpleNamespace(name="E_end")], name="s"),
                            axis_names=["physics.alpha", "fluid.0.velocity"])
    _summary_plot(df, sweep, tmp_path / "summary.png")
    assert (tmp_path / "summary.png").stat().st_size > 1000
