"""Geometry helpers: the paper's particle counts (SPEC §4, Table 2), wall particles
and normals, tank snapping to the lattice."""

import numpy as np
import pytest

from riada.geometry import Tank, fill_box, hydrostatic_density

TANK = (1.6, 0.15, 0.6)


@pytest.mark.parametrize("dp,h30,h60", [
    (0.02, 3150, 6300),     # paper H60: 6090 (one layer short, docs/theory/geometry.md)
    (0.015, 7200, 14400),   # paper H60: 14040
    (0.01, 25200, 50400),
    (0.005, 208800, 417600),
])
def test_lobovsky_counts(dp, h30, h60):
    tank = Tank((0, 0, 0), TANK).snapped(dp)
    assert len(tank.fill((0, 0, 0), (0.6, 0.15, 0.3), dp)) == h30
    assert len(tank.fill((0, 0, 0), (0.6, 0.15, 0.6), dp)) == h60


@pytest.mark.parametrize("dp", [0.02, 0.015, 0.01])
def test_fluid_keeps_one_dp_from_walls(dp):
    tank = Tank((0, 0, 0), TANK).snapped(dp)
    fluid = tank.fill((0, 0, 0), (0.6, 0.15, 0.3), dp)
    walls, _ = tank.wall_particles(dp / 2)
    # nearest wall particle of the fluid particles next to walls
    near = fluid[(fluid[:, 1] > tank.hi[1] - 1.5 * dp) | (fluid[:, 2] < 1.5 * dp)]
    d = np.sqrt(((near[:, None, :] - walls[None, ::7, :]) ** 2).sum(-1)).min(axis=1)
    assert d.min() >= dp * (1 - 1e-9) - 1e-12


def test_wall_particles_normals_and_spacing():
    tank = Tank((0, 0, 0), (0.2, 0.1, 0.3))
    pos, nrm = tank.wall_particles(0.01)
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
    assert len(np.unique(np.round(pos, 9), axis=0)) == len(pos)  # edges and corners once
    centre = np.array([0.1, 0.05, 0.15])
    assert np.all(((centre - pos) * nrm).sum(axis=1) > 0)  # normals point into the tank
    assert pos[:, 2].max() == pytest.approx(0.3)
    assert not np.any((pos[:, 2] > 0.3 - 1e-9) & (pos[:, 0] > 1e-9) & (pos[:, 0] < 0.2 - 1e-9)
                      & (pos[:, 1] > 1e-9) & (pos[:, 1] < 0.1 - 1e-9)), "open top has no lid"
    closed, _ = Tank((0, 0, 0), (0.2, 0.1, 0.3), open_top=False).wall_particles(0.01)
    assert len(closed) > len(pos)
    # nodes on the surface of a 21 x 11 x 31 node box, less the open lid's interior
    assert len(pos) == (21 * 11 * 31 - 19 * 9 * 29) - 19 * 9
    assert len(closed) == 21 * 11 * 31 - 19 * 9 * 29


def test_2d_tank_and_fill():
    tank = Tank((0, 0), (1.6, 0.6)).snapped(0.02)
    fluid = tank.fill((0, 0), (0.6, 0.3), 0.02)
    assert fluid.shape == (30 * 15, 2)
    pos, nrm = tank.wall_particles(0.01)
    assert pos.shape[1] == 2 and len(pos) == 161 + 2 * 60


def test_fill_box_errors():
    with pytest.raises(ValueError, match="empty"):
        fill_box([0, 0, 0], [0, 1, 1], 0.1)
    with pytest.raises(ValueError, match="dp must be positive"):
        fill_box([0, 0, 0], [1, 1, 1], 0.0)


def test_hydrostatic_density_inverts_tait():
    pts = np.array([[0, 0, 0.0], [0, 0, 0.1], [0, 0, 0.3]])
    rho = hydrostatic_density(pts, 0.3, 1000.0, 7.0, 9.81)
    p = 1000.0 * 49 / 7 * ((rho / 1000.0) ** 7 - 1)
    assert np.allclose(p, 1000.0 * 9.81 * np.array([0.3, 0.2, 0.0]))
