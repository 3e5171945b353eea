"""The CUDA backend against the serial one (issue 19), on a device only: marked
`gpu`, skipped with the reason where there is none (tests/conftest.py). The case is the
3D Lobovsky H30 dam break at dp = 0.02 m with the paper's full model (paper preset,
alpha_vor, U_corr), cases/lobovsky_h30_dp0.02_ucorr.toml.

float32 sums in another order (the direct walk, CUB's reduction tree) round
differently from the host's blocked ones, so fields agree within float32 tolerance,
not bit for bit; benchmarks/gpu_check.sh runs these tests and cpp/tests/cuda_check.cu."""

from pathlib import Path

import json

import numpy as np
import pytest

import riada
from riada import post

pytestmark = pytest.mark.gpu

CASES = Path(__file__).resolve().parents[2] / "cases"
CASE = CASES / "lobovsky_h30_dp0.02_ucorr.toml"


def build(backend, *overrides):
    return riada.Simulation.from_case(riada.load_case(CASE, list(overrides)), backend=backend)


def test_the_device_primitives_give_the_serial_backend_s_sort_sums_and_pairs():
    """At t = 0 both hold the same particles: the counting sort (with ties by id) gives
    the same order, the reductions the same diagnostics, the pair walk the same count."""
    a, b = build("serial"), build("cuda")
    assert np.array_equal(np.asarray(a._solver.id()), np.asarray(b._solver.id()))
    assert a._solver.n_active == b._solver.n_active
    assert a.count_pairs() == b.count_pairs()
    da, db = a.diagnostics, b.diagnostics
    for k in ("e_kin", "e_pot", "rho_mean", "rho_std", "max_v"):
        assert getattr(db, k) == pytest.approx(getattr(da, k), rel=1e-5, abs=1e-9), k
    a._solver.evaluate_rates(), b._solver.evaluate_rates()
    np.testing.assert_allclose(np.asarray(b._solver.dvdt()), np.asarray(a._solver.dvdt()), rtol=1e-4, atol=1e-3)
    np.testing.assert_allclose(np.asarray(b._solver.drho()), np.asarray(a._solver.drho()), rtol=1e-4, atol=1e-2)


def test_fields_after_50_steps_agree_within_float32_tolerance():
    a, b = build("serial"), build("cuda")
    a.step(50), b.step(50)
    sa, sb = a.get_state(), b.get_state()
    dp, vmax = a.params.dp, max(a.diagnostics.max_v, 1e-3)
    assert np.max(np.abs(sb["position"] - sa["position"])) < 1e-3 * dp
    assert np.max(np.abs(sb["velocity"] - sa["velocity"])) < 1e-3 * vmax
    assert np.max(np.abs(sb["density"] - sa["density"])) < 0.05  # kg/m^3, of 1000
    assert b.diagnostics.e_kin == pytest.approx(a.diagnostics.e_kin, rel=1e-3)


def test_energy_injected_energy_and_front_after_half_a_second_within_one_percent():
    out = {}
    for backend in ("serial", "cuda"):
        sim = build(backend)
        d = sim.advance(0.5)
        out[backend] = (d.e_total, d.e_injected, post.front_position(sim.get_state()["position"], sim.params.dp))
    (ea, ia, fa), (eb, ib, fb) = out["serial"], out["cuda"]
    assert eb == pytest.approx(ea, rel=0.01)
    assert ib == pytest.approx(ia, rel=0.01)
    assert fb == pytest.approx(fa, rel=0.01)


def test_fields_on_the_device_are_copies_and_set_field_writes_them():
    sim = build("cuda")
    s = sim._solver
    assert type(s).host_memory is False
    v = s.vel()
    assert not v.flags.writeable  # a write into a copy would be lost: numpy refuses it
    w = np.full_like(np.asarray(v), 0.5)
    s.set_field("vel", w)
    s.sync()
    assert np.array_equal(np.asarray(s.vel()), w)
    assert sim.device["memory_used_by_solver"] == sim.bytes_allocated > 0


@pytest.mark.parametrize("first,second", [("cuda", "cpu"), ("cpu", "cuda")])
def test_a_checkpoint_written_on_one_backend_resumes_on_the_other(tmp_path, first, second):
    over = ["output.checkpoint_interval=0.05", "output.interval=0.05"]
    straight = build("serial", *over).advance(0.1)
    sim = build(first, *over)
    sim.run(tmp_path / "run", t_end=0.05)
    case = riada.load_case(CASE, over)
    info = riada.Simulation.from_case(case, backend=second).run(tmp_path / "run", t_end=0.1, resume=True)
    assert info["status"] == "finished" and info["t"] == pytest.approx(0.1)
    assert info["build"]["backend"] == ("openmp" if second == "cpu" else "cuda")
    assert (info["device"] is None) == (second == "cpu")
    assert json.loads((tmp_path / "run" / "run.json").read_text())["t"] == pytest.approx(0.1)
    d = riada.read_run(tmp_path / "run").timeseries.iloc[-1]
    assert d["e_kin"] == pytest.approx(straight.e_kin, rel=0.01)
