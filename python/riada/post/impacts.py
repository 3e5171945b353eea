"""Counting wall impacts from a physical signal, with hysteresis.

Definition (docs/theory/analysis.md): an impact begins when the signal (e.g. the
horizontal force of the fluid on an end wall, N, or a pressure) rises above `high`
while no impact is in progress, and ends when it falls below `low` (< high). A signal
that chatters around one threshold therefore counts once; one that never reaches
`high` never counts. `min_gap` (s) further merges a rise that follows the end of the
previous impact too closely (a splash landing back during the same run-up).
"""

from __future__ import annotations

import numpy as np


def impact_times(t, signal, high: float, low: float | None = None, min_gap: float = 0.0) -> list[float]:
    """Times at which impacts begin."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(signal, dtype=float)
    if t.shape != s.shape or t.ndim != 1:
        raise ValueError(f"t and signal must be 1-D arrays of one length, got {t.shape} and {s.shape}")
    if np.any(np.diff(t) < 0):
        raise ValueError("t must be non-decreasing")
    low = 0.5 * high if low is None else low
    if not low < high:
        raise ValueError(f"low ({low}) must be below high ({high})")
    if min_gap < 0:
        raise ValueError(f"min_gap must be >= 0, got {min_gap}")
    starts: list[float] = []
    on, last_end = False, -np.inf
    for ti, si in zip(t, s):
        if not np.isfinite(si):
            continue
        if not on and si > high:
            on = True
            if ti - last_end >= min_gap or not starts:
                starts.append(float(ti))
        elif on and si < low:
            on, last_end = False, ti
    return starts


def count_impacts(t, signal, high: float, low: float | None = None, min_gap: float = 0.0) -> int:
    """Number of impacts (see impact_times)."""
    return len(impact_times(t, signal, high, low, min_gap))
