"""File-system faults (issue 21): a full disk, a read-only or unwritable folder, a file
where a folder goes, damaged checkpoints and run files. Each ends in one paragraph and
the README's exit code (3: cannot write; 2: cannot read what was given), never a
traceback, and nothing already written is lost:

- a run that cannot write stops at once, keeping its last complete checkpoint and
  snapshot; `--resume` after the fault is fixed ends bit for bit where an uninterrupted
  run ends;
- a fault before the first checkpoint leaves no half-written folder behind;
- a damaged checkpoint is refused with the previous one offered (`--resume --previous`).

The disk is filled for real where the test may: a file-size limit (RLIMIT_FSIZE, which
any user may lower) in a subprocess, and a 1 MiB tmpfs where mounting is allowed
(root). The read-only folder is a chmod for users, a read-only tmpfs for root (whom
chmod does not stop)."""

from __future__ import annotations

import errno
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import riada
from riada.io import read_checkpoint

CASE = Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml"
SET = ["physics.dp=0.02", "output.interval=0.05", "output.checkpoint_interval=0.1", "output.timeseries_interval=0.01"]
ARGS = ["--threads", "1", *[a for s in SET for a in ("--set", s)]]


def riada_cli(*args, limit_fsize: int | None = None, **kw) -> subprocess.CompletedProcess:
    def lower_limit():  # in the child only; Python ignores SIGXFSZ, so writes fail with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_fsize, limit_fsize))

    return subprocess.run([sys.executable, "-m", "riada.cli", *map(str, args)], capture_output=True, text=True,
                          preexec_fn=lower_limit if limit_fsize else None, timeout=300, **kw)


def assert_clean_refusal(p: subprocess.CompletedProcess, rc: int, *words: str) -> None:
    text = p.stdout + p.stderr
    assert p.returncode == rc, text
    assert "Traceback" not in text, text
    for w in words:
        assert w in text, f"{w!r} not in: {text}"


def end_state(folder: Path) -> dict:
    return read_checkpoint(folder / "checkpoint.h5")[0]


def assert_same_end(a: Path, b: Path) -> None:
    sa, sb = end_state(a), end_state(b)
    assert sa["t"] == sb["t"] and sa["steps"] == sb["steps"]
    for k in ("position", "velocity", "density"):
        np.testing.assert_array_equal(sa[k], sb[k], err_msg=k)
    ta, tb = pd.read_csv(a / "timeseries.csv"), pd.read_csv(b / "timeseries.csv")
    cols = [c for c in ta.columns if c != "wall_s"]
    pd.testing.assert_frame_equal(ta[cols], tb[cols])


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """An uninterrupted run to t = 0.3 s: what every faulted-then-resumed run must equal."""
    out = tmp_path_factory.mktemp("ref") / "run"
    p = riada_cli("run", CASE, "--out", out, "--t-end", "0.3", *ARGS)
    assert p.returncode == 0, p.stderr
    return out


def _mount_tmpfs(where: Path, options: str) -> bool:
    where.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0:
        return False
    return subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)],
                          capture_output=True).returncode == 0


def _umount(where: Path) -> None:
    subprocess.run(["umount", "-l", str(where)], capture_output=True)


# ---- a full disk --------------------------------------------------------------------------

def test_file_size_limit_mid_run_keeps_the_last_checkpoint_and_resumes_bit_for_bit(reference, tmp_path):
    """The time series grows row by row; below a file-size limit a little over the size
    of every other file, its write fails part-way through the run (EFBIG, as ENOSPC)."""
    sizes = {p.name: p.stat().st_size for p in reference.rglob("*") if p.is_file()}
    ts = sizes.pop("timeseries.csv")
    limit = max(sizes.values()) + 4096
    # rows often enough that the time series reaches the limit at t = 0.2 s, after two checkpoints
    row = ts / len(pd.read_csv(reference / "timeseries.csv"))
    every = f"output.timeseries_interval={0.2 * row / limit:.3g}"
    out = tmp_path / "run"
    p = riada_cli("run", CASE, "--out", out, "--t-end", "0.3", *ARGS, "--set", every, limit_fsize=limit)
    assert_clean_refusal(p, 3, "cannot write", "timeseries.csv", "file-size limit", "--resume")
    info = riada.read_run(out).info
    assert info["status"] == "io_error"
    state, _ = read_checkpoint(out / "checkpoint.h5")
    assert 0.1 <= state["t"] < 0.3
    assert "last complete checkpoint" in info["message"]
    # the fault fixed (no limit), the run continues; another row interval is another
    # case, so compare against an uninterrupted run of the same settings
    p = riada_cli("run", CASE, "--out", out, "--t-end", "0.3", *ARGS, "--set", every, "--resume")
    assert p.returncode == 0, p.stderr
    ref = tmp_path / "ref"
    p = riada_cli("run", CASE, "--out", ref, "--t-end", "0.3", *ARGS, "--set", every)
    assert p.returncode == 0, p.stderr
    assert_same_end(ref, out)


