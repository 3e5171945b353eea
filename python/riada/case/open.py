"""Open boundaries of a case (docs/theory/open_boundaries.md): their buffer particles in
the build, and the engine's description of each (`engine_specs`).

A boundary's buffer is the slab of depth `layers` dp behind its plane, within its box.
At t = 0 it holds the fluid blocks' nodes that fall in it, and, below `level`, the other
nodes of the fluid lattice there (clear of walls as fluid is); fluid nodes behind the
buffer are dropped. Buffer particles start at the boundary's velocity (an inlet's) or at
rest, with the hydrostatic density below `level` where it has one.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .load import CaseError


def _n(b) -> np.ndarray:
    n = np.asarray(b.normal, float)
    return n / np.linalg.norm(n)


def depth(case, b) -> float:
    p = case.physics
    layers = b.layers if b.layers is not None else math.ceil(2 * p.h / p.dp - 1e-9)
    return layers * p.dp


def names(case) -> list[str]:
    """Each boundary's name: its own, or inlet0, outlet1, ... by its place in the file."""
    return [b.name or f"{b.kind}{i}" for i, b in enumerate(case.open_boundaries)]


def signed_distance(b, x: np.ndarray) -> np.ndarray:
    """> 0 on the domain's side of the plane."""
    return (np.asarray(x, float) - np.asarray(b.at, float)) @ _n(b)


_TOL = 1e-6  # in units of dp: a lattice node on the buffer's far plane belongs to the buffer


def in_buffer(case, b, x: np.ndarray) -> np.ndarray:
    """Mask of the points in the buffer: in the box, behind the plane, within its depth."""
    s = signed_distance(b, x)
    return in_box(b, x) & (s < 0) & (s >= -depth(case, b) - _TOL * case.physics.dp)


def in_box(b, x: np.ndarray, pad: float = 0.0) -> np.ndarray:
    x = np.asarray(x, float)
    return np.all((x >= np.asarray(b.lo) - pad) & (x <= np.asarray(b.hi) + pad), axis=1)


def speed_table(case, i: int) -> tuple[list[float], list[float]]:
    """(t, U) of boundary i: the speed into the domain, a table or one constant row."""
    b = case.open_boundaries[i]
    w = f"open_boundaries[{i}]"
    if b.kind == "outlet":
        return [0.0], [0.0]
    if b.ramp > 0 and b.velocity_table is not None:
        raise CaseError(f"{w}.ramp goes with velocity or discharge; a velocity_table ramps itself")
    if b.velocity_table is not None:
        path = Path(case._base_dir) / b.velocity_table
        try:
            data = np.genfromtxt(path, delimiter=",", names=True)
        except (OSError, ValueError) as e:
            raise CaseError(f"{w}.velocity_table: cannot read {b.velocity_table} ({e})") from None
        if data.dtype.names is None or not {"t", "u"} <= set(data.dtype.names):
            raise CaseError(f"{w}.velocity_table: {b.velocity_table} needs a header line 't,u' and rows of numbers")
        t, u = np.atleast_1d(data["t"]).astype(float), np.atleast_1d(data["u"]).astype(float)
        if len(t) == 0 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(u))):
            raise CaseError(f"{w}.velocity_table: {b.velocity_table} has no rows, or values that are not numbers")
        bad = np.flatnonzero(np.diff(t) <= 0)
        if len(bad):
            raise CaseError(f"{w}.velocity_table: the times do not increase at row {bad[0] + 2} "
                            f"(t = {t[bad[0]]:g} then {t[bad[0] + 1]:g})")
        if t[-1] < case.run.t_end:
            raise CaseError(f"{w}.velocity_table ends at t = {t[-1]:g} s, before run.t_end = {case.run.t_end:g} s")
        if np.any(u < 0):  # 0 is a closed inlet (a ramp may start there); backwards is an outlet's business
            raise CaseError(f"{w}.velocity_table: an inlet's speed into the domain must not be negative "
                            f"(u = {u[np.argmax(u < 0)]:g} at t = {t[np.argmax(u < 0)]:g} s)")
        return t.tolist(), u.tolist()
    if b.discharge is not None:
        n = _n(b)
        axis = int(np.argmax(np.abs(n)))
        height = b.level - b.lo[-1]
        width = 1.0
        if case.dim == 3:
            across = [d for d in range(2) if d != axis][0]
            width = b.hi[across] - b.lo[across]
        U = b.discharge / (width * height)
    else:
        U = float(b.velocity)
    return ([0.0, b.ramp], [0.0, U]) if b.ramp > 0 else ([0.0], [U])


