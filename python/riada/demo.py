"""python -m riada.demo: a real small dam break, end to end.

The Lobovsky H30 column (SPEC §4) in 3D at dp = 0.02 m (3150 fluid particles),
released at t = 0 and run for 1 s of simulated time on all cores. Prints what it
does and writes a time series (CSV) and the final particles (NPZ) to ./riada-demo/
(or --out DIR).
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from . import __version__, _core, setups

COLUMNS = ["t", "dt", "cs", "steps", "e_kin", "e_pot", "e_total", "max_v", "n_out", "n_behind_wall", "n_crossed_ever"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m riada.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("riada-demo"), help="output folder (default ./riada-demo)")
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated seconds (default 1.0)")
    ap.add_argument("--dp", type=float, default=0.02, help="particle spacing in m (default 0.02)")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: all)")
    args = ap.parse_args(argv)
    con = Console()

    sim = setups.lobovsky_dam_break(H=0.3, dp=args.dp, dim=3, threads=args.threads)
    con.print(f"riada {__version__} ({_core.real_dtype}, OpenMP {'on' if _core.openmp else 'off'}, "
              f"{sim.threads} threads)")
    con.print(f"Lobovsky H30 dam break, 3D, dp = {args.dp} m: {sim.n_fluid} fluid + "
              f"{sim.diagnostics.n_boundary} wall particles; simulating {args.t_end} s")
    args.out.mkdir(parents=True, exist_ok=True)
    series = args.out / "timeseries.csv"
    e0 = sim.diagnostics.e_pot
    t0 = time.perf_counter()
    n_frames = max(1, int(round(args.t_end / 0.02)))
    with series.open("w", newline="") as fh, Progress(
        TextColumn("[bold]t = {task.fields[t]:.3f} s"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
        TextColumn("dt {task.fields[dt]:.1e} s  cs {task.fields[cs]:.1f} m/s  E/E0 {task.fields[e]:.3f}"),
        TimeRemainingColumn(), console=con, transient=True,
    ) as bar:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        task = bar.add_task("run", total=n_frames, t=0.0, dt=0.0, cs=sim.diagnostics.cs, e=1.0)
        for k in range(1, n_frames + 1):
            d = sim.advance(args.t_end * k / n_frames).as_dict()
            w.writerow([d[c] for c in COLUMNS])
            fh.flush()
            bar.update(task, advance=1, t=d["t"], dt=d["dt"], cs=d["cs"], e=d["e_total"] / e0)
    wall = time.perf_counter() - t0
    final = args.out / "final_particles.npz"
    f = sim.fields_by_id()
    np.savez(final, position=f["position"], velocity=f["velocity"], density=f["density"],
             pressure=f["pressure"], wall_position=sim.walls[0])
    d = sim.diagnostics
    con.print(f"done: {d.steps} steps in {wall:.1f} s wall ({wall / args.t_end:.1f} s per simulated s); "
              f"E_total/E_pot(0) = {d.e_total / e0:.3f}, max|v| = {d.max_v:.2f} m/s, "
              f"{d.n_out} particles out of the box, {d.n_crossed_ever} wall crossings")
    con.print(f"wrote {series} and {final}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
