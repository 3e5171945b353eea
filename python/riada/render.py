"""`riada render RUN_DIR --out run.mp4`: a movie of a run's snapshots (issue 23), one
frame per snapshot, drawn by riada/pictures.py (side view, one colour scale for the whole
movie, walls grey, the time in the corner) and encoded by imageio: MP4 through
imageio-ffmpeg (whose wheel ships the ffmpeg binary), GIF through pillow."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from .pictures import FIELDS, RunPictures, lobovsky_front


def render(run_dir: str | Path, out: str | Path, field: str = "velocity", view: str = "projected", fps: int = 20,
           every: int = 1, width_px: int = 1280, progress: Callable[[int, int], None] | None = None) -> Path:
    """Write the movie `out` (.mp4 or .gif) of the run folder's snapshots (every
    `every`-th one); `progress(done, total)` after each frame. Returns its path."""
    import imageio.v2 as imageio
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise ValueError(f"{out}: the movie is written as .mp4 or .gif")
    pics = RunPictures(run_dir, field=field, view=view)
    frames = list(range(0, len(pics.run.frames), max(1, every)))
    vmin, vmax = pics.limits(frames[:: max(1, len(frames) // 8)])  # the scale from a sample of frames
    x0, x1, z0, z1 = pics.extent()
    dpi = 100
    w = width_px / dpi
    h = max(2.0, w * (z1 - z0) / (x1 - x0) * 0.85 + 0.8)
    h = round(h * dpi / 16) * 16 / dpi  # whole macro blocks: the encoder does not rescale
    fig = plt.figure(figsize=(w, h), dpi=dpi)
    ax = fig.add_axes([0.06, 0.12, 0.80, 0.80])
    cax = fig.add_axes([0.88, 0.12, 0.02, 0.80])
    kw = {"fps": fps} if suffix == ".mp4" else {"duration": 1.0 / fps, "loop": 0}
    if suffix == ".mp4":
        kw.update(codec="libx264", quality=7, macro_block_size=16)
    with imageio.get_writer(out, **kw) as writer:
        for i, k in enumerate(frames):
            ax.clear()
            cax.clear()
            im = pics.draw(ax, k, vmin, vmax, front=lobovsky_front(pics.run.case, pics.run.times[k]))
            ax.set(xlabel="x (m)", ylabel="z (m)")
            fig.colorbar(im, cax=cax, label=FIELDS[field])
            fig.canvas.draw()
            writer.append_data(np.asarray(fig.canvas.buffer_rgba())[:, :, :3])
            if progress:
                progress(i + 1, len(frames))
    plt.close(fig)
    return out
