"""Choosing the engine's backend (riada.backends, issue 19): run.backend = "cpu" |
"cuda", the environment's RIADA_BACKEND, and the clear error where the CUDA backend
cannot run. These hold on every machine, with or without a GPU."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import riada
from riada import _core, backends
from riada.case import CaseError
from riada.case.fingerprint import run_fingerprint
from riada.run import resolved_case

CASES = Path(__file__).resolve().parents[2] / "cases"
NO_DEVICE = "cuda" not in _core.backends or bool(_core.cuda_unavailable())


def test_cpu_means_openmp_unless_the_environment_names_serial(monkeypatch):
    monkeypatch.delenv("RIADA_BACKEND", raising=False)
    assert backends.resolve(None) == "openmp"
    assert backends.resolve("cpu") == "openmp"
    assert backends.resolve("serial") == "serial"
    monkeypatch.setenv("RIADA_BACKEND", "serial")
    assert backends.resolve(None) == "serial"
    assert backends.resolve("cpu") == "serial"
    assert backends.resolve("openmp") == "openmp"


def test_an_unknown_backend_names_the_choices():
    with pytest.raises(backends.BackendError, match="choose one of cpu, cuda, openmp, serial"):
        backends.resolve("gpu")


@pytest.mark.skipif(not NO_DEVICE, reason="a CUDA device is here: the error path needs a machine without one")
def test_cuda_without_a_device_is_a_clear_error_before_anything_is_built(monkeypatch):
    monkeypatch.delenv("RIADA_BACKEND", raising=False)
    with pytest.raises(backends.BackendError, match="backend 'cuda'") as e:
        backends.resolve("cuda")
    assert "cpu" in str(e.value)  # says what to do instead
    case = riada.load_case(CASES / "dam_break_2d.toml", ["run.backend=cuda"])
    with pytest.raises(CaseError, match=r"case 'dam_break_2d': run\.backend: backend 'cuda'"):
        riada.Simulation.from_case(case)
    with pytest.raises(backends.BackendError, match="backend 'cuda'"):
        riada.Simulation(np.array([[0.1, 0.1]]), np.zeros((0, 2)), np.zeros((0, 2)), case.physics, backend="cuda")


def test_run_backend_in_the_case_file():
    case = riada.load_case(CASES / "dam_break_2d.toml", ["run.backend=cpu"])
    assert case.run.backend == "cpu"
    with pytest.raises(CaseError, match="run.backend"):
        riada.load_case(CASES / "dam_break_2d.toml", ["run.backend=gpu"])


def test_the_backend_is_not_part_of_the_fingerprint():
    """A checkpoint written on one backend resumes on the other: same fingerprint."""
    plain = riada.load_case(CASES / "dam_break_2d.toml")
    prints = {run_fingerprint(resolved_case(riada.load_case(CASES / "dam_break_2d.toml", [f"run.backend={b}"])),
                              trajectory=True) for b in ("cpu", "cuda")}
    assert prints == {run_fingerprint(resolved_case(plain), trajectory=True)}


def test_set_field_writes_into_the_engine_and_checks_the_size(monkeypatch):
    monkeypatch.delenv("RIADA_BACKEND", raising=False)
    sim = riada.Simulation.from_case(riada.load_case(CASES / "dam_break_2d.toml"))
    s = sim._solver
    assert type(s).host_memory
    v = np.full((2, sim.n_fluid), 0.25, dtype=_core.real_dtype)
    s.set_field("vel", v)
    assert np.array_equal(s.vel(), v)
    with pytest.raises(ValueError, match=r"set_field\('rho'\): expected"):
        s.set_field("rho", np.zeros(3, dtype=_core.real_dtype))
    with pytest.raises(ValueError, match="no field 'mass'"):
        s.set_field("mass", np.zeros(3, dtype=_core.real_dtype))


@pytest.mark.skipif("cuda" not in _core.backends, reason="this build has no CUDA backend")
def test_the_cuda_module_loads_and_describes_itself():
    """CI builds the CUDA backend with nvcc on a machine without a GPU: the module
    loads, lists the backend, and its solver classes say their fields are copies."""
    assert _core.cuda.Solver3D_wendland_c2.host_memory is False
    assert _core.cuda_archs
    assert isinstance(backends.devices(), list)
    if NO_DEVICE:
        assert backends.devices() == [] and _core.cuda_unavailable().startswith("no usable CUDA device")
    # the engine itself, asked for device memory without a device, raises (no crash):
    # in a child process, so that a crash could not take the test session with it
    code = ("import numpy as np, riada\nfrom riada import _core\n"
            "c = riada.load_case('%s')\n"
            "p = c.physics.to_core(2, np.zeros(2), np.ones(2))\n"
            "x = np.full((2, 4), 0.5, dtype=_core.real_dtype)\n"
            "e = np.zeros((2, 0), dtype=_core.real_dtype)\n"
            "try:\n    _core.cuda.Solver2D_wendland_c2(p, x, 0 * x, np.zeros(0, x.dtype), e, e)\n"
            "except RuntimeError as err:\n    print('refused:', err)\n" % (CASES / "dam_break_2d.toml").as_posix())
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    if NO_DEVICE:
        assert "refused: CUDA:" in r.stdout


def test_info_lists_backends_and_devices():
    r = subprocess.run([sys.executable, "-m", "riada.cli", "info"], capture_output=True, text=True)
    assert r.returncode == 0
    assert "backends    : openmp, serial" in r.stdout
    assert "cuda        :" in r.stdout
    if "cuda" in _core.backends and not NO_DEVICE:
        assert "device 0" in r.stdout
