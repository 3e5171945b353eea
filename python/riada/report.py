"""`riada report RUN_DIR...`: a Markdown page with PNG figures for one or several runs
(issue 4): the paper's Tables 2-4 (particles, compute time, interactions per second,
coefficients, energies, impacts) and Figures 4-5 (vorticity, and times dp), 9-10
(E(t), Delta E(t)), 11 (Delta E / E_pi and the coefficient against dp), end-wall
loads with the counted impacts, and the pressure probes (against the Lobovsky H300
Table 2 bands when the probes are named S1-S4 and H = 0.3 m)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np

from .io import read_run
from .pictures import FIELDS, RunPictures, lobovsky_front
from .post import energy_budget, run_impacts

LOBOVSKY_BANDS = {"S1": (2.56, 4.46), "S2": (1.82, 2.16), "S3": (1.36, 1.69), "S4": (0.82, 1.24)}


def _label(r) -> str:
    p = r.case.get("physics", {})
    c = p.get("correction", {})
    corr = "" if c.get("kind", "none") == "none" else f", U_corr {c['kind']} {c.get('coef', 0):g}"
    return f"{r.case.get('name', r.path.name)} ({p.get('viscosity', 'constant')}{corr})"


def _row(r) -> dict:
    p = r.case.get("physics", {})
    c = p.get("correction", {})
    ts = r.timeseries
    nan = float("nan")
    b = energy_budget(ts) if _has_rows(r) else SimpleNamespace(E0=nan, E_end=nan, E_integral=nan, dE_end=nan,
                                                                 dE_integral=nan)
    try:
        im = run_impacts(r) if _has_rows(r) else None
        impacts, itimes = (im.count, ", ".join(f"{t:.2f}" for t in im.times)) if im else (None, "")
    except ValueError:  # no tank or no wall loads in this run
        im, impacts, itimes = None, None, ""
    info = r.info
    steps = info.get("steps", 0)
    pairs = info.get("pairs_mean")
    wall = info.get("wall_s", float("nan"))
    return {
        "run": r.path.name, "label": _label(r), "dp": p.get("dp"), "fluid": info["particles"]["fluid"],
        "boundary": info["particles"]["boundary"], "t": info.get("t"), "steps": steps, "wall_s": wall,
        "interactions_per_s": (3 * steps * pairs / wall) if pairs and wall else None,
        "threads": info.get("threads"), "viscosity": p.get("viscosity", "constant"),
        "kind": c.get("kind", "none"), "coef": c.get("coef", 0.0), "E_pi": b.E0, "E_end": b.E_end,
        "E_int": b.E_integral, "dE_end": b.dE_end, "dE_int": b.dE_integral, "impacts": impacts,
        "impact_times": itimes, "status": info.get("status"), "_impacts": im,
        "crossed": info.get("leaks", {}).get("crossed_ever"), "behind": info.get("leaks", {}).get("behind_wall"),
        "out": info.get("leaks", {}).get("out"),
    }


def _table(rows: list[dict], cols: list[tuple[str, str, str]]) -> str:
    head = "| " + " | ".join(c[1] for c in cols) + " |"
    sep = "|" + "---|" * len(cols)
    body = []
    for r in rows:
        cells = []
        for key, _, fmt in cols:
            v = r.get(key)
            cells.append("—" if v is None or v == "" else (format(v, fmt) if fmt else str(v)))
        body.append("| " + " | ".join(cells) + " |")
    return "\n".join([head, sep, *body])


def write_report(run_dirs: list[str | Path], out: str | Path, times: list[float] | None = None,
                 field: str = "velocity", view: str = "projected") -> Path:
    """Write out/report.md and its figures; returns the page's path. `times`: the
    snapshot panels' times (default four spread over each run), `field` and `view`
    what they show (riada.pictures)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    every = [read_run(d) for d in run_dirs]
    rows = [_row(r) for r in every]
    runs = [r for r in every if _has_rows(r)]  # the figures: runs with a time series
    empty = [r for r in every if not _has_rows(r)]
    figs: list[tuple[str, str]] = []

    def save(fig, name, caption):
        if fig.get_layout_engine() is None:
            fig.tight_layout()
        fig.savefig(out / name, dpi=110, bbox_inches="tight", pad_inches=0.1)  # no label cut at the edge
        plt.close(fig)
        figs.append((name, caption))

    # Fig. 9 / 10: energy and injected energy
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    for r in runs:
        ts = r.timeseries
        ax[0].plot(ts["t"], ts["e_total"], label=_label(r), lw=1)
        if "e_injected" in ts:
            line, = ax[1].plot(ts["t"], ts["e_injected"], lw=1)
            if "e_withheld" in ts and ts["e_withheld"].max() > 0:  # what the bound E <= E0 kept back
                ax[1].plot(ts["t"], ts["e_withheld"], lw=1, ls="--", color=line.get_color())
    ax[0].set(xlabel="t (s)", ylabel="E_kin + E_pot (J)", title="total energy of the fluid (paper Fig. 9)")
    ax[1].set(xlabel="t (s)", ylabel="Delta E (J)", title="energy injected by U_corr (paper Fig. 10; dashed: kept back by the bound)")
    ax[0].legend(fontsize=7)
    save(fig, "energy.png", "Total energy E(t) and the injected energy Delta E(t).")

    # snapshots: a strip of side views per run (riada/pictures.py)
    for r in every:
        if not r.frames:
            continue
        fig = snapshot_strip(r, times, field, view, plt)
        save(fig, f"snapshots_{r.path.name}.png", f"Side views of {r.path.name} ({view} view, coloured by {field}); "
             "walls grey" + ("; dashed red: the experiment's front (Lobovsky et al. 2014 Fig. 12)"
                             if lobovsky_front(r.case, r.times[-1] / 2) is not None else "") + ".")

    # the time step: the mean since the previous row (the last step is often cut short
    # to land on the output time, and alone reads like a collapse)
    fig, ax = plt.subplots(figsize=(12, 3.2))
    for r in runs:
        ts = r.timeseries
        col = "dt_mean" if "dt_mean" in ts else "dt"
        l, = ax.plot(ts["t"], ts[col], lw=1, label=_label(r))
        ax.plot(ts["t"], ts["dt"], lw=0.5, ls=":", color=l.get_color())
    ax.set(xlabel="t (s)", ylabel="dt (s)", yscale="log",
           title="time step: mean since the previous row (solid), last step before the row (dotted)")
    ax.legend(fontsize=7)
    save(fig, "time_step.png", "The time step: the mean step between time-series rows (solid) and the last step "
         "before each row (dotted: often cut short to land on the output time).")

    # Figs. 4-5: vorticity
    if any(ts_has(r, "vort_max") and r.timeseries["vort_max"].max() > 0 for r in runs):
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
        for r in runs:
            ts = r.timeseries
            if not ts_has(r, "vort_max") or ts["vort_max"].max() <= 0:
                continue
            l, = ax[0].plot(ts["t"], ts["vort_max"], lw=0.8, label=_label(r))
            ax[0].plot(ts["t"], ts["vort_mean"], lw=1.2, color=l.get_color(), ls="--")
            ax[1].plot(ts["t"], ts["vort_max_dp"], lw=0.8, color=l.get_color())
            ax[1].plot(ts["t"], ts["vort_mean_dp"], lw=1.2, color=l.get_color(), ls="--")
        ax[0].set(xlabel="t (s)", ylabel="vorticity (1/s)", title="max (solid) and mean (dashed) vorticity (Fig. 4)")
        ax[1].set(xlabel="t (s)", ylabel="vorticity x dp (m/s)", title="the same times dp (Fig. 5)")
        ax[0].legend(fontsize=7)
        save(fig, "vorticity.png", "Vorticity of the fluid particles (alpha_vor runs), and the same times dp.")

    # open boundaries: the discharge through each, and the fluid's mass in the domain
    opened = [r for r in every if _has_rows(r) and ts_has(r, "m_fluid")]
    if opened:
        fig, ax = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
        for r in opened:
            ts = r.timeseries
            rho0 = float(r.case.get("physics", {}).get("rho0", 1000.0))
            for c in [c for c in ts.columns if c.startswith("Q_")]:
                # 1 s running mean: a column of buffer particles crosses at once, so the raw rows are spiky
                step = float(np.median(np.diff(ts["t"]))) if len(ts) > 1 else 1.0
                win = max(1, int(round(1.0 / step))) if step > 0 else 1
                ax[0].plot(ts["t"], ts[c].rolling(win, min_periods=1).mean(), lw=1, label=f"{_label(r)}: {c[2:]}")
            ax[1].plot(ts["t"], ts["m_fluid"] / rho0, lw=1, label=_label(r))
        ax[0].set(ylabel="discharge (m^3/s; 2D m^2/s)", title="discharge through each open boundary (1 s mean)")
        ax[1].set(xlabel="t (s)", ylabel="fluid volume in the domain (m^3)")
        ax[0].legend(fontsize=7)
        save(fig, "discharge.png", "Discharge through each open boundary (into the domain at an inlet, out at an "
             "outlet; 1 s running mean), and the fluid in the domain (m_fluid / rho0).")

    # end-wall loads and impacts
    loads = [(r, w["_impacts"]) for r, w in zip(every, rows) if _has_rows(r) and ts_has(r, "F_xhi")]
    if loads:
        fig, axs = plt.subplots(len(loads), 1, figsize=(12, 2.6 * len(loads)), squeeze=False)
        for ax, (r, im) in zip(axs[:, 0], loads):
            ts = r.timeseries
            ax.plot(ts["t"], ts["F_xlo"], lw=0.7, label="upstream wall F_xlo")
            ax.plot(ts["t"], ts["F_xhi"], lw=0.7, label="downstream wall F_xhi")
            if im is not None:
                ax.axhline(im.high, color="k", lw=0.6, ls="--")
                ax.axhline(im.low, color="k", lw=0.6, ls=":")
                for t in im.times:
                    ax.axvline(t, color="r", lw=0.8, alpha=0.6)
                for t in im.bursts:  # both walls at once: a pressure burst, not counted (analysis.md)
                    ax.axvline(t, color="grey", lw=0.8, ls="--", alpha=0.8)
                extra = f", {len(im.bursts)} starts in bursts grey, not counted" if im.bursts else ""
                ax.set_title(f"{_label(r)}: {im.count} impacts (red{extra}; thresholds dashed/dotted)", fontsize=9)
                ax.set_ylim(0, max(6 * im.high, 1.0))
            else:
                ax.set_title(_label(r), fontsize=9)
            ax.set_ylabel("load (N)")
            ax.legend(fontsize=7, loc="upper right")
        axs[-1, 0].set_xlabel("t (s)")
        save(fig, "wall_loads.png", "Fluid loads on the end walls and the impacts counted "
             "(docs/theory/analysis.md: 0.05 s moving average, thresholds 2 and 1.25 F_rest; starts on both "
             "walls within 0.1 s are a pressure burst, not counted).")

    # Fig. 11: Delta E / E_pi and the coefficient against dp
    corr = [w for w in rows if w["kind"] != "none" and w["dp"] and np.isfinite(w["E_pi"])]
    if len({w["dp"] for w in corr}) >= 2:
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for kind in sorted({w["kind"] for w in corr}):
            sel = sorted((w for w in corr if w["kind"] == kind), key=lambda w: w["dp"])
            ax[0].plot([w["dp"] for w in sel], [w["dE_end"] / w["E_pi"] for w in sel], "o-", label=kind)
            ax[1].plot([w["dp"] for w in sel], [w["coef"] for w in sel], "o-", label=kind)
        ax[0].set(xlabel="dp (m)", ylabel="Delta E(T) / E_pi", title="injected energy (Fig. 11a)")
        ax[1].set(xlabel="dp (m)", ylabel="coefficient", yscale="log", title="coefficient against dp (Fig. 11b)")
        ax[0].legend()
        save(fig, "coefficients.png", "Injected energy over initial potential energy, and the coefficient, against dp.")

    # probes
    probed = [r for r in runs if r.probes is not None and len(r.probes)]
    for r in probed:
        p = r.probes
        names = [c[2:] for c in p.columns if c.startswith("p_")]
        H = _column_height(r)
        fig, ax = plt.subplots(figsize=(10, 4))
        g = 9.81
        for n in names:
            T = p["t"] * np.sqrt(g / H) if H else p["t"]
            ax.plot(T, p[f"p_{n}"] / (1000 * g * H) if H else p[f"p_{n}"], lw=0.7, label=n)
            if H and abs(H - 0.3) < 1e-6 and n in LOBOVSKY_BANDS:
                lo, hi = LOBOVSKY_BANDS[n]
                ax.axhspan(lo, hi, alpha=0.08, color=ax.lines[-1].get_color())
        ax.set(xlabel="T = t sqrt(g/H)" if H else "t (s)", ylabel="P* = p / (rho g H)" if H else "p (Pa)",
               title=f"{_label(r)}: pressure probes (shaded: Lobovsky Table 2 peak bands)", xlim=(0, None))
        ax.legend(fontsize=7)
        save(fig, f"probes_{r.path.name}.png", f"Pressure probes of {r.path.name}, unfiltered.")

    lines = ["# riada report", "", f"{len(every)} run(s): " + ", ".join(f"`{r.path}`" for r in every), ""]
    if empty:
        lines += ["Without a time series (no rows in timeseries.csv, so in the tables only): "
                  + ", ".join(f"`{r.path}` ({r.info.get('status', '?')})" for r in empty), ""]
    lines += [
             "## Runs (paper Tables 2-3)", "",
             _table(rows, [("run", "run", ""), ("dp", "dp (m)", "g"), ("fluid", "fluid particles", "d"),
                           ("boundary", "boundary particles", "d"), ("t", "simulated (s)", "g"),
                           ("steps", "steps", "d"), ("wall_s", "compute time (s)", ".1f"),
                           ("threads", "threads", ""), ("interactions_per_s", "interactions/s", ".3g"),
                           ("viscosity", "viscosity", ""), ("kind", "U_corr", ""), ("coef", "coefficient", "g"),
                           ("status", "status", ""), ("crossed", "crossed a wall", ""),
                           ("behind", "behind a wall", ""), ("out", "out of the domain", "")]), "",
             "## Energies and impacts (paper Table 4)", "",
             _table(rows, [("run", "run", ""), ("E_pi", "E_pi (J)", ".3f"), ("E_end", "E(T) (J)", ".3f"),
                           ("E_int", "∫E dt (J s)", ".2f"), ("dE_end", "ΔE(T) (J)", ".3f"),
                           ("dE_int", "∫ΔE dt (J s)", ".2f"), ("impacts", "impacts", ""),
                           ("impact_times", "impact starts (s)", "")]), ""]
    lines += ["Impacts: end-wall load above 2 F_rest after a 0.05 s moving average, with hysteresis "
              "(docs/theory/analysis.md); on the wall the water rests on at t = 0 nothing counts before the "
              "front's first impact on the other end. interactions/s = 3 stages x steps x mean pairs / compute "
              "time.", ""]
    lines += _case_notes(every)
    for name, caption in figs:
        lines += [f"![{caption}]({name})", "", f"*{caption}*", ""]
    page = out / "report.md"
    page.write_text("\n".join(lines), encoding="utf-8")
    return page


