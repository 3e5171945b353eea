"""The energy watch (riada/energy_watch.py): a run whose E_kin + E_pot + E_elastic +
E_wall, less what a correction handed back, climbs above E0 warns, and past a second
limit stops as failed keeping its last good checkpoint; the real cases stay silent."""

import json
from pathlib import Path

import numpy as np
import pytest

import riada
from riada.energy_watch import energy_scale
from riada.io.checkpoint import read_checkpoint

CASES = Path(__file__).resolve().parents[2] / "cases"
# the sound speed rising from a very soft start without the pressure kept: the start-up rise, unbounded
MAKES_ENERGY = ["physics.dp=0.02", "physics.cs_min=3.7", "physics.cs_keep_pressure=false",
                "output.checkpoint_interval=0.01"]


def _run(tmp_path, name, sets, t_end):
    case = riada.load_case(CASES / "dam_break_2d.toml", sets)
    info = riada.Simulation.from_case(case, threads=1).run(tmp_path / name, t_end=t_end)
    return info, json.loads((tmp_path / name / "run.json").read_text())


def test_a_run_that_makes_energy_is_warned_then_stopped(tmp_path):
    info, rj = _run(tmp_path, "gain", MAKES_ENERGY, 0.5)
    assert info["status"] == rj["status"] == "failed"
    assert "run.stop_energy_gain" in rj["message"] and "above E0" in rj["message"]
    assert len(rj["warnings"]) == 1 and "energy from nowhere" in rj["warnings"][0]
    assert rj["t"] < 0.5
    # the last good state is kept: the checkpoint before the stop reads back, from before it
    state, meta = read_checkpoint(tmp_path / "gain" / "checkpoint.h5")
    assert state["t"] < rj["t"] and np.all(np.isfinite(state["velocity"]))


def test_between_the_limits_it_only_warns(tmp_path):
    """The start-up rise of the pressure not kept (about 1-2 % of E0 in 2D at dp 0.02) against
    a warning limit of 0.3 %: warned once, and the run goes on to its end."""
    sets = ["physics.dp=0.02", "physics.cs_keep_pressure=false", "run.max_energy_gain=0.003"]
    info, rj = _run(tmp_path, "warn", sets, 0.3)
    assert info["status"] == "finished"
    assert len(rj["warnings"]) == 1 and "above E0" in rj["warnings"][0]


@pytest.mark.parametrize("case, t_end", [("dam_break_2d.toml", 0.5), ("lobovsky_h30_dp0.02.toml", 0.3)])
def test_the_real_cases_stay_silent(tmp_path, case, t_end):
    c = riada.load_case(CASES / case, ["physics.dp=0.02"])
    riada.Simulation.from_case(c, threads=2).run(tmp_path / "r", t_end=t_end)
    rj = json.loads((tmp_path / "r" / "run.json").read_text())
    assert rj["status"] == "finished" and "warnings" not in rj, rj.get("warnings")


def test_the_limits_must_be_in_order_and_a_pushing_wall_is_refused():
    with pytest.raises(riada.CaseError, match="stop_energy_gain .* must exceed run.max_energy_gain"):
        riada.load_case(CASES / "dam_break_2d.toml", ["run.max_energy_gain=0.5", "run.stop_energy_gain=0.2"])
    with pytest.raises(riada.CaseError, match="dummy_p_min = 10000 Pa: a positive floor .* puts energy"):
        riada.load_case(CASES / "dam_break_2d.toml", ["physics.dummy_p_min=10000"])


def test_the_gain_does_not_depend_on_the_origin():
    g, m = (0.0, -9.81), 12.0
    box = ((0.0, 0.0), (1.0, 2.0))
    s0 = energy_scale(100.0, m, g, box)
    up = ((0.0, 50.0), (1.0, 52.0))  # the same case 50 m higher: E_pot + m g 50
    assert energy_scale(100.0 + m * 9.81 * 50.0, m, g, up) == pytest.approx(s0)
    assert s0 == pytest.approx(100.0)  # the box's bottom at z = 0
