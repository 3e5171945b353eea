"""alpha_vor and U_corr inside the engine (SPEC §2, §3): the vorticity the gather pass
computes, alpha_vor reducing to a constant alpha, the injected energy Delta E
accounting exactly for what U_corr adds, and the wall loads and pressure probes the
analysis uses (docs/theory/analysis.md)."""

import numpy as np
import pytest

import riada
from riada import PhysicsParams, Simulation

G = 9.81


def lattice_sim(dim, vel_fn, n_side=16, **physics):
    dp = 0.02
    pos = riada.geometry.fill_box([0.0] * dim, [n_side * dp] * dim, dp)
    params = PhysicsParams(dp=dp, cs_min=10.0, gravity=(0.0,) * dim, viscosity="alpha_vor", **physics)
    empty = np.zeros((0, dim))
    return Simulation(pos, empty, empty, params, fluid_vel=vel_fn(pos))


def interior(sim, margin):
    pos = sim.fields["position"].astype(float)
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    return np.all((pos > lo + margin) & (pos < hi - margin), axis=1)


def test_vorticity_of_rigid_rotation_2d():
    omega = 3.0
    c = 0.16
    sim = lattice_sim(2, lambda p: np.c_[-omega * (p[:, 1] - c), omega * (p[:, 0] - c)])
    sim._solver.evaluate_rates()
    w = np.array(sim._solver.vorticity())
    inner = interior(sim, 2 * sim.params.h)
    assert inner.sum() > 20
    # curl of a rigid rotation is 2 omega; SPH on a lattice, within its normalisation error
    assert np.median(w[inner]) == pytest.approx(2 * omega, rel=0.03)
    assert np.all(np.abs(w[inner] - 2 * omega) < 0.05 * 2 * omega)


def test_vorticity_of_shear_3d_and_of_uniform_flow():
    S = 2.0
    sim = lattice_sim(3, lambda p: np.c_[S * p[:, 2], np.zeros(len(p)), np.zeros(len(p))], n_side=10)
    sim._solver.evaluate_rates()
    inner = interior(sim, 2 * sim.params.h)
    w = np.array(sim._solver.vorticity())
    assert np.all(np.abs(w[inner] - S) < 0.05 * S)
    sim = lattice_sim(3, lambda p: np.tile([0.4, -0.2, 0.1], (len(p), 1)), n_side=8)
    sim._solver.evaluate_rates()
    assert np.max(np.abs(sim._solver.vorticity())) < 1e-4


def dam_break_2d(**physics):
    return riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=2, threads=1, **physics)


def test_alpha_vor_with_thresholds_out_of_reach_is_constant_alpha_low():
    # omega never reaches omega_min: every alpha is alpha_low, the constant model. The same
    # arithmetic, but not bit for bit: the neighbour loop's `omp simd reduction`
    # (fluid_rates.hpp) lets the compiler sum the pair terms in any order, and the two
    # feature sets are separate template instances that it may vectorise differently. On
    # session 8's AVX-512 machine one coordinate of 900 differs by 6e-8 m (1 ulp), with
    # -march=native off two by 7e-9 m, and with the pragma removed none (session 9). So the
    # positions are compared to 1e-6 m (5e-5 dp); alpha_low = 0.0041 instead of 0.004 moves
    # them by 1.5 mm.
    a = dam_break_2d(viscosity="alpha_vor", alpha_vor={"c_min": 1e9, "c_max": 1e9, "alpha_low": 0.004})
    b = dam_break_2d(alpha=0.004)
    a.advance(0.3)
    b.advance(0.3)
    assert a.diagnostics.steps == b.diagnostics.steps
    np.testing.assert_allclose(a.get_state()["position"], b.get_state()["position"], rtol=0, atol=1e-6)
    assert a.diagnostics.vort_max > 0 and b.diagnostics.vort_max == 0


def test_alpha_vor_changes_the_flow_and_reports_vorticity():
    a = dam_break_2d(viscosity="alpha_vor")
    b = dam_break_2d(alpha=0.01)
    a.advance(0.4)
    b.advance(0.4)
    d = a.diagnostics
    assert 0 < d.vort_mean < d.vort_max
    assert not np.array_equal(a.get_state()["position"], b.get_state()["position"])


