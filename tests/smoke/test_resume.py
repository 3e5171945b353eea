"""Kill a run with SIGKILL mid-way, resume it: the end state equals that of an
uninterrupted run bit for bit (CPU backend, same thread count), and the time series
and snapshot series are those of the uninterrupted run (issue 3). Ctrl-C writes a
checkpoint and exits cleanly."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import pandas as pd

from riada.io import read_checkpoint

CASES = Path(__file__).resolve().parents[2] / "cases"
ARGS = ["--threads", "1", "--t-end", "2.5", "--set", "physics.dp=0.02", "--set", "output.checkpoint_interval=0.1",
        "--set", "output.interval=0.05"]


def riada(*args, **kw):
    return [sys.executable, "-m", "riada.cli", *map(str, args)]


def wait_for_time(folder: Path, t: float, proc, timeout=120.0):
    """Poll the time series until it reaches simulated time t."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if proc.poll() is not None:
            raise AssertionError(f"the run ended before t = {t} s (rc {proc.returncode})")
        try:
            ts = pd.read_csv(folder / "timeseries.csv")
            if len(ts) and ts["t"].iloc[-1] >= t:
                return
        except (FileNotFoundError, pd.errors.EmptyDataError, KeyError):
            pass
        time.sleep(0.02)
    raise AssertionError("timed out")


# alpha_vor's lagged vorticity and U_corr's injected energy are state too; probes are resampled
PAPER_MODELS = ["--set", "physics.viscosity=alpha_vor", "--set", "physics.correction.kind=energy",
                "--set", "physics.correction.coef=0.2", "--set", "output.probe_interval=0.002",
                "--set", "output.probes=[{name = 'P1', at = [1.6, 0.01]}, {name = 'P2', at = [1.6, 0.05]}]"]


