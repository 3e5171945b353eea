"""Ready-made set-ups from the geometry helpers (SPEC §4): the Lobovsky dam break
and a tank of still water. Used by the demo, the tests and the benchmarks; the
TOML case files describe the same geometry declaratively."""

from __future__ import annotations

import math

import numpy as np

from .case import Case
from .params import PhysicsParams
from .simulation import Simulation

# Lobovsky tank as the paper models it (SPEC §4): 1.60 x 0.15 x 0.60 m, column 0.60 m long.
LOBOVSKY_TANK = (1.60, 0.15, 0.60)
LOBOVSKY_COLUMN_LENGTH = 0.60


def _physics(dp: float, dim: int, cs_min: float, overrides: dict) -> PhysicsParams:
    g = (0.0, -9.81) if dim == 2 else (0.0, 0.0, -9.81)
    return PhysicsParams(**{"dp": dp, "cs_min": cs_min, "gravity": g, **overrides})


def tank_with_block(tank_size, block_size, dp: float, dim: int, cs_min: float, wall_spacing: float | None = None,
                    threads: int | None = None, t_end: float = 10.0, **physics) -> Simulation:
    """A fluid block at rest in the corner of an open tank, hydrostatic initial density:
    the case of one tank and one fluid box, built by the case builder (riada.case), so
    that a set-up and the same geometry in a case file give the same particles."""
    if dim == 2:  # the (x, z) plane: drop the width
        tank_size = (tank_size[0], tank_size[-1])
        block_size = (block_size[0], block_size[-1])
    params = _physics(dp, dim, cs_min, physics)
    tank = {"kind": "tank", "lo": [0.0] * dim, "hi": list(tank_size), "open_top": True}
    if wall_spacing is not None:
        tank["spacing"] = wall_spacing
    case = Case.model_validate({
        "schema_version": 1, "name": "setup", "dim": dim, "physics": params.model_dump(), "run": {"t_end": t_end},
        "walls": [tank], "fluid": [{"kind": "box", "lo": [0.0] * dim, "hi": list(block_size)}]})
    return Simulation.from_case(case, threads=threads)


def lobovsky_dam_break(H: float = 0.3, dp: float = 0.02, dim: int = 3, cs_min: float | None = None,
                       threads: int | None = None, **physics) -> Simulation:
    """The Lobovsky dam break of SPEC §4: column 0.60 m x H against the left wall,
    released at t = 0. cs_min defaults to the paper's: 7 m/s for H30, 10 m/s for H60
    (about 4 sqrt(g H) in between)."""
    if cs_min is None:
        cs_min = 7.0 if abs(H - 0.3) < 1e-9 else 10.0 if abs(H - 0.6) < 1e-9 else 4.1 * math.sqrt(9.81 * H)
    L, W, T = LOBOVSKY_TANK
    return tank_with_block((L, W, T), (LOBOVSKY_COLUMN_LENGTH, W, H), dp, dim, cs_min, threads=threads, **physics)


def still_water(length: float = 0.3, width: float = 0.15, depth: float = 0.2, dp: float = 0.02, dim: int = 3,
                cs_min: float | None = None, wall_spacing: float | None = None, threads: int | None = None,
                **physics) -> Simulation:
    """A tank filled to `depth` with water at rest (hydrostatic initial density)."""
    if cs_min is None:
        cs_min = 10.0 * math.sqrt(9.81 * depth)
    return tank_with_block((length, width, depth * 1.5), (length, width, depth), dp, dim, cs_min,
                           wall_spacing=wall_spacing, threads=threads, **physics)


def fluid_depth(sim: Simulation) -> float:
    """Depth of the water the particles stand for: volume / tank floor area, taken from
    the lattice (n * dp^dim over the floor covered)."""
    pos = sim.fields["position"]
    dp = sim.params.dp
    floor = np.prod(pos[:, :-1].max(axis=0) - pos[:, :-1].min(axis=0) + dp)
    return sim.n_fluid * dp**sim.dim / floor