@pytest.mark.parametrize("kind,coef", [("paper", 20.0), ("energy", 0.5)])
def test_injected_energy_is_exactly_the_kinetic_energy_added(kind, coef):
    a, b = dam_break_2d(), dam_break_2d()
    a.advance(0.3)
    b.advance(0.3)
    a.update_params(correction={"kind": kind, "coef": coef})
    va0 = a.get_state()["velocity"].astype(float)
    a.step(1)
    b.step(1)
    assert a.diagnostics.dt == b.diagnostics.dt  # dt is set before the correction
    ek_a, ek_b = a.diagnostics.e_kin, b.diagnostics.e_kin
    dE = a.diagnostics.e_injected
    assert dE > 0
    assert ek_a - ek_b == pytest.approx(dE, rel=2e-3)
    va, vb = a.get_state()["velocity"].astype(float), b.get_state()["velocity"].astype(float)
    sa, sb = np.linalg.norm(va, axis=1), np.linalg.norm(vb, axis=1)
    assert np.all(sa >= sb * (1 - 1e-6))  # only ever speeds a particle up ...
    moved = sa > sb * (1 + 1e-4)
    assert 0 < moved.sum() < len(sa)
    cos = np.sum(va[moved] * vb[moved], axis=1) / (sa[moved] * sb[moved])
    assert np.all(cos > 1 - 1e-5)  # ... along its own velocity
    assert va0.shape == va.shape


def test_dissipation_kind_scales_every_velocity_by_one_factor():
    """kind "dissipation" hands Delta E = C_D dt sum m q to the whole flow: from the same
    state, the corrected step's velocities are the uncorrected step's times one factor,
    and the kinetic energy it adds is Delta E."""
    a, b = dam_break_2d(), dam_break_2d()
    a.advance(0.3)
    b.advance(0.3)
    a.update_params(correction={"kind": "dissipation", "coef": 0.5, "bounded": False})
    a.step(1)
    b.step(1)
    assert a.diagnostics.dt == b.diagnostics.dt
    dE = a.diagnostics.e_injected
    assert dE > 0
    assert a.diagnostics.e_kin - b.diagnostics.e_kin == pytest.approx(dE, rel=2e-3)
    va, vb = a.get_state()["velocity"].astype(float), b.get_state()["velocity"].astype(float)
    moving = np.linalg.norm(vb, axis=1) > 1e-3
    ratio = np.linalg.norm(va[moving], axis=1) / np.linalg.norm(vb[moving], axis=1)
    assert ratio.mean() > 1 + 1e-7 and np.ptp(ratio) < 1e-5
    np.testing.assert_allclose(va, vb * ratio.mean(), rtol=1e-5, atol=1e-7)


def _step_by_step(sim, t_end):
    """E_kin + E_pot, Delta E and the energy kept back after every step to t_end."""
    rows = []
    while sim.time < t_end:
        sim.step(1)
        d = sim.diagnostics
        rows.append((d.e_total, d.e_injected, d.e_withheld))
    return np.array(rows).T


def test_dissipation_bound_keeps_the_energy_at_most_e0():
    """Bounded (the default), kind "dissipation" hands nothing back that would lift
    E_kin + E_pot above E0, the fluid's energy when the first corrected step began: every
    step that hands energy back ends at or below E0. (Between corrections the flow itself
    can rise above E0, through the elastic energy and the time integration: up to 1.04 E0
    here, and then it gets nothing.) C_D = 5 hands back far too much, and the bound keeps the
    excess back. Unbounded, the same run climbs to 1.11 E0 by t = 0.4 s."""
    corr = {"kind": "dissipation", "coef": 5.0}
    a = dam_break_2d(correction=corr)
    e0 = a.diagnostics.e_total
    e, injected, withheld = _step_by_step(a, 0.4)
    assert a._solver.energy_bound == pytest.approx(e0, rel=1e-12)
    gave = np.diff(injected, prepend=0.0) > 0
    assert gave.sum() > 10 and withheld[-1] > injected[-1] > 0
    assert np.all(e[gave] <= e0 * (1 + 1e-6))
    d = a.diagnostics  # the books: handed on + kept back = C_D x the viscosity's heat
    assert d.e_injected + d.e_withheld == pytest.approx(5.0 * d.e_viscous, rel=1e-9)
    b = dam_break_2d(correction={**corr, "bounded": False})
    e_b, _, withheld_b = _step_by_step(b, 0.4)
    assert withheld_b[-1] == 0.0 and np.isnan(b._solver.energy_bound)
    assert e_b.max() > 1.05 * e0
    assert b.diagnostics.e_injected == pytest.approx(5.0 * b.diagnostics.e_viscous, rel=1e-9)
    c = dam_break_2d(correction={"kind": "dissipation", "coef": 0.0})  # the heat is measured at C_D = 0 too
    c.advance(0.4)
    assert c.diagnostics.e_injected == 0.0 and c.diagnostics.e_viscous > 0.0


