"""Dummy walls from a case file (physics.boundary = "dummy_adami2012"): which lattice
nodes become dummies for a tank and a solid box, that STL walls are refused with a
clear error, and that a Lobovsky case file runs with them."""

import numpy as np
import pytest

from riada import Simulation
from riada.case import CaseError, build_particles, load_case

HEAD = """schema_version = 1
dim = 3
[physics]
dp = 0.05
cs_min = 7.0
boundary = "dummy_adami2012"
density_filter = "delta_sph_molteni2009"
[run]
t_end = 0.01
"""
TANK = '[[walls]]\nkind = "tank"\nlo = [0.0, 0.0, 0.0]\nhi = [0.4, 0.2, 0.3]\nopen_top = false\n'
FLUID = '[[fluid]]\nkind = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [0.2, 0.2, 0.15]\n'


def test_closed_tank_dummies_are_the_shell_of_lattice_nodes(tmp_path):
    (tmp_path / "c.toml").write_text(HEAD + TANK + FLUID)
    p = build_particles(load_case(tmp_path / "c.toml"))
    d, n = p.dummy_pos, p.dummy_normal
    dp = 0.05
    # nodes from -dp to hi + dp on every axis, less those strictly inside the tank
    box = (8 + 3) * (4 + 3) * (6 + 3)
    inner = 7 * 3 * 5
    assert len(d) == box - inner
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    # every dummy is on a face or behind it, and its normal points back into the tank
    lo, hi = np.zeros(3), np.array([0.4, 0.2, 0.3])
    outside = np.any((d <= lo + 1e-9) | (d >= hi - 1e-9), axis=1)
    assert outside.all()
    dist = lambda x: np.linalg.norm(np.clip(x, lo, hi) - x, axis=1)  # noqa: E731  (to the inner box)
    behind = dist(d) > 1e-9
    assert np.all(dist(d + 1e-3 * n)[behind] < dist(d)[behind] - 0.9e-3)  # straight at the box
    on_face = d[~behind] + 1e-3 * n[~behind]
    assert np.all((on_face > lo) & (on_face < hi))  # on a face: into the tank
    # the fluid and the dummies share the lattice: the first layer is one dp off the faces
    gap = np.min(np.linalg.norm(p.fluid_pos[:, None, :] - d[None, :, :], axis=2))
    assert gap == pytest.approx(dp)


def test_solid_box_dummies_lie_inside_the_box(tmp_path):
    box = '[[walls]]\nkind = "box"\nlo = [0.25, 0.0, 0.0]\nhi = [0.35, 0.2, 0.1]\n'
    (tmp_path / "c.toml").write_text(HEAD + TANK + box + FLUID)
    p = build_particles(load_case(tmp_path / "c.toml"))
    tank_only = build_particles(load_case(tmp_path / "c.toml", ["walls=[" + "{kind='tank', lo=[0.0,0.0,0.0], "
                                                                "hi=[0.4,0.2,0.3], open_top=false}]"]))
    extra = len(p.dummy_pos) - len(tank_only.dummy_pos)
    # the box's nodes x in {0.25, 0.3, 0.35} x y 0..0.2 x z 0..0.1, less those on the tank's faces
    # (y = 0, y = 0.2, z = 0 are tank dummies already): 3 x 3 x 2
    assert extra == 3 * 3 * 2
    inside = np.all((p.dummy_pos >= [0.25 - 1e-9, -1e-9, -1e-9]) & (p.dummy_pos <= [0.35 + 1e-9, 0.2 + 1e-9, 0.1 + 1e-9]),
                    axis=1)
    top = inside & (np.abs(p.dummy_pos[:, 2] - 0.1) < 1e-9) & (np.abs(p.dummy_pos[:, 0] - 0.3) < 1e-9)
    top &= (p.dummy_pos[:, 1] > 1e-9) & (p.dummy_pos[:, 1] < 0.2 - 1e-9)  # not on the tank's side walls
    assert top.sum() == 3
    np.testing.assert_allclose(p.dummy_normal[top], [[0.0, 0.0, 1.0]] * 3)  # up, out of the box


def test_stl_walls_with_dummies_are_refused(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    m = trimesh.creation.box(extents=[0.1, 0.1, 0.1])
    m.apply_translation([0.3, 0.1, 0.05])
    m.export(tmp_path / "pillar.stl")
    stl = '[[walls]]\nkind = "stl"\nfile = "pillar.stl"\nfluid_side = "outside"\n'
    (tmp_path / "c.toml").write_text(HEAD + TANK + stl + FLUID)
    with pytest.raises(CaseError, match=r"walls\[1\]: .*dummy_adami2012.* not STL walls"):
        build_particles(load_case(tmp_path / "c.toml"))


def test_lobovsky_case_runs_with_dummy_walls():
    case = load_case("cases/lobovsky_h30_dp0.02.toml", ["physics.boundary=dummy_adami2012", "physics.dp=0.04",
                                                        "physics.density_filter=delta_sph_molteni2009",
                                                        "run.threads=1"])
    sim = Simulation.from_case(case)
    assert sim._solver.n_dummy == len(sim.built.dummy_pos) > 0
    d = sim.advance(0.05)
    assert d.n_out == 0 and d.n_crossed_ever == 0 and d.max_v > 0.1
