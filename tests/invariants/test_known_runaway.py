"""A recorded state of the 3D H30 dam break (dp = 0.02 m, t = 2.795 s) from which
the engine used to run away: one clumped bulk particle flipped its velocity each
step with growing amplitude, cs = 10 max|v| followed it, and the run stopped with a
time-step collapse at t = 2.82 s. The local acoustic time-step limit (C_ac,
docs/theory/time_step.md) cures it. With the paper's time step (C_ac = 0) it comes
back: with the paper's XSPH fast (a collapse, or max|v| 16 m/s within 0.05 s), with bounded XSPH (xsph.md) more slowly
(max|v| 7.4 m/s, cs 74 m/s 0.05 s later) - bounded XSPH is no substitute for C_ac."""

from pathlib import Path

import numpy as np
import pytest

import riada

STATE = Path(__file__).parent.parent / "data" / "h30_dp002_runaway_state.npz"


def run_from_recorded_state(**physics):
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02, dim=3, **physics)
    state = dict(np.load(STATE))
    sim.set_state(state)
    sim.advance(float(state["t"]) + 0.05)
    return sim.diagnostics


@pytest.mark.slow
def test_recorded_state_runs_on_without_blow_up():
    assert run_from_recorded_state().max_v < 2 * np.sqrt(9.81 * 0.3)


@pytest.mark.slow
def test_recorded_state_still_runs_away_with_bounded_xsph_and_the_papers_time_step():
    assert run_from_recorded_state(C_ac=0.0).max_v > 2 * np.sqrt(9.81 * 0.3)


@pytest.mark.slow
def test_recorded_state_runs_away_with_the_papers_time_step_and_xsph():
    # How far it gets in 0.05 s depends on rounding: the scalar gather collapsed the
    # step at t = 2.82 s; the vector gather (same sums, another order) reaches
    # max|v| = 16 m/s. Either is the run-away.
    try:
        d = run_from_recorded_state(C_ac=0.0, xsph_bounded=False)
    except riada.SimulationError as e:
        assert "time step collapsed" in str(e)
    else:
        assert d.max_v > 2 * np.sqrt(9.81 * 0.3)
