"""A recorded state of the 3D H30 dam break (dp = 0.02 m, t = 2.795 s, defaults)
from which the engine runs away: one clumped bulk particle flips its velocity each
step with growing amplitude, cs = 10 max|v| follows it, and the run stops with a
time-step collapse at t = 2.82 s (docs/theory/time_step.md, "Known problem").

This is an expected failure until the engine is fixed: when a change makes it pass,
strict xfail turns it red, and the mark should go."""

from pathlib import Path

import numpy as np
import pytest

import riada

STATE = Path(__file__).parent.parent / "data" / "h30_dp002_runaway_state.npz"


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=riada.SimulationError,
                   reason="open: variable-sound-speed runaway of a clumped particle (docs/theory/time_step.md)")
def test_recorded_state_runs_on_without_blow_up():
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=3)
    state = dict(np.load(STATE))
    sim.set_state(state)
    sim.advance(float(state["t"]) + 0.05)
    assert sim.diagnostics.max_v < 2 * np.sqrt(9.81 * 0.3)
