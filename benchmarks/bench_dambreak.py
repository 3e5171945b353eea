"""Throughput and memory of the engine on the 3D Lobovsky H30 dam break (SPEC §4).

Prints, for each particle size and thread count: fluid-particle force evaluations
per second (one per particle per RK stage), particle-steps per second, pair
interactions per second, wall seconds per simulated second, and bytes of memory per
fluid particle; writes the same as JSON. Numbers, not a pass/fail test.

    python benchmarks/bench_dambreak.py                      # dp 0.02 and 0.01, 1 and 2 threads
    python benchmarks/bench_dambreak.py --dp 0.01 --threads 2 --repeat 5
    python benchmarks/bench_dambreak.py --model basic       # without alpha_vor and U_corr
    python benchmarks/bench_dambreak.py --model riada       # dummy walls + delta-SPH
    python benchmarks/bench_dambreak.py --model riada_xcont # the same + xsph_continuity
    python benchmarks/bench_dambreak.py --model riada_xcont_kgc  # + kernel_correction

The default model is the one the performance issue measures: the engine's defaults
(PhysicsParams: Lennard-Jones walls and the sigma clip, the riada preset of sessions
1-12) plus alpha_vor and U_corr (kind "energy", the H30 dp 0.02 calibrated C_E), so
that every functor of the paper's model is in the timed loop.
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


def window(sim, threads: int, t_span: float, pairs: int) -> dict:
    """Time one window of simulated time with `threads` threads."""
    sim.threads = threads
    s0, t0 = sim.diagnostics.steps, sim.time
    w0 = time.perf_counter()
    d = sim.advance(t0 + t_span)
    wall = time.perf_counter() - w0
    steps = d.steps - s0
    n = sim.n_fluid
    return {
        "threads": threads, "t_window": [t0, t0 + t_span], "steps": steps, "wall_s": wall,
        "mean_dt": t_span / steps,
        "steps_per_s": steps / wall,
        "particle_steps_per_s": n * steps / wall,
        "force_evals_per_s": n * STAGES * steps / wall,
        "pair_interactions_per_s": pairs * STAGES * steps / wall,
        "wall_s_per_sim_s": wall / t_span,
    }


MODELS = {
    "paper": {"viscosity": "alpha_vor", "correction": {"kind": "energy", "coef": 0.298}},
    "basic": {},
    # the riada preset's walls and filter (python/riada/case/presets.py): dummy walls and
    # delta-SPH, whose pairs within 2h count as pair interactions
    "riada": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019"},
    # the same with continuity moved by the XSPH velocity (docs/theory/xsph.md)
    "riada_xcont": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019",
                    "xsph_continuity": True},
}
# ... and with the kernel-gradient correction (docs/theory/kernel_correction.md: the direct walk)
MODELS["riada_xcont_kgc"] = {**MODELS["riada_xcont"], "kernel_correction": True}


def measure(dp: float, threads: list[int], repeat: int, t_start: float, t_span: float,
            model: str = "paper") -> list[dict]:
    """Warm one simulation up to t_start, then alternate the thread counts over
    `repeat` consecutive windows each, so that their ratio is measured in one run."""
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=dp, dim=3, threads=max(threads), **MODELS[model])
    sim.advance(t_start)  # into the flow: the front is running, cs is ~10 max|v|
    pairs = sim.count_pairs()
    runs = {th: [] for th in threads}
    for _ in range(repeat):
        for th in threads:
            runs[th].append(window(sim, th, t_span, pairs))
    rows = []
    for th, rs in runs.items():
        row = {k: statistics.median(r[k] for r in rs) for k in rs[0] if isinstance(rs[0][k], float)}
        row.update({"dp": dp, "threads": th, "model": model, "repeats": repeat, "n_fluid": sim.n_fluid,
                    "n_boundary": sim.diagnostics.n_boundary, "pairs_per_eval": pairs,
                    "windows": [r["t_window"] for r in rs], "steps": [r["steps"] for r in rs],
                    "engine_bytes": sim.bytes_allocated,
                    "bytes_per_fluid_particle": sim.bytes_allocated / sim.n_fluid,
                    "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024})
        rows.append(row)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dp", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=3, help="windows per thread count; the median is reported")
    ap.add_argument("--t-start", type=float, default=0.1, help="simulated time before measuring (s)")
    ap.add_argument("--t-span", type=float, default=None, help="simulated time measured (s)")
    ap.add_argument("--model", choices=sorted(MODELS), default="paper",
                    help="paper: alpha_vor + U_corr (default); basic: constant alpha, no correction; "
                    "riada: the riada preset's dummy walls and delta-SPH, constant alpha; riada_xcont: the same with "
                    "xsph_continuity")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "dambreak.json")
    args = ap.parse_args()
    rows = []
    for dp in args.dp:
        span = args.t_span or (0.05 if dp >= 0.015 else 0.01)
        for med in measure(dp, args.threads, args.repeat, args.t_start, span, args.model):
            rows.append(med)
            print(f"dp={dp:<6} threads={med['threads']}  n={med['n_fluid']:>6}+{med['n_boundary']:<6} "
                  f"force evals/s {med['force_evals_per_s']:.3g}  particle-steps/s {med['particle_steps_per_s']:.3g}  "
                  f"pairs/s {med['pair_interactions_per_s']:.3g}  wall s/sim s {med['wall_s_per_sim_s']:.0f}  "
                  f"steps/s {med['steps_per_s']:.1f}  mean dt {med['mean_dt']:.2e}  "
                  f"bytes/fluid particle {med['bytes_per_fluid_particle']:.0f}", flush=True)
        by = {r["threads"]: r for r in rows if r["dp"] == dp}
        if 1 in by and 2 in by:
            print(f"dp={dp:<6} 2-thread speed-up {by[2]['steps_per_s'] / by[1]['steps_per_s']:.2f} "
                  f"(parallel efficiency {by[2]['steps_per_s'] / by[1]['steps_per_s'] / 2:.0%})")
    meta = {"machine": platform.node(), "cpu": platform.processor() or platform.machine(),
            "commit": git_commit(), "real": riada._core.real_dtype, "case": "Lobovsky H30, 3D, riada.setups"}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"meta": meta, "results": rows}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
