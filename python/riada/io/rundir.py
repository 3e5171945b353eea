"""The run folder: one place for everything a run writes.

    DIR/case.resolved.toml   the case with every default filled in
    DIR/run.json             version, build, threads, particle counts, status, wall time, throughput
    DIR/timeseries.csv       one row per output.timeseries_interval, written during the run
    DIR/probes.csv           pressure probes (t, p_<name>...), when the case has any
    DIR/particles.pvd        the snapshot series (ParaView: File > Open this file)
    DIR/particles/frame_NNNNNN.vtu
    DIR/walls.vtu            the wall particles, once
    DIR/dummies.vtu          the dummy wall particles, once (physics.boundary = "dummy_adami2012")
    DIR/checkpoint.h5        the last checkpoint (state + bookkeeping), for --resume
"""

from __future__ import annotations

import json
from pathlib import Path

import tomli_w

from .atomic import write_text_atomic


def _drop_none(x):
    if isinstance(x, dict):
        return {k: _drop_none(v) for k, v in x.items() if v is not None}
    if isinstance(x, (list, tuple)):
        return [_drop_none(v) for v in x]
    return x


class RunDir:
    def __init__(self, path: str | Path):
        self.path = Path(path)

    case = property(lambda self: self.path / "case.resolved.toml")
    run_json = property(lambda self: self.path / "run.json")
    timeseries = property(lambda self: self.path / "timeseries.csv")
    probes = property(lambda self: self.path / "probes.csv")
    pvd = property(lambda self: self.path / "particles.pvd")
    frames = property(lambda self: self.path / "particles")
    walls = property(lambda self: self.path / "walls.vtu")
    dummies = property(lambda self: self.path / "dummies.vtu")
    checkpoint = property(lambda self: self.path / "checkpoint.h5")

    def frame(self, k: int) -> Path:
        return self.frames / f"frame_{k:06d}.vtu"

    def holds_a_run(self) -> bool:
        return any(p.exists() for p in (self.case, self.run_json, self.timeseries, self.checkpoint, self.pvd))

    def create(self) -> None:
        self.path.mkdir(parents=True, exist_ok=True)
        self.frames.mkdir(exist_ok=True)

    def write_case(self, resolved: dict) -> None:
        write_text_atomic(self.case, tomli_w.dumps(_drop_none(resolved)))

    def write_info(self, info: dict) -> None:
        write_text_atomic(self.run_json, json.dumps(info, indent=2, default=str) + "\n")

    def read_info(self) -> dict:
        return json.loads(self.run_json.read_text(encoding="utf-8"))
