"""Periodic axes of a case (docs/theory/periodic.md): what the engine needs
(`engine_periodic`), and the particles of the build brought into one period (`wrap`).

The domain box is one period along each axis of `domain.periodic`; an image across
axis d is shifted by the period (hi - lo) along d and by `domain.shift` along the
others. The build lays its lattices as usual, then moves every particle at or beyond
hi back by one period and keeps one of any two that then coincide (the nodes of a
floor at both ends of a channel), so that the walls tile the seam as they tile
everywhere else.
"""

from __future__ import annotations

import numpy as np

from ..geometry import FACE_NAMES


def periodic_axes(case) -> list[int]:
    return [FACE_NAMES[case.dim].index(a) for a in case.domain.periodic]


def periods(case) -> np.ndarray:
    """(dim, dim) array: row d is what an image across periodic axis d adds (zeros for
    the other axes)."""
    dim = case.dim
    out = np.zeros((dim, dim))
    names = FACE_NAMES[dim]
    for d in periodic_axes(case):
        out[d] = case.domain.shift.get(names[d], [0.0] * dim)
        out[d, d] = case.domain.hi[d] - case.domain.lo[d]
    return out


def engine_periodic(case) -> tuple[int, list[float]]:
    """(bit mask of the periodic axes, row-major 3 x 3 shifts) for SolverParams."""
    mask = sum(1 << d for d in periodic_axes(case))
    shift = np.zeros((3, 3))
    dim = case.dim
    for d in periodic_axes(case):
        shift[d, :dim] = periods(case)[d]
        shift[d, d] = 0.0
    return mask, shift.ravel().tolist()


def wrap(case, pos: np.ndarray, *others: np.ndarray) -> np.ndarray:
    """`pos` with the points at or beyond hi (or below lo) of a periodic axis moved by
    one period into [lo, hi), and `others` (ghost nodes of the same particles) moved
    alike; returns (pos, *others), new arrays."""
    pos = np.array(pos, float)
    others = [np.array(o, float) for o in others]
    P = periods(case)
    lo, hi = np.asarray(case.domain.lo, float), np.asarray(case.domain.hi, float)
    tol = 1e-9 * max(1.0, float(np.max(np.abs(hi - lo))))
    for d in periodic_axes(case):
        for sign, sel in ((-1.0, pos[:, d] >= hi[d] - tol), (1.0, pos[:, d] < lo[d] - tol)):
            pos[sel] += sign * P[d]
            for o in others:
                o[sel] += sign * P[d]
        pos[:, d] = np.clip(pos[:, d], lo[d], np.nextafter(hi[d], lo[d]))
    return (pos, *others)


def unique_rows(pos: np.ndarray, tol: float) -> np.ndarray:
    """Indices of the first of each group of points closer than `tol` to each other
    (the same lattice node reached from both ends of a period)."""
    if len(pos) == 0:
        return np.zeros(0, int)
    key = np.round(pos / tol).astype(np.int64)
    _, first = np.unique(key, axis=0, return_index=True)
    return np.sort(first)