def snapshot_strip(r, times, field, view, plt):
    """One figure: panels of run r's snapshots nearest to `times` (default: four spread
    over the run), one colour scale and bar for all."""
    pics = RunPictures(r, field=field, view=view)
    if not times:
        t_all = r.times
        times = list(np.linspace(t_all[0], t_all[-1], min(4, len(t_all))))
    frames = sorted({pics.frame_index(t) for t in times})
    vmin, vmax = pics.limits(frames)
    x0, x1, z0, z1 = pics.extent()
    width = 11.0
    # the axes get about width - 2.2 in (labels, colour bar); equal axes set their height
    panel_h = max(1.2, (width - 2.2) * (z1 - z0) / (x1 - x0) + 0.35)
    fig, axs = plt.subplots(len(frames), 1, figsize=(width, panel_h * len(frames) + 0.6), squeeze=False,
                            constrained_layout=True)
    for ax, k in zip(axs[:, 0], frames):
        im = pics.draw(ax, k, vmin, vmax, front=lobovsky_front(r.case, r.times[k]))
        ax.set_ylabel("z (m)")
    axs[-1, 0].set_xlabel("x (m)")
    fig.colorbar(im, ax=axs[:, 0].tolist(), label=FIELDS[field], shrink=min(0.9, 3.0 / len(frames)), aspect=25)
    fig.suptitle(f"{_label(r)}: {view} side view", fontsize=9)
    return fig


