"""mDBC walls (physics.boundary = "mdbc_english2022", English et al. 2022;
docs/theory/walls.md "mDBC"): the dummy layers of dummy_adami2012, whose density is the
fluid's at each dummy's ghost node (its mirror image across the boundary interface),
continued linearly to the dummy by the first-order corrected interpolation.

- The ghost nodes are the mirror images the docs give (tanks: across the interface dp/2
  inside each face, through the edge or corner point behind an edge or corner; solid
  boxes: across the nearest face of the box grown by dp/2).
- A density field linear in space is continued into the wall exactly (to round-off)
  wherever the ghost's matrix is regular; the Adami extrapolation is not exact for it.
- Still water against mDBC walls is hydrostatic: floor load and wall probes."""

import numpy as np
import pytest

import riada
from riada.case.build import _solid_box_ghosts
from riada.case.schema import SolidBox
from riada.geometry import Tank

G = 9.81


def test_tank_ghost_nodes_mirror_across_the_interface():
    dp = 0.01
    t = Tank((0.0, 0.0), (0.4, 0.3), open_top=True)
    pts, _ = t.dummy_particles(dp, layers=2)
    g = t.ghost_nodes(pts, dp)
    # behind the left wall, one plane deep at mid-height: x = -dp -> x = 2 (dp/2) + dp = 2 dp
    k = np.argmin(np.abs(pts[:, 0] + dp) + np.abs(pts[:, 1] - 0.15))
    assert g[k] == pytest.approx([2 * dp, 0.15])
    # the face plane x = 0 mirrors to the first fluid layer, x = dp
    k = np.argmin(np.abs(pts[:, 0]) + np.abs(pts[:, 1] - 0.15))
    assert g[k] == pytest.approx([dp, 0.15])
    # the bottom-left corner dummy (-dp, -dp) mirrors through the interface corner (dp/2, dp/2)
    k = np.argmin(np.abs(pts[:, 0] + dp) + np.abs(pts[:, 1] + dp))
    assert g[k] == pytest.approx([2 * dp, 2 * dp])
    # every ghost lies inside the interface box, so the fluid surrounds it
    assert np.all(g[:, 0] >= 0.5 * dp - 1e-12) and np.all(g[:, 0] <= 0.4 - 0.5 * dp + 1e-12)
    assert np.all(g[:, 1] >= 0.5 * dp - 1e-12)


def test_solid_box_ghost_nodes_leave_the_box_through_the_nearest_face():
    dp = 0.01
    box = SolidBox(kind="box", lo=(0.5, 0.0), hi=(0.6, 0.1))
    pts = np.array([[0.5, 0.05], [0.51, 0.05], [0.6, 0.02], [0.5, 0.1]])
    g = _solid_box_ghosts(box, pts, dp)
    assert g[0] == pytest.approx([0.5 - dp, 0.05])       # on the face: to the first fluid layer
    assert g[1] == pytest.approx([0.5 - 2 * dp, 0.05])   # one plane in: two dp out
    assert g[2] == pytest.approx([0.6 + dp, 0.02])
    assert g[3] == pytest.approx([0.5 - dp, 0.1 + dp])   # the edge: through the edge point


def _still(boundary, **kw):
    return riada.setups.still_water(length=0.4, depth=0.2, dp=0.01, dim=2, threads=1, alpha=0.02,
                                    boundary=boundary, density_filter="delta_sph_fourtakas2019", **kw)


def _dummy_density(sim):
    p = sim.params
    cs = sim.diagnostics.cs
    B = p.rho0 * cs**2 / p.gamma
    return p.rho0 * (sim.dummy_pressure() / B + 1.0) ** (1.0 / p.gamma)


