"""Steady uniform flow in an open channel (3D): the discharges in and out agree and the
depth is the imposed one over the steady window (SOURCE.md)."""

from pathlib import Path

import pandas as pd
import pytest

from _common import load, plt, run_cached, save_figure

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
STEADY = 10.0  # s: the steady window starts here


def test_discharge_and_depth_in_the_steady_window():
    case = load(HERE / "case.toml")
    r = run_cached(case, "open_channel_3d")
    ts = r.timeseries
    inlet, outlet = case.open_boundaries
    Q = inlet.discharge
    h = outlet.level - inlet.lo[-1]  # the imposed level above the bed's surface
    w = ts[ts["t"] >= STEADY]
    q_in, q_out = w["Q_inlet"].mean(), w["Q_outlet"].mean()
    # the mean over the window from the books (no sampling noise): mass across / (rho0 * time)
    rho0 = case.physics.rho0
    span = w["t"].iloc[-1] - w["t"].iloc[0]
    b_in = (w["m_in_inlet"].iloc[-1] - w["m_in_inlet"].iloc[0] - w["m_out_inlet"].iloc[-1] + w["m_out_inlet"].iloc[0]) / (rho0 * span)
    b_out = (w["m_out_outlet"].iloc[-1] - w["m_out_outlet"].iloc[0] - w["m_in_outlet"].iloc[-1] + w["m_in_outlet"].iloc[0]) / (rho0 * span)
    g = r.gauges
    gw = g[g["t"] >= STEADY]
    depths = {c[2:]: gw[c].mean() for c in gw.columns if c.startswith("h_")}
    print(f"open channel: Q = {Q} m^3/s imposed; over t >= {STEADY} s: Q_in {b_in:.5f}, Q_out {b_out:.5f} m^3/s "
          f"(|Q_in - Q_out| / Q = {abs(b_in - b_out) / Q:.2%}); depths "
          + ", ".join(f"{k} {v:.4f} m ({(v - h) / h:+.1%})" for k, v in depths.items()) + f" against {h:.3f} m")
    p = plt()
    fig, ax = p.subplots(2, 1, figsize=(6, 5), sharex=True)
    ax[0].plot(ts["t"], ts["Q_inlet"].rolling(20, min_periods=1).mean(), label="Q in (1 s mean)")
    ax[0].plot(ts["t"], ts["Q_outlet"].rolling(20, min_periods=1).mean(), label="Q out (1 s mean)")
    ax[0].axhline(Q, color="k", lw=0.8)
    ax[0].set(ylabel="Q (m^3/s)")
    ax[0].legend(fontsize=7)
    for c in g.columns:
        if c.startswith("h_"):
            ax[1].plot(g["t"], g[c], label=c[2:])
    ax[1].axhline(h, color="k", lw=0.8)
    ax[1].set(xlabel="t (s)", ylabel="depth (m)")
    ax[1].legend(fontsize=7)
    save_figure(fig, r, "discharge_depth")
    assert abs(b_in - b_out) / Q < 0.01
    for k, v in depths.items():
        assert abs(v - h) / h < 0.02, k
