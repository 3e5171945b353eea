"""How close the target impact came: a continuous calibration of each U_corr kind (issue 24).

The impact count is a step function of C_L: the N-th impact (N = 7 for H30, 9 for H60) counts when
the smoothed end-wall load passes 2 F_rest (riada.post.dam_break), and near a bracket's edge it
peaks within a few per cent of that. The margin of a run is the largest smoothed load on either
end wall, over F_rest, after the (N-1)-th impact's start plus the rule's min_gap (0.5 s) to the end
of the run: >= 2 where the N-th impact came. Its median over an ensemble moves smoothly with C_L,
so the coefficient at which it crosses 2 (linear between the two tried values around it) is a
calibration finer than the bracket of counts.

Reads the saved riada-preset members (energy_path.members(): calibration/h<H>_dp<dp>_riada_xcont*/ for the
loss kind, _riada_energy/ and _riada_paper/ for the others; the uncorrected members count as coefficient 0 of
every kind).

    python validation/impacts/margin.py

prints per (kind, H, dp, coefficient) the members' margins and their median, and per (kind, H, dp) the crossing.
ensemble_brackets() gives the bracket of counts from ensemble.csv (coef_vs_dp.py, check.py)."""

import inspect

import numpy as np
import pandas as pd

try:  # a script in this folder, or impacts.margin under pytest (check.py)
    from .energy_path import members
except ImportError:
    from energy_path import members
from riada.post.dam_break import smooth, wall_impacts

TARGET = {30: 7, 60: 9}
_RULE = inspect.signature(wall_impacts).parameters  # the count's own defaults, so that the two cannot drift apart
HIGH, MIN_GAP, WINDOW = (_RULE[k].default for k in ("high", "min_gap", "window"))


def ensemble_brackets(ens: pd.DataFrame, kind: str = "loss", setting: str = "riada") -> pd.DataFrame:
    """Per (H, dp): the smallest coefficient whose median reached the target (`coef`), the largest
    tried below it whose median fell short (`lo`, NaN if none), the members' counts at `coef`, and
    every tried coefficient whose median equals the target exactly (`exact`). The uncorrected rows
    (coefficient 0, filed under the loss kind) are coefficient 0 of every kind: the same runs."""
    g = ens[((ens["kind"] == kind) | (ens["coef"] == 0)) & (ens["setting"] == setting) & ens["median"].notna()]
    out = []
    for (H, dp), rows in g.groupby(["H", "dp"]):
        rows = rows.sort_values("coef")
        reached = rows[rows["median"] >= TARGET[H]]
        if not len(reached):
            continue
        hi = reached.iloc[0]
        short = rows[(rows["coef"] < hi["coef"]) & (rows["median"] < TARGET[H])]
        out.append({"H": H, "dp": dp, "coef": float(hi["coef"]), "lo": float(short["coef"].max()) if len(short) else np.nan,
                    "counts": hi["counts"], "members": int(hi["members"]),
                    "exact": " ".join(f"{c:g}" for c in rows[rows["median"] == TARGET[H]]["coef"])})
    return pd.DataFrame(out)


def margin(ts: pd.DataFrame, F_rest: float, impacts: list[float], n: int) -> float:
    """Largest smoothed end-wall load / F_rest after the (n-1)-th impact start + MIN_GAP."""
    if len(impacts) < n - 1:
        return float("nan")  # not even n-1 impacts: the margin of the n-th is undefined
    t = ts["t"].to_numpy(float)
    after = t > impacts[n - 2] + MIN_GAP
    loads = [smooth(t, ts[c], WINDOW)[after] for c in ("F_xlo", "F_xhi")]
    return float(max(x.max() for x in loads) / F_rest) if after.any() else float("nan")


def table() -> pd.DataFrame:
    df = members()
    out = []
    for (kind, H, dp, coef), g in df.groupby(["kind", "H", "dp", "coef"]):
        m = [margin(r.ts, r.F_rest, r.impacts, TARGET[H]) for r in g.itertuples()]
        out.append({"kind": kind, "H": H, "dp": dp, "coef": coef, "members": len(m), "margins": " ".join(f"{x:.2f}" for x in m),
                    "median": float(np.nanmedian(m)) if np.isfinite(m).any() else np.nan})
    return pd.DataFrame(out)


def crossings(t: pd.DataFrame, kind: str = "loss") -> pd.DataFrame:
    """Per (H, dp): the coefficient of `kind` where the median margin crosses HIGH, linear between the
    tried values around it (the uncorrected members are its coefficient 0)."""
    out = []
    t = t[t["kind"].isin([kind, "none"])]
    for (H, dp), g in t.dropna(subset=["median"]).groupby(["H", "dp"]):
        g = g.sort_values("coef")
        c, m = g["coef"].to_numpy(), g["median"].to_numpy()
        k = np.flatnonzero((m[:-1] < HIGH) & (m[1:] >= HIGH))
        if len(k):
            i = k[0]
            spread = g["margins"].to_numpy()
            out.append({"kind": kind, "H": H, "dp": dp, "C_star": c[i] + (HIGH - m[i]) * (c[i + 1] - c[i]) / (m[i + 1] - m[i]),
                        "between": f"{c[i]:g} ({m[i]:.2f}) and {c[i + 1]:g} ({m[i + 1]:.2f})",
                        "members' margins": f"{spread[i]} | {spread[i + 1]}"})
        else:
            out.append({"kind": kind, "H": H, "dp": dp, "C_star": np.nan,
                        "between": "not bracketed: " + " ".join(f"{a:g} ({b:.2f})" for a, b in zip(c, m))})
    return pd.DataFrame(out, columns=["kind", "H", "dp", "C_star", "between", "members' margins"])


if __name__ == "__main__":
    t = table()
    with pd.option_context("display.width", 200, "display.max_colwidth", 60):
        print(t.to_string(index=False))
        print(pd.concat([crossings(t, k) for k in ("loss", "energy", "paper")]).to_string(index=False))
