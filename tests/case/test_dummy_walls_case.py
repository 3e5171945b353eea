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


OBSTACLE = """schema_version = 1
dim = 3
[physics]
dp = 0.025
cs_min = 7.0
boundary = "{boundary}"
density_filter = "delta_sph_fourtakas2019"
[[walls]]
kind = "tank"
lo = [0.0, 0.0, 0.0]
hi = [1.6, 0.15, 0.6]
[[walls]]
kind = "box"
lo = [{x0}, 0.0, 0.0]
hi = [{x1}, 0.15, 0.1]
[[fluid]]
kind = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.6, 0.15, 0.3]
[run]
t_end = 0.01
"""


@pytest.mark.parametrize("boundary", ["dummy_adami2012", "mdbc_english2022"])
def test_an_off_lattice_box_keeps_its_faces_where_the_case_puts_them(tmp_path, boundary):
    """Issue 22 item 5: at dp 0.025 a box from x = 0.8245 to 0.9445 (off the fluid
    lattice) has its dummy face layers on x = 0.8245 and 0.9445, not on the lattice
    nodes 0.825 / 0.925 inside it; its spacing along x is 0.024, and check's note says so."""
    (tmp_path / "c.toml").write_text(OBSTACLE.format(boundary=boundary, x0=0.8245, x1=0.9445))
    p = build_particles(load_case(tmp_path / "c.toml"))
    d = p.dummy_pos
    in_box = np.all((d >= [0.8245 - 1e-9, -1e-9, -1e-9]) & (d <= [0.9445 + 1e-9, 0.15 + 1e-9, 0.1 + 1e-9]), axis=1)
    inner = in_box & (d[:, 2] > 0.01) & (d[:, 1] > 0.01) & (d[:, 1] < 0.14)  # off the tank's floor and side dummies
    xs = np.unique(np.round(d[inner, 0], 9))
    np.testing.assert_allclose(xs[[0, -1]], [0.8245, 0.9445], atol=1e-12)
    np.testing.assert_allclose(np.diff(xs), 0.024, rtol=1e-9)
    # the upstream face's layer: normals out of the box (-x) on the face's interior
    face = in_box & (np.abs(d[:, 0] - 0.8245) < 1e-9) & (d[:, 2] > 0.03) & (d[:, 2] < 0.07)
    face &= (d[:, 1] > 0.03) & (d[:, 1] < 0.12)
    assert face.sum() > 0
    np.testing.assert_allclose(p.dummy_normal[face], [[-1.0, 0.0, 0.0]] * int(face.sum()), atol=1e-12)
    if boundary == "mdbc_english2022":  # mirrored through the face's interface, dp/2 upstream of it
        np.testing.assert_allclose(p.dummy_ghost[face][:, 0], 0.8245 - 0.025, atol=1e-12)
    assert "dummy spacing 0.024 x 0.025 x 0.025 m" in p.wall_notes[1]
    # no fluid within dp/2 of the box, and none inside it
    f = p.fluid_pos
    near = np.all((f > [0.8245 - 0.0125, -1, -1]) & (f < [0.9445 + 0.0125, 1, 0.1 + 0.0125]), axis=1)
    assert not near.any()
    # the same case runs: nothing crosses the box in a few steps
    d = Simulation.from_case(load_case(tmp_path / "c.toml", ["run.threads=1"])).step(3)
    assert d.n_behind_wall == 0 and d.n_crossed_ever == 0


def test_a_box_spanning_the_tank_follows_its_snapped_face(tmp_path):
    """At dp 0.02 the 0.15 m wide tank is built 0.16 m wide (a whole number of dp); a box
    that spans the width as given spans it as built, and check's notes say what moved."""
    (tmp_path / "c.toml").write_text(OBSTACLE.format(boundary="dummy_adami2012", x0=1.0, x1=1.12)
                                     .replace("dp = 0.025", "dp = 0.02"))
    p = build_particles(load_case(tmp_path / "c.toml"))
    assert p.wall_notes[0] == p.wall_notes[1] == "faces moved: hi y 0.15 -> 0.16 m"
    d = p.dummy_pos
    box = (d[:, 0] > 1.0 + 1e-9) & (d[:, 0] < 1.12 - 1e-9) & (d[:, 2] > 0.05 - 1e-9) & (d[:, 2] < 0.1 + 1e-9)
    # across the width the box's dummies reach the tank's side dummies: no slot at y = 0.15
    ys = np.unique(np.round(d[box, 1], 9))
    assert np.all(np.diff(ys) <= 0.02 + 1e-9) and ys[0] <= 0.0 + 1e-9 and ys[-1] >= 0.16 - 1e-9


def test_a_box_thinner_than_half_dp_is_refused_with_dummy_walls(tmp_path):
    (tmp_path / "c.toml").write_text(OBSTACLE.format(boundary="dummy_adami2012", x0=1.0, x1=1.01))
    with pytest.raises(CaseError, match=r"walls\[1\]: the box is 0\.01 m thick along x, under dp/2"):
        build_particles(load_case(tmp_path / "c.toml"))