def _held(d):
    """E_kin + E_pot + E_wall: what the loss kind counts (the Lennard-Jones walls' springs
    included; E_elastic is not, its size is set by cs: ucorr.md)."""
    return d.e_total + d.e_wall


def _fluid_energy_by_step(sim, t_end):
    """What the fluid holds, the numerical loss and Delta E after every step to t_end."""
    rows = []
    while sim.time < t_end:
        sim.step(1)
        d = sim.diagnostics
        rows.append((_held(d), d.e_lost, d.e_injected, d.e_withheld))
    return np.array(rows).T


def test_loss_kind_measures_the_fall_of_the_fluid_s_energy():
    """kind "loss" at C_L = 0 hands nothing back, and its e_lost grows in every step by
    exactly the fall of E_kin + E_pot + E_wall over that step."""
    a = dam_break_2d(correction={"kind": "loss", "coef": 0.0})
    d0 = a.diagnostics
    e, lost, injected, _ = _fluid_energy_by_step(a, 0.4)
    assert injected.max() == 0.0
    fall = -np.diff(e, prepend=_held(d0))
    np.testing.assert_allclose(np.diff(lost, prepend=0.0), fall, rtol=0, atol=1e-9 * e[0])
    assert lost[-1] > 0.005 * e[0]  # a dam break loses energy (the viscosity, XSPH, the walls)
    # and some steps gain: the loss is signed (at cs 7 m/s the column's elastic energy, 1.5 % of
    # E_pot, turns into motion as it collapses); the water in the floor's springs is counted
    assert (fall < 0).any() and a.diagnostics.e_wall > 0


def test_loss_kind_at_one_keeps_the_fluid_s_energy():
    """Unbounded at C_L = 1, the loss kind hands back all the fluid has lost, less the gains it
    has not yet paid off: after every step that hands something back, E_kin + E_pot +
    E_wall is back at its value at t = 0 (to the float round-off of scaling the velocities),
    and it is never below it. Handed back = C_L x lost + the gains not yet paid off (>= 0)."""
    a = dam_break_2d(correction={"kind": "loss", "coef": 1.0, "bounded": False})
    d0 = a.diagnostics
    e_init = _held(d0)
    e, lost, injected, withheld = _fluid_energy_by_step(a, 0.4)
    gave = np.diff(injected, prepend=0.0) > 0
    assert gave.sum() > 10 and withheld.max() == 0.0
    np.testing.assert_allclose(e[gave], e_init, rtol=2e-5)
    assert e.min() >= e_init * (1 - 2e-5)
    np.testing.assert_allclose(injected[gave], lost[gave], rtol=1e-12)
    assert np.all(injected >= lost - 1e-12 * e_init)
    b = dam_break_2d()  # uncorrected, it loses
    b.advance(0.4)
    assert _held(b.diagnostics) < e_init - 0.5 * lost[-1]


