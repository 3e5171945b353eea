"""Analysis of runs (issue 4): wave-front position, wall-impact counting. Pure
functions of arrays, usable on a running Simulation's fields or on a read run."""

from .front import front_position
from .impacts import count_impacts, impact_times

__all__ = ["count_impacts", "front_position", "impact_times"]
