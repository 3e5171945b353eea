"""Issue 24, item 3: the energy path of the corrected runs, not only their count.

E(t) / E_pi of the loss kind's members (riada preset, C_L as ensemble.csv's calibrated row; the other
C_L tried are in the printed table only) at every dp run, beside the uncorrected runs of the same preset at each dp, for H30 and H60; and the first three
impact times of each against the experiment's first-impact onset (H30 only: Lobovsky et al. 2014's
sensor-1 onset T = 2.44, t = T sqrt(H / g) = 0.427 s, ../shared/validation/README.md item 5; the
physical model's later impact times are not in the paper, which gives the counts only).

Reads the saved evidence only (validation/impacts/calibration/h<H>_dp<dp>_riada_xcont*/ for the loss kind and
the uncorrected runs, h<H>_dp<dp>_riada_energy/ and _paper/ for the other two kinds, written by save_runs.py):
each member's *_timeseries.csv and *_run.json. The figure shows the loss kind; the table every kind.

    python validation/impacts/energy_path.py [OUT.png]   (default: calibration/energy_path.png)

It prints, per (H, dp, kind, coefficient), the members' E / E_pi at 1, 2, 4, 6, 8 and 10 s (min-max) and the
medians of their first three impact times."""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from riada.post.dam_break import rest_load, wall_impacts

HERE = Path(__file__).resolve().parent
CAL = HERE / "calibration"
T_ROWS = [1, 2, 4, 6, 8, 10]
FIRST_IMPACT_EXPERIMENT = {30: 2.44 * np.sqrt(0.3 / 9.81)}  # s; sensor-1 onset (shared README item 5)
# member files: h<H>_dp<dp>_<C|E|P><coef>_s<seed> (loss, energy, paper kind) or h<H>_dp<dp>_unc_xcont
NAME = re.compile(r"h(?P<H>\d+)_dp(?P<dp>[\d.]+)_(?:[CEP](?P<coef>[\d.]+)|unc_xcont)(?:_s(?P<seed>\d+))?_timeseries\.csv$")
FOLDERS = ("h*_dp*_riada_xcont*", "h*_dp*_riada_energy", "h*_dp*_riada_paper")  # the riada preset's members


def members() -> pd.DataFrame:
    """Every saved riada-preset member: H, dp, kind ("none" uncorrected), coef (0 uncorrected), seed, time
    series, impacts."""
    rows = []
    for folder in sorted(f for pattern in FOLDERS for f in CAL.glob(pattern)):
        if "kgc" in folder.name:  # the kernel-correction runs are another setting
            continue
        for ts_path in sorted(folder.glob("*_timeseries.csv")):
            m = NAME.match(ts_path.name)
            if not m:
                continue
            info = json.loads(ts_path.with_name(ts_path.name.replace("_timeseries.csv", "_run.json")).read_text())
            ts = pd.read_csv(ts_path)
            tank = next(w for w in info["walls"] if w["kind"] == "tank")
            lo, hi = np.asarray(tank["lo"]), np.asarray(tank["hi"])
            dp = float(info["physics"]["dp"])
            F_rest = rest_load(info["particles"]["fluid"] * dp**3, hi[0] - lo[0], hi[1] - lo[1], 1000.0, 9.81)
            corr = info["physics"].get("correction") or {}
            kind = corr.get("kind", "none") if float(corr.get("coef", 0.0)) else "none"
            rows.append({"H": int(m["H"]), "dp": dp, "kind": kind, "coef": float(m["coef"] or 0.0), "seed": int(m["seed"] or 0),
                         "status": info["status"], "ts": ts, "F_rest": F_rest, "impacts": wall_impacts(ts, F_rest).times})
    return pd.DataFrame(rows)


def energy_at(ts: pd.DataFrame, t: float) -> float:
    return float(np.interp(t, ts["t"], ts["e_total"]) / ts["e_total"].iloc[0])


def summary(df: pd.DataFrame) -> pd.DataFrame:
    out = []
    for (H, dp, kind, coef), g in df.groupby(["H", "dp", "kind", "coef"]):
        e = np.array([[energy_at(ts, t) for t in T_ROWS] for ts in g["ts"]])
        first3 = [np.median([imp[k] for imp in g["impacts"] if len(imp) > k]) for k in range(3)]
        out.append({"H": H, "dp": dp, "kind": kind, "coef": coef, "members": len(g), "counts": " ".join(str(len(i)) for i in g["impacts"]),
                    **{f"E({t})": f"{lo:.2f}-{hi:.2f}" if f"{lo:.2f}" != f"{hi:.2f}" else f"{lo:.2f}"
                       for t, lo, hi in zip(T_ROWS, e.min(0), e.max(0))},
                    "impacts 1-3 (s)": " ".join(f"{x:.2f}" for x in first3)})
    return pd.DataFrame(out)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else CAL / "energy_path.png"
    df = members()
    ens = pd.read_csv(HERE / "ensemble.csv", comment="#")
    cal = ens[(ens["kind"] == "loss") & (ens["setting"] == "riada") & (ens["role"] == "calibrated")]["coef"]
    C_L = float(cal.iloc[0])
    shown = df[(df["kind"] == "none") | ((df["kind"] == "loss") & np.isclose(df["coef"], C_L))]  # the other C_L: in the table only
    fig, ax = plt.subplots(1, 2, figsize=(14, 5.5), sharey=True)
    colors = {0.02: "tab:blue", 0.015: "tab:orange", 0.01: "tab:green", 0.005: "tab:purple"}
    for a, H in zip(ax, (30, 60)):
        for (dp, coef), g in shown[shown["H"] == H].groupby(["dp", "coef"]):
            for k, ts in enumerate(g["ts"]):
                label = (f"dp {dp:g}, " + (f"C_L {coef:g}" if coef else "uncorrected") + f" ({len(g)})") if k == 0 else None
                a.plot(ts["t"], ts["e_total"] / ts["e_total"].iloc[0], color=colors.get(dp, "grey"),
                       ls="-" if coef else "--", lw=0.8, alpha=0.8, label=label)
        if H in FIRST_IMPACT_EXPERIMENT:
            a.axvline(FIRST_IMPACT_EXPERIMENT[H], color="black", lw=0.7, ls=":")
            a.annotate("experiment's first impact", (FIRST_IMPACT_EXPERIMENT[H], 0.32), rotation=90, fontsize=7,
                       xytext=(3, 0), textcoords="offset points")
        a.set(xlabel="t (s)", title=f"H{H}: fluid E_kin + E_pot (solid: loss kind C_L {C_L:g}; dashed: uncorrected)")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_ylabel("E / E_pi")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(summary(df).to_string(index=False))
    for H, t in FIRST_IMPACT_EXPERIMENT.items():
        print(f"experiment H{H}: first impact (sensor-1 onset) {t:.3f} s")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
