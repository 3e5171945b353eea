"""A fluid store whose particle count changes (DESIGN.md "Born and removed particles"):
particles join with new ids and the capacity grows by steps, not by one; flagged
particles leave by truncation; a state with another particle set (a checkpoint's after
particles came and went) replaces the set and continues bit for bit; an older checkpoint
(no ids) still loads."""

import numpy as np
import pytest

import riada
from riada import Simulation
from riada.io import read_checkpoint, write_checkpoint

CASES = riada.__file__ and __import__("pathlib").Path(__file__).resolve().parents[2] / "cases"


def _sim():
    case = riada.load_case(CASES / "dam_break_2d.toml", ["physics.dp=0.02", "run.threads=1"])
    return Simulation.from_case(case), case


def test_particles_join_with_new_ids_and_the_capacity_grows_by_steps():
    sim, _ = _sim()
    n0 = sim.n_fluid
    assert sim._solver.capacity == n0
    caps = []
    for k in range(20):  # one particle at a time, as an inlet would add them
        ids = sim.add_particles([[0.3 + 0.001 * k, 0.5]])
        assert ids.tolist() == [n0 + k]
        caps.append(sim._solver.capacity)
    assert sim.n_fluid == n0 + 20
    assert len(set(caps)) == 1 and caps[0] >= n0 * 1.5  # one growth for all twenty
    f = sim.fields_by_id()
    assert f["id"].tolist() == list(range(n0 + 20))
    assert np.allclose(f["position"][-1], [0.319, 0.5], atol=1e-6)
    d = sim.step(5)
    assert d.n_fluid == n0 + 20 and np.all(np.isfinite(sim.fields["position"]))


def test_flagged_particles_leave_and_the_others_keep_their_ids():
    sim, _ = _sim()
    n0 = sim.n_fluid
    sim.step(2)
    before = sim.fields_by_id()
    left = sim.remove_particles([0, 5, n0 - 1, 10**6])
    assert left == n0 - 3 == sim.n_fluid
    after = sim.fields_by_id()
    keep = ~np.isin(before["id"], [0, 5, n0 - 1])
    assert np.array_equal(after["id"], before["id"][keep])
    assert np.array_equal(after["position"], before["position"][keep])
    ids = sim.add_particles([[0.3, 0.5]])
    assert ids.tolist() == [n0]  # ids are never reused
    sim.step(3)
    assert sim.diagnostics.n_fluid == n0 - 2


def test_a_state_with_another_particle_set_continues_bit_for_bit(tmp_path):
    sim, case = _sim()
    sim.step(3)
    sim.remove_particles(np.arange(0, 40, 3))
    sim.add_particles([[0.35, 0.45], [0.37, 0.45]], vel=[[0.1, 0.0], [0.1, 0.0]])
    sim.step(2)
    write_checkpoint(tmp_path / "c.h5", sim.get_state(), {"fingerprint": "x", "e0": 1.0, "frame": 0})
    state, _ = read_checkpoint(tmp_path / "c.h5")
    sim.step(10)
    other = Simulation.from_case(case)  # built with the case's own particles
    other.set_state(state)
    assert other.n_fluid == state["position"].shape[0] and int(other._solver.next_id) == state["next_id"]
    other.step(10)
    a, b = sim.get_state(), other.get_state()
    for k in ("id", "position", "velocity", "density"):
        assert np.array_equal(a[k], b[k]), k
    assert a["steps"] == b["steps"]


def test_a_checkpoint_without_ids_still_loads(tmp_path):
    sim, case = _sim()
    sim.step(2)
    state = sim.get_state()
    for k in ("id", "next_id", "crossed_removed"):
        del state[k]
    other = Simulation.from_case(case)
    other.set_state(state)
    assert np.array_equal(other.get_state()["position"], sim.get_state()["position"])
    assert int(other._solver.next_id) == sim.n_fluid


def test_bad_states_are_refused():
    sim, _ = _sim()
    state = sim.get_state()
    state["id"] = state["id"][::-1].copy()
    with pytest.raises(ValueError, match="increasing order"):
        sim.set_state(state)
