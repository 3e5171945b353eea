"""Periodic axes (docs/theory/periodic.md): a fully periodic box keeps a uniform flow
uniform and every particle in the box; every particle of a periodic lattice has the
neighbours of the bulk; a coarse plane Poiseuille flow (periodic, body force, laminar
viscosity, no-slip dummies) approaches the analytic profile; a run resumes bit for bit
across the seam; and bad periodic input is refused with the key named."""

import numpy as np
import pytest

import riada
from riada import PhysicsParams, Simulation
from riada.case import CaseError
from riada.geometry import fill_box
from riada.io import read_checkpoint


def _box(L=0.2, dp=0.01):
    pts = fill_box([0.0, 0.0], [L, L], dp, origin=[0.0, 0.0]) - 0.5 * dp  # nodes at (k + 1/2) dp
    return pts, (np.zeros(2), np.full(2, L))


@pytest.mark.parametrize("walk", ["vector", "direct"])
def test_uniform_flow_in_a_fully_periodic_box_stays_uniform(walk):
    pts, domain = _box()
    U = np.array([0.3, -0.2])
    p = PhysicsParams(dp=0.01, cs_min=10.0, gravity=(0.0, 0.0))
    sim = Simulation(pts, np.zeros((0, 2)), np.zeros((0, 2)), p, fluid_vel=np.tile(U, (len(pts), 1)),
                     domain=domain, periodic=[0, 1], threads=1)
    sim._solver._set_direct_gather(walk == "direct")
    d = sim.step(600)
    t = d.t
    assert t * np.abs(U).max() > 0.2  # every particle crossed a seam at least once
    f = sim.fields_by_id()
    assert d.n_out == 0 and d.n_fluid == len(pts)
    x = np.asarray(f["position"])
    assert np.all((x >= 0) & (x < 0.2))
    assert np.allclose(f["velocity"], U, atol=1e-5)
    assert np.allclose(f["density"], p.rho0, rtol=1e-5)
    # each particle is where uniform motion puts it, modulo the period
    expect = np.mod(pts + U * t, 0.2)
    dx = np.abs(x - expect)
    dx = np.minimum(dx, 0.2 - dx)
    assert dx.max() < 1e-4


def test_every_particle_of_a_periodic_lattice_has_the_bulk_neighbours():
    pts, domain = _box()
    p = PhysicsParams(dp=0.01, cs_min=10.0, gravity=(0.0, 0.0))
    r2 = (2 * p.h) ** 2
    off = fill_box([-0.05, -0.05], [0.05, 0.05], 0.01, origin=[0.0, 0.0])
    k = int(np.sum((np.sum(off**2, axis=1) < r2) & (np.sum(off**2, axis=1) > 0)))
    for axes, expect in (([0, 1], k * len(pts)), ([], None)):
        sim = Simulation(pts, np.zeros((0, 2)), np.zeros((0, 2)), p, domain=domain, periodic=axes, threads=1)
        n = sim.count_pairs()
        if expect is not None:
            assert n == expect
        else:
            assert n < k * len(pts)  # without the wrap the particles at the ends miss some


def _poiseuille_case(tmp_path, across=10, t_end=0.7, extra="", velocity=0.0):
    d = 1e-3
    dp = d / across
    L = 10 * dp
    text = f"""
schema_version = 1
name = "poiseuille_test"
dim = 2
[physics]
dp = {dp!r}
cs_min = 2.5e-4
nu = 1.0e-6
gravity = [2.0e-4, 0.0]
density_filter = "delta_sph_molteni2009"
[[walls]]
kind = "tank"
lo = [0.0, {-dp / 2!r}]
hi = [{L!r}, {d + dp / 2!r}]
open_top = false
open = ["x-", "x+"]
[[fluid]]
kind = "box"
lo = [0.0, {-dp / 2!r}]
hi = [{L!r}, {d + dp / 2!r}]
density = "uniform"
velocity = [{velocity!r}, 0.0]
[domain]
lo = [0.0, {-8 * dp!r}]
hi = [{L!r}, {d + 8 * dp!r}]
periodic = ["x"]
{extra}
[run]
t_end = {t_end!r}
threads = 1
[output]
interval = 0.05
checkpoint_interval = 0.1
"""
    path = tmp_path / "poiseuille.toml"
    path.write_text(text)
    return path, d, dp


