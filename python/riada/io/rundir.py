"""The run folder: one place for everything a run writes.

    DIR/case.resolved.toml   the case with every default filled in
    DIR/run.json             version, build, threads, particle counts, status, wall time, throughput
    DIR/timeseries.csv       one row per output.timeseries_interval, written during the run
    DIR/probes.csv           pressure probes (t, p_<name>...), when the case has any
    DIR/gauges.csv           water-height gauges (t, h_<name>...), when the case has any
    DIR/particles.pvd        the snapshot series (ParaView: File > Open this file)
    DIR/particles/frame_NNNNNN.vtu
    DIR/walls.vtu            the wall particles, once
    DIR/dummies.vtu          the dummy wall particles, once (physics.boundary = "dummy_adami2012")
    DIR/checkpoint.h5        the last checkpoint (state + bookkeeping), for --resume
    DIR/checkpoint.prev.h5   the one before it, kept until the next is complete
                             (--resume --previous, if checkpoint.h5 is damaged)
    DIR/.lock                held (flock) by the process running in the folder, so that
                             two runs or resumes cannot write it at once; the OS lets go
                             of it when that process ends, however it ends
"""

from __future__ import annotations

import json
import os
from contextlib import contextmanager, suppress
from pathlib import Path

import tomli_w

from ..errors import DamagedRunFile
from .atomic import write_text_atomic


def _drop_none(x):
    if isinstance(x, dict):
        return {k: _drop_none(v) for k, v in x.items() if v is not None}
    if isinstance(x, (list, tuple)):
        return [_drop_none(v) for v in x]
    return x


class RunDirBusy(RuntimeError):
    """Another process is running in this run folder."""


class RunDir:
    def __init__(self, path: str | Path):
        self.path = Path(path)

    case = property(lambda self: self.path / "case.resolved.toml")
    run_json = property(lambda self: self.path / "run.json")
    timeseries = property(lambda self: self.path / "timeseries.csv")
    probes = property(lambda self: self.path / "probes.csv")
    gauges = property(lambda self: self.path / "gauges.csv")
    pvd = property(lambda self: self.path / "particles.pvd")
    frames = property(lambda self: self.path / "particles")
    walls = property(lambda self: self.path / "walls.vtu")
    dummies = property(lambda self: self.path / "dummies.vtu")
    checkpoint = property(lambda self: self.path / "checkpoint.h5")
    previous_checkpoint = property(lambda self: self.path / "checkpoint.prev.h5")
    lock_file = property(lambda self: self.path / ".lock")

    @contextmanager
    def lock(self):
        """Hold the folder for one run: a second run or resume into it is refused (a
        RunDirBusy naming the process that holds it) instead of interleaving its rows."""
        try:
            import fcntl
        except ImportError:  # no flock (Windows): no lock
            yield
            return
        fd = os.open(self.lock_file, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "another process"
                raise RunDirBusy(f"{self.path} is in use by another riada run (pid {holder}): wait for it to "
                                 "end, or choose another output folder (nothing was written)") from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, str(os.getpid()).encode(), 0)
            yield
        finally:
            os.close(fd)  # closing lets go of the lock

    def in_use(self) -> bool:
        """True while a process holds the folder's lock (a run is going on in it)."""
        try:
            import fcntl
        except ImportError:
            return False
        if not self.lock_file.exists():
            return False
        fd = os.open(self.lock_file, os.O_RDONLY)
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
            return False
        except BlockingIOError:
            return True
        finally:
            os.close(fd)

    def frame(self, k: int) -> Path:
        return self.frames / f"frame_{k:06d}.vtu"

    def holds_a_run(self) -> bool:
        return any(p.exists() for p in (self.case, self.run_json, self.timeseries, self.checkpoint,
                                         self.previous_checkpoint, self.pvd))

    def discard(self, remove_folder: bool) -> None:
        """Remove what a new run wrote before its first checkpoint (a write fault there
        leaves nothing to resume from, and the half-written folder would block a rerun)."""
        for p in (self.case, self.run_json, self.timeseries, self.probes, self.gauges, self.pvd, self.walls, self.dummies,
                  self.checkpoint, self.lock_file):
            p.unlink(missing_ok=True)
        if self.frames.is_dir():
            for f in self.frames.glob("frame_*.vtu"):
                f.unlink()
            with suppress(OSError):
                self.frames.rmdir()
        if remove_folder:
            with suppress(OSError):  # not empty: the user's own files stay
                self.path.rmdir()

    def create(self) -> None:
        self.path.mkdir(parents=True, exist_ok=True)
        self.frames.mkdir(exist_ok=True)

    def write_case(self, resolved: dict) -> None:
        write_text_atomic(self.case, tomli_w.dumps(_drop_none(resolved)))

    def write_info(self, info: dict) -> None:
        write_text_atomic(self.run_json, json.dumps(info, indent=2, default=str) + "\n")

    def read_info(self) -> dict:
        """run.json; a "running" status whose process is gone (nobody holds the lock: it
        was killed, the machine stopped, the disk filled) reads as "stopped"."""
        try:
            info = json.loads(self.run_json.read_text(encoding="utf-8"))
            if not isinstance(info, dict):
                raise ValueError("not a JSON object")
        except (ValueError, UnicodeDecodeError) as e:  # JSONDecodeError is a ValueError
            hint = ("; checkpoint.h5 is there: --resume rewrites run.json" if self.checkpoint.exists()
                    else "")
            raise DamagedRunFile(f"{self.run_json} is damaged ({e}){hint}") from None
        if info.get("status") == "running" and not self.in_use():
            info["status"] = "stopped"
            info["message"] = ("the run's process ended without writing a final status (killed, the machine "
                               "stopped, or the disk filled); --resume continues from the last checkpoint")
        return info
