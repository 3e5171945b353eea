"""Reading a run folder back: riada.read_run(DIR)."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .rundir import RunDir
from .vtk import PvdSeries, read_particles


@dataclass
class RunResult:
    path: Path
    info: dict              # run.json
    case: dict              # case.resolved.toml
    timeseries: pd.DataFrame
    frames: list[tuple[float, Path]]  # (t, snapshot file)
    probes: pd.DataFrame | None = None  # probes.csv (t, p_<name>...), when the case has probes

    def snapshot(self, k: int) -> dict:
        """Arrays of frame k (position, velocity, density, pressure, id)."""
        return read_particles(self.frames[k][1])

    @property
    def times(self) -> list[float]:
        return [t for t, _ in self.frames]


def read_run(path: str | Path) -> RunResult:
    rd = RunDir(path)
    if not rd.run_json.exists():
        raise FileNotFoundError(f"{rd.path}: not a riada run folder (no run.json)")
    case = tomllib.loads(rd.case.read_text(encoding="utf-8")) if rd.case.exists() else {}
    ts = pd.read_csv(rd.timeseries) if rd.timeseries.exists() else pd.DataFrame()
    frames = [(t, rd.path / f) for t, f in PvdSeries.read(rd.pvd).frames]
    probes = pd.read_csv(rd.probes) if rd.probes.exists() else None
    return RunResult(rd.path, rd.read_info(), case, ts, frames, probes)
