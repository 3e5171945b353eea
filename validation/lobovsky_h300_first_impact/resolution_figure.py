"""The H300 sensors at several particle sizes (or settings) against the experiment, in one
figure: each run's four sensors filtered and onset-aligned as check.py does them, the
Table 2 peak bands, and for sensor 2 the experiment's 2.5-97.5 % history (SOURCE.md,
session 10).

    python validation/lobovsky_h300_first_impact/resolution_figure.py OUT.png RUN_DIR[=LABEL]...

RUN_DIR is a run of this case (e.g. validation/_runs/lobovsky_h300_dp0.005_set...); the
label defaults to its dp and cs_factor."""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

import riada  # noqa: E402
from _common import plt, shared_data  # noqa: E402
from check import BANDS, filtered, onset_aligned  # noqa: E402


def main(out: str, runs: list[str]) -> None:
    pl = plt()
    fig, axs = pl.subplots(4, 1, figsize=(8, 10), sharex=True)
    ref = shared_data("lobovsky2014_H300_sensor2_percentiles.csv")
    axs[1].fill_between(ref["T"], ref["p2_5"], ref["p97_5"], color="0.8", label="experiment 2.5-97.5 %")
    for arg in runs:
        path, _, label = arg.partition("=")
        r = riada.read_run(path)
        ph = r.case["physics"]
        tu, P = filtered(r.probes)
        T = onset_aligned(tu, P["S2"])[0]
        for ax, name in zip(axs, BANDS):
            ax.plot(T, P[name], lw=0.7, label=label or f"dp {ph['dp']:g}, cs {ph['cs_factor']:g} max|v|")
    for ax, (name, (lo, hi)) in zip(axs, BANDS.items()):
        ax.axhspan(lo, hi, color="tab:red", alpha=0.15, label="Table 2 peak band")
        ax.set(ylabel=f"{name} P*", xlim=(2.2, 5.8), ylim=(-0.2, max(2.5, 1.2 * hi)))
        ax.legend(fontsize=7, loc="upper right")
    axs[-1].set_xlabel("T = t sqrt(g/H), aligned on sensor 2's onset (2.46)")
    axs[0].set_title("Lobovsky H300: sensors 1-4, 1 ms moving average (y clipped; peaks in SOURCE.md)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
