"""Lobovsky et al. (2014) H300: wave front and first-impact wall pressures (SOURCE.md)."""

from pathlib import Path

import numpy as np
import pytest

import riada
from _common import load, plt, run_cached, save_figure, shared_data
from riada.post import front_position, smooth

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
H, G, RHO = 0.3, 9.81, 1000.0
X_GATE = 0.60
BANDS = {"S1": (2.56, 4.46), "S2": (1.82, 2.16), "S3": (1.36, 1.69), "S4": (0.82, 1.24)}


def filtered(p):
    """Every probe of probes.csv as P* = p/(rho g H), keyed by its name (S2, W2, ...), on a 0.1 ms
    grid tu and filtered by a 1 ms moving average (the samples come every step, unevenly)."""
    t = p["t"].to_numpy()
    tu = np.arange(0.0, t[-1], 1e-4)
    return tu, {c[2:]: smooth(tu, np.interp(tu, t, p[c]) / (RHO * G * H), 1e-3) for c in p.columns if c.startswith("p_")}


def onset_aligned(tu, P2):
    """T = t sqrt(g/H) shifted so that sensor 2's onset (its first filtered P* > 0.1) falls on
    the experiment's T = 2.46 (../shared/validation/README.md), and the onset itself."""
    Tu = tu * np.sqrt(G / H)
    onset = Tu[np.argmax(P2 > 0.1)]
    return Tu - onset + 2.46, onset


def history_in_band(Ta, P2, ref, a, b):
    """How much of the onset-aligned sensor-2 signal on T in [a, b] lies in the experiment's
    2.5-97.5 % band, and its RMS distance from the median (SOURCE.md, session 10)."""
    m = (ref["T"] >= a) & (ref["T"] <= min(b, Ta[-1]))
    s = np.interp(ref["T"][m].to_numpy(), Ta, P2)
    inside = (s >= ref["p2_5"][m].to_numpy()) & (s <= ref["p97_5"][m].to_numpy())
    rms = np.sqrt(np.mean((s - ref["median"][m].to_numpy()) ** 2))
    return f"T {a}-{b}: {100 * inside.mean():.0f} % in, RMS {rms:.3f}"


def case_on_built_wall():
    case = load(HERE / "case.toml")
    x_wall = float(riada.case.build_particles(case).wall_pos[:, 0].max())
    probes = ", ".join(f'{{name = "{p.name}", at = [{x_wall!r}, {p.at[1]!r}, {p.at[2]!r}], kind = "{p.kind}"'
                       + (f", normal = {list(p.normal)!r}" if p.normal else "") + "}" for p in case.output.probes)
    return load(HERE / "case.toml", [f"output.probes=[{probes}]"])


@pytest.fixture(scope="module")
def run():
    case = case_on_built_wall()
    return case, run_cached(case, f"lobovsky_h300_dp{case.physics.dp:g}", threads=case.run.threads)


def test_front_against_fig12(run):
    case, r = run
    dp = case.physics.dp
    t = np.array(r.times)
    x = np.array([front_position(r.snapshot(k)["position"], dp) for k in range(len(t))]) + 0.5 * dp
    T, X = t * np.sqrt(G / H), (x - X_GATE) / H
    ref = shared_data("lobovsky2014_wavefront_fig12.csv")
    ref = ref[(ref["case"] == "H300") & (ref["T"] >= 1.0) & (ref["T"] <= 2.4)]
    Tr, Xr = ref["T"].to_numpy(), ref["X_from_gate_over_H"].to_numpy()
    errs = {s: np.sqrt(np.mean(((np.interp(Tr + s, T, X) - Xr) / Xr) ** 2)) for s in np.linspace(-0.3, 0.3, 61)}
    s_best = min(errs, key=errs.get)
    m = (T >= 1.0) & (T <= 2.4)
    slope = np.polyfit(T[m], X[m], 1)[0]
    print(f"Lobovsky H300 front, dp {dp}: RMS {errs[0.0]:.3f} unshifted, {errs[s_best]:.3f} at dT = {s_best:+.2f}; "
          f"dX/dT {slope:.3f} (data 1.54, Ritter 2)")
    p = plt()
    fig, ax = p.subplots(figsize=(6, 4))
    ax.plot(T, X, "-", label=f"riada dp = {dp}")
    allref = shared_data("lobovsky2014_wavefront_fig12.csv")
    allref = allref[allref["case"] == "H300"]
    ax.plot(allref["T"], allref["X_from_gate_over_H"], "k.", ms=3, label="Lobovsky et al. (2014) Fig. 12")
    ax.set(xlabel="T = t sqrt(g/H)", ylabel="X = x_gate / H", xlim=(0, 3), ylim=(0, 3.6), title="H300 wave front")
    ax.legend()
    save_figure(fig, r, "front")
    assert errs[s_best] < 0.10