def test_loss_bound_keeps_the_energy_at_most_e0():
    """Bounded (the default), the loss kind, like the dissipation kind, never lifts
    E_kin + E_pot above E0 by what it hands back; C_L = 3 asks for far more, the bound keeps
    the excess back, and the books hold: handed on + kept back = C_L x lost after every step
    that handed something on (or kept it back), and at least that after the others."""
    a = dam_break_2d(correction={"kind": "loss", "coef": 3.0})
    e0 = a.diagnostics.e_total
    rows = []
    while a.time < 0.4:
        a.step(1)
        d = a.diagnostics
        rows.append((d.e_total, d.e_lost, d.e_injected + d.e_withheld, d.e_withheld))
    e, lost, asked, withheld = np.array(rows).T
    assert a._solver.energy_bound == pytest.approx(e0, rel=1e-12)
    gave = np.diff(asked - withheld, prepend=0.0) > 0
    assert gave.sum() > 10 and withheld[-1] > 0
    assert np.all(e[gave] <= e0 * (1 + 1e-6))
    asked_now = np.diff(asked, prepend=0.0) > 0
    np.testing.assert_allclose(asked[asked_now], 3.0 * lost[asked_now], rtol=1e-9)
    assert np.all(asked >= 3.0 * lost - 1e-9 * e0)


@pytest.mark.parametrize("kind", ["dissipation", "loss"])
def test_whole_flow_kinds_survive_a_restart_bit_for_bit(kind):
    """E0, the energy kept back and the loss kind's e_lost travel in get_state: a run
    continued from a state of t = 0.2 s is the uninterrupted run bit for bit. A state without
    E0 (an older checkpoint) takes it from itself."""
    corr = {"kind": kind, "coef": 5.0}
    a = dam_break_2d(correction=corr)
    a.advance(0.2)
    e_02 = a.diagnostics.e_total
    state = a.get_state()
    assert state["e_withheld"] > 0 and np.isfinite(state["e_bound"])
    a.advance(0.3)
    b = dam_break_2d(correction=corr)
    b.set_state(state)
    b.advance(0.3)
    fa, fb = a.get_state(), b.get_state()
    for k in ("position", "velocity", "density"):
        np.testing.assert_array_equal(fa[k], fb[k])
    keys = ("e_injected", "e_withheld", "e_bound", "e_viscous", "e_lost")
    assert [fa[k] for k in keys] == [fb[k] for k in keys]
    c = dam_break_2d(correction=corr)
    c.set_state({k: v for k, v in state.items() if k != "e_bound"})  # an older checkpoint: no E0
    c.advance(0.3)
    assert c.get_state()["e_bound"] == pytest.approx(e_02, rel=1e-12)


@pytest.mark.parametrize("walls", ["lennard_jones", "dummy_adami2012"])
def test_dissipation_kind_du_dt_is_the_heat_the_viscosity_takes_out(walls):
    """U_corr kind "dissipation" (docs/theory/ucorr.md): its du_a/dt is the artificial
    viscosity's heating, 1/2 sum_b m Pi_ab v_ab . grad_a W_ab (+ the whole of each
    dummy pair's). Summed, it must be the kinetic energy the viscous force removes,
    -sum_a m v_a . (dv_a/dt)_visc, where (dv/dt)_visc is the acceleration with alpha
    less the acceleration with alpha = 0, from the same state (one gather each)."""
    filt = "delta_sph_fourtakas2019" if walls != "lennard_jones" else "none"
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=2, threads=1, boundary=walls, density_filter=filt,
                                          alpha=0.05, correction={"kind": "dissipation", "coef": 0.0})
    sim.advance(0.3)  # shear, a free surface, impacts on the floor
    s = sim._solver
    s.evaluate_rates()
    m = sim.mass
    v = sim.fields["velocity"].astype(float)
    heat = np.array(s.dudt(), dtype=float)
    acc = np.array(s.dvdt(), dtype=float).T
    sim.update_params(alpha=0.0)
    s.evaluate_rates()
    assert np.all(np.array(s.dudt()) == 0.0)  # no viscosity, no heat
    acc0 = np.array(s.dvdt(), dtype=float).T
    removed = -m * np.sum(v * (acc - acc0))
    assert heat.min() >= 0.0 and heat.max() > 0.0
    assert m * heat.sum() == pytest.approx(removed, rel=1e-3)


def test_correction_with_zero_coefficient_changes_nothing():
    a = dam_break_2d(correction={"kind": "paper", "coef": 0.0})
    b = dam_break_2d()
    a.advance(0.2)
    b.advance(0.2)
    np.testing.assert_array_equal(a.get_state()["velocity"], b.get_state()["velocity"])
    assert a.diagnostics.e_injected == 0.0


@pytest.fixture(scope="module")
def settled_2d():
    sim = riada.setups.still_water(length=0.4, depth=0.2, dp=0.01, dim=2, threads=1, alpha=0.02)
    sim.settle(3.0)
    return sim


