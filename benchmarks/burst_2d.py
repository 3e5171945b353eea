"""The late-time burst of the 2D dam break (docs/theory/clumping.md, xsph.md): continue
cases/dam_break_2d.toml with the paper's plain XSPH (xsph_eps = 0.5, xsph_bounded =
false, as the state was made) from its checkpoint at t = 4.2 s in the 0.01 s chunks
`riada run` uses, and print the energy. E goes 73.7 J (4.2 s) -> 170.1 J (4.28 s);
overrides are case keys, e.g. physics.xsph_bounded=true (riada's default: no burst).

    python benchmarks/burst_2d.py [key=value ...]

The checkpoint (benchmarks/data/) was made by
`riada run cases/dam_break_2d.toml --threads 1 --t-end 4.2 --set physics.xsph_bounded=false`
(4 min on 1 thread) and is reproduced bit for bit by it.
"""
import sys
from pathlib import Path

import riada
from riada.io import read_checkpoint


def main() -> None:
    extra = ["physics.xsph_eps=0.5", "physics.xsph_bounded=false", *sys.argv[1:]]  # as the state was made
    case = riada.load_case(Path(__file__).parents[1] / "cases" / "dam_break_2d.toml", extra)
    sim = riada.Simulation.from_case(case, threads=1)
    state, _ = read_checkpoint(Path(__file__).parent / "data" / "dam_break_2d_t4.2_checkpoint.h5")
    sim.set_state(state)
    print(extra, "from t =", sim.time)
    for k in range(1, 61):
        t = round(state["t"] + 0.01 * k, 10)
        sim.advance(t)
        d = sim.diagnostics
        if k % 3 == 0 or d.e_total > 80:
            print(f"t={t:.2f} E={d.e_total:.1f} ek={d.e_kin:.2f} cs={d.cs:.1f} dt={d.dt:.1e} steps={d.steps}", flush=True)
        if d.e_total > 120:
            break


if __name__ == "__main__":
    main()
