"""How tightly the fluid particles are packed (docs/theory/clumping.md, "The fluid's volume
shrinks"): the SPH fluid fraction at each particle

    phi_a = sum_b (m / rho_b) W(|r_a - r_b|, h)      (b over the fluid, a itself included)

about 1 where the particles fill the volume their densities say (0.98 on the initial lattice at
h = 1.3 dp), above 1 where they are packed closer than that. Near a wall or a free surface the
support is cut and phi reads low: callers pick the particles with a full support (the neighbour
count returned beside phi)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .. import _core


def fluid_fraction(pos: np.ndarray, rho: np.ndarray, mass: float, h: float,
                   kernel: str = "wendland_c2") -> tuple[np.ndarray, np.ndarray]:
    """(phi, neighbour count within 2h) of each particle; pos (n, dim), rho (n,)."""
    pos = np.asarray(pos, float)
    dim = pos.shape[1]
    pairs = cKDTree(pos).query_pairs(2.0 * h, output_type="ndarray")
    r = np.linalg.norm(pos[pairs[:, 0]] - pos[pairs[:, 1]], axis=1)
    W = np.asarray(_core.testing.kernel_w(kernel, dim, r, h), dtype=float)
    W0 = float(np.asarray(_core.testing.kernel_w(kernel, dim, np.zeros(1), h))[0])
    vol = mass / np.asarray(rho, float)
    phi = vol * W0
    np.add.at(phi, pairs[:, 0], vol[pairs[:, 1]] * W)
    np.add.at(phi, pairs[:, 1], vol[pairs[:, 0]] * W)
    return phi, np.bincount(pairs.ravel(), minlength=len(pos))
