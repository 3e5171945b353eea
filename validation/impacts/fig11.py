"""The paper's Fig. 11 from the saved calibrations: the calibrated U_corr coefficient
against dp (each kind, H30 and H60; the bar reaches down to the largest tried value
below the target) and the energy that coefficient injects in the run, Delta E(T) / E_pi;
and, from ensemble.csv, the ensembles' median impact count against the coefficient for each
case (the loss kind, one coefficient for every dp: docs/theory/ucorr.md), with the members'
spread as a bar and the physical counts 7 (H30) and 9 (H60) as lines.

    python validation/impacts/fig11.py [OUT.png]       (default: calibration/fig11.png)

Reads coefficients.csv and calibration/h<H>_dp<dp>_<kind>[_closed]/coef_<coef>_timeseries.csv
(save_runs.py wrote them; `_closed` for the rows run in the closed tank of session 6,
docs/theory/geometry.md); E_pi is the total energy at release (the first row)."""

import sys
from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent


def calibrated_rows() -> pd.DataFrame:
    table = pd.read_csv(HERE / "coefficients.csv", comment="#")
    out = []
    for r in table.to_dict("records"):
        folder = f"h{r['H']}_dp{r['dp']:g}_{r['kind']}" + ("_closed" if r["tank"] == "closed" else "")
        ts_path = HERE / "calibration" / folder / f"coef_{r['coef']:g}_timeseries.csv"
        dE = E_pi = T = float("nan")
        if ts_path.exists():
            ts = pd.read_csv(ts_path)
            E_pi, dE, T = float(ts["e_total"].iloc[0]), float(ts["e_injected"].iloc[-1]), float(ts["t"].iloc[-1])
        out.append({**r, "E_pi": E_pi, "dE_T": dE, "T": T, "dE_over_Epi": dE / E_pi})
    return pd.DataFrame(out)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "calibration" / "fig11.png"
    df = calibrated_rows()
    fig, ax = plt.subplots(1, 3, figsize=(16, 7.5))
    for (H, kind, tank), g in df.groupby(["H", "kind", "tank"]):
        g = g.sort_values("dp")
        line = ax[0].errorbar(g["dp"], g["coef"], yerr=[g["coef"] - g["lo"], 0 * g["coef"]], fmt="o-", capsize=3,
                              label=f"H{H}, {kind}, {tank}, C_cv 1.5")
        col = line[0].get_color()
        ax[1].plot(g["dp"], g["dE_over_Epi"], "o-", color=col, label=f"H{H}, {kind}, {tank}")
        for _, r in g.iterrows():
            if r["exact"] != "yes":  # no finished run gave the target: hollow marker
                for a, y in ((ax[0], r["coef"]), (ax[1], r["dE_over_Epi"])):
                    a.plot(r["dp"], y, "o", mfc="white", color=col, zorder=5)
            if r["T"] < 9.99:  # the run left the tank early: Delta E only up to then
                ax[1].annotate(f"to {r['T']:.1f} s", (r["dp"], r["dE_over_Epi"]), fontsize=7,
                               textcoords="offset points", xytext=(4, 4))
    ax[0].set(xlabel="dp (m)", ylabel="calibrated coefficient", yscale="log",
              title="coefficient against dp (Fig. 11b; hollow: target jumped over)")
    ax[1].set(xlabel="dp (m)", ylabel="Delta E(T) / E_pi", title="injected energy at that coefficient (Fig. 11a)")
    ax[1].set_ylim(bottom=0)
    ens = pd.read_csv(HERE / "ensemble.csv", comment="#")
    target = {30: 7, 60: 9}
    for (H, kind, setting), g in ens.groupby(["H", "kind", "setting"]):  # the coefficients whose median hit the target
        hit = g[g["median"] == g["H"].map(target)].groupby("dp")["coef"].agg(["min", "max"]).reset_index()
        if len(hit):
            ax[0].errorbar(hit["dp"], hit["min"], yerr=[0 * hit["min"], hit["max"] - hit["min"]], fmt="s--", capsize=3,
                           label=f"H{H}, {kind}, by ensemble, {setting} (bar: all that hit)")
    ens = ens[ens["median"].notna()]  # an ensemble whose members all failed has no count
    for (H, dp, kind, setting), g in ens.groupby(["H", "dp", "kind", "setting"]):
        g = g.sort_values("coef")
        counts = [[int(c) for c in str(s).split() if c != "x"] for s in g["counts"]]
        lo = [m - min(c) for m, c in zip(g["median"], counts)]
        hi = [max(c) - m for m, c in zip(g["median"], counts)]
        ax[2].errorbar(g["coef"], g["median"], yerr=[lo, hi], fmt="s-", capsize=3,
                       label=f"H{H}, dp {dp:g}, {kind}, {setting} ({int(g['members'].max())} members)")
    for H, n in ((30, 7), (60, 9)):
        ax[2].axhline(n, color="grey", lw=0.8, ls=":")
        ax[2].annotate(f"physical model H{H}", (ax[2].get_xlim()[0], n), fontsize=7, xytext=(2, 2),
                       textcoords="offset points")
    ax[2].set(xlabel="coefficient", ylabel="median impacts in 10 s", title="ensembles (ensemble.csv; bar: members' range)")
    for a in ax:
        a.grid(alpha=0.3, which="both")
        # below the axes: the ensemble panel has a line per (H, dp, setting), which hid the data
        a.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(df[["H", "dp", "kind", "tank", "coef", "lo", "exact", "T", "dE_over_Epi"]].to_string(index=False))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
