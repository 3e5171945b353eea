"""Water-height gauges (docs/theory/analysis.md "Water-height gauges"): the free-surface
elevation on a vertical line, from the SPH fluid fraction

    phi(r) = sum_f (m / rho_f) W(|r - r_f|, h)

which is about 1 inside the fluid, 0 in the air and 0.5 on a free surface (half the
kernel's support filled). The gauge reads the highest point of its line where phi
crosses 0.5, linearly interpolated between samples dp/4 apart. DualSPHysics'
MeasureTool finds its water height with a threshold on the kernel-interpolated mass of
the same kind. A lattice of particles dp apart whose top layer is at z_top reads about
z_top + dp/2: the top layer stands for the water up to dp/2 above it.
"""

from __future__ import annotations

import numpy as np


def fluid_fraction(points: np.ndarray, pos: np.ndarray, volume: np.ndarray, kernel: str, h: float) -> np.ndarray:
    """phi at each of `points` (k, dim) from particles at `pos` (n, dim) of `volume` m/rho."""
    from .. import _core

    dim = pos.shape[1]
    r = np.sqrt(((points[:, None, :] - pos[None, :, :]) ** 2).sum(axis=2))
    W = np.asarray(_core.testing.kernel_w(kernel, dim, r.ravel(), h), dtype=float).reshape(r.shape)
    return W @ volume


def water_height(pos: np.ndarray, rho: np.ndarray, mass: float, at, z_range: tuple[float, float], dp: float,
                 h: float, kernel: str = "wendland_c2") -> float:
    """Free-surface elevation (m) on the vertical line through `at` (x in 2D, (x, y) in
    3D), searched within z_range = (bottom, top); the bottom when the line is dry, the
    top when it is wet to the top."""
    dim = pos.shape[1]
    at = np.asarray(at, float).reshape(dim - 1)
    reach = 2.0 * h
    near = np.sum((pos[:, :-1] - at) ** 2, axis=1) < reach * reach
    lo, hi = float(z_range[0]), float(z_range[1])
    if not near.any():
        return lo
    p, vol = pos[near], mass / rho[near]
    # only where the particles can reach: from below their lowest to above their highest
    z0, z1 = max(lo, p[:, -1].min() - reach), min(hi, p[:, -1].max() + reach)
    if z0 >= z1:
        return lo
    dz = 0.25 * dp
    z = np.linspace(z0, z1, max(2, int(np.ceil((z1 - z0) / dz)) + 1))
    line = np.column_stack([np.broadcast_to(at, (len(z), dim - 1)), z])
    phi = fluid_fraction(line, p, vol, kernel, h)
    wet = np.flatnonzero(phi >= 0.5)
    if not len(wet):
        return lo
    k = wet[-1]
    if k == len(z) - 1:
        return hi if z1 >= hi else float(z[k])
    return float(z[k] + (phi[k] - 0.5) / (phi[k] - phi[k + 1]) * (z[k + 1] - z[k]))


def gauge_heights(sim, gauges, z_ranges) -> list[float]:
    """The reading of every gauge of a case (`output.gauges`) for the simulation's state."""
    f = sim.fields
    p = sim.params
    return [water_height(f["position"], f["density"], sim.mass, g.at, zr, p.dp, p.h, p.kernel)
            for g, zr in zip(gauges, z_ranges)]
