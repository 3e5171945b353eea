"""Reading an STL file of a case ([[walls]] or [[fluid]] with kind = "stl") into a
trimesh mesh, with CaseErrors naming the table's key. Shared by the builder
(case/build.py) and the size estimate (case/estimate.py)."""

from __future__ import annotations

from pathlib import Path

from .load import CaseError


def load_stl(path: Path, scale: float, where: str):
    """The mesh of `path`, scaled; `where` is the table's key for messages (walls[2])."""
    import trimesh

    if not path.is_file():
        raise CaseError(f"{where}.file: no such STL file: {path}")
    try:
        mesh = trimesh.load(path, file_type="stl", force="mesh")
    except Exception as e:  # trimesh raises many kinds on a bad file
        raise CaseError(f"{where}.file: cannot read STL {path}: {e}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise CaseError(f"{where}.file: {path} holds no triangles")
    mesh.apply_scale(scale)
    return mesh


def subdivision(mesh, spacing: float) -> tuple[float, int]:
    """(vertices, halvings) of `mesh` subdivided until no triangle edge exceeds `spacing`,
    as trimesh.remesh.subdivide_to_size does it: every halving splits each triangle that
    still has a longer edge into 4, so a triangle whose longest edge is L takes
    k = ceil(log2(L / spacing)) halvings and ends as 4^k triangles, about half as many
    vertices once shared. Known before any subdivision, so a spacing far below the
    triangles' size is refused by the size estimate instead of exhausting memory or time."""
    import numpy as np

    tri = np.asarray(mesh.vertices, float)[np.asarray(mesh.faces)]
    longest = np.max(np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2), axis=1)
    k = np.ceil(np.log2(np.maximum(longest / spacing, 1.0)))
    return float(len(mesh.vertices) + 0.5 * np.sum(4.0 ** k)), int(k.max(initial=0))