def test_wall_loads_of_still_water_2d(settled_2d):
    sim = settled_2d
    d = sim.diagnostics
    weight = sim.n_fluid * sim.mass * G  # N per metre of width (2D)
    floor = d.wall_load[2]   # walls facing +z: the floor
    assert floor == pytest.approx(weight, rel=0.03)
    H = riada.setups.fluid_depth(sim)
    side = 0.5 * 1000 * G * H**2  # hydrostatic thrust on a vertical wall
    assert d.wall_load[0] == pytest.approx(side, rel=0.15)
    assert d.wall_load[1] == pytest.approx(side, rel=0.15)
    assert d.wall_load[3] == 0.0  # no lid


def test_pressure_probes_read_hydrostatic_pressure(settled_2d):
    sim = settled_2d
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    pts = np.array([[0.2, 0.05], [0.2, 0.1], [0.2, 0.5]])  # two in the water, one in the air
    sim.set_probes(pts, interval=0.0)
    p = sim.probe_now()
    expect = 1000 * G * (surface - pts[:2, 1])
    np.testing.assert_allclose(p[:2], expect, rtol=0.06)
    assert p[2] == 0.0
    t0 = sim.time
    sim.step(3)
    rows = sim.take_probe_samples()
    assert rows.shape == (3, 4) and rows[0, 0] == t0
    assert sim.take_probe_samples().shape == (0, 4)


def test_wall_probes_read_the_hydrostatic_wall_pressure(settled_2d):
    """kind = "wall": the Lennard-Jones load on a wall patch over its area (analysis.md).
    Measured on this tank (200 steps averaged): -5 % at mid-depth on the side wall, -1 % on
    the floor; the patch is 9 wall particles (radius 2 dp at spacing dp/2)."""
    sim = settled_2d
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    x_wall = sim.walls[0][:, 0].max()
    pts = [[x_wall, 0.05], [x_wall, 0.1], [0.2, 0.0]]
    sim.set_probes(pts, interval=0.0, kinds=["wall"] * 3, radius=[0.02] * 3, wall_spacing=[0.005] * 3)
    sim.step(100)
    p = sim.take_probe_samples()[:, 1:].mean(axis=0)
    np.testing.assert_allclose(p[:2], 1000 * G * (surface - np.array([0.05, 0.1])), rtol=0.1)
    assert p[2] == pytest.approx(1000 * G * surface, rel=0.05)


def test_a_wall_probe_on_an_edge_takes_the_face_it_is_given(settled_2d):
    """The particle nearest to a bottom-corner point is the corner's, with the mean normal of
    wall and floor: without a normal the patch is that corner alone; with normal = -x it is
    the side wall's lowest 2 dp. Measured: 1400 Pa against rho0 g (h - 1 cm) = 1905 Pa
    (-27 %): the corner's fluid is held off two walls at once."""
    sim = settled_2d
    surface = sim.fields["position"][:, -1].max() + 0.5 * sim.params.dp
    x_wall = sim.walls[0][:, 0].max()
    sim.set_probes([[x_wall, 0.0], [x_wall, 0.0]], interval=0.0, kinds=["wall", "wall"], radius=[0.02] * 2,
                   wall_spacing=[0.005] * 2, normals=[None, [-1.0, 0.0]])
    sim.step(50)
    corner, face = sim.take_probe_samples()[:, 1:].mean(axis=0)
    assert face == pytest.approx(1000 * G * (surface - 0.01), rel=0.35)
    assert corner < 0.5 * face, (corner, face)


def test_wall_probe_arguments_are_checked(settled_2d):
    sim = settled_2d
    with pytest.raises(ValueError, match="probe kinds"):
        sim.set_probes([[0.4, 0.1]], kinds=["force"])
    with pytest.raises(ValueError, match="radius"):
        sim.set_probes([[0.4, 0.1]], kinds=["wall"], radius=[0.01, 0.02], wall_spacing=[0.005])
    with pytest.raises(ValueError, match="no wall particle"):  # a patch smaller than the lattice, off it
        sim.set_probes([[0.4, 0.1027]], kinds=["wall"], radius=[1e-4], wall_spacing=[0.005])
