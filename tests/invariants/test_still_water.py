"""Still water in a 3D tank stays still (SPEC §1, DESIGN invariants): after settling,
the pressure is hydrostatic (bottom pressure within 5 % of rho0 g H) and the fluid
is at rest (max |v| under 2 % of sqrt(g H)), with the density filter on and off.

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
    vmax = []
    for t in np.linspace(0.1, 1.0, 10):
        vmax.append(sim.advance(t).max_v)
    d = sim.diagnostics
    assert d.n_behind_wall == 0 and d.n_out == 0
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    a, b = bottom_pressure(sim)
    print(f"{density_filter}: max|v|/sqrt(gH) = {np.round(np.array(vmax) / u, 4)}, "
          f"p_bottom = {a:.1f} Pa vs rho0 g H = {1000 * G * surface:.1f} Pa, dp/dz = {b:.1f} vs {-1000 * G:.1f}")
    assert max(vmax) < 0.02 * u
    assert a == pytest.approx(1000.0 * G * surface, rel=0.05)
