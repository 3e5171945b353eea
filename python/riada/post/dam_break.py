"""Dam-break analysis of a run's time series (docs/theory/analysis.md): how many times
the wave front hits the tank's end walls, and the paper's energy budget (Table 4).

Wall impacts. The signal is the fluid's load on each end wall (time-series columns
F_xlo, the upstream wall, and F_xhi, the downstream one). Loads are compared with
F_rest, the hydrostatic thrust on an end wall of the same water at rest,
F_rest = rho0 g d^2 W / 2 with d = V / (L W) (2D: W = 1, loads per metre). Rules:

1. each load is smoothed by a centred moving average over `window` (0.05 s), so
   that the chatter of single wall particles does not count;
2. an impact begins when the smoothed load rises above `high` F_rest (2: the depth at
   the wall is sqrt(2) times the rest depth, or a dynamic load as large) and ends when
   it falls below `low` F_rest (1.25); a rise within `min_gap` (0.5 s) of the end of
   the previous impact on the same wall is the same run-up (a jet falling back);
3. on the upstream wall nothing counts before the first impact on the downstream
   wall: until the front has come back, that wall's load is the collapsing column
   itself, not a wave;
4. impacts that begin on both walls within `burst_window` (0.1 s) of each other are a
   pressure burst, not a front, and neither counts (they are listed in `bursts`): one
   front cannot be at both ends of the tank at once, it needs at least L / (2 sqrt(g H))
   (0.47 s for H30, 0.33 s for H60) to cross; analysis.md lists this as rule 5. A burst is the whole water volume
   ringing acoustically, which the paper preset's time step can let through
   (docs/theory/time_step.md).
The count is the number of impacts on both walls that begin by `t_end`.

With `alternate=True` an impact counts only if the previous counted one was on the other
wall: a sloshing front runs from one end to the other, so a second rise on the same wall
(a splash falling back later than `min_gap`) is not a new hit of the front. Off by
default; both counts are reported in docs/theory/ucorr.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .impacts import impact_times

G = 9.81
_trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy < 2 has only trapz


def rest_load(volume: float, length: float, width: float = 1.0, rho0: float = 1000.0, g: float = G) -> float:
    """Hydrostatic thrust (N; 2D: N/m with width 1) of `volume` of water at rest in a
    tank of floor `length` x `width` on one end wall."""
    d = volume / (length * width)
    return 0.5 * rho0 * g * d * d * width


def smooth(t, x, window: float) -> np.ndarray:
    """Centred moving average over `window` seconds of a uniformly sampled signal."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    if len(t) < 2 or window <= 0:
        return x.copy()
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(window / dt)))
    if k % 2 == 0:
        k += 1
    pad = k // 2
    xp = np.pad(x, pad, mode="edge")
    return np.convolve(xp, np.ones(k) / k, mode="valid")


@dataclass
class Impacts:
    count: int
    times_lo: list[float]   # impact starts on the end wall at x low (upstream in the Lobovsky tank)
    times_hi: list[float]   # ... and on the one at x high
    F_rest: float
    high: float
    low: float
    bursts: list[float] = field(default_factory=list)  # starts dropped as pressure bursts (rule 4 above)

    @property
    def times(self) -> list[float]:
        return sorted(self.times_lo + self.times_hi)


def flow_direction(case: dict) -> int:
    """+1 where a case's water starts in the low-x half of its first tank (the front runs
    toward +x, the upstream wall is x low), -1 where it starts in the high-x half; from
    the [[fluid]] boxes' centre of volume (+1 without boxes or a tank)."""
    tanks = [w for w in case.get("walls", []) if w.get("kind") == "tank"]
    boxes = [f for f in case.get("fluid", []) if f.get("kind") == "box"]
    if not tanks or not boxes:
        return 1
    vol = [float(np.prod(np.subtract(b["hi"], b["lo"]))) for b in boxes]
    x = sum(v * (b["lo"][0] + b["hi"][0]) / 2 for v, b in zip(vol, boxes)) / max(sum(vol), 1e-300)
    return 1 if x <= (tanks[0]["lo"][0] + tanks[0]["hi"][0]) / 2 else -1