def _case_notes(runs) -> list[str]:
    """What the analysis assumed of each case that is not the Lobovsky tank's."""
    from .post.dam_break import flow_direction

    notes = []
    for r in runs:
        walls = r.case.get("walls", [])
        others = [f"walls[{i}] ({w.get('kind')})" for i, w in enumerate(walls) if w.get("kind") != "tank"]
        if flow_direction(r.case) < 0:
            notes.append(f"`{r.path.name}`: the water starts against the tank's far end (x high), so the front runs "
                         "toward -x: front_x is its lowest x, and impacts count from the x-low wall first.")
        if others:
            notes.append(f"`{r.path.name}`: F_xlo and F_xhi are the loads on every wall face facing +x and -x, "
                         f"the faces of {', '.join(others)} included: its impact count includes hits on the "
                         "obstacle, and is not the end walls' alone.")
    return [f"- {n}" for n in notes] + ([""] if notes else [])


def _has_rows(r) -> bool:
    return len(r.timeseries) > 0 and "e_total" in r.timeseries


def ts_has(r, col: str) -> bool:
    return col in r.timeseries


def _column_height(r) -> float | None:
    """Top of the first fluid box (the dam-break column height H), if any."""
    for f in r.case.get("fluid", []):
        if f.get("kind") == "box":
            return float(f["hi"][-1] - f["lo"][-1])
    return None
