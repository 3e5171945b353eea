"""The runs whose end states must not change when the engine is restructured
(issue 18, "numbers unchanged"): each is a case file with overrides, run to t_end
on the public API. `python tests/regression/reference_runs.py --write` stores their
end states for the build target of the installed engine (riada._core.target), in
tests/data/reference_states/<target>/; run it on a build of the commit a
restructuring starts from, never on the restructured code.

The states are re-stored only when the order of the floating-point sums changes on
purpose, with the reason in build.json ("stored") and the old-to-new differences in
docs/theory/performance.md:
  * 7757fd3 (issue 18): the engine before the backend seam;
  * session 15 (issue 20): the pair loop vectorized on AVX2 and SSE2, whose lanes sum
    in another order than the scalar loop the compiler had left there before."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import riada

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "reference_states"

# name -> (case file, overrides, t_end)
RUNS = {
    # the paper's full model in 3D: paper preset, alpha_vor, U_corr (energy kind)
    "h30_dp0.02_paper_ucorr_1s": ("cases/lobovsky_h30_dp0.02_ucorr.toml", [], 1.0),
    # the riada preset of sessions 1-12 in 2D: Lennard-Jones walls, sigma clip (named, so
    # that the preset can follow the wall-model table without changing this run)
    "dam_break_2d_2s": ("cases/dam_break_2d.toml",
                        ["physics.boundary=lennard_jones", "physics.density_filter=sigma_clip",
                         "physics.xsph_continuity=false", "physics.cs_keep_pressure=false"], 2.0),
    # dummy walls with delta-SPH and alpha_vor in 2D (the other wall model); continuity
    # with v and the pressure not kept when cs changes, as stored before the preset took
    # xsph_continuity (session 22) and cs_keep_pressure (session 27)
    "dam_break_2d_dummy_1s": ("cases/dam_break_2d.toml",
                              ["physics.boundary=dummy_adami2012", "physics.density_filter=delta_sph_molteni2009",
                               "physics.viscosity=alpha_vor", "physics.xsph_continuity=false",
                               "physics.cs_keep_pressure=false"], 1.0),
}

FIELDS = ("position", "velocity", "density", "vorticity", "crossed_ever")
# the end state's diagnostics, then its 6 wall loads
DIAGNOSTICS = ("e_kin", "e_pot", "max_v", "rho_mean", "rho_std", "n_out", "n_behind_wall", "n_crossed_ever",
               "vort_mean", "vort_max", "e_injected", "cs", "dt")


def run(name: str, threads: int = 2) -> dict:
    case_file, overrides, t_end = RUNS[name]
    case = riada.load_case(ROOT / case_file, [*overrides, f"run.t_end={t_end}"])
    sim = riada.Simulation.from_case(case, threads=threads)
    # probes every 0.1 s: an interpolation in the column, and the downstream end wall
    # (Lennard-Jones wall particles, or the dummies' p_w)
    dim, dp = sim.dim, case.physics.dp
    mid = [0.075] if dim == 3 else []
    sim.set_probes([[0.3, *mid, 0.05], [1.6, *mid, 0.05]], interval=0.1, kinds=["interpolate", "wall"],
                   radius=[0.0, 0.03], wall_spacing=[0.0, dp / 2])
    d = sim.advance(t_end)
    state = sim.get_state()
    out = {k: np.asarray(state[k]) for k in FIELDS if k in state}
    out["probes"] = np.asarray(sim.take_probe_samples())
    out["diagnostics"] = np.array([getattr(d, k) for k in DIAGNOSTICS] + list(d.wall_load), dtype=np.float64)
    out["t"] = np.float64(state["t"])
    out["steps"] = np.int64(state["steps"])
    out["e_injected"] = np.float64(state["e_injected"])
    return out


def path(name: str, target: str | None = None) -> Path:
    return DATA / (target or riada._core.target) / f"{name}.npz"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--write", action="store_true", help="store the end states for this build target")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--why", default=None, help="with --write: why the states are stored (kept in build.json)")
    ap.add_argument("--target", default=None,
                    help="store under this target instead of riada._core.target: for an old commit built with "
                    "CXXFLAGS=-march=<target>, whose build could not name it (e.g. x86-64-v3, the avx2 flavour)")
    args = ap.parse_args()
    for name in RUNS:
        s = run(name, args.threads)
        print(f"{name}: t = {float(s['t']):.6f} s, {int(s['steps'])} steps, target {riada._core.target}")
        if args.write:
            p = path(name, args.target)
            p.parent.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(p, **s)
            (p.parent / "build.json").write_text(json.dumps(
                {"target": args.target or riada._core.target, "simd": riada._core.simd,
                 "compiler": riada._core.compiler, "real": riada._core.real_dtype,
                 **({"stored": args.why} if args.why else {})}, indent=1) + "\n")


if __name__ == "__main__":
    main()
