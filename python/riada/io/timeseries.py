"""The time-series CSV of a run, written row by row during the run (flushed after
each row), so that a crashed or still-running run can be read at any time."""

from __future__ import annotations

import csv
from pathlib import Path

from .atomic import atomic_path


class TimeSeriesWriter:
    def __init__(self, path: str | Path, columns: list[str]):
        self.path = Path(path)
        self.columns = list(columns)
        new = not self.path.exists() or self.path.stat().st_size == 0
        if not new:  # continuing a file: keep its columns (one an older riada wrote may have fewer)
            with self.path.open(newline="", encoding="utf-8") as fh:
                header = next(csv.reader(fh), None)
            if header:
                self.columns = header
        self._fh = self.path.open("a", newline="", encoding="utf-8")
        self._w = csv.writer(self._fh)
        if new:
            self._w.writerow(self.columns)
            self._fh.flush()

    def write(self, row: dict) -> None:
        self._w.writerow([row.get(c, "") for c in self.columns])
        self._fh.flush()

    def close(self) -> None:
        self._fh.close()

    @staticmethod
    def truncate_after(path: str | Path, t: float, tol: float = 1e-9) -> None:
        """Keep the header and the rows with time <= t (a resumed run writes the rest again)."""
        path = Path(path)
        if not path.exists():
            return
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        if not rows:
            return
        header, body = rows[0], rows[1:]
        i = header.index("t")
        keep = []
        for r in body:
            try:
                if len(r) == len(header) and float(r[i]) <= t + tol:
                    keep.append(r)
            except (ValueError, IndexError):  # a row cut short by a kill or a full disk
                pass
        with atomic_path(path) as tmp, tmp.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(keep)
