"""Geometry helpers for the cases everyone starts with: fluid blocks on a cubic
lattice and the walls of a rectangular tank as boundary particles.

Lattice convention (documented in docs/theory/geometry.md), as a lattice-based
pre-processor (DualSPHysics' GenCase) does it: fluid and walls share one cubic
lattice of spacing ``dp`` anchored on the tank's inner corner. A tank whose size is
not a multiple of ``dp`` is snapped up to the next lattice plane (``Tank.snapped``;
at most ``dp`` wider), so every wall lies on a lattice plane. A fluid block takes the
nodes ``origin + k * dp`` in ``(lo, hi]`` that do not lie on a wall. The first fluid
layer then sits one ``dp`` from the wall particles, just outside the Lennard-Jones
range (r0 = dp - 0.1 mm): the fluid starts at rest, with no wall kick. This gives
the paper's Table 2 counts for H30 (3150 / 7200 / 25200 / 208800) and for H60 at
0.01 and 0.005 m (50400 / 417600); at 0.02 and 0.015 m H60 gets one more layer
than the paper (6300 vs 6090, 14400 vs 14040), whose volumes imply 29 and 39
layers for a 0.60 m column, i.e. a rounding in the paper's own set-up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_TOL = 1e-6  # in units of dp: nodes on a face within this count as on it


def fill_box(lo, hi, dp: float, origin=None) -> np.ndarray:
    """Lattice nodes ``origin + k*dp`` inside the box ``(lo, hi]``; shape (n, dim)."""
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != hi.shape or lo.ndim != 1 or lo.size not in (2, 3):
        raise ValueError(f"fill_box: lo and hi must be 2 or 3 coordinates, got {lo} and {hi}")
    if np.any(hi <= lo):
        raise ValueError(f"fill_box: the box is empty (lo = {lo.tolist()}, hi = {hi.tolist()})")
    if dp <= 0:
        raise ValueError(f"fill_box: dp must be positive, got {dp}")
    origin = lo if origin is None else np.asarray(origin, dtype=float)
    axes = []
    for d in range(lo.size):
        k0 = int(np.floor((lo[d] - origin[d]) / dp + _TOL)) + 1
        k1 = int(np.floor((hi[d] - origin[d]) / dp + _TOL))
        axes.append(origin[d] + dp * np.arange(k0, k1 + 1))
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


FACE_NAMES = {2: ("x", "z"), 3: ("x", "y", "z")}  # the axes' names: 2D runs in the x-z plane


def face_name(axis: int, side: int, dim: int) -> str:
    """"x-" for the lower face of axis 0, "z+" for the upper face of the last axis."""
    return FACE_NAMES[dim][axis] + ("-" if side == 0 else "+")


def parse_face(name: str, dim: int) -> tuple[int, int]:
    """(axis, side) of a face name such as "x-" or "z+"; ValueError naming the choices."""
    names = {face_name(d, s, dim): (d, s) for d in range(dim) for s in (0, 1)}
    if name not in names:
        raise ValueError(f"{name!r} is not a face of a {dim}D box: one of {', '.join(names)}")
    return names[name]


@dataclass(frozen=True)
class Tank:
    """A rectangular tank: inner box [lo, hi], walls on its faces but the open ones.
    `open_top` leaves the top face (the last axis' upper one) open; `open` names more
    open faces as (axis, side) pairs, side 0 the lower face: the ends of a channel that
    is periodic along them, or where water enters and leaves."""

    lo: tuple[float, ...]
    hi: tuple[float, ...]
    open_top: bool = True
    open: frozenset = frozenset()

    @property
    def dim(self) -> int:
        return len(self.lo)

    def is_open(self, axis: int, side: int) -> bool:
        return (axis, side) in self.open or (self.open_top and axis == self.dim - 1 and side == 1)

    def snapped(self, dp: float) -> "Tank":
        """The same tank with each size rounded up to a whole number of dp, so that
        its walls lie on the fluid lattice."""
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        n = np.ceil((hi - lo) / dp - _TOL)
        return Tank(tuple(lo), tuple(lo + n * dp), self.open_top, self.open)

    def _faces(self):
        """(axis, side) of every wall face; side 0 = lower face, 1 = upper face."""
        return [(d, s) for d in range(self.dim) for s in (0, 1) if not self.is_open(d, s)]

    def wall_particles(self, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """Boundary particles on the wall faces at (at most) `spacing`, with unit
        normals pointing into the tank (averaged on edges and corners)."""
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        if spacing <= 0:
            raise ValueError(f"wall spacing must be positive, got {spacing}")
        n = np.maximum(1, np.ceil((hi - lo) / spacing - _TOL).astype(int))  # intervals per axis
        idx_parts, nrm_parts = [], []
        for axis, side in self._faces():
            ranges = [np.arange(n[d] + 1) if d != axis else np.array([side * n[d]]) for d in range(self.dim)]
            grid = np.stack([g.ravel() for g in np.meshgrid(*ranges, indexing="ij")], axis=1)
            normal = np.zeros(self.dim)
            normal[axis] = 1.0 if side == 0 else -1.0
            idx_parts.append(grid)
            nrm_parts.append(np.broadcast_to(normal, grid.shape))
        # nodes shared by two or three faces (edges, corners) appear once, normals summed
        idx, inverse = np.unique(np.concatenate(idx_parts), axis=0, return_inverse=True)
        nrm = np.zeros((len(idx), self.dim))
        np.add.at(nrm, inverse.ravel(), np.concatenate(nrm_parts))
        pos = lo + idx * (hi - lo) / n
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        return pos, nrm

    def dummy_particles(self, dp: float, layers: int) -> tuple[np.ndarray, np.ndarray]:
        """Dummy wall particles (Adami et al. 2012): the lattice nodes on the wall faces
        and up to `layers - 1` planes behind them, with unit normals into the tank (on
        the face: the face's normal, averaged on edges; behind it: towards the nearest
        point of the inner box). Use it on a tank snapped to dp."""
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        pad = (layers - 1) * dp
        # behind a closed face the layers; at an open one the walls end on its plane
        bottom = np.array([lo[d] - (0.5 * dp if self.is_open(d, 0) else pad + 0.5 * dp) for d in range(self.dim)])
        top = np.array([hi[d] + (0.5 * dp if self.is_open(d, 1) else pad + 0.5 * dp) for d in range(self.dim)])
        pts = fill_box(bottom, top, dp, origin=lo)
        on_face = np.zeros((len(pts), self.dim))
        for axis, side in self._faces():
            plane = (lo if side == 0 else hi)[axis]
            near = np.abs(pts[:, axis] - plane) <= _TOL * dp
            on_face[near, axis] += 1.0 if side == 0 else -1.0
        strictly = (pts > lo + _TOL * dp) & (pts < hi - _TOL * dp)
        inside = np.all(strictly, axis=1)
        for axis in range(self.dim):  # an open face's plane is no face: nodes on it inside the walls are not dummies
            for side in (0, 1):
                if self.is_open(axis, side):
                    on = np.abs(pts[:, axis] - (lo if side == 0 else hi)[axis]) <= _TOL * dp
                    others = np.all(np.delete(strictly, axis, axis=1), axis=1)
                    inside |= on & others
        keep = ~inside
        pts, on_face = pts[keep], on_face[keep]
        nrm = np.clip(pts, lo, hi) - pts  # behind a face: towards the box
        flat = np.linalg.norm(nrm, axis=1) <= _TOL * dp
        nrm[flat] = on_face[flat]
        walled = np.linalg.norm(nrm, axis=1) > 0  # a node on the edge of two open faces is on no wall
        pts, nrm = pts[walled], nrm[walled]
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        return pts, nrm

    def ghost_nodes(self, points: np.ndarray, dp: float) -> np.ndarray:
        """mDBC ghost nodes of dummy particles `points` (English et al. 2022): each one's
        mirror image through the nearest point of the boundary interface, the tank's
        inner box shrunk by dp/2 (half-way to the first fluid layer, the effective wall).
        Behind a face that is a mirror along the face's normal; behind an edge or a
        corner, through the edge or corner point of the interface."""
        lo, hi = np.asarray(self.lo, float) + 0.5 * dp, np.asarray(self.hi, float) - 0.5 * dp
        for d in range(self.dim):  # no interface beyond an open face: the walls mirror across the others only
            if self.is_open(d, 0):
                lo[d] = -np.inf
            if self.is_open(d, 1):
                hi[d] = np.inf
        points = np.asarray(points, float)
        return 2.0 * np.clip(points, lo, hi) - points

    def clear_of_walls(self, points: np.ndarray, clearance: float) -> np.ndarray:
        """Mask of the points inside the tank and farther than `clearance` from every wall."""
        points = np.asarray(points, float)
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        ok = np.ones(len(points), bool)
        c = clearance
        for axis, side in self._faces():
            if side == 0:
                ok &= points[:, axis] - lo[axis] > c
            else:
                ok &= hi[axis] - points[:, axis] > c
        return ok

    def fill(self, lo, hi, dp: float) -> np.ndarray:
        """Fluid block (lo, hi] on the tank-anchored lattice, without the nodes on (or
        closer than dp/2 to) a wall. Use it on a tank snapped to dp."""
        pts = fill_box(lo, hi, dp, origin=self.lo)
        return pts[self.clear_of_walls(pts, 0.5 * dp)]


def hydrostatic_density(points: np.ndarray, surface: float, rho0: float, cs: float, g: float, gamma: float = 7.0):
    """Tait density of a fluid at rest with its free surface at height `surface`
    (last coordinate is up): p = rho0 g (surface - z), rho = rho0 (1 + p/B)^(1/gamma)."""
    z = np.asarray(points)[:, -1]
    B = rho0 * cs * cs / gamma
    p = rho0 * abs(g) * np.maximum(surface - z, 0.0)
    return rho0 * (1.0 + p / B) ** (1.0 / gamma)

def default_domain(points: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Bounding box of all particles, padded by 4h on every side and, upwards, by the
    box's own height as well (room for jets and spray before a particle counts as out)."""
    lo = points.min(axis=0) - 4 * h
    hi = points.max(axis=0) + 4 * h
    hi[-1] += points[:, -1].max() - points[:, -1].min()
    return lo, hi
