"""Open boundaries (docs/theory/open_boundaries.md) on a short 2D channel at dp 0.02:
the mass books close exactly (what the domain holds = what it held + in - out), the inlet
delivers its imposed discharge, ids stay unique and are never reused, a run resumes bit for
bit with the inlet and outlet active, and bad input is refused naming the key."""

import json

import numpy as np
import pandas as pd
import pytest

import riada
from riada import Simulation
from riada.case import CaseError
from riada.io import read_checkpoint

CHANNEL = """
schema_version = 1
name = "channel2d"
dim = 2
[physics]
dp = 0.02
cs_min = 15.0
[[walls]]
kind = "tank"
lo = [0.0, 0.0]
hi = [2.0, 0.5]
open = ["x-", "x+"]
[[fluid]]
kind = "box"
lo = [0.0, 0.0]
hi = [2.0, 0.2]
[[open_boundaries]]
kind = "inlet"
at = [0.2, 0.0]
normal = [1.0, 0.0]
lo = [0.0, 0.01]
hi = [0.2, 0.45]
velocity = 0.3
level = 0.21
[[open_boundaries]]
kind = "outlet"
at = [1.8, 0.0]
normal = [-1.0, 0.0]
lo = [1.8, 0.01]
hi = [2.0, 0.45]
level = 0.21
density = "hydrostatic"
[run]
t_end = 2.0
threads = 1
[output]
interval = 0.5
timeseries_interval = 0.01
checkpoint_interval = 0.5
"""


