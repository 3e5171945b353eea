"""STL geometry through trimesh: fluid filling a closed surface, walls sampled from
a surface with normals on the fluid side, and fluid carved out of an STL obstacle."""

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

from riada import Simulation  # noqa: E402
from riada.case import build_particles, load_case  # noqa: E402

HEAD = """schema_version = 1
dim = 3
[physics]
dp = 0.02
cs_min = 7.0
[run]
t_end = 0.1
"""


def box_stl(path, lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    m.export(path)


def test_fluid_from_stl_matches_the_same_box(tmp_path):
    box_stl(tmp_path / "block.stl", [0.0, 0.0, 0.0], [0.2, 0.1, 0.1])
    tank = '[[walls]]\nkind = "tank"\nlo = [0.0, 0.0, 0.0]\nhi = [0.4, 0.1, 0.3]\n'
    (tmp_path / "stl.toml").write_text(HEAD + tank + '[[fluid]]\nkind = "stl"\nfile = "block.stl"\n')
    (tmp_path / "box.toml").write_text(HEAD + tank + '[[fluid]]\nkind = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [0.2, 0.1, 0.1]\n')
    a = build_particles(load_case(tmp_path / "stl.toml"))
    b = build_particles(load_case(tmp_path / "box.toml"))
    # the STL's faces lie on lattice planes; nodes on its surface may fall either way,
    # the interior is the same
    inner = lambda p: p[np.all((p > 0.015) & (p < [0.185, 0.085, 0.085]), axis=1)]  # noqa: E731
    assert len(inner(a.fluid_pos)) == len(inner(b.fluid_pos)) > 0


def test_stl_obstacle_walls_and_carving(tmp_path):
    box_stl(tmp_path / "pillar.stl", [0.2, 0.0, 0.0], [0.3, 0.1, 0.2])
    text = HEAD + """[[walls]]
kind = "tank"
lo = [0.0, 0.0, 0.0]
hi = [0.6, 0.1, 0.3]
[[walls]]
kind = "stl"
file = "pillar.stl"
fluid_side = "outside"
[[fluid]]
kind = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.6, 0.1, 0.15]
"""
    (tmp_path / "c.toml").write_text(text)
    case = load_case(tmp_path / "c.toml")
    p = build_particles(case)
    n_tank = p.wall_counts[0]
    stl_pos, stl_nrm = p.wall_pos[n_tank:], p.wall_normal[n_tank:]
    assert p.wall_counts[1] > 0
    # wall particles on the pillar surface (STL coordinates are float32)
    assert np.all((stl_pos >= np.array([0.2, 0.0, 0.0]) - 1e-6) & (stl_pos <= np.array([0.3, 0.1, 0.2]) + 1e-6))
    # normals point out of the pillar, into the fluid
    centre = np.array([0.25, 0.05, 0.1])
    assert np.all(np.einsum("ij,ij->i", stl_nrm, stl_pos - centre) > 0)
    # no fluid inside the pillar nor closer than dp/2 to its particles
    f = p.fluid_pos
    assert not np.any(np.all((f > [0.2, 0.0, 0.0]) & (f < [0.3, 0.1, 0.2]), axis=1))
    d = np.min(np.linalg.norm(f[:, None, :] - stl_pos[None, ::7, :], axis=2), axis=1)
    assert d.min() >= 0.5 * 0.02 - 1e-9
    assert p.removed[0] > 0
    sim = Simulation.from_case(case, threads=1)
    d = sim.step(5)
    assert d.n_behind_wall == 0 and d.n_out == 0


def test_open_stl_obstacle_is_refused(tmp_path):
    m = trimesh.creation.box(extents=[0.1, 0.1, 0.1])
    m.update_faces(np.arange(len(m.faces)) > 1)  # drop two triangles: a hole
    m.apply_translation([0.25, 0.05, 0.05])
    m.export(tmp_path / "holed.stl")
    (tmp_path / "c.toml").write_text(HEAD + '[[walls]]\nkind = "stl"\nfile = "holed.stl"\n'
                                     '[[fluid]]\nkind = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [0.1, 0.1, 0.1]\n')
    from riada.case import CaseError

    with pytest.raises(CaseError, match="not a closed surface"):
        build_particles(load_case(tmp_path / "c.toml"))


def test_the_riada_preset_keeps_lennard_jones_walls_for_stl_cases():
    """The preset's dummy walls need a lattice behind the wall: tanks and boxes get them,
    a case with an STL wall keeps the Lennard-Jones walls and the clip (presets.py)."""
    from riada.case.presets import preset_values

    assert preset_values("riada", {"walls": [{"kind": "tank"}]})["boundary"] == "dummy_adami2012"
    assert "boundary" not in preset_values("riada", {"walls": [{"kind": "tank"}, {"kind": "stl"}]})
    assert "density_filter" not in preset_values("riada", {"walls": [{"kind": "stl"}]})