def wall_impacts(ts: pd.DataFrame, F_rest: float, high: float = 2.0, low: float = 1.25, window: float = 0.05,
                 min_gap: float = 0.5, t_end: float | None = None, alternate: bool = False,
                 burst_window: float = 0.1, upstream: str = "lo") -> Impacts:
    """Impacts of the wave front on the two end walls (rules in the module doc;
    burst_window = 0 turns rule 4 off). `upstream`: the end wall the water rests on at
    t = 0, "lo" (x low, the Lobovsky tank) or "hi" (a reservoir at the far end); the
    Impacts' lo and hi lists stay those of the walls at x low and x high."""
    if F_rest <= 0:
        raise ValueError(f"F_rest must be positive, got {F_rest}")
    if burst_window < 0:
        raise ValueError(f"burst_window must be >= 0, got {burst_window}")
    for c in ("t", "F_xlo", "F_xhi"):
        if c not in ts:
            raise ValueError(f"time series has no column {c!r} (a run from before riada 0.1 wall loads?)")
    t = ts["t"].to_numpy(float)
    if t_end is not None:
        keep = t <= t_end + 1e-9
        ts, t = ts[keep], t[keep]
    if upstream not in ("lo", "hi"):
        raise ValueError(f"upstream must be 'lo' or 'hi', got {upstream!r}")
    down_col, up_col = ("F_xhi", "F_xlo") if upstream == "lo" else ("F_xlo", "F_xhi")
    # below, "hi" is the downstream wall and "lo" the upstream one, whichever end each is
    hi = impact_times(t, smooth(t, ts[down_col], window), high * F_rest, low * F_rest, min_gap)
    lo_all = impact_times(t, smooth(t, ts[up_col], window), high * F_rest, low * F_rest, min_gap)
    first = hi[0] if hi else np.inf
    lo = [x for x in lo_all if x > first]
    bursts: list[float] = []
    if burst_window > 0:  # after rule 3: the collapsing column's own load is not a burst
        bursts = sorted([x for x in hi if any(abs(x - y) <= burst_window for y in lo)]
                        + [y for y in lo if any(abs(x - y) <= burst_window for x in hi)])
        hi = [x for x in hi if x not in bursts]
        lo = [y for y in lo if y not in bursts]
    if alternate:
        events = sorted([(x, "hi") for x in hi] + [(x, "lo") for x in lo])
        kept, last = [], None
        for x, wall in events:
            if wall != last:
                kept.append((x, wall))
                last = wall
        hi = [x for x, w in kept if w == "hi"]
        lo = [x for x, w in kept if w == "lo"]
    if upstream == "hi":
        lo, hi = hi, lo
    return Impacts(len(hi) + len(lo), lo, hi, F_rest, high * F_rest, low * F_rest, bursts)


def run_impacts(run, **kw) -> Impacts:
    """wall_impacts of a read run (riada.read_run) of a dam break in a tank: F_rest
    from the first tank of the case and the fluid volume (n_fluid dp^dim)."""
    case = run.case
    tanks = [w for w in case.get("walls", []) if w.get("kind") == "tank"]
    if not tanks:
        raise ValueError(f"{run.path}: the case has no tank, so no end walls to count impacts on")
    lo, hi = np.asarray(tanks[0]["lo"], float), np.asarray(tanks[0]["hi"], float)
    dim = int(case["dim"])
    dp = float(case["physics"]["dp"])
    n = int(run.info["particles"]["fluid"])
    L = hi[0] - lo[0]
    W = hi[1] - lo[1] if dim == 3 else 1.0
    F_rest = rest_load(n * dp**dim, L, W, float(case["physics"].get("rho0", 1000.0)),
                       abs(float(case["physics"]["gravity"][-1])))
    kw.setdefault("upstream", "lo" if flow_direction(case) > 0 else "hi")
    return wall_impacts(run.timeseries, F_rest, **kw)


@dataclass
class EnergyBudget:
    E0: float               # initial E_kin + E_pot (J)
    E_end: float
    E_integral: float       # int_0^T E_total dt (J s), paper Table 4 "Energia total x t"
    dE_end: float           # Delta E injected by U_corr by T (J)
    dE_integral: float      # int_0^T Delta E dt (J s), paper Table 4 "Delta Energia x t"
    T: float


def energy_budget(ts: pd.DataFrame) -> EnergyBudget:
    """The paper's Table 4 quantities from a time series (trapezoidal integrals over
    its rows, every output.timeseries_interval)."""
    t = ts["t"].to_numpy(float)
    E = ts["e_total"].to_numpy(float)
    dE = ts["e_injected"].to_numpy(float) if "e_injected" in ts else np.zeros_like(t)
    return EnergyBudget(float(E[0]), float(E[-1]), float(_trapezoid(E, t)), float(dE[-1]),
                        float(_trapezoid(dE, t)), float(t[-1]))
