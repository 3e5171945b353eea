"""Clumping metric on the 3D H30 dam break (docs/theory/clumping.md): how many fluid
particles have a neighbour closer than 0.5 dp and 0.25 dp at t = 0.5 and 1 s.

    python benchmarks/clumping.py                      # defaults
    python benchmarks/clumping.py xsph_eps=0.0 density_filter="'none'"   # PhysicsParams overrides
    python benchmarks/clumping.py shifting_A=2.0 times="[0.5, 1, 1.5, 2, 2.5, 3.5, 4, 5]"   # a longer run
"""
import ast
import sys

import numpy as np

import riada


def nearest_neighbour_over_dp(pos: np.ndarray, dp: float) -> np.ndarray:
    """Distance of every particle to its nearest neighbour, in dp, via riada's own grid."""
    dim = pos.shape[1]
    lo, hi = pos.min(axis=0) - dp, pos.max(axis=0) + dp
    f = riada._core.testing.neighbor_pairs_3d if dim == 3 else riada._core.testing.neighbor_pairs_2d
    pairs = f(np.ascontiguousarray(pos.T.astype(np.float32)), list(lo), list(hi), dp, dp).astype(int)
    nn = np.full(len(pos), np.inf)
    if len(pairs):
        d = np.linalg.norm(pos[pairs[:, 0]] - pos[pairs[:, 1]], axis=1)
        np.minimum.at(nn, pairs[:, 0], d)
        np.minimum.at(nn, pairs[:, 1], d)
    return nn / dp


def main() -> None:
    kw = {k: ast.literal_eval(v) for k, v in (a.split("=", 1) for a in sys.argv[1:])}
    times = [float(t) for t in kw.pop("times", (0.5, 1.0))]
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, **kw)
    e0 = sim.diagnostics.e_pot
    out = []
    for t in times:
        d = sim.advance(t)
        nn = nearest_neighbour_over_dp(sim.fields["position"].astype(float), 0.02)
        out.append(f"t={t:g}: <0.5dp {(nn < 0.5).sum()}, <0.25dp {(nn < 0.25).sum()}, min {nn.min():.3f}, "
                   f"E/E0 {d.e_total / e0:.3f}, crossed {d.n_crossed_ever}, out {d.n_out}")
    print(kw, " | ".join(out))


if __name__ == "__main__":
    main()
