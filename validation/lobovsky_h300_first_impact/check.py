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
T_FIRST_IMPACT = 5.7  # the pressure checks look at T < 5.7 (t < 1 s), the first impact and its run-up
# water levels (SOURCE.md "Water levels"): onset = first h/H > 0.02 (../shared/validation/README.md §6);
# tolerances chosen before the first run, not from it
ONSET_TOL, LAYER_RMS_TOL, BORE_TOL = 0.3, 0.05, 0.3


def filtered(p):
    """Every probe of probes.csv as P* = p/(rho g H), keyed by its name (S2, W2, ...), on a 0.1 ms
    grid tu and filtered by a 1 ms moving average (the samples come every step, unevenly)."""
    p = p[p["t"] < T_FIRST_IMPACT / np.sqrt(G / H)]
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


def impulses(probes, names, window=0.04) -> str:
    """The impulse per area (Pa s) at each sensor over `window` s after its onset (first
    P* > 0.1), unfiltered, riada's against the experiment's event 5 (20 kHz): what a
    structure slower than the pulse feels, whatever the pulse's shape."""
    ev = shared_data("lobovsky2014_H300_pressure_event5.csv")
    scale = np.sqrt(H / G)  # t = T scale

    def one(t, P):
        on = t[np.argmax(P > 0.1)]
        m = (t >= on) & (t <= on + window)
        return np.trapezoid(P[m], t[m]) * RHO * G * H

    p = probes[probes["t"] < T_FIRST_IMPACT * scale]
    t = p["t"].to_numpy()
    tu = np.arange(0.0, t[-1], 2e-5)
    Te = ev["T"].to_numpy() * scale
    return "; ".join(f"{n} {one(tu, np.interp(tu, t, p[f'p_{n}']) / (RHO * G * H)):.0f} "
                     f"(experiment {one(Te, ev[f'P{n[1:]}'].to_numpy()):.0f})" for n in names)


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
    print("impulse over the 40 ms after each sensor's onset (not tested; SOURCE.md, session 14): "
          + impulses(r.probes, BANDS))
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


def onset(T, h, level=0.02):
    """The first T at which h/H exceeds `level`, linearly interpolated (nan if never)."""
    k = np.flatnonzero(h > level)
    if not len(k) or k[0] == 0:
        return float(T[k[0]]) if len(k) else float("nan")
    i = k[0]
    return float(T[i - 1] + (level - h[i - 1]) / (h[i] - h[i - 1]) * (T[i] - T[i - 1]))


def test_water_levels_against_fig16(run):
    """Lobovsky's water levels H1-H4 (Fig. 16) against riada's gauges (gauges.csv).
    H1 stands in the reservoir (no onset): its h/H on T in [0, 5.5], unaligned. H2-H4: the
    onset T (first h/H > 0.02) within ONSET_TOL of the experiment's; after aligning the
    onsets, the RMS of h/H over the thin-layer phase [onset, 5.5] under LAYER_RMS_TOL; and
    the arrival of the bore reflected from the end wall (first h/H > 0.45 after T = 5.5)
    within BORE_TOL, where the run reaches it. Both experiment series count: the distance
    is to the nearer."""
    case, r = run
    assert r.gauges is not None and len(r.gauges), "the case's gauges wrote no gauges.csv"
    T = r.gauges["t"].to_numpy() * np.sqrt(G / H)
    # the gauges read depth above the floor's surface (run.json "gauges" says where it is)
    ref = shared_data("lobovsky2014_H300_water_levels.csv")
    Tr = ref["T"].to_numpy()
    rows, fails = [], []
    pl = plt()
    fig, axs = pl.subplots(4, 1, figsize=(8, 9), sharex=True)
    for ax, name in zip(axs, ("H1", "H2", "H3", "H4")):
        h = r.gauges[f"h_{name}"].to_numpy() / H
        series = {c: ref[c].to_numpy() for c in ref.columns if c.startswith(name + "_")}
        for c, v in series.items():
            ax.plot(Tr, v, color="0.5", lw=0.7, label=f"experiment {c[len(name) + 1:]}")
        ax.plot(T, h, lw=1.0, label=f"riada dp = {case.physics.dp}")
        ax.set(ylabel=f"{name}: h/H", ylim=(0, 1.05))
        if name == "H1":
            m = Tr <= min(5.5, T[-1])
            rms = min(np.sqrt(np.mean((np.interp(Tr[m], T, h) - v[m]) ** 2)) for v in series.values())
            rows.append(f"H1 RMS {rms:.3f} on T 0-5.5")
            fails += [f"H1 RMS {rms:.3f}"] if rms > LAYER_RMS_TOL else []
            ax.legend(fontsize=7, loc="upper right")
            continue
        on = onset(T, h)
        on_ref = {c: onset(Tr, v) for c, v in series.items()}
        d_on = min((on - o for o in on_ref.values()), key=abs)
        # the thin layer after the onset, each series aligned on its own onset
        rms = min(np.sqrt(np.mean((np.interp(Tr[(Tr >= o) & (Tr <= 5.5)] - o + on, T, h)
                                   - v[(Tr >= o) & (Tr <= 5.5)]) ** 2)) for (c, v), o in zip(series.items(), on_ref.values()))
        bore = onset(T[T > 5.5], h[T > 5.5], 0.45) if T[-1] > 5.5 else float("nan")
        late = T > 5.5  # the same, but held for 0.1 in T (a jet passing over the gauge is not the bore; not tested)
        held = [T[late][i] for i in range(late.sum()) if np.all(h[late][(T[late] >= T[late][i])
                                                                       & (T[late] <= T[late][i] + 0.1)] > 0.45)]
        bore_ref = {c: onset(Tr[Tr > 5.5], v[Tr > 5.5], 0.45) for c, v in series.items()}
        d_bore = min((bore - b for b in bore_ref.values()), key=abs)
        rows.append(f"{name} onset {on:.2f} (experiment {'/'.join(f'{o:.2f}' for o in on_ref.values())}), "
                    f"layer RMS {rms:.3f}, bore {bore:.2f} (experiment {'/'.join(f'{b:.2f}' for b in bore_ref.values())}; "
                    f"held 0.1: {held[0] if held else float('nan'):.2f})")
        if not abs(d_on) <= ONSET_TOL:
            fails.append(f"{name} onset off by {d_on:+.2f}")
        if not rms <= LAYER_RMS_TOL:
            fails.append(f"{name} layer RMS {rms:.3f}")
        if T[-1] > max(bore_ref.values()) + BORE_TOL and not abs(d_bore) <= BORE_TOL:
            fails.append(f"{name} bore off by {d_bore:+.2f}")
        ax.axvline(on, color="tab:blue", ls=":", lw=0.7)
        ax.legend(fontsize=7, loc="upper left")
    axs[-1].set(xlabel="T = t sqrt(g/H) (not aligned)", xlim=(0, max(T[-1], 6)))
    fig.suptitle(f"Lobovsky H300 water levels (Fig. 16) and riada's gauges, dp = {case.physics.dp}")
    save_figure(fig, r, "water_levels")
    print(f"Lobovsky H300 water levels, dp {case.physics.dp}: " + "; ".join(rows))
    assert not fails, f"water levels outside the tolerances (SOURCE.md): {fails}"
