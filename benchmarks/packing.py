"""How tightly the fluid particles are packed, from saved run folders (docs/theory/clumping.md,
"The fluid's volume shrinks"): for frames of each run, the SPH fluid fraction at each particle

    phi_a = sum_b (m / rho_b) W(|r_a - r_b|, h)      (b over the fluid, a itself included)

which is about 1 in water whose particles fill the volume their densities say (0.98 on the
initial lattice at h = 1.3 dp) and above 1 where they are packed closer than that: phi = 1.3 means
the particles take 1/1.3 of the volume sum m / rho. Reported over the particles whose kernel
support is full (farther than 2h from every tank face, and with at least 90 % of a lattice's
neighbour count within 2h, which leaves out the free surface): the median phi; also how many
particles have a neighbour closer than dp/2, and the fluid's mean height (m).

    python benchmarks/packing.py RUN_DIR [RUN_DIR ...] [--frames 0,0.5,1]   (frames as fractions of the run)
    python benchmarks/packing.py RUN_DIR --frames 0.6 --xbins 8   (also the median phi in 8 bins of x,
        over the particles with a full neighbour count, the wall layers included: where it packs)
"""

import argparse

import numpy as np
from scipy.spatial import cKDTree

import riada


def packing(pos: np.ndarray, rho: np.ndarray, mass: float, dp: float, h: float, kernel: str,
            lo: np.ndarray, hi: np.ndarray, xbins: int = 0) -> dict:
    dim = pos.shape[1]
    tree = cKDTree(pos)
    phi, count = riada.post.fluid_fraction(pos, rho, mass, h, kernel)
    g = np.arange(-int(2 * h / dp) - 1, int(2 * h / dp) + 2)
    lattice = np.stack(np.meshgrid(*[g] * dim), axis=-1).reshape(-1, dim) * dp
    full = int((np.linalg.norm(lattice, axis=1) < 2 * h).sum()) - 1  # neighbours of a lattice site
    inner = (np.min(np.concatenate([pos - lo, hi - pos], axis=1), axis=1) > 2 * h) & (count >= 0.9 * full)
    nn = tree.query(pos, k=2)[0][:, 1]
    filled = count >= 0.9 * full  # the wall layers too: dummies are not in the sum, so phi there reads low
    edges = np.linspace(pos[:, 0].min(), pos[:, 0].max(), xbins + 1)
    in_bin = [filled & (pos[:, 0] >= a) & (pos[:, 0] <= b) for a, b in zip(edges[:-1], edges[1:])]
    by_x = [(0.5 * (a + b), float(np.median(phi[m])) if m.any() else float("nan"), int(m.sum()))
            for a, b, m in zip(edges[:-1], edges[1:], in_bin)]
    return {"by_x": by_x, "phi_median": float(np.median(phi[inner])) if inner.any() else float("nan"),
            "phi_p90": float(np.percentile(phi[inner], 90)) if inner.any() else float("nan"),
            "n_full": int(inner.sum()), "n_close": int((nn < 0.5 * dp).sum()), "mean_z": float(pos[:, -1].mean())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--frames", default="0,0.5,1", help="fractions of the run's frames, e.g. 0,0.5,1")
    ap.add_argument("--xbins", type=int, default=0, help="also the median phi in this many bins of x")
    a = ap.parse_args()
    print("run | t (s) | median phi | 90th pct phi | particles with a full support | neighbour < dp/2 | mean height (m)")
    for d in a.runs:
        run = riada.read_run(d)
        ph = run.case["physics"]
        dp, dim = float(ph["dp"]), int(run.case["dim"])
        h, kernel = float(ph["h_factor"]) * dp, str(ph["kernel"])
        mass = float(ph["rho0"]) * dp**dim
        tank = [w for w in run.case.get("walls", []) if w.get("kind") == "tank"]
        lo = np.asarray(tank[0]["lo"], float)[:dim] if tank else np.full(dim, -np.inf)
        hi = np.asarray(tank[0]["hi"], float)[:dim] if tank else np.full(dim, np.inf)
        for f in (float(x) for x in a.frames.split(",")):
            i = min(len(run.times) - 1, int(round(f * (len(run.times) - 1))))
            s = run.snapshot(i)
            p = packing(np.asarray(s["position"], float), np.asarray(s["density"], float), mass, dp, h, kernel, lo, hi,
                        a.xbins)
            print(f"{d} | {run.times[i]:.2f} | {p['phi_median']:.3f} | {p['phi_p90']:.3f} | {p['n_full']} | "
                  f"{p['n_close']} | {p['mean_z']:.4f}")
            if a.xbins:
                print("    phi by x: " + ", ".join(f"x {x:.2f}: {v:.3f} ({n})" for x, v, n in p["by_x"]))


if __name__ == "__main__":
    main()
