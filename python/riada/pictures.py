"""Pictures of the particles (issue 23): side views of a run's snapshots, for
`riada report` (a strip of panels at chosen times) and `riada render` (a movie).

A side view is the x-z plane. A 3D run is either projected along y (every particle, the
field averaged along the line of sight) or sliced at mid-width (the particles within dp
of the tank's middle plane): `view = "projected" | "slice"`. The field (|velocity| by
default, pressure, density, or vorticity for alpha_vor runs) is binned on a grid of
pixels dp/2 wide and averaged over 3 x 3 pixels (no holes where particles sit off the
grid; the edge blurs by 3/4 dp), empty pixels transparent, and drawn as one image, so a
panel of 10^6 particles costs what one of 10^3 does. Walls (walls.vtu, dummies.vtu) are
drawn in grey the same way, in 3D without the side walls facing the viewer; the axes are
equal, with a colour bar and the time in each panel."""

from __future__ import annotations

from pathlib import Path

import numpy as np

FIELDS = {"velocity": "|v| (m/s)", "pressure": "p (Pa)", "density": "rho (kg/m^3)", "vorticity": "|omega| (1/s)"}


def field_values(snap: dict, field: str) -> np.ndarray:
    """The scalar drawn for `field` from a snapshot's arrays."""
    if field not in FIELDS:
        raise ValueError(f"field {field!r}: choose one of {', '.join(FIELDS)}")
    if field not in snap:
        raise ValueError(f"field {field!r} is not in the snapshots (vorticity is written for alpha_vor runs only)")
    v = np.asarray(snap[field], float)
    return np.linalg.norm(v, axis=1) if v.ndim == 2 else v


