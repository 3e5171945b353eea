"""Dummy walls (physics.boundary = "dummy_adami2012", Adami, Hu & Adams 2012;
docs/theory/walls.md "Dummy walls"): layers of fixed particles behind every face that
enter continuity and momentum with the pressure the fluid extrapolates to them.

Measured on the 2D tank below (0.4 m, 0.2 m of water, dp = 0.01 m, alpha = 0.02,
delta-SPH of Fourtakas et al. 2019), between t = 1.1 and 2 s, no settling: floor load
0.978-0.997 of the weight, side-wall loads +1.6 % of the hydrostatic thrust, wall probes
+2.7 % (floor), -0.8 % and -2.6 % (side wall at 5 and 10 cm), interpolated probes +2.3 % and
+1.7 %, 99th percentile |v| 1.8 % of sqrt(g H), free surface 0.3 mm above its start. The
Lennard-Jones walls need a 3 s settling before they hold these tolerances, and their wall
probes read -5 % (test_paper_models_engine.py)."""

import numpy as np
import pytest

import riada

G = 9.81


@pytest.fixture(scope="module")
def still_2d():
    sim = riada.setups.still_water(length=0.4, depth=0.2, dp=0.01, dim=2, threads=1, alpha=0.02,
                                   boundary="dummy_adami2012", density_filter="delta_sph_fourtakas2019")
    x_wall = sim.walls[0][:, 0].max()
    pts = [[x_wall, 0.05], [x_wall, 0.1], [0.2, 0.0], [0.2, 0.05], [0.2, 0.1]]
    sim.set_probes(pts, interval=0.0, kinds=["wall"] * 3 + ["interpolate"] * 2, radius=[0.02] * 5,
                   wall_spacing=[0.005] * 5)
    weight = sim.n_fluid * sim.mass * G
    floor = []
    for t in np.linspace(1.1, 2.0, 10):
        floor.append(sim.advance(t).wall_load[2] / weight)
    rows = sim.take_probe_samples()
    return sim, np.array(pts), rows[rows[:, 0] > 1.0][:, 1:].mean(axis=0), np.array(floor)


def test_dummies_fill_the_solid_behind_each_face(still_2d):
    sim = still_2d[0]
    d = sim.dummies
    dp = sim.params.dp
    assert sim.params.resolved_dummy_layers == 2  # h = 1.3 dp: the faces and one plane behind
    x_wall = sim.walls[0][:, 0].max()
    # 2 columns per side wall from the floor's lowest plane to the top, 2 floor rows between
    n_side = 2 * (round(0.3 / dp) + 2)
    assert len(d) == 2 * n_side + 2 * (round(x_wall / dp) - 1)
    assert d[:, 0].min() == pytest.approx(-dp) and d[:, 0].max() == pytest.approx(x_wall + dp)
    assert d[:, 1].min() == pytest.approx(-dp)
    p_w = sim.dummy_pressure()
    assert p_w.shape == (len(d),) and p_w.min() >= 0.0  # floored at dummy_p_min = 0
    assert p_w.max() > 1000 * G * 0.2  # the floor's deepest dummies: below the fluid


def test_still_water_against_dummy_walls_is_hydrostatic(still_2d):
    sim, pts, p, floor = still_2d
    d = sim.diagnostics
    assert d.n_out == 0 and d.n_crossed_ever == 0
    assert np.all(np.abs(floor - 1.0) < 0.05), floor
    H = riada.setups.fluid_depth(sim)
    side = 0.5 * 1000 * G * H**2
    assert d.wall_load[0] == pytest.approx(side, rel=0.08)
    assert d.wall_load[1] == pytest.approx(side, rel=0.08)
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    expect = 1000 * G * (surface - pts[:, 1])
    np.testing.assert_allclose(p, expect, rtol=0.06)  # wall probes (mean p_w of a patch) and interpolated
    u = np.sqrt(G * H)
    assert np.percentile(np.linalg.norm(sim.fields["velocity"], axis=1), 99) < 0.03 * u


