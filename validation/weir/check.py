"""A sharp-crested weir (2D) at two heads: the discharge coefficient from the measured head
and discharge against Rehbock's formula (SOURCE.md)."""

from pathlib import Path

import numpy as np
import pytest

from _common import load, plt, run_cached, save_figure

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
STEADY = 5.0  # s: the window over which the head and discharge are averaged starts here
G = 9.81
P = 0.1  # m: the crest above the bed's surface (both dp/2 above their wall particles)
UPSTREAM = (0.45, 0.65)  # m: where the head is read, 0.35-0.55 m (5-14 H) before the plate


def rehbock(H: float, P: float) -> float:
    """Cd of a full-width sharp-crested weir, q = Cd (2/3) sqrt(2 g) H^1.5 (Rehbock 1929;
    Henderson 1966, Open Channel Flow, eq. 6-23; Chanson 2004, eq. 19.7)."""
    return 0.611 + 0.08 * H / P


def measure(tag: str):
    case = load(HERE / f"{tag}.toml")
    r = run_cached(case, f"weir_{tag}")
    assert r.info.get("status") == "finished", (r.info.get("status"), r.info.get("message"))
    inlet = case.open_boundaries[0]
    bed = inlet.lo[-1]
    crest = case.walls[1].hi[-1] + 0.5 * case.physics.dp  # the crest's surface
    assert abs(crest - bed - P) < 1e-9
    g = r.gauges
    gw = g[g["t"] >= STEADY]
    cols = [c for c in g.columns if c.startswith("h_x") and UPSTREAM[0] <= int(c[3:]) / 100 <= UPSTREAM[1]]
    H = float(gw[cols].to_numpy().mean()) + bed - crest  # the water's surface above the crest
    ts = r.timeseries
    tw = ts[ts["t"] >= STEADY]
    span = tw["t"].iloc[-1] - tw["t"].iloc[0]
    rho0 = case.physics.rho0
    net_in = tw["m_in_inlet"] - tw["m_out_inlet"]  # less any backflow into the inlet's buffer
    q_in = (net_in.iloc[-1] - net_in.iloc[0]) / (rho0 * span)
    q_out = (tw["m_out_outlet"].iloc[-1] - tw["m_out_outlet"].iloc[0]) / (rho0 * span)
    Cd = q_in / ((2.0 / 3.0) * np.sqrt(2 * G) * H**1.5)  # the inflow: imposed, exact, what goes over when steady
    want = rehbock(H, P)
    # steady: the head's 1-s means over the window within 2 % of their mean
    hw = (gw[cols].mean(axis=1) + bed - crest).groupby((gw["t"] // 1.0).to_numpy()).mean()
    drift = float((hw.max() - hw.min()) / H)
    out = dict(tag=tag, H=H, q_in=q_in, q_out=q_out, Cd=Cd, rehbock=want, err=Cd / want - 1, head_spread=drift)
    print(f"{tag}: H {H:.4f} m (H/P {H / P:.2f}; 1-s means within {drift:.1%}); q in {q_in:.5f}, out {q_out:.5f} "
          f"m^2/s; Cd {Cd:.4f} against Rehbock's {want:.4f} ({out['err']:+.1%}) over t >= {STEADY} s")
    p = plt()
    fig, ax = p.subplots(2, 1, figsize=(6, 5))
    ax[0].plot(ts["t"], ts["Q_inlet"].rolling(20, min_periods=1).mean(), label="q in (1 s mean)")
    ax[0].plot(ts["t"], ts["Q_outlet"].rolling(20, min_periods=1).mean(), label="q out (1 s mean)")
    ax[0].set(ylabel="q (m^2/s)", title=f"weir {tag}")
    ax[0].legend(fontsize=7)
    ax[1].plot(g["t"], g[cols].mean(axis=1) + bed - crest)
    ax[1].set(xlabel="t (s)", ylabel="head above the crest (m)")
    save_figure(fig, r, "weir")
    return out


@pytest.mark.parametrize("tag", ["h05", "h08"])
def test_discharge_coefficient_within_5_percent_of_rehbock(tag):
    m = measure(tag)
    assert m["head_spread"] < 0.02, m  # steady
    assert abs(m["err"]) < 0.05, m
