"""Water-depth gauges (docs/theory/analysis.md "Water-depth gauges"): the depth of water
on a vertical line above the bed's surface, from the SPH fluid fraction

    phi(r) = sum_f (m / rho_f) W(|r - r_f|, h)

which is about 1 inside the fluid, 0 in the air and 0.5 on a free surface (half the
kernel's support filled). Two readings of one line:

- "column" (the default): the water column connected to the bed, as a resistive wave
  gauge reads it. The line is walked up from the bed's surface while phi >= 0.5, and the
  gauge reads where phi first falls below 0.5; a line whose bed is dry reads 0, however
  much water passes above it. The fluid near the bed is mirrored in the bed's surface
  before phi is summed (a free-slip ghost image): the kernel of a point on the bed then
  sees water below as well as above, as it would far from the wall, so a layer thinner
  than the kernel's support still reads its depth.
- "highest_wet": the highest point of the line where phi crosses 0.5, whatever lies
  below (DualSPHysics' MeasureTool finds its water height with a threshold of this kind):
  a jet over a dry bed counts as water.

The bed's surface: the fluid's first layer stands dp above the bed's top layer of wall
particles and stands for the water from dp/2 above them, so the surface is that layer's
elevation + dp/2 (a lattice of still water of depth d then reads d). The top layer is
the highest wall particle within dp of the line (horizontally) whose normal points up,
below the gauge's z_range top; where the line meets no such wall, the surface is the
z_range bottom.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

KINDS = ("column", "highest_wet")


@dataclass(frozen=True)
class GaugeLine:
    """One gauge as the run reads it: where, which reading, and the bed it measures from."""

    name: str
    at: tuple[float, ...]
    kind: str
    bed: float        # elevation of the bed's surface (m)
    bed_from: str     # what that surface is, in words (run.json)
    top: float        # the line ends here (m)

    def as_dict(self) -> dict:
        return {"name": self.name, "at": list(self.at), "kind": self.kind, "bed": self.bed,
                "bed_from": self.bed_from, "top": self.top}


def fluid_fraction(points: np.ndarray, pos: np.ndarray, volume: np.ndarray, kernel: str, h: float) -> np.ndarray:
    """phi at each of `points` (k, dim) from particles at `pos` (n, dim) of `volume` m/rho."""
    from .. import _core

    dim = pos.shape[1]
    r = np.sqrt(((points[:, None, :] - pos[None, :, :]) ** 2).sum(axis=2))
    W = np.asarray(_core.testing.kernel_w(kernel, dim, r.ravel(), h), dtype=float).reshape(r.shape)
    return W @ volume


def find_bed(wall_pos: np.ndarray, wall_normal: np.ndarray, at, z_range: tuple[float, float], dp: float
             ) -> tuple[float, str]:
    """(elevation of the bed's surface, what it is) under the vertical line through `at`."""
    dim = wall_pos.shape[1] if len(wall_pos) else len(np.atleast_1d(at)) + 1
    at = np.asarray(at, float).reshape(dim - 1)
    lo, hi = float(z_range[0]), float(z_range[1])
    if len(wall_pos):
        near = ((np.sum((wall_pos[:, :-1] - at) ** 2, axis=1) < dp * dp) & (wall_normal[:, -1] > 0.5)
                & (wall_pos[:, -1] < hi) & (wall_pos[:, -1] + 0.5 * dp >= lo))
        if near.any():
            z = float(wall_pos[near, -1].max())
            return z + 0.5 * dp, f"the wall particles' top layer under the gauge (z = {z:.6g} m) + dp/2"
    return lo, "the gauge's z_range bottom (no upward-facing wall under the gauge)"


def _line_phi(pos, volume, at, z0, z1, dp, h, kernel, mirror_at=None):
    """(z, phi) on the line through `at` from z0 to z1, samples dp/4 apart."""
    dim = pos.shape[1]
    z = np.linspace(z0, z1, max(2, int(np.ceil((z1 - z0) / (0.25 * dp))) + 1))
    if mirror_at is not None:
        low = (pos[:, -1] >= mirror_at) & (pos[:, -1] - mirror_at < 2.0 * h)
        image = pos[low].copy()
        image[:, -1] = 2.0 * mirror_at - image[:, -1]
        pos, volume = np.concatenate([pos, image]), np.concatenate([volume, volume[low]])
    line = np.column_stack([np.broadcast_to(at, (len(z), dim - 1)), z])
    return z, fluid_fraction(line, pos, volume, kernel, h)


def _crossing(z, phi, k) -> float:
    """Where phi falls through 0.5 between samples k (wet) and k + 1 (dry)."""
    return float(z[k] + (phi[k] - 0.5) / (phi[k] - phi[k + 1]) * (z[k + 1] - z[k]))


def water_depth(pos: np.ndarray, rho: np.ndarray, mass: float, at, bed: float, top: float, dp: float,
                h: float, kernel: str = "wendland_c2", kind: str = "column") -> float:
    """Depth of water (m) above the bed's surface `bed` on the vertical line through `at`
    (x in 2D, (x, y) in 3D), up to `top`: 0 where the line is dry, top - bed where it is
    wet to the top. `kind` as in the module's docstring."""
    if kind not in KINDS:
        raise ValueError(f"gauge kind {kind!r}: one of {', '.join(KINDS)}")
    dim = pos.shape[1]
    at = np.asarray(at, float).reshape(dim - 1)
    reach = 2.0 * h
    near = (np.sum((pos[:, :-1] - at) ** 2, axis=1) < reach * reach) & (pos[:, -1] > bed - reach)
    if not near.any() or top <= bed:
        return 0.0
    p, vol = pos[near], mass / rho[near]
    z1 = min(top, float(p[:, -1].max()) + reach)
    if z1 <= bed:
        return 0.0
    if kind == "column":
        z, phi = _line_phi(p, vol, at, bed, z1, dp, h, kernel, mirror_at=bed)
        dry = np.flatnonzero(phi < 0.5)
        if not len(dry):
            return (top if z1 >= top else z1) - bed
        k = dry[0]
        return 0.0 if k == 0 else _crossing(z, phi, k - 1) - bed
    z, phi = _line_phi(p, vol, at, bed, z1, dp, h, kernel)
    wet = np.flatnonzero(phi >= 0.5)
    if not len(wet):
        return 0.0
    k = wet[-1]
    if k == len(z) - 1:
        return (top if z1 >= top else float(z[k])) - bed
    return max(0.0, _crossing(z, phi, k) - bed)


def gauge_lines(sim, gauges) -> list[GaugeLine]:
    """Each gauge of a case (`output.gauges`) with the bed it reads from, for `sim`'s walls."""
    wall_pos, wall_normal = sim.walls
    z_lo, z_hi = float(sim.domain[0][-1]), float(sim.domain[1][-1])
    lines = []
    for g in gauges:
        lo, hi = g.z_range or (z_lo, z_hi)
        if g.bed is not None:
            bed, what = float(g.bed), "set in the case (output.gauges bed)"
        else:
            bed, what = find_bed(wall_pos, wall_normal, g.at, (lo, hi), sim.params.dp)
        lines.append(GaugeLine(g.name, tuple(float(a) for a in g.at), g.kind, bed, what, float(hi)))
    return lines


def gauge_depths(sim, lines: list[GaugeLine]) -> list[float]:
    """The reading (m of water above the bed's surface) of every gauge for `sim`'s state."""
    f = sim.fields
    p = sim.params
    return [water_depth(f["position"], f["density"], sim.mass, g.at, g.bed, g.top, p.dp, p.h, p.kernel, g.kind)
            for g in lines]