def test_a_full_tmpfs_stops_the_run_with_exit_3(reference, tmp_path):
    mnt = tmp_path / "small"
    if not _mount_tmpfs(mnt, "size=160k"):
        pytest.skip("mounting a tmpfs needs root (the file-size-limit test covers a full disk without it)")
    try:
        out = mnt / "run"
        p = riada_cli("run", CASE, "--out", out, "--t-end", "0.3", *ARGS)
        if p.returncode == 0:
            pytest.fail(f"the run fit in 160 KiB ({sum(f.stat().st_size for f in out.rglob('*') if f.is_file())} B)")
        assert_clean_refusal(p, 3, "cannot write", "the disk is full")
        if (out / "checkpoint.h5").exists():  # a checkpoint was completed: it is intact
            state, _ = read_checkpoint(out / "checkpoint.h5")
            assert state["t"] < 0.3
            for t, f in riada.io.PvdSeries.read(out / "particles.pvd").frames:
                riada.io.read_particles(out / f)  # every listed snapshot is complete
        else:  # the first checkpoint did not fit: nothing left behind to block a rerun
            assert not out.exists() or not any(out.iterdir())
    finally:
        _umount(mnt)


def test_enospc_on_a_checkpoint_keeps_the_previous_one(reference, tmp_path, monkeypatch):
    """In the process: the third checkpoint write fails as on a full disk."""
    import riada.run as run_mod

    real, calls = run_mod.write_checkpoint, []

    def failing(path, state, meta):
        calls.append(state["t"])
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(path, state, meta)

    monkeypatch.setattr(run_mod, "write_checkpoint", failing)
    case = riada.load_case(CASE, SET)
    out = tmp_path / "run"
    info = riada.Simulation.from_case(case, threads=1).run(out, t_end=0.3)
    assert info["status"] == "io_error"
    assert "checkpoint.h5" in info["message"] and "the disk is full" in info["message"]
    state, _ = read_checkpoint(out / "checkpoint.h5")
    assert state["t"] == pytest.approx(calls[1])  # the second, complete one
    assert not list(out.glob(".*tmp*")), "a temporary file was left behind"
    monkeypatch.setattr(run_mod, "write_checkpoint", real)
    info = riada.Simulation.from_case(case, threads=1).run(out, t_end=0.3, resume=True)
    assert info["status"] == "finished"
    assert_same_end(reference, out)


def test_a_fault_before_the_first_checkpoint_leaves_no_folder(tmp_path, monkeypatch):
    import riada.run as run_mod

    def full(path, state, meta):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(run_mod, "write_checkpoint", full)
    case = riada.load_case(CASE, SET)
    out = tmp_path / "run"
    with pytest.raises(riada.RunWriteError, match="Nothing was kept"):
        riada.Simulation.from_case(case, threads=1).run(out, t_end=0.05)
    assert not out.exists()
    monkeypatch.undo()
    assert riada.Simulation.from_case(case, threads=1).run(out, t_end=0.05)["status"] == "finished"


# ---- folders that cannot be written ---------------------------------------------------------

def test_a_read_only_folder_is_exit_3(tmp_path):
    ro = tmp_path / "ro"
    mounted = _mount_tmpfs(ro, "ro,size=64k")
    if not mounted:
        if os.geteuid() == 0:
            pytest.skip("root ignores chmod, and mounting a read-only tmpfs was refused")
        ro.chmod(0o555)
    try:
        p = riada_cli("run", CASE, "--out", ro / "run", "--t-end", "0.05", *ARGS)
        assert_clean_refusal(p, 3, "cannot write", str(ro / "run"))
        assert ("read-only" in p.stderr) or ("permission denied" in p.stderr)
    finally:
        _umount(ro) if mounted else ro.chmod(0o755)


