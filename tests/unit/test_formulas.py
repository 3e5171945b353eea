"""The pure formulas of SPEC §1 through the engine's own functions."""

import math

import numpy as np
import pytest

from riada._core import testing as T


@pytest.mark.parametrize("cs", [7.0, 10.0, 30.0])
def test_tait_round_trip(cs):
    rho0 = 1000.0
    assert T.tait_pressure(rho0, rho0, cs, 7.0) == 0.0
    for rho in np.linspace(980.0, 1060.0, 17):
        p = T.tait_pressure(rho, rho0, cs, 7.0)
        assert math.isclose(p, rho0 * cs**2 / 7 * ((rho / rho0) ** 7 - 1), rel_tol=2e-4, abs_tol=0.05)
        assert math.isclose(T.tait_density(p, rho0, cs, 7.0), rho, rel_tol=1e-5)
    # the general-gamma branch
    assert math.isclose(T.tait_density(T.tait_pressure(1010.0, rho0, cs, 5.0), rho0, cs, 5.0), 1010.0, rel_tol=1e-5)


@pytest.mark.parametrize("cs_from, cs_to", [(20.0, 70.0), (70.0, 20.0), (7.0, 7.0)])
def test_density_keeping_pressure(cs_from, cs_to):
    """cs_keep_pressure: the remapped density gives the same pressure under the new cs."""
    rho0 = 1000.0
    for rho in np.linspace(995.0, 1010.0, 7):
        r2 = T.tait_density_keeping_pressure(rho, rho0, cs_from, cs_to, 7.0)
        p1, p2 = T.tait_pressure(rho, rho0, cs_from, 7.0), T.tait_pressure(r2, rho0, cs_to, 7.0)
        assert math.isclose(p1, p2, rel_tol=2e-3, abs_tol=0.5), (rho, r2, p1, p2)
        assert (r2 - rho0) * (rho - rho0) >= 0  # same side of rho0
    # a tension the softer EOS cannot hold is capped, never a non-positive density
    assert T.tait_density_keeping_pressure(960.0, rho0, 70.0, 7.0, 7.0) > 0


def test_lennard_jones():
    D, r0 = 5.0, 0.0199
    assert T.lj_factor(r0 * 1.001, D, r0, 4, 2) == 0.0
    assert T.lj_factor(0.05, D, r0, 4, 2) == 0.0
    for r in (0.5 * r0, 0.8 * r0, 0.99 * r0):
        q = r0 / r
        assert math.isclose(T.lj_factor(r, D, r0, 4, 2), D * (q**4 - q**2) / r**2, rel_tol=1e-5)
        assert T.lj_factor(r, D, r0, 4, 2) > 0  # repulsive: f = factor * r_ab points away from the wall


def test_monaghan_viscosity():
    h = 0.026
    assert T.monaghan_pi(+0.1, 1e-4, h, 0.01, 0.0, 10.0, 1000.0) == 0.0  # separating
    pi = T.monaghan_pi(-0.1, 1e-4, h, 0.01, 0.0, 10.0, 1000.0)
    mu = h * -0.1 / (1e-4 + 0.01 * h * h)
    assert math.isclose(pi, -0.01 * 10.0 * mu / 1000.0, rel_tol=1e-5)
    assert pi > 0


def test_lennard_jones_stiffness_matches_finite_differences():
    D, r0 = 5.0, 0.0199
    for r in (0.6 * r0, 0.8 * r0, 0.95 * r0):
        e = 1e-6
        force = lambda x: T.lj_factor(x, D, r0, 4, 2) * x  # |f| = factor * r
        fd = -(force(r + e) - force(r - e)) / (2 * e)
        assert math.isclose(T.lj_stiffness(r, D, r0, 4, 2), fd, rel_tol=2e-3)
    assert T.lj_stiffness(1.01 * r0, D, r0, 4, 2) == 0.0


@pytest.mark.parametrize("p1, p2", [(4, 2), (12, 6)])
def test_lennard_jones_potential_is_the_force_integrated(p1, p2):
    # Phi(r) = int_r^r0 |f| dr' (the energy budget's wall term): zero at r0 and beyond,
    # -dPhi/dr = |f| inside; for p1 = 4, p2 = 2 it is D (q^2 - 1)^2 / 4, q = r0 / r
    D, r0 = 5.0, 0.0199
    for r in (0.6 * r0, 0.8 * r0, 0.95 * r0):
        e = 1e-3 * r  # r^2 is rounded to float inside: a smaller step only resolves round-off
        fd = -(T.lj_potential(r + e, D, r0, p1, p2) - T.lj_potential(r - e, D, r0, p1, p2)) / (2 * e)
        assert math.isclose(fd, T.lj_factor(r, D, r0, p1, p2) * r, rel_tol=1e-3)
        if (p1, p2) == (4, 2):
            assert math.isclose(T.lj_potential(r, D, r0, 4, 2), D * ((r0 / r) ** 2 - 1) ** 2 / 4, rel_tol=1e-5)
    assert T.lj_potential(r0 * (1 - 1e-6), D, r0, p1, p2) == pytest.approx(0.0, abs=1e-9)
    assert T.lj_potential(1.01 * r0, D, r0, p1, p2) == 0.0


def test_time_step_eqs_7_to_9():
    h, cs, a = 0.026, 7.0, 9.81
    dt = T.time_step(h, cs, 0.01, a, 1.5, 0.3)
    assert math.isclose(dt, min(1.5 * h / (cs * (1 + 0.6 * 0.01)), 0.3 * math.sqrt(h / a)), rel_tol=1e-12)
    assert math.isclose(T.time_step(h, cs, 0.01, 1e5, 1.5, 0.3), 0.3 * math.sqrt(h / 1e5), rel_tol=1e-12)
    assert math.isclose(T.time_step(h, cs, 0.01, 0.0, 1.5, 0.3), 1.5 * h / (cs * 1.006), rel_tol=1e-12)
    # riada's local limit: 1 / sqrt(max_a s_a)
    assert math.isclose(T.time_step(h, cs, 0.01, a, 1.5, 0.3, 1e6), 1e-3, rel_tol=1e-12)
    assert T.time_step(h, cs, 0.01, a, 1.5, 0.3, 0.0) == dt