def project(pos: np.ndarray, dim: int, view: str, dp: float,
            mid_y: float | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, z) of the particles drawn and the mask of those kept (3D: all, or the slice)."""
    pos = np.asarray(pos, float)
    if dim == 2 or pos.shape[1] == 2:  # the x-z plane already (snapshots pad it with z = 0)
        return pos[:, 0], pos[:, 1], np.ones(len(pos), bool)
    if view == "slice":
        y0 = float(np.median(pos[:, 1])) if mid_y is None else mid_y
        keep = np.abs(pos[:, 1] - y0) <= dp
    elif view == "projected":
        keep = np.ones(len(pos), bool)
    else:
        raise ValueError(f"view {view!r}: 'projected' or 'slice'")
    return pos[keep, 0], pos[keep, 2], keep


def binned(x, z, values, extent, pixel, smooth: int = 0) -> np.ndarray:
    """Mean of `values` per pixel (`pixel` wide) over extent = (x0, x1, z0, z1); NaN where
    empty. With `smooth` = k > 0 the sums and counts are averaged over (2k+1)^2 pixels
    first, so that particles off the pixel grid leave no holes: a pixel is drawn where
    that window holds at least half a particle."""
    x0, x1, z0, z1 = extent
    nx, nz = max(1, int(np.ceil((x1 - x0) / pixel))), max(1, int(np.ceil((z1 - z0) / pixel)))
    bins = [np.linspace(x0, x0 + nx * pixel, nx + 1), np.linspace(z0, z0 + nz * pixel, nz + 1)]
    s, _, _ = np.histogram2d(x, z, bins=bins, weights=values)
    n, _, _ = np.histogram2d(x, z, bins=bins)
    if smooth:
        from scipy.ndimage import uniform_filter

        size = 2 * smooth + 1
        s = uniform_filter(s, size, mode="constant")
        n = uniform_filter(n, size, mode="constant")
        n[n * size * size < 0.5] = 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, s / np.where(n > 0, n, 1.0), np.nan).T  # rows: z


class RunPictures:
    """Side views of one run folder's snapshots."""

    def __init__(self, run, field: str = "velocity", view: str = "projected"):
        import riada

        self.run = run if hasattr(run, "frames") else riada.read_run(run)
        if not self.run.frames:
            raise ValueError(f"{self.run.path}: no snapshots to draw")
        self.field, self.view = field, view
        case = self.run.case
        self.dim = int(case.get("dim", 3))
        self.dp = float(case.get("physics", {}).get("dp", 0.01))
        tanks = [w for w in case.get("walls", []) if w.get("kind") == "tank"]
        self.mid_y = 0.5 * (tanks[0]["lo"][1] + tanks[0]["hi"][1]) if tanks and self.dim == 3 else None
        self.walls = self._walls()
        self._extent = None
        self._snaps: dict[int, dict] = {}

    def _walls(self) -> np.ndarray:
        """The wall and dummy particles a side view shows. In 3D that leaves out the walls
        facing the viewer (the tank's side faces, and the dummies behind them), which would
        cover the whole picture: only what lies strictly between them is drawn (floor, end
        walls, lid, obstacles)."""
        from .io import read_particles

        parts = [read_particles(p)["position"] for p in (self.run.path / "walls.vtu", self.run.path / "dummies.vtu")
                 if p.exists()]
        if not parts:
            return np.zeros((0, 3))
        pts = np.concatenate(parts)
        if self.dim == 3 and len(parts[0]):
            ylo, yhi = parts[0][:, 1].min(), parts[0][:, 1].max()  # the side faces (walls.vtu: on the faces)
            pts = pts[(pts[:, 1] > ylo + 0.25 * self.dp) & (pts[:, 1] < yhi - 0.25 * self.dp)]
        return pts

    def extent(self) -> tuple[float, float, float, float]:
        """The drawing's box: walls and the first snapshot, padded by 2 dp."""
        if self._extent is None:
            first = self.snapshot(0)["position"]
            pts = np.concatenate([first, self.walls]) if len(self.walls) else first
            zc = 2 if self.dim == 3 else 1
            pad = 2 * self.dp
            self._extent = (pts[:, 0].min() - pad, pts[:, 0].max() + pad, pts[:, zc].min() - pad,
                            pts[:, zc].max() + pad)
        return self._extent

    def frame_index(self, t: float) -> int:
        return int(np.argmin(np.abs(np.asarray(self.run.times) - t)))

    def limits(self, frames: list[int]) -> tuple[float, float]:
        """Colour range over the frames drawn (the 1st-99th percentile: a spike does not wash out the rest)."""
        vals = np.concatenate([field_values(self.snapshot(k), self.field) for k in frames])
        lo, hi = np.percentile(vals, [1, 99]) if len(vals) else (0.0, 1.0)
        if self.field == "velocity":
            lo = 0.0
        return float(lo), float(max(hi, lo + 1e-12))

    def snapshot(self, k: int) -> dict:
        """Frame k's arrays, read once for the colour range and the panel (the last 8 kept:
        a movie reads thousands)."""
        if k not in self._snaps:
            if len(self._snaps) >= 8:
                self._snaps.pop(next(iter(self._snaps)))
            self._snaps[k] = self.run.snapshot(k)
        return self._snaps[k]

    def draw(self, ax, k: int, vmin: float, vmax: float, cmap: str = "viridis", front=None):
        """Panel of frame k on `ax`; returns the image (for a colour bar)."""
        snap = self.snapshot(k)
        x, z, keep = project(snap["position"], self.dim, self.view, self.dp, self.mid_y)
        ext = self.extent()
        if len(self.walls):
            wx, wz, _ = project(self.walls, self.dim, "projected", self.dp, self.mid_y)
            w = binned(wx, wz, np.ones(len(wx)), ext, self.dp / 2, smooth=1)
            ax.imshow(np.where(np.isnan(w), np.nan, 0.55), origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1,
                      interpolation="nearest")
        img = binned(x, z, field_values(snap, self.field)[keep], ext, self.dp / 2, smooth=1)
        im = ax.imshow(img, origin="lower", extent=ext, cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
        ax.set_aspect("equal")
        ax.set_xlim(ext[0], ext[1])
        ax.set_ylim(ext[2], ext[3])
        ax.set_title(f"t = {self.run.times[k]:.3f} s", loc="left", fontsize=8, pad=2)  # over the panel, not on a wall
        if front is not None:
            ax.axvline(front, color="r", lw=1.0, ls="--")
        return im


def lobovsky_front(case: dict, t: float) -> float | None:
    """The experiment's wave-front position x (m) at time t for a Lobovsky case (a 0.6 m
    column of H = 0.3 or 0.6 m: the digitised Fig. 12 of ../shared/validation/, x from
    the gate, a copy of which ships in riada/data/ with its provenance header), None for
    other cases, before the data start or after they end."""
    fluid = [f for f in case.get("fluid", []) if f.get("kind") == "box"]
    if not fluid:
        return None
    lo, hi = fluid[0]["lo"], fluid[0]["hi"]
    H, L = float(hi[-1] - lo[-1]), float(hi[0] - lo[0])
    name = {0.3: "H300", 0.6: "H600"}.get(round(H, 6))
    path = Path(__file__).with_name("data") / "lobovsky2014_wavefront_fig12.csv"
    if name is None or abs(L - 0.6) > 1e-6 or not path.exists():
        return None
    import pandas as pd

    d = pd.read_csv(path, comment="#")
    d = d[d["case"] == name].sort_values("T")
    T = t * np.sqrt(9.81 / H)
    if not len(d) or T < d["T"].iloc[0] or T > d["T"].iloc[-1]:
        return None
    return float(hi[0] + np.interp(T, d["T"], d["X_from_gate_over_H"]) * H)
