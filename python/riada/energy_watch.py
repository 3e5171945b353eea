"""The run's energy watch: a closed flow cannot gain mechanical energy.

The budget is E_kin + E_pot + E_elastic + E_wall (what the fluid moves with, what gravity
and the equation of state hold, and what Lennard-Jones walls hold), less what a
correction handed back (e_injected). Viscosity and the density filter only take energy
out, so the budget stays at or below its value at t = 0; a run whose budget climbs is
making energy from nowhere (a setting that pushes by construction, an instability that
has not gone non-finite yet). The gain is measured against E0 above the domain's lowest
point along gravity, so that it does not depend on where the case puts its origin.

Above run.max_energy_gain the run warns (progress line and run.json "warnings"); above
run.stop_energy_gain it stops as "failed", keeping the last checkpoint and snapshots it
wrote before (docs/user/cases.md, "Energy watch").
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

import numpy as np


class EnergyGainError(RuntimeError):
    """The budget rose past run.stop_energy_gain."""


def budget(d) -> float:
    """E_kin + E_pot + E_elastic + E_wall - e_injected (J) of a Diagnostics."""
    return d.e_kin + d.e_pot + d.e_elastic + d.e_wall - d.e_injected


def energy_scale(e_budget0: float, fluid_mass: float, gravity, domain) -> float:
    """E0 measured from the lowest point of the domain along gravity (J): the potential
    energy is sum m (-g . r), so the lowest it can be is M min over the box's corners."""
    g = np.asarray(gravity, float)
    lowest = min(float(-g @ np.asarray(c, float)) for c in product(*zip(*domain)))
    return e_budget0 - fluid_mass * lowest


@dataclass
class EnergyWatch:
    e_budget0: float   # the budget at t = 0 (J)
    scale: float       # E0 above the domain's lowest point (J)
    warn_at: float     # run.max_energy_gain (fraction of scale)
    stop_at: float     # run.stop_energy_gain
    warned: bool = False

    def gain(self, d) -> float:
        return (budget(d) - self.e_budget0) / self.scale if self.scale > 0 else 0.0

    def check(self, d) -> str | None:
        """A warning the first time the gain passes warn_at (None otherwise); raises
        EnergyGainError past stop_at."""
        g = self.gain(d)
        if g > self.stop_at:
            raise EnergyGainError(
                f"the fluid's mechanical energy rose {100 * g:.1f} % above E0 by t = {d.t:.4f} s with nothing to "
                f"supply it (limit run.stop_energy_gain = {self.stop_at:g}): a setting makes energy, or the run is "
                "going unstable; the last checkpoint and snapshots before this are kept")
        if g > self.warn_at and not self.warned:
            self.warned = True
            return (f"energy from nowhere: E_kin + E_pot + E_elastic + E_wall - e_injected is {100 * g:.1f} % above E0 "
                    f"at t = {d.t:.4f} s (warning at run.max_energy_gain = {self.warn_at:g}; the run stops at "
                    f"run.stop_energy_gain = {self.stop_at:g})")
        return None
