"""Throughput and memory of the engine on the 3D Lobovsky H30 dam break (SPEC §4).

Prints, for each particle size and thread count: fluid-particle force evaluations
per second (one per particle per RK stage), particle-steps per second, pair
interactions per second, wall seconds per simulated second, and bytes of memory per
fluid particle; writes the same as JSON. Numbers, not a pass/fail test.

    python benchmarks/bench_dambreak.py                      # dp 0.02 and 0.01, 1 and 2 threads
    python benchmarks/bench_dambreak.py --dp 0.01 --threads 2 --repeat 3
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import statistics
import subprocess
import time
from pathlib import Path

import riada

STAGES = 3  # TVD-RK3: three gather passes per step


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              cwd=Path(__file__).parent).stdout.strip()
    except OSError:
        return "unknown"


def measure(dp: float, threads: int, t_start: float, t_span: float) -> dict:
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=dp, dim=3, threads=threads)
    sim.advance(t_start)  # into the flow: the front is running, cs is ~10 max|v|
    pairs = sim.count_pairs()
    s0 = sim.diagnostics.steps
    w0 = time.perf_counter()
    d = sim.advance(t_start + t_span)
    wall = time.perf_counter() - w0
    steps = d.steps - s0
    n = sim.n_fluid
    return {
        "dp": dp, "threads": threads, "n_fluid": n, "n_boundary": d.n_boundary,
        "t_window": [t_start, t_start + t_span], "steps": steps, "wall_s": wall,
        "mean_dt": t_span / steps,
        "steps_per_s": steps / wall,
        "particle_steps_per_s": n * steps / wall,
        "force_evals_per_s": n * STAGES * steps / wall,
        "pairs_per_eval": pairs,
        "pair_interactions_per_s": pairs * STAGES * steps / wall,
        "wall_s_per_sim_s": wall / t_span,
        "engine_bytes": sim.bytes_allocated,
        "bytes_per_fluid_particle": sim.bytes_allocated / n,
        "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dp", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=3, help="runs per configuration; the median is reported")
    ap.add_argument("--t-start", type=float, default=0.2, help="simulated time before measuring (s)")
    ap.add_argument("--t-span", type=float, default=None, help="simulated time measured (s)")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "dambreak.json")
    args = ap.parse_args()
    rows = []
    for dp in args.dp:
        span = args.t_span or (0.1 if dp >= 0.015 else 0.02)
        for th in args.threads:
            runs = [measure(dp, th, args.t_start, span) for _ in range(args.repeat)]
            med = {k: (statistics.median(r[k] for r in runs) if isinstance(runs[0][k], float) else runs[0][k])
                   for k in runs[0]}
            med["repeats"] = args.repeat
            rows.append(med)
            print(f"dp={dp:<6} threads={th}  n={med['n_fluid']:>6}+{med['n_boundary']:<6} "
                  f"force evals/s {med['force_evals_per_s']:.3g}  particle-steps/s {med['particle_steps_per_s']:.3g}  "
                  f"pairs/s {med['pair_interactions_per_s']:.3g}  wall s/sim s {med['wall_s_per_sim_s']:.0f}  "
                  f"steps/s {med['steps_per_s']:.1f}  mean dt {med['mean_dt']:.2e}  "
                  f"bytes/fluid particle {med['bytes_per_fluid_particle']:.0f}", flush=True)
    meta = {"machine": platform.node(), "cpu": platform.processor() or platform.machine(),
            "commit": git_commit(), "real": riada._core.real_dtype, "case": "Lobovsky H30, 3D, riada.setups"}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"meta": meta, "results": rows}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
