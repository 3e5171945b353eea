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