def test_a_file_where_the_folder_goes_is_exit_3(tmp_path):
    (tmp_path / "afile").write_text("mine\n")
    p = riada_cli("run", CASE, "--out", tmp_path / "afile" / "run", "--t-end", "0.05", *ARGS)
    assert_clean_refusal(p, 3, "cannot write", "is a file, not a folder")
    assert (tmp_path / "afile").read_text() == "mine\n"


def test_report_into_an_unwritable_place_is_exit_3(reference, tmp_path):
    (tmp_path / "afile").write_text("mine\n")
    p = riada_cli("report", reference, "--out", tmp_path / "afile" / "rep")
    assert_clean_refusal(p, 3, "cannot write")


# ---- damaged files -------------------------------------------------------------------------

def _copy_run(src: Path, dst: Path) -> Path:
    import shutil

    shutil.copytree(src, dst, ignore=shutil.ignore_patterns(".lock"))
    return dst


def _truncate(path: Path, keep: float = 0.5) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


def test_resume_from_a_damaged_checkpoint_offers_the_previous_one(reference, tmp_path):
    run = _copy_run(reference, tmp_path / "run")
    prev_t = read_checkpoint(run / "checkpoint.prev.h5")[0]["t"]
    _truncate(run / "checkpoint.h5")
    args = ["run", CASE, "--out", run, "--t-end", "0.3", *ARGS, "--resume"]
    p = riada_cli(*args)
    assert_clean_refusal(p, 2, "checkpoint.h5 is damaged", "checkpoint.prev.h5", f"t = {prev_t:.6g} s",
                         "--resume --previous")
    p = riada_cli(*args, "--previous")
    assert p.returncode == 0, p.stderr
    assert (run / "checkpoint.damaged.h5").exists(), "the damaged checkpoint is kept for inspection"
    assert_same_end(reference, run)  # from the previous checkpoint, the same end bit for bit


def test_resume_with_every_checkpoint_damaged_says_start_over(reference, tmp_path):
    run = _copy_run(reference, tmp_path / "run")
    for f in ("checkpoint.h5", "checkpoint.prev.h5"):
        (run / f).write_bytes(b"not hdf5 at all")
    p = riada_cli("run", CASE, "--out", run, "--t-end", "0.4", *ARGS, "--resume")
    assert_clean_refusal(p, 2, "checkpoint.h5 is damaged", "start over")
    p = riada_cli("run", CASE, "--out", run, "--t-end", "0.4", *ARGS, "--resume", "--previous")
    assert_clean_refusal(p, 2, "checkpoint.prev.h5 is damaged")
    assert (run / "checkpoint.h5").read_bytes() == b"not hdf5 at all", "nothing was moved"


def test_report_on_a_damaged_run_json_names_it(reference, tmp_path):
    run = _copy_run(reference, tmp_path / "run")
    _truncate(run / "run.json")
    p = riada_cli("report", run, "--out", tmp_path / "rep")
    assert_clean_refusal(p, 2, "run.json is damaged", "--resume rewrites run.json")
    with pytest.raises(riada.DamagedRunFile, match="run.json"):
        riada.read_run(run)


def test_report_on_a_damaged_snapshot_list_names_it(reference, tmp_path):
    run = _copy_run(reference, tmp_path / "run")
    _truncate(run / "particles.pvd")
    p = riada_cli("report", run, "--out", tmp_path / "rep")
    assert_clean_refusal(p, 2, "particles.pvd is damaged")


@pytest.mark.parametrize("how", ["missing", "empty", "header only"])
def test_report_without_a_time_series_still_writes_the_page(reference, tmp_path, how):
    run = _copy_run(reference, tmp_path / "run")
    ts = run / "timeseries.csv"
    if how == "missing":
        ts.unlink()
    else:
        ts.write_text("" if how == "empty" else ts.read_text().splitlines()[0] + "\n")
    p = riada_cli("report", run, "--out", tmp_path / "rep")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "Without a time series" in (tmp_path / "rep" / "report.md").read_text()


def test_a_row_cut_short_is_dropped_when_read(reference, tmp_path):
    run = _copy_run(reference, tmp_path / "run")
    ts = run / "timeseries.csv"
    whole = ts.read_bytes()
    ts.write_bytes(whole + whole.splitlines(keepends=True)[-1][:25])  # half a row, no line end
    assert len(riada.read_run(run).timeseries) == len(pd.read_csv(reference / "timeseries.csv"))
