"""Invariants of the engine: pair antisymmetry (internal forces conserve momentum),
mass and particle identity conserved through sorting, determinism across runs and
thread counts."""

import numpy as np
import pytest

import riada
from riada import PhysicsParams, Simulation


def cloud_sim(dim, seed=0, n_side=8, density_filter="none", kernel="wendland_c2", tensile_eps=0.0):
    """A jittered block of fluid with random velocities, no walls, no gravity."""
    dp = 0.02
    rng = np.random.default_rng(seed)
    pos = riada.geometry.fill_box([0.0] * dim, [n_side * dp] * dim, dp)
    pos += rng.uniform(-0.2, 0.2, pos.shape) * dp
    vel = rng.normal(0.0, 0.5, pos.shape)
    rho = 1000.0 * (1 + rng.uniform(-0.01, 0.01, len(pos)))
    params = PhysicsParams(dp=dp, cs_min=10.0, gravity=(0.0,) * dim, alpha=0.1, density_filter=density_filter,
                           kernel=kernel, tensile_eps=tensile_eps)
    empty = np.zeros((0, dim))
    return Simulation(pos, empty, empty, params, fluid_vel=vel, fluid_rho=rho)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
@pytest.mark.parametrize("tensile_eps", [0.0, 0.2])
def test_internal_forces_conserve_momentum(dim, kernel, tensile_eps):
    sim = cloud_sim(dim, kernel=kernel, tensile_eps=tensile_eps)
    sim._solver.evaluate_rates()
    acc = sim.fields["acceleration"].astype(np.float64)
    total = acc.sum(axis=0) * sim.mass
    scale = np.abs(acc).sum(axis=0) * sim.mass
    assert np.all(np.abs(total) <= 1e-5 * scale), (total, scale)


def test_momentum_conserved_over_steps():
    sim = cloud_sim(3)
    f = sim.fields
    p0 = f["velocity"].astype(np.float64).sum(axis=0) * sim.mass
    sim.step(20)
    p1 = sim.fields["velocity"].astype(np.float64).sum(axis=0) * sim.mass
    scale = np.abs(sim.fields["velocity"]).sum() * sim.mass
    assert np.all(np.abs(p1 - p0) < 1e-5 * scale)


def test_mass_and_identity_conserved_through_sorting():
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3)
    n = sim.n_fluid
    sim.step(60)
    ids = np.sort(sim.fields["id"])
    assert np.array_equal(ids, np.arange(n)), "the cell sort lost or duplicated a particle"
    d = sim.diagnostics
    assert d.n_fluid == n and d.n_out == 0
    assert sim.mass * n == pytest.approx(1000.0 * 0.04**3 * n, rel=1e-12)


def run_positions(threads):
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3, threads=threads)
    sim.advance(0.15)
    return sim.fields_by_id()["position"], sim.diagnostics.steps


def test_deterministic_across_runs_and_thread_counts():
    a, na = run_positions(2)
    b, nb = run_positions(2)
    c, nc = run_positions(1)
    assert na == nb == nc
    assert np.array_equal(a, b), "two runs with the same thread count differ"
    assert np.array_equal(a, c), "1 and 2 threads differ"


def test_state_round_trip_continues_bit_for_bit():
    """A run stopped, saved and put back into a fresh simulation ends exactly where an
    uninterrupted run ends (the basis of checkpoint/resume)."""
    a = riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3)
    a.advance(0.1)
    state = a.get_state()
    a.advance(0.2)
    b = riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3)
    b.set_state(state)
    assert b.time == pytest.approx(0.1) and b.diagnostics.steps == state["steps"]
    b.advance(0.2)
    fa, fb = a.get_state(), b.get_state()
    assert fa["steps"] == fb["steps"]
    for k in ("position", "velocity", "density"):
        assert np.array_equal(fa[k], fb[k]), k
    with pytest.raises(ValueError, match="position has shape"):
        b.set_state({**state, "position": state["position"][:-1]})


def test_artificial_pressure_acts_only_under_tension():
    """Monaghan (2000) term: zero where every pressure is positive, present where some are negative."""
    def acc(rho_scale, eps):
        sim = cloud_sim(3, tensile_eps=eps)
        f = sim.fields_by_id()
        sim2 = Simulation(f["position"], np.zeros((0, 3)), np.zeros((0, 3)), sim.params,
                          fluid_vel=f["velocity"], fluid_rho=f["density"] * rho_scale)
        sim2._solver.evaluate_rates()
        return sim2.fields_by_id()["acceleration"]
    # all p > 0: the term is exactly 0; the two runs go through different compiled
    # vector loops (optional terms off / on), so they agree to rounding, not bit for bit
    np.testing.assert_allclose(acc(1.05, 0.0), acc(1.05, 0.2), rtol=1e-6, atol=1e-3)
    assert not np.allclose(acc(1.0, 0.0), acc(1.0, 0.2))       # some p < 0


