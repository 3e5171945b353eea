"""xsph_continuity (docs/theory/xsph.md): continuity sums the velocities the particles
move with, drho_a/dt = sum_b m (v^_a - v^_b) . grad_a W_ab with v^ = v + dv^ and dv^ XSPH's
correction of the previous gather; the lagged correction is state: saved with the run and
put back, so that a resumed run continues bit for bit."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

import riada
from riada import PhysicsParams, Simulation

CASES = Path(__file__).resolve().parents[2] / "cases"


def cloud(dim, xsph_continuity):
    """A jittered block with random velocities, no walls, no gravity, no density filter."""
    dp = 0.02
    rng = np.random.default_rng(3)
    pos = riada.geometry.fill_box([0.0] * dim, [8 * dp] * dim, dp)
    pos += rng.uniform(-0.2, 0.2, pos.shape) * dp
    vel = rng.normal(0.0, 0.5, pos.shape)
    params = PhysicsParams(dp=dp, cs_min=10.0, gravity=(0.0,) * dim, density_filter="none",
                           xsph_continuity=xsph_continuity)
    empty = np.zeros((0, dim))
    return Simulation(pos, empty, empty, params, fluid_vel=vel, threads=1), dp


def continuity(pos, w, dim, dp):
    """sum_b m (w_a - w_b) . grad_a W_ab, grad_a W_ab = F(r) r_ab (Wendland C2, h = 1.3 dp)."""
    h = 1.3 * dp
    i, j = cKDTree(pos).query_pairs(2 * h, output_type="ndarray").T
    i, j = np.concatenate([i, j]), np.concatenate([j, i])
    rab = pos[i] - pos[j]
    F = riada._core.testing.kernel_f("wendland_c2", dim, np.linalg.norm(rab, axis=1), h)
    out = np.zeros(len(pos))
    np.add.at(out, i, 1000.0 * dp**dim * F * np.einsum("kd,kd->k", w[i] - w[j], rab))
    return out


@pytest.mark.parametrize("dim", [2, 3])
def test_density_follows_the_xsph_motion(dim):
    sim, dp = cloud(dim, True)
    s = sim._solver
    assert np.all(np.asarray(s.xsph_correction()) == 0)  # the first gather: continuity with v
    s.evaluate_rates()
    pos, vel = np.array(s.pos().T, dtype=float), np.array(s.vel().T, dtype=float)
    first = np.array(s.drho(), dtype=float)
    drdt = np.array(s.drdt().T, dtype=float)
    dv = np.array(s.xsph_correction().T, dtype=float)
    assert np.abs(dv - (drdt - vel)).max() < 1e-5 * np.abs(vel).max()
    assert np.abs(dv).max() > 0.05  # the random field has a correction worth testing with
    s.evaluate_rates()  # the same state: now with the correction of the gather before
    second = np.array(s.drho(), dtype=float)
    plain, moved = continuity(pos, vel, dim, dp), continuity(pos, drdt, dim, dp)
    scale = np.abs(moved).max()
    assert np.abs(first - plain).max() < 1e-4 * scale
    assert np.abs(second - moved).max() < 1e-4 * scale
    assert np.abs(moved - plain).max() > 0.1 * scale  # and the two differ by far more than rounding


def test_off_leaves_continuity_with_v():
    sim, dp = cloud(3, False)
    s = sim._solver
    assert s.xsph_correction() is None  # no buffer, no state
    s.evaluate_rates()
    s.evaluate_rates()
    pos, vel = np.array(s.pos().T, dtype=float), np.array(s.vel().T, dtype=float)
    plain = continuity(pos, vel, 3, dp)
    assert np.abs(np.array(s.drho(), dtype=float) - plain).max() < 1e-4 * np.abs(plain).max()


def test_resume_continues_bit_for_bit():
    def make():
        return riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3, xsph_continuity=True)
    a = make()
    a.advance(0.1)
    state = a.get_state()
    assert np.abs(state["xsph_correction"]).max() > 0
    a.advance(0.2)
    b = make()
    b.set_state(state)
    b.advance(0.2)
    fa, fb = a.get_state(), b.get_state()
    assert fa["steps"] == fb["steps"]
    for k in ("position", "velocity", "density", "xsph_correction"):
        assert np.array_equal(fa[k], fb[k]), k


def fluid_fraction(sim, dp, dim=2):
    """Median phi = sum_b (m / rho_b) W_ab (riada.post.fluid_fraction) over the particles with the
    most neighbours (a full support): 1 for a fluid that keeps its volume (docs/theory/clumping.md)."""
    f = sim.fields_by_id()
    phi, count = riada.post.fluid_fraction(f["position"][:, :dim], f["density"], 1000.0 * dp**dim, 1.3 * dp)
    return float(np.median(phi[count >= np.percentile(count, 75)]))


def test_the_riada_preset_keeps_the_volume_that_plain_xsph_loses():
    """4 s of the 2D dam break at dp 0.02 (riada preset, eps 0.5): with the density moved by the
    XSPH velocity the fluid fraction stays within a few per cent of 1; with continuity moved by v
    (the paper's XSPH) the particles pack (phi 1.19 at 4 s when this test was written)."""
    dp = 0.02

    def history(*overrides):
        case = riada.load_case(CASES / "dam_break_2d.toml", [f"physics.dp={dp}", *overrides])
        assert case.physics.xsph_eps == 0.5
        sim = Simulation.from_case(case, threads=1)
        out = []
        for t in (1.0, 2.0, 3.0, 4.0):
            sim.advance(t)
            out.append(fluid_fraction(sim, dp))
        return sim, out

    sim, kept = history()
    assert sim.params.xsph_continuity  # the preset's setting
    _, plain = history("physics.xsph_continuity=false")
    assert all(0.94 < phi < 1.04 for phi in kept), kept
    assert plain[-1] > 1.10, plain
