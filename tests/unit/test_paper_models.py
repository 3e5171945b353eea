"""The paper's two models as formulas (SPEC §2, §3): the alpha_vor law of eqs. 10-14
and the U_corr velocity update of eq. 18 and its energy variant, through the
engine's own code (riada._core.testing), against the equations written out here."""

import math

import pytest
from hypothesis import given, strategies as st

from riada._core import testing as T


def alpha_vor_spec(omega, dp):
    w_min, w_max = 0.02 * dp**-1.7, 0.03 * dp**-1.7
    if omega < w_min:
        return 0.001
    if omega > w_max:
        return dp * w_max
    return 3 * dp * (omega - w_min)


@pytest.mark.parametrize("dp", [0.02, 0.015, 0.01, 0.005])
def test_alpha_vor_law_matches_eqs_10_to_14(dp):
    w_min, w_max = 0.02 * dp**-1.7, 0.03 * dp**-1.7
    for omega in [0.0, 0.5 * w_min, 0.999 * w_min, w_min, 0.5 * (w_min + w_max), w_max, 1.001 * w_max, 10 * w_max]:
        assert T.alpha_vor(omega, dp) == pytest.approx(alpha_vor_spec(omega, dp), rel=1e-5, abs=1e-6)
    # the paper's constants make the law continuous at omega_max
    assert T.alpha_vor(w_max * (1 - 1e-6), dp) == pytest.approx(T.alpha_vor(w_max * (1 + 1e-6), dp), rel=1e-4)


def test_alpha_vor_dp002_values():
    # dp = 0.02 m: omega_min = 15.48 1/s, omega_max = 23.22 1/s, alpha_max = 0.464
    assert T.alpha_vor(1000.0, 0.02) == pytest.approx(0.02 * 0.03 * 0.02**-1.7, rel=1e-5)
    assert T.alpha_vor(1000.0, 0.02) == pytest.approx(0.4644, abs=1e-3)


@given(st.floats(0.0, 200.0))
def test_alpha_vor_is_monotone_above_omega_min(omega):
    dp = 0.01
    w_min = 0.02 * dp**-1.7
    if omega > w_min:
        assert T.alpha_vor(omega * 1.01, dp) >= T.alpha_vor(omega, dp) - 1e-7


def test_ucorr_paper_eq_18():
    # dv = C sqrt(du/dt dt / rho), added along v
    speed, dudt, dt, rho, C = 1.3, 40.0, 2e-4, 1010.0, 32.0
    f = T.ucorr_factor("paper", C, speed, dudt, dt, rho)
    assert f * speed == pytest.approx(speed + C * math.sqrt(dudt * dt / rho), rel=1e-6)


def test_ucorr_energy_returns_the_work_fraction():
    speed, dudt, dt, rho, C = 0.7, 25.0, 1e-4, 1000.0, 0.4
    f = T.ucorr_factor("energy", C, speed, dudt, dt, rho)
    # kinetic energy per unit mass gained = C * du/dt * dt
    assert 0.5 * (f * speed) ** 2 - 0.5 * speed**2 == pytest.approx(C * dudt * dt, rel=1e-4)  # float32 f


@pytest.mark.parametrize("kind", ["paper", "energy"])
def test_ucorr_only_where_compressed_and_moving(kind):
    assert T.ucorr_factor(kind, 10.0, 1.0, -5.0, 1e-4, 1000.0) == 1.0   # expansion: nothing
    assert T.ucorr_factor(kind, 10.0, 1.0, 0.0, 1e-4, 1000.0) == 1.0
    assert T.ucorr_factor(kind, 10.0, 0.0, 50.0, 1e-4, 1000.0) == 1.0   # at rest: no direction
    assert T.ucorr_factor(kind, 0.0, 1.0, 50.0, 1e-4, 1000.0) == 1.0    # coef 0: nothing
    assert T.ucorr_factor("none", 10.0, 1.0, 50.0, 1e-4, 1000.0) == 1.0
    assert T.ucorr_factor(kind, 10.0, 1.0, 50.0, 1e-4, 1000.0) > 1.0
