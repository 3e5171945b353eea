"""Reading a run folder back: riada.read_run(DIR)."""

from __future__ import annotations

import io
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..errors import DamagedRunFile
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
    gauges: pd.DataFrame | None = None  # gauges.csv (t, h_<name>...: water heights, m), when the case has gauges

    def snapshot(self, k: int) -> dict:
        """Arrays of frame k (position, velocity, density, pressure, id)."""
        return read_particles(self.frames[k][1])

    @property
    def times(self) -> list[float]:
        return [t for t, _ in self.frames]


def read_run(path: str | Path) -> RunResult:
    """The run folder `path` read back. A file that is there but cannot be read raises
    DamagedRunFile naming it; a missing or empty time series reads as an empty table
    (a run stopped before its first row)."""
    rd = RunDir(path)
    if not rd.run_json.exists():
        raise FileNotFoundError(f"{rd.path}: not a riada run folder (no run.json)")
    info = rd.read_info()
    try:
        case = tomllib.loads(rd.case.read_text(encoding="utf-8")) if rd.case.exists() else {}
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise DamagedRunFile(f"{rd.case} is damaged ({e})") from None
    frames = [(t, rd.path / f) for t, f in PvdSeries.read(rd.pvd).frames]
    ts = _read_csv(rd.timeseries)
    probes = _read_csv(rd.probes) if rd.probes.exists() else None
    gauges = _read_csv(rd.gauges) if rd.gauges.exists() else None
    return RunResult(rd.path, info, case, ts if ts is not None else pd.DataFrame(), frames, probes, gauges)


def _read_csv(path: Path) -> pd.DataFrame | None:
    """A run's CSV; a last row cut short (a kill or a full disk mid-row: every row is
    written whole with its line end) is dropped."""
    if not path.exists():
        return None
    raw = path.read_bytes()
    if raw and not raw.endswith(b"\n"):
        raw = raw[: raw.rfind(b"\n") + 1]
    try:
        df = pd.read_csv(io.BytesIO(raw), on_bad_lines="skip")
    except pd.errors.EmptyDataError:
        return pd.DataFrame()
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as e:
        raise DamagedRunFile(f"{path} is damaged ({e})") from None
    if "t" not in df.columns:
        raise DamagedRunFile(f"{path} is damaged: its header has no t column")
    return df.dropna(subset=["t"]).reset_index(drop=True)
