"""Plane Poiseuille flow (2D, periodic along x, body force): the velocity profile
against the analytic one, steady and on the way there (SOURCE.md)."""

from pathlib import Path

import numpy as np
import pytest

from _common import load, plt, run_cached, save_figure

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent


def analytic(z, t, f, d, nu, terms=200):
    """u(z, t) of a fluid at rest at t = 0 (Morris et al. 1997, eq. 21); t = inf: steady."""
    u = f * z * (d - z) / (2 * nu)
    if np.isinf(t):
        return u
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4 * f * d**2 / (nu * np.pi**3 * k**3) * np.sin(np.pi * z * k / d) * np.exp(-(k**2) * np.pi**2 * nu * t / d**2)
    return u


def layer_profile(snap, dp, d):
    """Mean u of each lattice layer across the channel, at the layers' mean height."""
    x = snap["position"]
    u = snap["velocity"][:, 0]
    k = np.floor(x[:, 1] / dp).astype(int)
    layers = np.arange(int(round(d / dp)))
    z = np.array([x[k == i, 1].mean() for i in layers])
    um = np.array([u[k == i].mean() for i in layers])
    return z, um


def rms_error(case_path=HERE / "case.toml", name="poiseuille_2d", overrides=None):
    case = load(case_path, overrides)
    r = run_cached(case, name + "".join("_" + o.split(".", 1)[-1].replace("=", "") for o in overrides or []))
    p = case.physics
    f, nu, dp = p.gravity[0], p.nu, p.dp
    d = case.walls[0].hi[1] - case.walls[0].lo[1] - dp  # the interfaces lie dp/2 inside the tank's faces
    umax = f * d**2 / (8 * nu)
    t = np.array(r.times)
    rows = []
    for k, tk in enumerate(t):
        if tk <= 0:
            continue
        z, u = layer_profile(r.snapshot(k), dp, d)
        e = np.sqrt(np.mean((u - analytic(z, tk, f, d, nu)) ** 2)) / umax
        rows.append((tk, e, z, u))
    return rows, (f, d, nu, umax, dp), r


# At the default h = 1.3 dp the laminar operator's lattice sum is 3.7 % short of the
# Laplacian (SOURCE.md): the flow runs that much too fast, and the profile misses 2 %.
@pytest.mark.parametrize("h_factor", [
    pytest.param(1.3, marks=pytest.mark.xfail(strict=True, reason="lattice Laplacian 0.963 at h = 1.3 dp (SOURCE.md)")),
    1.5])
def test_profile_within_2_percent(h_factor):
    rows, (f, d, nu, umax, dp), r = rms_error(overrides=[f"physics.h_factor={h_factor}"])
    steady = [e for tk, e, _, _ in rows if tk >= 0.7]
    for tk, e, _, _ in rows:
        if abs(tk - round(tk, 1)) < 1e-9:
            print(f"t = {tk:.2f} s: RMS error {100 * e:.2f} % of u_max")
    worst = max(steady)
    print(f"Poiseuille, {int(round(d / dp))} particles across, h = {h_factor} dp: steady (t >= 0.7 s) RMS error at most "
          f"{100 * worst:.2f} % of u_max = {umax:.3e} m/s")
    p = plt()
    fig, ax = p.subplots(figsize=(5, 4))
    zz = np.linspace(0, d, 200)
    for tk, _, z, u in rows:
        if any(abs(tk - s) < 1e-9 for s in (0.05, 0.1, 0.2, 1.0)):
            ax.plot(u * 1e6, z * 1e3, "o", ms=3, label=f"riada t = {tk:g} s")
            ax.plot(analytic(zz, tk, f, d, nu) * 1e6, zz * 1e3, "k-", lw=0.8)
    ax.set(xlabel="u (um/s)", ylabel="z (mm)", title="plane Poiseuille flow (lines: analytic)")
    ax.legend(fontsize=7)
    save_figure(fig, r, "profile")
    assert worst < 0.02