def moving_block(pos, A):
    """A block moving uniformly at 1 m/s (no gravity, no walls), shifting coefficient A."""
    dim = pos.shape[1]
    params = PhysicsParams(dp=0.02, cs_min=10.0, gravity=(0.0,) * dim, density_filter="none", shifting_A=A)
    empty = np.zeros((0, dim))
    vel = np.tile([1.0] + [0.0] * (dim - 1), (len(pos), 1))
    return Simulation(pos.copy(), empty, empty, params, fluid_vel=vel, threads=1)


def test_shifting_separates_a_clumped_pair():
    """One pair squeezed to 0.2 dp inside the block: shifting pushes it apart."""
    dp = 0.02
    pos = riada.geometry.fill_box([0.0] * 3, [10 * dp] * 3, dp)
    a = int(np.argmin(np.linalg.norm(pos - pos.mean(axis=0), axis=1)))
    b = int(np.argmin(np.linalg.norm(pos - (pos[a] + [dp, 0, 0]), axis=1)))
    pos[b] = pos[a] + [0.2 * dp, 0, 0]
    gaps = {}
    for A in (0.0, 2.0):
        sim = moving_block(pos, A)
        sim.step(20)
        p = sim.fields_by_id()["position"].astype(float)
        gaps[A] = np.linalg.norm(p[a] - p[b]) / dp
    assert gaps[2.0] > gaps[0.0] + 0.1, gaps


def test_shifting_leaves_a_regular_lattice_alone():
    """On a regular lattice grad C vanishes inside: the block's core (3 dp clear of its
    surface) ends where it does without shifting."""
    dp = 0.02
    pos = riada.geometry.fill_box([0.0] * 3, [10 * dp] * 3, dp)
    end = {}
    for A in (0.0, 2.0):
        sim = moving_block(pos, A)
        sim.step(20)
        end[A] = sim.fields_by_id()["position"].astype(float)
    core = np.all((pos > 3 * dp) & (pos < 7 * dp), axis=1)
    assert core.sum() > 0
    assert np.abs(end[2.0][core] - end[0.0][core]).max() < 0.01 * dp


@pytest.mark.parametrize("bounded", [False, True])
def test_xsph_bound_keeps_a_clumped_particles_own_velocity(bounded):
    """Four neighbours squeezed onto particle a: S = sum_b (m/rhobar) W_ab exceeds 1, and
    plain XSPH leaves a only 1 - eps S of its own velocity; bounded XSPH keeps 1 - eps."""
    dp, eps = 0.02, 0.5
    pos = riada.geometry.fill_box([0.0] * 3, [8 * dp] * 3, dp)
    a = int(np.argmin(np.linalg.norm(pos - pos.mean(axis=0), axis=1)))
    others = np.argsort(np.linalg.norm(pos - pos[a], axis=1))[1:5]
    rng = np.random.default_rng(1)
    pos[others] = pos[a] + rng.uniform(-0.03, 0.03, (4, 3)) * dp
    vel = np.zeros_like(pos)
    vel[a] = [1.0, 0.0, 0.0]
    params = PhysicsParams(dp=dp, cs_min=10.0, gravity=(0.0, 0.0, 0.0), density_filter="none", xsph_eps=eps,
                           xsph_bounded=bounded)
    empty = np.zeros((0, 3))
    sim = Simulation(pos, empty, empty, params, fluid_vel=vel, threads=1)
    s = sim._solver
    s.evaluate_rates()
    i = int(np.where(s.id() == a)[0][0])
    own = float(s.drdt()[0, i])  # others at rest: dr_a/dt = own weight * v_a
    kern = riada._core.testing.kernel_w
    r = np.linalg.norm(pos - pos[a], axis=1)
    r = r[(r > 0) & (r < 2 * 1.3 * dp)]
    S = float(np.sum(dp**3 * kern("wendland_c2", 3, r, 1.3 * dp)))  # rhobar = rho0 here
    assert S > 1.3
    expected = 1 - eps if bounded else 1 - eps * S
    assert own == pytest.approx(expected, abs=0.02)


def test_elastic_energy_is_the_work_of_compression():
    """Diagnostics.e_elastic = sum_a m int_rho0^rho_a p / rho^2 drho, the Tait EOS at the
    state's cs (physics/eos.hpp): against the integral done numerically, per particle."""
    sim = cloud_sim(2)
    d = sim.diagnostics
    rho = sim.fields["density"].astype(float)
    rho0, gamma = sim.params.rho0, sim.params.gamma
    B = rho0 * d.cs**2 / gamma
    s = np.linspace(0.0, 1.0, 4001)[None, :]
    path = rho0 + (rho[:, None] - rho0) * s  # rho0 -> rho_a
    integrand = B * ((path / rho0) ** gamma - 1.0) / path**2
    work = np.trapezoid(integrand, path, axis=1)
    assert np.all(work >= 0.0)
    assert d.e_elastic == pytest.approx(sim.mass * work.sum(), rel=1e-6)
    assert d.e_elastic == pytest.approx(sim.mass * np.sum(0.5 * d.cs**2 * (rho / rho0 - 1) ** 2), rel=0.02)