@pytest.mark.parametrize("extra", [[], PAPER_MODELS], ids=["default", "paper_models"])
def test_resume_after_sigkill_is_bit_identical(tmp_path, extra):
    case = CASES / "dam_break_2d.toml"
    ref, killed = tmp_path / "ref", tmp_path / "killed"
    args = [*ARGS, *extra]
    subprocess.run(riada("run", case, "--out", ref, *args), check=True, capture_output=True)

    p = subprocess.Popen(riada("run", case, "--out", killed, *args), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    wait_for_time(killed, 0.45, p)
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert p.returncode == -signal.SIGKILL
    mid, _ = read_checkpoint(killed / "checkpoint.h5")
    assert 0.0 < mid["t"] < 2.5

    r = subprocess.run(riada("run", case, "--out", killed, *args, "--resume"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    a, _ = read_checkpoint(ref / "checkpoint.h5")
    b, _ = read_checkpoint(killed / "checkpoint.h5")
    assert a["t"] == b["t"] == 2.5 and a["steps"] == b["steps"]
    for k in ("position", "velocity", "density", "crossed_ever") + (("vorticity",) if extra else ()):
        assert np.array_equal(a[k], b[k]), k
    assert a["e_injected"] == b["e_injected"] and (a["e_injected"] > 0) == bool(extra)
    if extra:
        pa, pb = pd.read_csv(ref / "probes.csv"), pd.read_csv(killed / "probes.csv")
        assert len(pa) > 1000 and pa["p_P1"].max() > 0
        pd.testing.assert_frame_equal(pa, pb)
    ta, tb = pd.read_csv(ref / "timeseries.csv"), pd.read_csv(killed / "timeseries.csv")
    cols = [c for c in ta.columns if c != "wall_s"]
    pd.testing.assert_frame_equal(ta[cols], tb[cols])
    assert (ref / "particles.pvd").read_text() == (killed / "particles.pvd").read_text()


def test_resume_refuses_a_different_case(tmp_path):
    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "r"
    short = ["--threads", "1", "--t-end", "0.05", "--set", "physics.dp=0.02"]
    subprocess.run(riada("run", case, "--out", out, *short), check=True, capture_output=True)
    r = subprocess.run(riada("run", case, "--out", out, *short, "--set", "physics.alpha=0.5", "--resume"),
                       capture_output=True, text=True)
    assert r.returncode == 2 and "different case" in r.stderr
    # resuming a finished run to the same t_end changes nothing
    pvd, series = (out / "particles.pvd").read_text(), (out / "timeseries.csv").read_text()
    r = subprocess.run(riada("run", case, "--out", out, *short, "--resume"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "particles.pvd").read_text() == pvd
    assert (out / "timeseries.csv").read_text() == series


def test_ctrl_c_writes_a_checkpoint_and_exits_cleanly(tmp_path):
    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "r"
    long = [a if a != "2.5" else "20" for a in ARGS]  # long enough that SIGINT surely lands mid-run
    # a shell that started the tests in the background hands its children SIGINT ignored:
    # give the run the default disposition, as an interactive terminal would
    p = subprocess.Popen(riada("run", case, "--out", out, *long), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    wait_for_time(out, 0.22, p)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr and "interrupted" in stderr
    state, _ = read_checkpoint(out / "checkpoint.h5")
    assert 0.22 <= state["t"] < 20
    short = [a if a != "20" else str(round(state["t"] + 0.1, 6)) for a in long]
    r = subprocess.run(riada("run", case, "--out", out, *short, "--resume"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_ctrl_c_while_settling_leaves_nothing_and_a_rerun_starts_over(tmp_path):
    """issue 21: Ctrl-C during settling used to leave a folder that a new run refused and
    --resume could not continue. Settling now comes before anything is written."""
    import os

    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "r"
    p = subprocess.Popen(riada("run", case, "--out", out, *ARGS, "--set", "run.settle=60"), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for line in p.stdout:
        if "settling for" in line:
            break
    time.sleep(1.0)
    assert p.poll() is None, "the settling ended before the interrupt"
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr and "interrupted while settling" in stderr
    assert not (out / "case.resolved.toml").exists() and not (out / "run.json").exists()
    r = subprocess.run(riada("run", case, "--out", out, *[a if a != "2.5" else "0.05" for a in ARGS],
                             "--set", "run.settle=0.05"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_a_second_run_into_a_busy_folder_is_refused_and_a_killed_run_reads_as_stopped(tmp_path):
    """issue 21: two --resume at once both ran and interleaved timeseries.csv; a SIGKILLed
    run left run.json at "running" for ever. The folder's lock (RunDir.lock) refuses the
    second, and a "running" status with nobody holding the lock reads as "stopped"."""
    from riada import read_run

    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "r"
    long = [a if a != "2.5" else "20" for a in ARGS]
    p = subprocess.Popen(riada("run", case, "--out", out, *long), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    try:
        wait_for_time(out, 0.15, p)
        second = subprocess.run(riada("run", case, "--out", out, *long, "--resume"), capture_output=True, text=True)
        assert second.returncode == 2, second.stderr
        assert "is in use by another riada run" in second.stderr and "Traceback" not in second.stderr
        assert read_run(out).info["status"] == "running"  # the first holds the lock
    finally:
        p.kill()
        p.communicate(timeout=60)
    info = read_run(out).info
    assert info["status"] == "stopped" and "--resume" in info["message"]
    ts = pd.read_csv(out / "timeseries.csv")
    assert ts["t"].is_monotonic_increasing and not ts["t"].duplicated().any()
    short = [a if a != "20" else "0.4" for a in long]
    r = subprocess.run(riada("run", case, "--out", out, *short, "--resume"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert read_run(out).info["status"] == "finished"


def test_sigterm_writes_a_checkpoint_and_marks_the_run_interrupted(tmp_path):
    """A scheduler's kill (SIGTERM) ends the run as Ctrl-C does: checkpoint, run.json says
    "interrupted" (not "running"), and --resume continues it."""
    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "r"
    long = [a if a != "2.5" else "20" for a in ARGS]
    p = subprocess.Popen(riada("run", case, "--out", out, *long), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    wait_for_time(out, 0.22, p)
    p.terminate()
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr and "terminated (SIGTERM)" in stderr
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "interrupted" and "SIGTERM" in info["message"]
    state, _ = read_checkpoint(out / "checkpoint.h5")
    assert 0.22 <= state["t"] < 20


def test_sigterm_stops_a_calibration_not_just_its_trial(tmp_path):
    """SIGTERM to `riada calibrate` ends the running trial as an interrupted run and then
    the calibration itself (exit 130), instead of going on with the next trial."""
    case = CASES / "dam_break_2d.toml"
    out = tmp_path / "cal"
    p = subprocess.Popen(riada("calibrate", case, "--target-impacts", "3", "--out", out, "--threads", "1",
                               "--set", "physics.dp=0.02", "--set", "run.t_end=20",
                               "--set", "physics.correction.kind=energy"),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for_time(out / "coef_0", 0.1, p)
    p.terminate()
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, (stdout, stderr)
    assert "interrupted" in stderr and "Traceback" not in stderr
    assert not any(d.name != "coef_0" for d in out.iterdir() if d.is_dir())  # no next trial started
    assert json.loads((out / "coef_0" / "run.json").read_text())["status"] == "interrupted"
