"""Still water in a 3D tank stays still (SPEC §1, DESIGN invariants): after settling,
the pressure is hydrostatic and the fluid is at rest, with the density filter on and
off. Measured over 1 s after settling, at 10 snapshots:
- the 99th percentile of |v| stays under 3 % of sqrt(g H) at every snapshot, and no
  particle exceeds 15 % (a blow-up guard);
- the bottom pressure of a hydrostatic fit, averaged over the snapshots, is within
  10 % of rho0 g H.

Why these statistics and not one snapshot and the single fastest particle: the
settling is chaotic at the particle level. Perturbing the initial velocities by
1e-6 m/s (or changing the summation order of the gather) moves the fastest particle
between 1 % and 10 % of sqrt(g H) and the one-snapshot bottom pressure between 0.91
and 1.07 rho0 g H, in the scalar build of session 3 and the vector build of session 4
alike (16 perturbed runs, docs/theory/walls.md). The 99th percentile stayed at or
under 2.8 % and the averaged bottom pressure within 0.905-1.070.

The test runs with alpha = 0.02. With the paper's alpha = 0.01 the clip case stays
under 1 % but without a filter max |v| reaches 1.5-3 % of sqrt(g H) in the first
second (docs/theory/walls.md has the numbers)."""

import numpy as np
import pytest

import riada

G = 9.81


def bottom_pressure(sim):
    """Hydrostatic fit p = a + b z over the column's interior (2h clear of walls, floor
    and surface), extrapolated to the floor z = 0 (the wall-particle plane)."""
    f = sim.fields
    pos, p = f["position"].astype(float), f["pressure"].astype(float)
    h = sim.params.h
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    inner = np.all((pos[:, :-1] > lo[:-1] + 2 * h) & (pos[:, :-1] < hi[:-1] - 2 * h), axis=1)
    inner &= (pos[:, -1] > lo[-1] + 2 * h) & (pos[:, -1] < hi[-1] - 2 * h)
    b, a = np.polyfit(pos[inner, -1], p[inner], 1)
    return a, b


@pytest.mark.slow
@pytest.mark.parametrize("density_filter", ["sigma_clip", "none"])
def test_still_water_3d_stays_still(density_filter):
    sim = riada.setups.still_water(length=0.3, width=0.15, depth=0.2, dp=0.02, dim=3, density_filter=density_filter,
                                   alpha=0.02)
    sim.settle()
    H = riada.setups.fluid_depth(sim)
    u = np.sqrt(G * H)
    vmax, v99, p_fit = [], [], []
    for t in np.linspace(0.1, 1.0, 10):
        vmax.append(sim.advance(t).max_v)
        v99.append(np.percentile(np.linalg.norm(sim.fields["velocity"], axis=1), 99))
        p_fit.append(bottom_pressure(sim))
    d = sim.diagnostics
    assert d.n_behind_wall == 0 and d.n_out == 0
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    a, b = np.mean(p_fit, axis=0)
    print(f"{density_filter}: 99th pct |v|/sqrt(gH) = {np.round(np.array(v99) / u, 4)}, "
          f"max {max(vmax) / u:.4f}; mean p_bottom = {a:.1f} Pa vs rho0 g H = {1000 * G * surface:.1f} Pa, "
          f"dp/dz = {b:.1f} vs {-1000 * G:.1f}")
    assert max(v99) < 0.03 * u
    assert max(vmax) < 0.15 * u
    assert a == pytest.approx(1000.0 * G * surface, rel=0.10)
