"""python -m riada.demo: a real small dam break, end to end.

The Lobovsky H30 column (SPEC §4) in 3D at dp = 0.02 m (3150 fluid particles),
released at t = 0 and run for 1 s of simulated time on all cores, through the same
case machinery as `riada run`. Prints what it does and writes a run folder
./riada-demo/ (or --out DIR): particles.pvd for ParaView, timeseries.csv, run.json.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from rich.console import Console

from . import __version__, _core
from .case import validate_case
from .io import RunDir
from .simulation import Simulation


def demo_case(dp: float, t_end: float) -> dict:
    return {
        "schema_version": 1, "name": "demo", "dim": 3,
        "description": "Lobovsky H30 dam break (SPEC §4), the riada demo",
        "physics": {"dp": dp, "cs_min": 7.0},
        "walls": [{"kind": "tank", "lo": [0.0, 0.0, 0.0], "hi": [1.60, 0.15, 0.60]}],
        "fluid": [{"kind": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.60, 0.15, 0.30]}],
        "run": {"t_end": t_end},
        "output": {"interval": 0.02, "checkpoint_interval": max(t_end, 0.02)},
    }


def main(argv=None) -> int:
    from .cli import _Reporter

    ap = argparse.ArgumentParser(prog="python -m riada.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("riada-demo"), help="output folder (default ./riada-demo)")
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated seconds (default 1.0)")
    ap.add_argument("--dp", type=float, default=0.02, help="particle spacing in m (default 0.02)")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: all)")
    args = ap.parse_args(argv)
    con = Console(soft_wrap=True)

    rd = RunDir(args.out)
    if rd.holds_a_run():
        try:
            own = rd.read_info().get("case") == "demo"
        except (OSError, ValueError):
            own = False
        if not own:
            con.print(f"{args.out} holds something other than a demo run: pass --out to choose another folder")
            return 2
        shutil.rmtree(args.out)  # the demo's own previous output
    case = validate_case(demo_case(args.dp, args.t_end), "demo")
    sim = Simulation.from_case(case, threads=args.threads)
    con.print(f"riada {__version__} ({_core.real_dtype}, OpenMP {'on' if _core.openmp else 'off'}, "
              f"{sim.threads} threads)")
    con.print(f"Lobovsky H30 dam break, 3D, dp = {args.dp} m: {sim.n_fluid} fluid + "
              f"{sim.diagnostics.n_boundary} wall particles; simulating {args.t_end} s")
    e0 = sim.diagnostics.e_pot
    with _Reporter(con) as rep:
        info = sim.run(args.out, callback=rep)
    d = sim.diagnostics
    con.print(f"{info['status']}: {d.steps} steps in {info['wall_s']:.1f} s wall "
              f"({info['wall_s'] / max(d.t, 1e-30):.1f} s per simulated s); E_total/E_pot(0) = {d.e_total / e0:.3f}, "
              f"max|v| = {d.max_v:.2f} m/s, {d.n_out} particles out of the box, {d.n_crossed_ever} wall crossings")
    con.print(f"wrote {rd.pvd} (open it in ParaView), {rd.timeseries}, {rd.run_json}")
    return 0 if info["status"] == "finished" else 1


if __name__ == "__main__":
    raise SystemExit(main())
