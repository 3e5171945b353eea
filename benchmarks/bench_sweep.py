"""Wall time of a sweep on a LocalCluster against the same runs one after the other
(issue 6: "8 small runs on 2 workers in about half the serial time").

    python benchmarks/bench_sweep.py                                   # cases/sweeps/dam_break_2d_alpha.toml
    python benchmarks/bench_sweep.py SWEEP.toml --workers 2 --repeat 3

Serial: `riada.sweep.run_point` for each point in this process, 1 thread each.
Parallel: `riada.sweep.run_sweep` with `--workers` workers of 1 thread, cluster
start-up included. Every repeat uses fresh output folders (nothing reused). Prints
each repeat and the ratio of the medians.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from riada.sweep import load_sweep, run_point, run_sweep

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", nargs="?", type=Path, default=ROOT / "cases" / "sweeps" / "dam_break_2d_alpha.toml")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sw = load_sweep(args.sweep)
    extracts = [e.model_dump() for e in sw.spec.extract]
    serial, parallel = [], []
    for k in range(args.repeat):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            for p in sw.points:
                run_point(p.case_path, p.overrides, str(Path(tmp) / "serial" / p.key), extracts, threads=1)
            serial.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            df = run_sweep(args.sweep, Path(tmp) / "parallel", workers=args.workers, progress=False)
            parallel.append(time.perf_counter() - t0)
            assert (df["status"] == "finished").all()
        print(f"repeat {k}: {len(sw.points)} runs serial {serial[-1]:.1f} s, {args.workers} workers "
              f"{parallel[-1]:.1f} s, ratio {parallel[-1] / serial[-1]:.2f}", flush=True)
    s, p = statistics.median(serial), statistics.median(parallel)
    print(f"median: serial {s:.1f} s, {args.workers} workers {p:.1f} s: parallel / serial = {p / s:.2f} "
          f"(speed-up {s / p:.2f})")


if __name__ == "__main__":
    main()
