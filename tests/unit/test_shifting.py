"""Particle shifting (physics/shifting.hpp, docs/theory/shifting.md): which part of
grad C the shift uses in the bulk, at a free surface, at a wall and in a splash."""

import numpy as np
import pytest

from riada._core import testing

G_C = [0.3, -0.4, 2.0]      # the anti-clumping gradient
G_PLAIN = [0.0, 0.0, 1.0]   # the plain kernel-gradient sum: its direction is the surface normal
NO_WALL = [0.0, 0.0, 0.0]


def test_bulk_particle_uses_the_whole_gradient():
    assert testing.shifting_gradient(G_C, G_PLAIN, 3.0, NO_WALL) == pytest.approx(G_C)


def test_splash_particle_is_not_shifted():
    assert testing.shifting_gradient(G_C, G_PLAIN, 0.5, NO_WALL) == pytest.approx([0, 0, 0])


def test_surface_particle_shifts_along_the_surface_only():
    g = np.array(testing.shifting_gradient(G_C, G_PLAIN, 2.0, NO_WALL))
    assert g == pytest.approx([0.3, -0.4, 0.0], abs=1e-6)


def test_wall_particle_shifts_along_the_wall_only():
    wall_n = [1.0, 0.0, 0.0]  # a wall at -x; the fluid is in the bulk otherwise
    g = np.array(testing.shifting_gradient(G_C, G_PLAIN, 3.0, wall_n))
    assert g == pytest.approx([0.0, -0.4, 2.0], abs=1e-6)


@pytest.mark.parametrize("seed", range(5))
def test_surface_and_wall_corner_removes_both_normals(seed):
    rng = np.random.default_rng(seed)
    g_c, g_plain, wall_n = rng.normal(size=(3, 3))
    g = np.array(testing.shifting_gradient(list(g_c), list(g_plain), 2.0, list(wall_n)))
    assert abs(g @ g_plain) <= 1e-5 * np.linalg.norm(g_c) * np.linalg.norm(g_plain)
    assert abs(g @ wall_n) <= 1e-5 * np.linalg.norm(g_c) * np.linalg.norm(wall_n)
    assert np.linalg.norm(g) <= np.linalg.norm(g_c) * (1 + 1e-6)
