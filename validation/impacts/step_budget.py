"""Where does a run's energy go over a short stretch from its last checkpoint, and how does
that depend on the time step? (docs/theory/ucorr.md, "Where the runaway's energy comes from")

    python validation/impacts/step_budget.py RUN_DIR [--span 0.02] [--variant "physics.C_cv=1.0" ...]

The run's case (case.resolved.toml) is rebuilt with U_corr's coefficient set to 0, kind
"dissipation" kept where the run had it (so the viscosity's heat is measured), its checkpoint
put back, and the flow advanced SPAN seconds, once as run and once per variant (case
overrides, space-separated within one variant). Printed per variant: the steps taken, the change
of E_kin + E_pot, the viscosity's heat H and the rest O = dE + H (everything that is not the
viscosity: XSPH, the filter, the walls, the time integration, the EOS's elastic energy).
"""

from __future__ import annotations

import argparse

import riada
from riada.io.checkpoint import read_checkpoint


def budget(run_dir: str, span: float, variants: list[list[str]], threads: int = 2) -> list[tuple]:
    state, _ = read_checkpoint(f"{run_dir}/checkpoint.h5")
    rows = []
    for extra in [[], *variants]:
        case = riada.load_case(f"{run_dir}/case.resolved.toml", ["physics.correction.coef=0.0", *extra])
        sim = riada.Simulation.from_case(case, threads=threads)
        sim.set_state(state)
        d0 = sim.diagnostics
        sim.advance(sim.time + span)
        d = sim.diagnostics
        de, heat = d.e_total - d0.e_total, d.e_viscous - d0.e_viscous
        rows.append((" ".join(extra) or "as run", d.steps - d0.steps, de, heat, de + heat, d0.cs))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--span", type=float, default=0.02, help="simulated seconds from the checkpoint")
    ap.add_argument("--variant", action="append", default=[], help="case overrides, space-separated")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    rows = budget(a.run_dir, a.span, [v.split() for v in a.variant], a.threads)
    print(f"from the checkpoint of {a.run_dir} (cs {rows[0][5]:.1f} m/s there), {a.span} s:")
    for name, steps, de, heat, other, _ in rows:
        print(f"  {name:50s} steps {steps:4d}  dE_mech {de:+.3f} J  heat {heat:.3f} J  other {other:+.3f} J")


if __name__ == "__main__":
    main()
