"""kernel_correction (docs/theory/kernel_correction.md): the pressure term reads grad_a W_ab
through B_a = L_a^-1, L_a = -sum_b V_b F r_ab (x) r_ab of the previous gather, in the symmetric
form  dv_a/dt = -sum_b m (P_a/rho_a^2 B_a + P_b/rho_b^2 B_b) F r_ab; continuity stays
uncorrected. Checked here against NumPy on a jittered cloud, for the conservation of momentum,
for the exact gradient of a linear pressure on a lattice, and for a resumed run continuing bit
for bit."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

import riada
from riada import PhysicsParams, Simulation

DP = 0.02
H = 1.3 * DP  # riada's h for dp (Wendland C2)
NC = {2: 3, 3: 6}  # packed symmetric components


def make(pos, dim, vel=None, rho=None, kernel_correction=True, cs=10.0, **physics):
    """Fluid only: no walls, no gravity, no density filter, no artificial viscosity (so that
    the whole pair force is the pressure term under test)."""
    params = PhysicsParams(dp=DP, cs_min=cs, gravity=(0.0,) * dim, density_filter="none", alpha=0.0,
                           kernel_correction=kernel_correction, **physics)
    empty = np.zeros((0, dim))
    return Simulation(pos, empty, empty, params, fluid_vel=vel, fluid_rho=rho, threads=1)


def jittered(dim, seed=5):
    rng = np.random.default_rng(seed)
    pos = riada.geometry.fill_box([0.0] * dim, [8 * DP] * dim, DP)
    pos += rng.uniform(-0.25, 0.25, pos.shape) * DP
    vel = rng.normal(0.0, 0.5, pos.shape)
    rho = 1000.0 * (1.0 + rng.uniform(-0.01, 0.01, len(pos)))
    return pos, vel, rho


def unpack(b, dim):
    """(n, ncomp) packed symmetric -> (n, dim, dim)."""
    M = np.empty((len(b), dim, dim))
    for k in range(dim):
        M[:, k, k] = b[:, k]
    off = [(0, 1)] if dim == 2 else [(0, 1), (0, 2), (1, 2)]
    for k, (i, j) in enumerate(off, start=dim):
        M[:, i, j] = M[:, j, i] = b[:, k]
    return M


def reference(pos, vel, rho, P, B, dim):
    """NumPy: L_a (to invert for the next gather), this gather's drho/dt (uncorrected) and dv/dt with B."""
    m = 1000.0 * DP**dim
    i, j = cKDTree(pos).query_pairs(2 * H, output_type="ndarray").T
    i, j = np.concatenate([i, j]), np.concatenate([j, i])
    rab = pos[i] - pos[j]
    F = riada._core.testing.kernel_f("wendland_c2", dim, np.linalg.norm(rab, axis=1), H)
    L = np.zeros((len(pos), dim, dim))
    np.add.at(L, i, -(m / rho[j] * F)[:, None, None] * np.einsum("kd,ke->kde", rab, rab))
    Ba_r = np.einsum("kde,ke->kd", B[i], rab)
    Bb_r = np.einsum("kde,ke->kd", B[j], rab)
    drho = np.zeros(len(pos))  # continuity: uncorrected
    np.add.at(drho, i, m * F * np.einsum("kd,kd->k", vel[i] - vel[j], rab))
    pr = P / rho**2
    acc = np.zeros_like(pos)
    np.add.at(acc, i, -m * F[:, None] * (pr[i, None] * Ba_r + pr[j, None] * Bb_r))
    return L, drho, acc


def blended_inverse(L, lo=0.8, hi=0.95):
    """B = s L^-1 + (1 - s) I, s = clamp((g - lo) / (hi - lo), 0, 1), g = det(L)^(1/dim)
    (physics/kernel_correction.hpp; lo, hi the defaults of physics.kernel_correction_lo, _hi)."""
    dim = L.shape[1]
    g = np.linalg.det(L) ** (1 / dim)
    s = np.clip((g - lo) / (hi - lo), 0.0, 1.0)[:, None, None]
    return s * np.linalg.inv(L) + (1 - s) * np.eye(dim)


@pytest.mark.parametrize("dim", [2, 3])
def test_rates_and_B_match_numpy(dim):
    pos, vel, rho = jittered(dim)
    sim = make(pos, dim, vel, rho)
    s = sim._solver
    packed = np.array(s.kernel_correction(), dtype=float).T
    assert np.array_equal(unpack(packed, dim), np.broadcast_to(np.eye(dim), (len(pos), dim, dim)))  # B = I at first
    s.evaluate_rates()  # B = I: the uncorrected rates; B from this gather's L
    r = lambda f: np.array(f(), dtype=float)  # noqa: E731
    P = r(s.pressure)
    pos, vel, rho = r(s.pos).T, r(s.vel).T, r(s.rho)  # the sorted order
    eye = np.broadcast_to(np.eye(dim), (len(pos), dim, dim))
    L, drho0, acc0 = reference(pos, vel, rho, P, eye, dim)
    assert np.abs(r(s.drho) - drho0).max() < 1e-4 * np.abs(drho0).max()
    assert np.abs(r(s.dvdt).T - acc0).max() < 1e-4 * np.abs(acc0).max()
    B = unpack(r(s.kernel_correction).T, dim)
    want = blended_inverse(L)
    assert np.abs(B - want).max() < 1e-4 * np.abs(want).max()
    g = np.linalg.det(L) ** (1 / dim)
    assert (g >= 0.95).mean() > 0.1 and ((g > 0.8) & (g < 0.95)).mean() > 0.1  # the corrected core, the blended rim
    s.evaluate_rates()  # the same state, now with B
    _, drho1, acc1 = reference(pos, vel, rho, P, B, dim)
    assert np.abs(r(s.drho) - drho1).max() < 1e-4 * np.abs(drho1).max()
    assert np.abs(r(s.dvdt).T - acc1).max() < 1e-4 * np.abs(acc1).max()
    assert np.abs(acc1 - acc0).max() > 0.05 * np.abs(acc0).max()  # and the correction is far above rounding


