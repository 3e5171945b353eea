"""Wave-front position of a dam break: how far along x the surge tip has run.

Definition (documented in docs/theory/analysis.md): among the fluid particles within
`band` of the floor (default 3 dp: the surge tip runs along the floor), the x of the
(`skip` + 1)-th most advanced one. Skipping the first `skip` particles (default 2)
keeps a few detached droplets ahead of the tip from counting as the front; a real
surge tip is many particles deep, so the estimate moves by well under dp when skip
changes by one.
"""

from __future__ import annotations

import numpy as np


def front_position(pos: np.ndarray, dp: float, floor: float = 0.0, band: float | None = None, skip: int = 2,
                   axis: int = 0, direction: int = 1) -> float:
    """Front position (m) from particle positions `pos` (n, dim); the last coordinate
    is up; `direction` -1 for a front that runs toward -x (the most advanced particles
    are then the lowest x). NaN when no particle lies in the floor band."""
    pos = np.asarray(pos, dtype=float)
    if pos.ndim != 2 or pos.shape[1] not in (2, 3):
        raise ValueError(f"pos: expected shape (n, 2) or (n, 3), got {pos.shape}")
    if skip < 0:
        raise ValueError(f"skip must be >= 0, got {skip}")
    band = 3.0 * dp if band is None else band
    if direction not in (1, -1):
        raise ValueError(f"direction must be 1 or -1, got {direction}")
    x = direction * pos[pos[:, -1] <= floor + band, axis]
    if len(x) == 0:
        return float("nan")
    k = min(skip, len(x) - 1)
    return direction * float(np.partition(x, len(x) - 1 - k)[len(x) - 1 - k])