def _steady(z, f=2e-4, d=1e-3, nu=1e-6):
    return f * z * (d - z) / (2 * nu)


def test_coarse_poiseuille_flow_approaches_the_analytic_profile(tmp_path):
    path, d, dp = _poiseuille_case(tmp_path)
    case = riada.load_case(path)
    sim = Simulation.from_case(case)
    d_ = sim.advance(0.7)
    assert d_.n_out == 0
    x = np.asarray(sim.fields["position"])
    u = np.asarray(sim.fields["velocity"])[:, 0]
    layer = np.floor(x[:, 1] / dp).astype(int)
    assert layer.min() == 0 and layer.max() == 9
    z = np.array([x[layer == i, 1].mean() for i in range(10)])
    um = np.array([u[layer == i].mean() for i in range(10)])
    umax = 2e-4 * d**2 / (8e-6)
    rms = np.sqrt(np.mean((um - _steady(z)) ** 2)) / umax
    assert rms < 0.05, f"RMS error {rms:.3%} of u_max at 10 particles across"
    # no-slip: the layer next to each wall moves at about the analytic speed there, far
    # below the free-slip plug a wall without shear would give
    assert um[0] == pytest.approx(_steady(z[0]), rel=0.25) and um[-1] == pytest.approx(_steady(z[-1]), rel=0.25)
    # the body force's work goes into the viscosity: E_kin + E_pot falls (the books keep
    # E_pot continuous across the seam), it never rises
    assert sim.diagnostics.e_kin + sim.diagnostics.e_pot < 0


def test_resume_across_the_seam_is_bit_identical(tmp_path):
    path, _, _ = _poiseuille_case(tmp_path, t_end=0.3, velocity=0.01)  # crosses the 1 mm period within 0.1 s
    case = riada.load_case(path)
    ref, split = tmp_path / "ref", tmp_path / "split"
    Simulation.from_case(case).run(ref)
    Simulation.from_case(case).run(split, t_end=0.15)
    Simulation.from_case(case).run(split, resume=True)
    a, _ = read_checkpoint(ref / "checkpoint.h5")
    b, _ = read_checkpoint(split / "checkpoint.h5")
    assert a["t"] == b["t"] == 0.3 and a["steps"] == b["steps"]
    for k in ("position", "velocity", "density"):
        assert np.array_equal(a[k], b[k]), k
    assert a["e_periodic"] == b["e_periodic"] != 0.0


@pytest.mark.parametrize("edit, words", [
    ('open = ["x-", "x+"]', "walls[0]: its faces x- and x+ are walled"),
    ('hi = [1.05e-3, 1.05e-3]', "not a whole number of dp"),
    ('periodic = ["y"]', "'y' is not an axis of a 2D case"),
    ('shift = { z = [0.0, 0.0] }', "domain.shift.z: axis z is not in domain.periodic"),
])
def test_bad_periodic_input_is_refused_naming_the_key(tmp_path, edit, words):
    path, _, _ = _poiseuille_case(tmp_path)
    text = path.read_text()
    if edit.startswith("open"):
        text = text.replace(edit, "open = []")
    elif edit.startswith("hi = [1.05"):
        text = text.replace("[domain]\n", "[domain]\n").replace(text.split("[domain]\n")[1].split("\n")[1], edit)
    elif edit.startswith("periodic"):
        text = text.replace('periodic = ["x"]', edit)
    else:
        text = text.replace('periodic = ["x"]', 'periodic = ["x"]\n' + edit)
    path.write_text(text)
    with pytest.raises(CaseError, match=".*".join(map(__import__("re").escape, [words]))):
        c = riada.load_case(path)
        Simulation.from_case(c)