@pytest.mark.parametrize("boundary", ["mdbc_english2022", "dummy_adami2012"])
def test_a_linear_density_field_is_continued_into_the_wall(boundary):
    sim = _still(boundary)
    rho0 = sim.params.rho0

    def linear(r):  # above rho0 everywhere near the tank, so that no floor applies
        return rho0 * (1.01 + 0.004 * (r[:, 0] - 0.2) / 0.4 - 0.004 * r[:, 1] / 0.2)

    state = sim.get_state()
    state["density"] = linear(state["position"])
    sim.set_state(state)
    sim._solver.evaluate_rates()
    d = sim.dummies
    err = np.abs(_dummy_density(sim) - linear(d)) / rho0
    # dummies whose ghost node is at least 2h under the free surface: a full matrix
    surface = sim.fields["position"][:, 1].max()
    deep = (d[:, 1] < surface - 2.6 * 0.01 - 3 * 0.01) & (d[:, 1] > -0.5)
    assert deep.sum() > 50
    if boundary == "mdbc_english2022":
        assert err[deep].max() < 2e-5, err[deep].max()  # exact, to float round-off
    else:  # Adami's Shepard-weighted extrapolation does not reproduce the x gradient
        assert err[deep].max() > 1e-4


@pytest.fixture(scope="module")
def still_mdbc():
    sim = _still("mdbc_english2022")
    x_wall = sim.walls[0][:, 0].max()
    pts = [[x_wall, 0.05], [x_wall, 0.1], [0.2, 0.0], [0.2, 0.05], [0.2, 0.1]]
    sim.set_probes(pts, interval=0.0, kinds=["wall"] * 3 + ["interpolate"] * 2, radius=[0.02] * 5,
                   wall_spacing=[0.005] * 5)
    weight = sim.n_fluid * sim.mass * G
    floor, vmax = [], []
    for t in np.linspace(1.1, 2.0, 10):
        floor.append(sim.advance(t).wall_load[2] / weight)
        v = np.linalg.norm(sim.fields["velocity"], axis=1)
        vmax.append(np.percentile(v, 99))
    rows = sim.take_probe_samples()
    return sim, np.array(pts), rows[rows[:, 0] > 1.0][:, 1:].mean(axis=0), np.array(floor), np.array(vmax)


def test_still_water_against_mdbc_walls_is_hydrostatic(still_mdbc):
    sim, pts, p, floor, vmax = still_mdbc
    d = sim.diagnostics
    assert d.n_out == 0 and d.n_crossed_ever == 0 and d.n_behind_wall == 0
    assert np.all(np.abs(floor - 1.0) < 0.05), floor
    # the water column runs from the effective floor, dp/2 up, to the top layer + dp/2
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    expected = 1000 * G * (surface - pts[:, 1])
    rel = (p - expected) / expected
    # measured: side wall at 5 and 10 cm -0.6 %, -3.1 %, floor +3.2 %, interpolated +2.2 %,
    # +1.5 % (dummy_adami2012 on the same tank: -1.1, -3.1, +2.6, +2.2, +1.2 %)
    assert np.all(np.abs(rel) < 0.05), rel
    H = riada.setups.fluid_depth(sim)
    assert d.wall_load[0] == pytest.approx(0.5 * 1000 * G * H**2, rel=0.05)  # measured +2.1 %
    # 99th percentile of |v|: measured 0.025-0.049 sqrt(gH) over 1.1-2 s, 0.015 at 2 s (Adami: 0.011)
    u = vmax / np.sqrt(G * H)
    assert u.max() < 0.06 and u[-1] < 0.03, u


def test_a_box_on_the_floor_mirrors_sideways_not_into_the_floor():
    dp = 0.01
    box = SolidBox(kind="box", lo=(0.5, 0.0), hi=(0.6, 0.1))
    g = _solid_box_ghosts(box, np.array([[0.5, 0.0], [0.51, 0.0]]), dp, floors=[0.0])
    assert g[0] == pytest.approx([0.5 - dp, 0.0]) and g[1] == pytest.approx([0.5 - 2 * dp, 0.0])