def test_fourtakas_diffusion_leaves_water_at_rest_alone(still_2d):
    """At rest (v = 0) the density rate is the diffusion term alone. Molteni & Colagrossi's
    diffuses the hydrostatic density gradient where the support is cut (the free surface):
    measured max |drho/dt| 82 kg/m^3/s, mean +4.1, and the water level rises 2 mm in 2 s.
    Fourtakas et al. (2019) take the hydrostatic part out: max 9.1, mean -0.18."""
    rates = {}
    for df in ("delta_sph_molteni2009", "delta_sph_fourtakas2019"):
        sim = riada.setups.still_water(length=0.4, depth=0.2, dp=0.01, dim=2, threads=1,
                                       boundary="dummy_adami2012", density_filter=df)
        sim._solver.evaluate_rates()
        rates[df] = np.array(sim._solver.drho(), dtype=float)
    m, f = rates["delta_sph_molteni2009"], rates["delta_sph_fourtakas2019"]
    assert np.abs(f).max() < 0.2 * np.abs(m).max()
    assert abs(f.mean()) < 0.5 < m.mean()
    sim = still_2d[0]
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    assert surface == pytest.approx(0.205, abs=1e-3)  # the top layer at 0.20 m, + dp/2, at t = 0


def test_lennard_jones_is_a_backstop_and_the_fluid_keeps_its_lattice_distance(still_2d):
    """With dummies the Lennard-Jones force acts within r0 = dp/2 only (the effective wall):
    the first layer, one dp off the face, never feels it and stays there instead of sinking
    into the wall potential."""
    sim = still_2d[0]
    dp = sim.params.dp
    assert sim._solver.params.lj_r0 == pytest.approx(0.5 * dp) and sim._solver.params.lj_D == 5.0
    pos = sim.fields["position"]
    x_wall = sim.walls[0][:, 0].max()
    gap = min(pos[:, 1].min(), pos[:, 0].min(), x_wall - pos[:, 0].max())
    assert 0.6 * dp < gap < 1.2 * dp


def test_dummy_walls_hold_a_dam_break_2d():
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=2, threads=1, boundary="dummy_adami2012",
                                          viscosity="alpha_vor", density_filter="delta_sph_molteni2009")
    d = sim.advance(0.8)  # past the impact on the far wall
    assert d.n_out == 0 and d.n_crossed_ever == 0
    assert d.wall_load[1] > 0.0  # the surge is on the downstream wall
    pos = sim.fields["position"]
    x_wall = sim.walls[0][:, 0].max()
    assert pos[:, 0].max() < x_wall and pos[:, 1].min() > 0.0


def test_dummy_walls_are_checked():
    fluid = np.array([[0.05, 0.05]])
    params = riada.PhysicsParams(dp=0.01, cs_min=5.0, gravity=(0.0, -9.81), boundary="dummy_adami2012",
                                 density_filter="none")
    with pytest.raises(ValueError, match="dummy_pos and dummy_normal are needed"):
        riada.Simulation(fluid, np.zeros((0, 2)), np.zeros((0, 2)), params)
    lj = riada.PhysicsParams(dp=0.01, cs_min=5.0, gravity=(0.0, -9.81))
    with pytest.raises(ValueError, match="Lennard-Jones walls have no dummies"):
        riada.Simulation(fluid, np.zeros((0, 2)), np.zeros((0, 2)), lj, dummy_pos=[[0.0, 0.0]], dummy_normal=[[0, 1]])
    with pytest.raises(ValueError, match="dummy wall particle 0 at .* outside the domain box"):
        riada.Simulation(fluid, np.zeros((0, 2)), np.zeros((0, 2)), params, dummy_pos=[[5.0, 0.0]],
                         dummy_normal=[[0.0, 1.0]], domain=([0.0, 0.0], [1.0, 1.0]))


def test_dummy_walls_refuse_the_sigma_clip():
    """The clip caps densities, so an impact cannot build the wall pressure that stops a jet:
    the H30 dam break at dp = 0.02 m lost 33 particles through the far wall by t = 1.1 s."""
    with pytest.raises(ValueError, match="does not go with density_filter = 'sigma_clip'"):
        riada.PhysicsParams(dp=0.01, cs_min=5.0, boundary="dummy_adami2012", density_filter="sigma_clip")
