"""Analysis of runs (issue 4): wave-front position, wall-impact counting, the energy
budget, the fluid fraction. Pure functions of arrays or time series, usable on a running Simulation's
fields or on a read run (riada.read_run)."""

from .dam_break import EnergyBudget, Impacts, energy_budget, rest_load, run_impacts, smooth, wall_impacts
from .front import front_position
from .impacts import count_impacts, impact_times
from .packing import fluid_fraction

__all__ = ["EnergyBudget", "Impacts", "count_impacts", "energy_budget", "fluid_fraction", "front_position", "impact_times",
           "rest_load", "run_impacts", "smooth", "wall_impacts"]