def _case(tmp_path, text=CHANNEL, name="channel.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.slow
def test_mass_books_close_and_the_inlet_delivers_its_discharge(tmp_path):
    case = riada.load_case(_case(tmp_path))
    sim = Simulation.from_case(case)
    ids0 = set(np.array(sim._solver.id()).tolist())
    info = sim.run(tmp_path / "run")
    assert info["status"] == "finished"
    mb = info["mass_balance"]
    assert abs(mb["imbalance"]) < 1e-12
    assert mb["mass_in"] == pytest.approx(0.06 * 1000 * 2.0, rel=0.10) and mb["mass_out"] > 0  # Q rho0 t
    ts = pd.read_csv(tmp_path / "run" / "timeseries.csv")
    # the domain's mass follows the books row by row
    m_in = ts[[c for c in ts.columns if c.startswith("m_in_")]].sum(axis=1)
    m_out = ts[[c for c in ts.columns if c.startswith("m_out_")]].sum(axis=1)
    assert np.allclose(ts["m_fluid"], ts["m_fluid"].iloc[0] + m_in - m_out, rtol=0, atol=1e-9)
    # U = 0.3 m/s over the 0.2 m below the level (bed surface at dp/2): 0.06 m^2/s
    late = ts[(ts["t"] > 0.5)]
    q_in = late["Q_inlet0"].mean()
    assert q_in == pytest.approx(0.06, rel=0.10)
    ids = np.array(sim._solver.id())
    assert len(np.unique(ids)) == len(ids)
    assert int(sim._solver.next_id) > max(ids0) + 1 + 100  # inflow made particles ...
    assert not ids0 <= set(ids.tolist())  # ... and outflow removed some of the first ones


@pytest.mark.slow
def test_resume_with_inlet_and_outlet_active_is_bit_identical(tmp_path):
    case = riada.load_case(_case(tmp_path), ["run.t_end=1.0"])
    ref, split = tmp_path / "ref", tmp_path / "split"
    Simulation.from_case(case).run(ref)
    Simulation.from_case(case).run(split, t_end=0.5)
    mid, _ = read_checkpoint(split / "checkpoint.h5")
    assert mid["t"] == 0.5 and mid["next_id"] > len(mid["id"]) - 1
    Simulation.from_case(case).run(split, resume=True)
    a, _ = read_checkpoint(ref / "checkpoint.h5")
    b, _ = read_checkpoint(split / "checkpoint.h5")
    assert a["t"] == b["t"] == 1.0 and a["steps"] == b["steps"]
    for k in ("id", "position", "velocity", "density", "zone", "open_mass_in", "open_mass_out"):
        assert np.array_equal(a[k], b[k]), k
    ja, jb = (json.loads((p / "run.json").read_text())["mass_balance"] for p in (ref, split))
    assert ja["fluid_mass"] == jb["fluid_mass"] and ja["mass_in"] == jb["mass_in"]


@pytest.mark.parametrize("edit, words", [
    (("velocity = 0.3", "discharge = -0.1"), "discharge"),
    (("velocity = 0.3", "velocity = 0.3\ndischarge = 0.06"), "one of velocity"),
    (("velocity = 0.3\n", ""), "none given"),
    (("normal = [1.0, 0.0]", "normal = [-1.0, 0.0]"), "points away from the fluid"),
    (("lo = [1.8, 0.01]", "lo = [0.1, 0.01]"), "overlaps open_boundaries[0]"),
    (("velocity = 0.3", "velocity_table = \"speed.csv\""), "ends at t = 1"),
    (("velocity = 0.3", "velocity_table = \"bad.csv\""), "do not increase at row 3"),
])
def test_bad_open_boundaries_are_refused_naming_the_key(tmp_path, edit, words):
    (tmp_path / "speed.csv").write_text("t,u\n0,0.1\n1,0.3\n")
    (tmp_path / "bad.csv").write_text("t,u\n0,0.1\n2,0.3\n1,0.3\n")
    path = _case(tmp_path, CHANNEL.replace(*edit, 1))
    with pytest.raises(CaseError, match=__import__("re").escape(words)):
        Simulation.from_case(riada.load_case(path))


def test_a_speed_table_drives_the_inlet(tmp_path):
    (tmp_path / "speed.csv").write_text("t,u\n0,0.1\n0.2,0.1\n0.4,0.4\n5,0.4\n")
    case = riada.load_case(_case(tmp_path, CHANNEL.replace("velocity = 0.3", 'velocity_table = "speed.csv"', 1)))
    sim = Simulation.from_case(case)
    z = np.asarray(sim._solver.zone())
    for t_end, u in ((0.1, 0.1), (0.5, 0.4)):
        sim.advance(t_end)
        z = np.asarray(sim._solver.zone())
        v = np.asarray(sim.fields["velocity"])[: len(z)]
        assert np.allclose(v[z == 1], [u, 0.0], atol=1e-6)  # the inlet's buffer moves at U(t) n


def test_a_run_whose_inlet_outgrows_max_particles_stops_keeping_its_checkpoint(tmp_path):
    """No outlet and a wall downstream: the inlet fills the channel, and the run stops as
    failed once the count passes run.max_particles, its last checkpoint the state before."""
    text = CHANNEL.replace('open = ["x-", "x+"]', 'open = ["x-"]')
    text = text[: text.index("[[open_boundaries]]\nkind = \"outlet\"")] + text[text.index("[run]"):]
    from riada.case.estimate import estimate

    case = riada.load_case(_case(tmp_path, text))
    sim = Simulation.from_case(case)
    n0 = sim.n_fluid + sim.diagnostics.n_boundary + sim.n_dummy
    # the build's estimate (an upper bound) must pass; the inlet (0.3 m/s over 10 rows at
    # dp 0.02) then adds about 150 particles a second
    limit = max(int(estimate(case).particles) + 1, n0) + 40
    t_past = (limit - n0) / 150.0
    case = riada.load_case(_case(tmp_path, text), [f"run.t_end={t_past + 2.0}", f"run.max_particles={limit}",
                                                    "output.checkpoint_interval=0.1"])
    info = Simulation.from_case(case).run(tmp_path / "out")
    assert info["status"] == "failed" and "run.max_particles" in info["message"], info
    assert 0.5 * t_past < info["t"] < t_past + 1.0, (info["t"], t_past)
    state, _ = read_checkpoint(tmp_path / "out" / "checkpoint.h5")
    assert state["t"] < info["t"] and len(state["id"]) <= limit - (n0 - sim.n_fluid)