def buffers(case, fluid_pos, fluid_vel, fluid_rho, lattice, clear, hydrostatic):
    """The fluid with its buffer particles: (pos, vel, rho, zone, dropped), zone 0 for the
    fluid and k + 1 for boundary k's buffer. `lattice(lo, hi)` gives the fluid lattice's
    nodes in a box, `clear(points)` the mask of those clear of walls and solids, and
    `hydrostatic(points, level)` their densities below a level."""
    zone = np.zeros(len(fluid_pos), np.uint8)
    keep = np.ones(len(fluid_pos), bool)
    dp = case.physics.dp
    add_pos, add_vel, add_rho, add_zone = [], [], [], []
    for k, b in enumerate(case.open_boundaries):
        D = depth(case, b)
        s = signed_distance(b, fluid_pos)
        box = in_box(b, fluid_pos)
        zone[in_buffer(case, b, fluid_pos)] = k + 1
        keep &= ~(box & (s < -D - _TOL * dp))  # behind the buffer: outside the domain
        U = speed_table(case, k)[1][0]
        n = _n(b)
        if b.level is not None:  # the lattice nodes of the buffer below the level, not already fluid
            pts = lattice(np.asarray(b.lo, float) - 0.5 * dp, np.asarray(b.hi, float) + 0.5 * dp)
            if len(pts):
                pts = pts[in_buffer(case, b, pts) & (pts[:, -1] < b.level)]
                pts = pts[clear(pts)] if len(pts) else pts
            if len(pts) and len(fluid_pos):
                from scipy.spatial import cKDTree

                d, _ = cKDTree(fluid_pos).query(pts, distance_upper_bound=0.25 * dp)
                pts = pts[~np.isfinite(d)]
            if len(pts):
                add_pos.append(pts)
                add_vel.append(np.tile(n * U, (len(pts), 1)))
                add_rho.append(hydrostatic(pts, b.level))
                add_zone.append(np.full(len(pts), k + 1, np.uint8))
        mine = zone == k + 1
        if b.kind == "inlet":
            fluid_vel = np.array(fluid_vel, float)
            fluid_vel[mine] = n * U
        if b.level is not None and (b.density or ("hydrostatic" if b.kind == "inlet" else "")) == "hydrostatic":
            fluid_rho = np.array(fluid_rho, float)
            fluid_rho[mine] = hydrostatic(fluid_pos[mine], b.level)
    dropped = int((~keep).sum())
    pos = np.concatenate([fluid_pos[keep]] + add_pos)
    vel = np.concatenate([np.asarray(fluid_vel)[keep]] + add_vel)
    rho = np.concatenate([np.asarray(fluid_rho)[keep]] + add_rho)
    zone = np.concatenate([zone[keep]] + add_zone)
    return pos, vel, rho, zone, dropped


def check_sides(case, pos, zone, wall_pos) -> None:
    """Each boundary faces the fluid, and no wall lies inside its buffer."""
    dp = case.physics.dp
    fluid = pos[zone == 0]
    for k, b in enumerate(case.open_boundaries):
        w = f"open_boundaries[{k}]"
        if len(fluid) and signed_distance(b, fluid.mean(axis=0)[None, :])[0] <= 0:
            raise CaseError(f"{w}.normal {list(b.normal)} points away from the fluid: it must point into the domain")
        if len(wall_pos):
            s = signed_distance(b, wall_pos)
            D = depth(case, b)
            inside = in_box(b, wall_pos, pad=-0.5 * dp) & (s < -0.5 * dp) & (s > -D + 0.5 * dp)
            if inside.any():
                x = np.round(wall_pos[np.argmax(inside)], 6).tolist()
                raise CaseError(f"{w}: its buffer overlaps wall particles (e.g. at {x}): keep the box clear of "
                                "walls (its bottom on the bed's surface, dp/2 above the floor's particles)")


def engine_specs(case) -> list:
    """The engine's OpenBoundarySpec of every boundary."""
    from .. import _core

    out = []
    for k, b in enumerate(case.open_boundaries):
        s = _core.OpenBoundarySpec()
        pad = lambda v: list(map(float, v)) + [0.0] * (3 - case.dim)  # noqa: E731
        s.inlet = b.kind == "inlet"
        s.at, s.normal, s.lo, s.hi = pad(b.at), pad(_n(b)), pad(b.lo), pad(b.hi)
        s.depth = depth(case, b)
        s.imposed_velocity = b.kind == "inlet"
        s.imposed_density = (b.density or ("hydrostatic" if b.kind == "inlet" else "extrapolated")) == "hydrostatic"
        s.level = float(b.level) if b.level is not None else 0.0
        s.t, s.U = speed_table(case, k)
        out.append(s)
    return out
