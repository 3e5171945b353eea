"""Walls hold the fluid, and nothing leaves silently: wall crossings and particles
outside the domain box are detected and reported (house rule 5)."""

import numpy as np
import pytest

import riada
from riada import PhysicsParams, Simulation, SimulationError


def small_tank(extra_fluid=None, extra_vel=None, **physics):
    dim = 3
    params = PhysicsParams(dp=0.02, cs_min=10.0, **physics)
    tank = riada.geometry.Tank((0, 0, 0), (0.2, 0.1, 0.2)).snapped(0.02)
    fluid = tank.fill((0, 0, 0), (0.2, 0.1, 0.1), 0.02)
    vel = np.zeros_like(fluid)
    if extra_fluid is not None:
        fluid = np.concatenate([fluid, extra_fluid])
        vel = np.concatenate([vel, extra_vel])
    wp, wn = tank.wall_particles(0.01)
    domain = (np.array([-0.1, -0.1, -0.1]), np.array([0.3, 0.2, 0.4]))
    return Simulation(fluid, wp, wn, params, fluid_vel=vel, domain=domain)


def test_particle_behind_a_wall_is_reported():
    # one particle 1 cm outside the x = 0 wall, at rest
    sim = small_tank(np.array([[-0.01, 0.05, 0.05]]), np.zeros((1, 3)))
    d = sim.diagnostics
    assert d.n_behind_wall == 1 and d.n_crossed_ever == 1


def test_particle_leaving_the_box_is_counted_and_frozen_not_clamped():
    # one particle flying up out of the open tank at 20 m/s
    sim = small_tank(np.array([[0.1, 0.05, 0.3]]), np.array([[0.0, 0.0, 20.0]]))
    sim.advance(0.05)
    d = sim.diagnostics
    assert d.n_out == 1
    f = sim.fields_by_id()
    z = f["position"][-1, 2]
    assert z >= 0.4, "an escaped particle must keep its position, not be clamped into the box"
    sim.advance(0.1)
    assert sim.fields_by_id()["position"][-1, 2] == z  # frozen
    assert sim.diagnostics.n_out == 1 and sim.diagnostics.n_fluid == sim.n_fluid


def test_time_step_collapse_stops_and_keeps_state():
    sim = small_tank(dt_min=1.0)  # any real step is below this floor
    before = sim.fields_by_id()["position"].copy()
    with pytest.raises(SimulationError, match="time step collapsed"):
        sim.step(1)
    assert np.array_equal(sim.fields_by_id()["position"], before)
    assert sim.time == 0.0


def test_non_finite_state_stops_and_restores_last_good_state():
    sim = small_tank()
    sim.step(2)
    t_good = sim.time
    good = sim.fields_by_id()["position"].copy()
    sim._solver.rho()[3] = np.inf  # corrupt one density: the next step goes non-finite
    with pytest.raises(SimulationError, match="non-finite") as e:
        sim.step(1)
    assert "first: particle" in str(e.value) and "last good position" in str(e.value)  # when and where
    assert sim.time == t_good
    restored = sim.fields_by_id()["position"]
    assert np.array_equal(restored, good)


@pytest.mark.slow
def test_dam_break_h30_3d_one_second_no_crossing_no_escape():
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=3)
    assert sim.n_fluid == 3150  # the paper's Table 2 count
    e0 = sim.diagnostics.e_pot
    crossings = []
    for t in np.linspace(0.1, 1.0, 10):
        d = sim.advance(t)
        crossings.append(d.n_behind_wall)
        assert d.n_out == 0, f"{d.n_out} particles left the box by t = {t:.1f} s"
    assert d.n_crossed_ever == 0, f"{d.n_crossed_ever} fluid particles crossed a wall"
    assert max(crossings) == 0
    # energy: the flow is dissipative and gains nothing from the numerics
    assert d.e_kin + d.e_pot < e0
    assert d.max_v < 2.0 * np.sqrt(9.81 * 0.3) * 1.05  # below Ritter's front speed


@pytest.mark.parametrize("dim", [2, 3])
def test_wall_forces_equal_the_brute_force_sum_over_all_wall_particles(dim):
    """The wall walk (neighbors/wall_walk.hpp: wall cells around the fluid cell, vector distance filter) misses no wall particle in
    range. Fluid at rest at rho0 (p = 0, v = 0: no fluid-fluid force) at random places
    within r0 of the walls and corners of a closed tank feels exactly the Lennard-Jones
    sum over every wall particle."""
    from riada._core import testing as T

    dp = 0.02
    tank = riada.geometry.Tank(lo=(0.0,) * dim, hi=(0.4,) * dim, open_top=False).snapped(dp)
    walls, normals = tank.wall_particles(dp / 2)
    params = PhysicsParams(dp=dp, cs_min=10.0, gravity=(0.0,) * dim, density_filter="none")
    r0 = params.resolved_lj_r0
    rng = np.random.default_rng(3)
    pts = rng.uniform(0.0, 0.4, (3000, dim))
    # pull one coordinate of each point to within r0 of a wall (the others stay random)
    axis = rng.integers(0, dim, len(pts))
    side = rng.integers(0, 2, len(pts))
    depth = rng.uniform(0.3, 1.0, len(pts)) * r0
    pts[np.arange(len(pts)), axis] = np.where(side == 0, depth, 0.4 - depth)
    sim = Simulation(pts, walls, normals, params)
    sim._solver.evaluate_rates()
    f = sim.fields
    acc, pos = f["acceleration"].astype(float), f["position"].astype(float)
    expect = np.zeros_like(acc)
    for i, x in enumerate(pos):
        d = x - walls
        r = np.linalg.norm(d, axis=1)
        near = r < r0
        k = np.array([T.lj_factor(ri, params.lj_D, r0, params.lj_p1, params.lj_p2) for ri in r[near]])
        expect[i] = (d[near] * k[:, None]).sum(axis=0)
    err = np.abs(acc - expect).max(axis=1) / (np.abs(expect).max(axis=1) + 1.0)
    assert err.max() < 1e-3, (err.max(), pos[err.argmax()])