@pytest.mark.parametrize("dim", [2, 3])
def test_momentum_is_conserved(dim):
    """Sum_a m dv_a/dt = 0 between fluid particles (each B on its own particle's pressure), while
    the pressure force differs from the uncorrected one by far more than rounding."""
    pos, vel, rho = jittered(dim, seed=11)
    s = make(pos, dim, vel, rho)._solver
    s.evaluate_rates()
    s.evaluate_rates()  # with B
    acc = np.array(s.dvdt(), dtype=float).T
    assert np.abs(acc.sum(axis=0)).max() < 1e-5 * np.abs(acc).sum()
    plain = make(pos, dim, vel, rho, kernel_correction=False)._solver
    plain.evaluate_rates()
    order = np.lexsort(np.array(s.pos(), dtype=float)), np.lexsort(np.array(plain.pos(), dtype=float))
    a0 = np.array(plain.dvdt(), dtype=float).T[order[1]]
    assert np.abs(acc[order[0]] - a0).max() > 0.05 * np.abs(a0).max()


@pytest.mark.parametrize("dim", [2, 3])
def test_linear_pressure_gradient_is_exact_on_a_lattice(dim):
    """A lattice at rest with rho(z) such that P rises linearly, dP/dz = -rho0 g: where a particle
    and all its neighbours have a full support (5.7 dp from the block's edge; the symmetric form
    is exact only where B is the same across the support), the uncorrected gradient is 2.6 %
    (2D) / 2.1 % (3D) short, the corrected one exact to 4e-4 (measured when this was written).
    cs = 30 m/s keeps rho within 0.1 % of rho0, so that the test sees the lattice, not the
    density's variation in V_b."""
    n, cs, grad = 16, 30.0, -9810.0  # grad in Pa/m
    pos = riada.geometry.fill_box([0.0] * dim, [n * DP] * dim, DP)  # nodes 1..n dp
    rho = np.array([riada._core.testing.tait_density(grad * (z - n * DP / 2), 1000.0, cs, 7.0) for z in pos[:, -1]])

    def az(kgc):
        s = make(pos, dim, rho=rho, kernel_correction=kgc, cs=cs)._solver
        s.evaluate_rates()
        s.evaluate_rates()
        p, a = np.array(s.pos(), dtype=float).T, np.array(s.dvdt(), dtype=float).T
        r, P = np.array(s.rho(), dtype=float), np.array(s.pressure(), dtype=float)
        ins = np.all((p > 6.5 * DP) & (p < (n - 5.5) * DP), axis=1)
        assert ins.sum() == 4**dim
        dPdz = np.polyfit(p[:, -1], P, 1)[0]  # the engine's own P (its cs)
        assert dPdz == pytest.approx(grad, rel=0.01)
        return a[ins, -1] / (-dPdz / r[ins]) - 1, a[ins, :-1] / 9.81

    err_plain, _ = az(False)
    err_kgc, lateral = az(True)
    assert np.all((-0.03 < err_plain) & (err_plain < -0.015)), err_plain  # L = 0.974 I in 2D at h = 1.3 dp
    assert np.abs(err_kgc).max() < 1.5e-3, err_kgc
    assert np.abs(lateral).max() < 1e-4


def test_off_has_no_state_and_the_paper_rates():
    pos, vel, rho = jittered(3)
    s = make(pos, 3, vel, rho, kernel_correction=False)._solver
    assert s.kernel_correction() is None
    s.evaluate_rates()
    s.evaluate_rates()
    r = lambda f: np.array(f(), dtype=float)  # noqa: E731
    p = r(s.pos).T
    _, drho, _ = reference(p, r(s.vel).T, r(s.rho), r(s.pressure), np.broadcast_to(np.eye(3), (len(p), 3, 3)), 3)
    assert np.abs(r(s.drho) - drho).max() < 1e-4 * np.abs(drho).max()


def test_resume_continues_bit_for_bit():
    """B is state (one gather behind): a run put back from get_state continues bit for bit; with
    the dummy walls of the riada preset, whose pairs use B_a on both sides."""
    def make_run():
        return riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=3, kernel_correction=True,
                                               boundary="dummy_adami2012", density_filter="delta_sph_fourtakas2019")
    a = make_run()
    a.advance(0.1)
    state = a.get_state()
    B = state["kernel_correction"]
    assert B.shape[1] == 6 and np.abs(B[:, :3] - 1).max() > 0.01  # a correction worth carrying
    a.advance(0.2)
    b = make_run()
    b.set_state(state)
    b.advance(0.2)
    fa, fb = a.get_state(), b.get_state()
    assert fa["steps"] == fb["steps"]
    for k in ("position", "velocity", "density", "kernel_correction"):
        assert np.array_equal(fa[k], fb[k]), k


def test_blend_thresholds_out_of_order_are_refused():
    with pytest.raises(ValueError, match="kernel_correction_hi .* must exceed kernel_correction_lo"):
        PhysicsParams(dp=DP, cs_min=10.0, kernel_correction=True, kernel_correction_lo=0.9, kernel_correction_hi=0.8)