def test_wall_pressures_against_table_2(run):
    case, r = run
    tu, P = filtered(r.probes)
    sensors = {name: P[name] for name in BANDS}
    walls = {name: P[f"W{name[1:]}"] for name in BANDS if f"W{name[1:]}" in P}
    if walls:
        print("wall patches (not tested): " + "; ".join(f"W{n[1:]} peak {w.max():.2f}" for n, w in walls.items()))
    out, fails = [], []
    for name, (lo, hi) in BANDS.items():
        Ps = sensors[name]
        peak = Ps.max()
        Tpk = tu[Ps.argmax()] * np.sqrt(G / H)
        out.append(f"{name} peak {peak:.2f} at T = {Tpk:.2f} (band {lo}-{hi})")
        if not lo <= peak <= hi:
            fails.append(name)
    print(f"Lobovsky H300 pressures, dp {case.physics.dp}: " + "; ".join(out))
    pl = plt()
    fig, axs = pl.subplots(4, 1, figsize=(8, 9), sharex=True)
    for ax, (name, (lo, hi)) in zip(axs, BANDS.items()):
        ax.plot(tu * np.sqrt(G / H), sensors[name], lw=0.8, label=f"riada {name}: SPH interpolation, 1 ms moving average")
        if name in walls:  # the wall patch at the same point, for comparison
            ax.plot(tu * np.sqrt(G / H), walls[name], lw=0.6, color="0.5", label=f"riada W{name[1:]}: wall patch")
        ax.axhspan(lo, hi, color="tab:red", alpha=0.15, label="Table 2 peak band (2.5-97.5 %)")
        ax.set(ylabel="P*", xlim=(2, 6))
        ax.legend(fontsize=7, loc="upper right")
    axs[-1].set_xlabel("T = t sqrt(g/H) (not aligned)")
    save_figure(fig, r, "pressures")
    assert not fails, f"peaks outside the Table 2 band: {fails}"


def test_sensor2_plateau(run):
    case, r = run
    tu, P = filtered(r.probes)
    P2 = P["S2"]
    Ta, onset = onset_aligned(tu, P2)
    m = (Ta >= 3.5) & (Ta <= 4.5)
    plateau = P2[m].mean()
    ref = shared_data("lobovsky2014_H300_sensor2_percentiles.csv")
    rm = (ref["T"] >= 3.5) & (ref["T"] <= 4.5)
    print(f"sensor 2: onset T = {onset:.2f} (experiment 2.46), plateau {plateau:.3f} "
          f"(experiment median {ref['median'][rm].mean():.3f}, band 0.49-0.71)")
    print("sensor 2 history against the experiment's 2.5-97.5 % band (not tested): "
          + "; ".join(history_in_band(Ta, P2, ref, a, b) for a, b in ((2.46, 3.5), (3.5, 4.5), (2.46, 5.5))))
    pl = plt()
    fig, ax = pl.subplots(figsize=(8, 4))
    ax.fill_between(ref["T"], ref["p2_5"], ref["p97_5"], color="0.8", label="experiment 2.5-97.5 %")
    ax.plot(ref["T"], ref["median"], "k", lw=0.8, label="experiment median")
    ax.plot(Ta, P2, lw=0.8, label=f"riada dp = {case.physics.dp}, onset aligned")
    if "W2" in P:
        W2 = P["W2"]
        print(f"sensor 2 as a wall patch (not tested): plateau {W2[m].mean():.3f}")
        ax.plot(Ta, W2, lw=0.6, color="0.5", label="riada, wall patch W2")
    ax.axvspan(3.5, 4.5, color="tab:green", alpha=0.1, label="plateau window")
    ax.set(xlabel="T (aligned on the first P* > 0.1)", ylabel="P*", xlim=(2, 6), title="sensor 2 (z = 15 mm)")
    ax.legend(fontsize=7)
    save_figure(fig, r, "sensor2")
    assert 0.49 <= plateau <= 0.71
