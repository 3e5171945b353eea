"""How the cost of a step grows with the particle count and the thread count
(performance issue: "cost per step grows linearly from 10^4 to 10^6 fluid particles;
report the log-log slope and the parallel efficiency").

The 3D Lobovsky H30 tank with the paper's model (alpha_vor + U_corr), at particle
sizes giving about 1e4 to 1e6 fluid particles. Each size is timed over a few steps
right after release (the column still a lattice, every particle with its full
neighbourhood): per-step cost, not a whole run. For each size the thread counts
alternate over `--repeat` windows and the medians are reported; then the slope of
log(seconds per step) against log(fluid particles) is fitted.

    python benchmarks/bench_scaling.py                        # 1e4 .. 1e6, 1 and 2 threads
    python benchmarks/bench_scaling.py --n 1e4 1e5 --threads 2
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

import riada

from bench_dambreak import MODELS, git_commit

N_REF, DP_REF = 25200, 0.01  # H30 at dp = 0.01 m


def dp_for(n: float) -> float:
    return DP_REF * (N_REF / n) ** (1.0 / 3.0)


def time_steps(sim, threads: int, steps: int) -> float:
    sim.threads = threads
    t0 = time.perf_counter()
    sim.step(steps)
    return (time.perf_counter() - t0) / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=float, nargs="+", default=[1e4, 3e4, 1e5, 3e5, 1e6], help="target fluid particles")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", type=float, default=3e6, help="particle-steps per timed window")
    ap.add_argument("--model", choices=sorted(MODELS), default="paper")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "scaling.json")
    args = ap.parse_args()
    rows = []
    for n_target in args.n:
        dp = dp_for(n_target)
        t_build = time.perf_counter()
        sim = riada.setups.lobovsky_dam_break(H=0.3, dp=dp, dim=3, threads=max(args.threads), **MODELS[args.model])
        t_build = time.perf_counter() - t_build
        sim.step(2)  # warm: first sort, buffers touched
        steps = max(2, int(args.work / sim.n_fluid))
        per = {th: [] for th in args.threads}
        for _ in range(args.repeat):
            for th in args.threads:
                per[th].append(time_steps(sim, th, steps))
        row = {"dp": dp, "n_fluid": sim.n_fluid, "n_boundary": sim.diagnostics.n_boundary, "steps": steps,
               "build_s": t_build, "bytes_per_fluid_particle": sim.bytes_allocated / sim.n_fluid,
               "bytes_per_particle": sim.bytes_allocated / (sim.n_fluid + sim.diagnostics.n_boundary)}
        for th, ts in per.items():
            s = statistics.median(ts)
            row[f"s_per_step_{th}t"] = s
            row[f"force_evals_per_s_{th}t"] = 3 * sim.n_fluid / s
        if 1 in per and 2 in per:
            row["efficiency_2t"] = row["s_per_step_1t"] / row["s_per_step_2t"] / 2
        rows.append(row)
        cols = "  ".join(f"{th}t {row[f's_per_step_{th}t'] * 1e3:8.2f} ms/step ({row[f'force_evals_per_s_{th}t']:.3g} evals/s)"
                         for th in args.threads)
        eff = f"  2-thread efficiency {row['efficiency_2t']:.0%}" if "efficiency_2t" in row else ""
        print(f"dp={dp:.5f} n={sim.n_fluid:>8}+{sim.diagnostics.n_boundary:<8} {cols}{eff}  "
              f"{row['bytes_per_fluid_particle']:.0f} B/fluid particle, build {t_build:.1f} s", flush=True)
        del sim
    fits = {}
    if len(rows) >= 2:
        x = np.log([r["n_fluid"] for r in rows])
        for th in args.threads:
            slope = np.polyfit(x, np.log([r[f"s_per_step_{th}t"] for r in rows]), 1)[0]
            fits[f"slope_{th}t"] = slope
            print(f"{th} thread(s): log-log slope of seconds per step against fluid particles = {slope:.3f}")
    meta = {"commit": git_commit(), "model": args.model, "real": riada._core.real_dtype,
            "case": "Lobovsky H30, 3D, riada.setups, steps right after release"}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"meta": meta, "results": rows, "fits": fits}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
