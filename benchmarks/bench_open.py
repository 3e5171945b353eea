"""What the open boundaries cost per step (issue 41 item 5): the open-channel case's
particles stepped with their inlet and outlet on, and the same particles with them off
(every particle plain fluid, nothing imposed or transferred), alternated over rounds on
one machine; the ratio of the two step rates is the cost.

    python benchmarks/bench_open.py [--case validation/open_channel/case.toml] [--rounds 5] [--steps 40]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import riada
from riada import Simulation
from riada.case import open as open_bc

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "validation/open_channel/case.toml"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--warm", type=float, default=3.0, help="simulated seconds first, so the inlet is running")
    a = ap.parse_args()
    case = riada.load_case(a.case)
    sim = Simulation.from_case(case, threads=a.threads)
    sim.advance(a.warm)
    s = sim._solver
    specs = open_bc.engine_specs(case)
    on_rates, off_rates = [], []
    for r in range(a.rounds):
        for on in (True, False):
            if not on:  # off: every particle plain fluid; each one's zone kept by its id
                zone_of = dict(zip(np.array(s.id()).tolist(), np.array(s.zone()).tolist()))
                s.set_open_boundaries([], np.zeros(sim.n_fluid, np.uint8))
            n = sim.n_fluid
            t0 = time.perf_counter()
            sim.step(a.steps)
            rate = a.steps * n / (time.perf_counter() - t0)
            (on_rates if on else off_rates).append(rate)
            if not on:  # back on, each particle in the zone it had (the particles were sorted meanwhile)
                zone = np.array([zone_of.get(i, 0) for i in np.array(s.id()).tolist()], np.uint8)
                s.set_open_boundaries(specs, zone)
        print(f"round {r + 1}: on {on_rates[-1]:.3e}, off {off_rates[-1]:.3e} particle-steps/s, "
              f"ratio {on_rates[-1] / off_rates[-1]:.3f}")
    ratio = np.median(np.array(on_rates) / np.array(off_rates))
    print(f"median on/off ratio {ratio:.3f}: the open boundaries cost {100 * (1 / ratio - 1):.1f} % of a step "
          f"({sim.n_fluid} particles, {riada._core.flavor} flavour, {sim.threads} threads)")


if __name__ == "__main__":
    main()
