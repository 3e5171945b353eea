"""A hydraulic jump in a horizontal channel (2D) at two upstream Froude numbers: the
sequent-depth ratio against Belanger's equation, and the jump's toe steady (SOURCE.md)."""

from pathlib import Path

import numpy as np
import pytest

from _common import load, plt, run_cached, save_figure

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
STEADY = 3.0  # s: the window over which the jump is judged starts here
G = 9.81


def belanger(Fr1: float) -> float:
    """y2 / y1 of a jump in a horizontal, frictionless rectangular channel (Belanger 1828;
    Chow 1959, Open-Channel Hydraulics, eq. 15-3)."""
    return 0.5 * (np.sqrt(1.0 + 8.0 * Fr1**2) - 1.0)


def gauge_table(r):
    """(t, x of each gauge, depths [time, gauge]) from gauges.csv, gauges ordered along x."""
    g = r.gauges
    cols = sorted((c for c in g.columns if c.startswith("h_x")), key=lambda c: int(c[3:]))
    x = np.array([int(c[3:]) / 100 for c in cols])
    return g["t"].to_numpy(), x, g[cols].to_numpy()


def toe(x, h, threshold):
    """x of the jump's toe in each row: the first gauge from upstream deeper than threshold."""
    deep = h > threshold
    first = np.argmax(deep, axis=1)
    return np.where(deep.any(axis=1), x[first], np.nan)


def measure(tag: str):
    case = load(HERE / f"{tag}.toml")
    r = run_cached(case, f"hydraulic_jump_{tag}")
    assert r.info.get("status") == "finished", r.info.get("status")
    inlet, outlet = case.open_boundaries
    bed = inlet.lo[-1]
    y1_0, y2_0 = inlet.level - bed, outlet.level - bed  # the design depths
    t, x, h = gauge_table(r)
    w = t >= STEADY
    ts = r.timeseries
    tw = ts[ts["t"] >= STEADY]
    span = tw["t"].iloc[-1] - tw["t"].iloc[0]
    rho0 = case.physics.rho0
    q = (tw["m_in_inlet"].iloc[-1] - tw["m_in_inlet"].iloc[0]) / (rho0 * span)  # the window's mean discharge
    xt = toe(x, h, 0.5 * (y1_0 + y2_0))
    xt_w = xt[w]
    x_toe = float(np.nanmedian(xt_w))
    # the supercritical stream: gauges from 0.1 m past the inlet to 0.1 m before the toe's
    # 5th-percentile position (clear of its fluctuation); y1 is their mean depth
    up = (x >= inlet.at[0] + 0.1) & (x <= np.nanpercentile(xt_w, 5) - 0.1)
    # the tailwater: from 6 y2 past the toe's 95th-percentile position (the roller's length,
    # Peterka 1958) to 0.15 m before the outlet
    down = (x >= np.nanpercentile(xt_w, 95) + 6 * y2_0) & (x <= outlet.at[0] - 0.15)
    hm = h[w].mean(axis=0)
    y1 = float(hm[up].mean()) if up.any() else float("nan")
    y2 = float(hm[down].mean()) if down.any() else float("nan")
    Fr1 = q / (np.sqrt(G) * y1**1.5)
    ratio, want = y2 / y1, belanger(Fr1)
    # the toe's drift: a line through its position over the window (m/s), and its spread
    tt = t[w][np.isfinite(xt_w)]
    slope = float(np.polyfit(tt, xt_w[np.isfinite(xt_w)], 1)[0]) if len(tt) > 2 else float("nan")
    spread = float(np.nanpercentile(xt_w, 95) - np.nanpercentile(xt_w, 5))
    out = dict(tag=tag, Fr1_design=inlet.discharge / (np.sqrt(G) * y1_0**1.5), q=q, y1=y1, y2=y2, Fr1=Fr1,
               ratio=ratio, belanger=want, err=ratio / want - 1, x_toe=x_toe, drift=slope, spread=spread,
               y1_design=y1_0, y2_design=y2_0, upstream=x[up], downstream=x[down])
    print(f"{tag}: q {q:.5f} m^2/s; y1 {y1:.4f} m (design {y1_0:.4f}) over x = {x[up].min() if up.any() else float('nan'):.2f}..{x[up].max() if up.any() else float('nan'):.2f} m, "
          f"Fr1 {Fr1:.2f} (design {out['Fr1_design']:.2f}); y2 {y2:.4f} m (imposed {y2_0:.4f}) over x = "
          f"{x[down].min() if down.any() else float('nan'):.2f}..{x[down].max() if down.any() else float('nan'):.2f} m; "
          f"y2/y1 {ratio:.3f} against Belanger's {want:.3f} ({out['err']:+.1%}); toe at {x_toe:.2f} m, "
          f"drift {slope * 100:+.2f} cm/s, 90 % spread {spread:.3f} m over t >= {STEADY} s")
    p = plt()
    fig, ax = p.subplots(2, 1, figsize=(7, 5))
    ax[0].plot(x, hm, "o-", ms=3, label=f"mean depth, t >= {STEADY} s")
    ax[0].axhline(y1_0, color="k", lw=0.6, ls=":")
    ax[0].axhline(y2_0, color="k", lw=0.6, ls=":")
    ax[0].axhline(want * y1, color="r", lw=0.8, label="Belanger y2 from the measured y1")
    ax[0].set(xlabel="x (m)", ylabel="depth (m)", title=f"hydraulic jump {tag}")
    ax[0].legend(fontsize=7)
    ax[1].plot(t, xt)
    ax[1].set(xlabel="t (s)", ylabel="toe x (m)")
    save_figure(fig, r, "jump")
    return out


@pytest.mark.parametrize("tag", ["fr35", "fr50"])
def test_sequent_depth_ratio_and_steady_toe(tag):
    m = measure(tag)
    assert np.isfinite(m["ratio"]), m
    assert abs(m["err"]) < 0.05, m
    assert abs(m["drift"]) < 0.01, m  # under 1 cm/s: the toe moves less than 5 cm over the window
