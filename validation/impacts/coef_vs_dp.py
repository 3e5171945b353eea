"""The calibrated U_corr coefficient against dp: the paper's (Table 3) beside riada's kinds.

Issue 24's figure. Left: each coefficient as calibrated (log scale; the paper's in its own units);
right: the same divided by its value at dp = 0.02 m, which is what compares across kinds and units
(the paper's H30 falls 44x from dp 0.02 to 0.005, 7.1x to 0.01).

- the paper: paper_table3.csv (one hand-bisected run per cell);
- riada's paper and energy kinds on the paper preset: coefficients.csv (paper preset + alpha_vor,
  Lennard-Jones walls, closed tank; a single run per trial, the bar down to the largest tried value
  that fell short), faded;
- riada's loss, energy and paper kinds by ensemble: ensemble.csv, setting `riada` (the riada preset). Per (H, dp) the
  calibrated value is the smallest tried coefficient whose ensemble median reached the physical
  count (7 for H30, 9 for H60); the bar goes down to the largest tried value below it whose median
  fell short (the bracket), and a marker is hollow where no value above 0 below it was tried at that dp;
  stars (same colour): the coefficient where the ensemble's median peak load of the target impact
  crosses the count's threshold (margin.py), a calibration finer than the bracket.

    python validation/impacts/coef_vs_dp.py [OUT.png]   (default: calibration/coef_vs_dp.png)

It prints the brackets and crossings it drew, and writes them beside the figure (OUT.csv: the table of
ensemble-calibrated coefficients, every kind, with brackets and spreads)."""

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from margin import crossings, ensemble_brackets
from margin import table as margin_table  # coef_vs_dp.py is run as a script only

HERE = Path(__file__).resolve().parent
CSV_HEADER = """\
# Written by coef_vs_dp.py from ensemble.csv and the saved members (margin.py); do not edit by hand.
# The riada preset's U_corr coefficients by ensemble (issue 24), per kind and case: bracket_lo < C <= bracket_hi,
# where bracket_hi is the smallest tried coefficient whose members' median count reached the physical model's
# (7 for H30, 9 for H60) and bracket_lo the largest tried below it whose median fell short (empty: none tried
# above 0; 0: the uncorrected run fell short); counts_at_hi: the members' counts at bracket_hi (their spread);
# medians_exactly_target: every tried coefficient whose median is the target exactly. C_star: where the members'
# median peak load of the target impact crosses 2 F_rest (linear between the two tried values in between, with
# their medians; members' margins: each member's peak load / F_rest at those two values), a calibration finer than
# the bracket; empty where no two tried values bracket it.
"""


def single_run_rows() -> pd.DataFrame:
    table = pd.read_csv(HERE / "coefficients.csv", comment="#")
    return table[table["tank"] == "closed"]


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "calibration" / "coef_vs_dp.png"
    paper = pd.read_csv(HERE / "paper_table3.csv", comment="#")
    riada = single_run_rows()
    fig, ax = plt.subplots(1, 2, figsize=(14, 7))
    style = {30: "-", 60: "--"}

    def draw(g, label, color, marker, hollow=None, shift=0.0):
        g = g.sort_values("dp")
        x = g["dp"] + shift
        ref = g[np.isclose(g["dp"], 0.02)]["coef"]
        for a, scale in ((ax[0], 1.0), (ax[1], float(ref.iloc[0]) if len(ref) else np.nan)):
            y = g["coef"] / scale
            lo = (g["coef"] - g["lo"].fillna(g["coef"])) / scale if "lo" in g else 0 * y
            a.errorbar(x, y, yerr=[lo, 0 * y], fmt=marker + style[int(g["H"].iloc[0])], color=color,
                       capsize=3, label=label)
            if hollow is not None:
                a.plot(x[hollow], y[hollow], marker, mfc="white", color=color, zorder=5)

    for H, g in paper.groupby("H"):
        draw(g, f"paper Table 3, H{H} (its units)", "black", "D")
    colors = {"loss": "tab:blue", "energy": "tab:red", "paper": "tab:green"}
    faded = {"energy": "lightsalmon", "paper": "yellowgreen"}
    for (H, kind), g in riada.groupby(["H", "kind"]):
        draw(g, f"riada {kind}, H{H}, paper preset + LJ walls (single runs)", faded[kind], "o",
             hollow=(g["exact"] != "yes"))
    ens = pd.read_csv(HERE / "ensemble.csv", comment="#")
    mt = margin_table()
    brackets, stars = {}, {}
    for kind, color in colors.items():
        b = ensemble_brackets(ens, kind)
        brackets[kind] = b
        for H, g in (b.assign(lo=b["lo"].where(b["lo"] > 0)).groupby("H") if len(b) else []):  # a bracket down to 0: no bar (log)
            draw(g, f"riada {kind}, H{H}, riada preset (ensemble median; bar: bracket)", color, "s",
                 hollow=g["lo"].isna(), shift=0.0002 * (H == 60))  # H60 shifted right a little: it may lie on H30
        stars[kind] = crossings(mt, kind)
        for H, g in stars[kind].dropna(subset=["C_star"]).rename(columns={"C_star": "coef"}).groupby("H"):
            draw(g, f"riada {kind}, H{H}, riada preset: where the peak load crosses 2 F_rest (margin.py)",
                 color, "*")
    ax[0].set(xlabel="dp (m)", ylabel="calibrated coefficient", yscale="log",
              title="calibrated coefficient (H30 solid, H60 dashed)")
    ax[1].set(xlabel="dp (m)", ylabel="coefficient / its value at dp 0.02", yscale="log",
              title="relative to dp 0.02: the paper's falls 44x (H30) and 41x (H60)")
    ax[1].axhspan(1 / 1.5, 1.5, color="tab:blue", alpha=0.08, lw=0)
    ax[1].annotate("issue 24 goal: within 1.5x", (0.0085, 1.3), fontsize=8, color="tab:blue")
    for a in ax:
        a.grid(alpha=0.3, which="both")
        a.invert_xaxis()  # finer to the right, as refinement goes
    fig.legend(*ax[0].get_legend_handles_labels(), fontsize=7.5, loc="lower center", ncol=3, frameon=False)
    fig.text(0.5, 0.005, "hollow marker: no tried value above 0 fell short below it (for the ensembles: the bracket "
             "reaches down to the uncorrected run), so it is an upper bound only", ha="center", fontsize=7.5)
    fig.tight_layout(rect=(0, 0.2, 1, 1))
    fig.savefig(out, dpi=110)
    table = pd.concat([brackets[k].assign(kind=k).merge(stars[k], how="outer",
                                                          on=["kind", "H", "dp"]) for k in colors if len(brackets[k])])
    table = table[["kind", "H", "dp", "lo", "coef", "members", "counts", "exact", "C_star", "between", "members' margins"]]
    table = table.rename(columns={"lo": "bracket_lo", "coef": "bracket_hi", "counts": "counts_at_hi",
                                  "exact": "medians_exactly_target"})
    with open(out.with_suffix(".csv"), "w") as f:
        f.write(CSV_HEADER)
        table.to_csv(f, index=False, float_format="%.4g")
    with pd.option_context("display.width", 250, "display.max_colwidth", 60):
        print(table.to_string(index=False))
    print(f"wrote {out.with_suffix('.csv')}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
