"""Particle snapshots ParaView opens directly: one VTK XML unstructured grid (.vtu,
vertex cells, binary, zlib) per frame, written by meshio, and a .pvd collection that
lists the frames with their times. 2D runs are written in the x-y plane (z = 0)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import DamagedRunFile
from .atomic import atomic_path, write_text_atomic


def _pad3(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 2 and a.shape[1] == 2:
        a = np.hstack([a, np.zeros((len(a), 1))])
    return a


def write_particles(path: str | Path, points: np.ndarray, point_data: dict[str, np.ndarray]) -> None:
    """One .vtu of `points` (n, 2 or 3) with per-point arrays (vectors padded to 3D)."""
    pts = _pad3(points)
    data = {k: (_pad3(v) if np.ndim(v) == 2 else np.asarray(v)) for k, v in point_data.items()}
    import meshio  # lazily: 0.11 s of start-up, needed only when snapshots are written or read

    mesh = meshio.Mesh(pts, [("vertex", np.arange(len(pts), dtype=np.int64)[:, None])], point_data=data)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu", binary=True, compression="zlib")


def read_particles(path: str | Path) -> dict[str, np.ndarray]:
    """The arrays of one snapshot (`position` plus its point data), via meshio."""
    import meshio

    m = meshio.read(path, file_format="vtu")
    return {"position": m.points, **m.point_data}


class PvdSeries:
    """The .pvd collection of a run's snapshots: (time, file) entries, rewritten
    atomically after every frame so that it always lists complete files only."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.frames: list[tuple[float, str]] = []

    @classmethod
    def read(cls, path: str | Path) -> "PvdSeries":
        s = cls(path)
        if s.path.exists():
            try:
                root = ET.parse(s.path).getroot()
                s.frames = [(float(e.get("timestep")), str(e.get("file"))) for e in root.iter("DataSet")]
            except (ET.ParseError, TypeError, ValueError) as e:
                raise DamagedRunFile(f"{s.path} is damaged ({e}); the snapshots themselves are in "
                                     f"{s.path.parent / 'particles'}") from None
        return s

    def add(self, t: float, file: str) -> None:
        self.frames.append((t, file))
        self.write()

    def truncate_after(self, t: float, tol: float = 1e-9) -> list[str]:
        """Drop the frames after time t (a resumed run writes them again); returns their files."""
        gone = [f for tf, f in self.frames if tf > t + tol]
        self.frames = [(tf, f) for tf, f in self.frames if tf <= t + tol]
        self.write()
        return gone

    def write(self) -> None:
        root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
        col = ET.SubElement(root, "Collection")
        for t, f in self.frames:
            ET.SubElement(col, "DataSet", timestep=repr(float(t)), group="", part="0", file=f)
        ET.indent(root)
        write_text_atomic(self.path, '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
