"""Runtime dispatch (issue 20): a build holds one engine per CPU flavour and
riada._core is the best one this CPU runs (python/riada/_core.py). These hold on any
x86-64 CPU; the flavours a CPU lacks are skipped, with the reason."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from riada import _core, _cpu

CASES = Path(__file__).resolve().parents[2] / "cases"
ORDER = ("native", "avx512", "avx2", "generic")


def child(code: str, keep_isa: bool = False, **env) -> subprocess.CompletedProcess:
    e = {k: v for k, v in os.environ.items() if keep_isa or k != "RIADA_ISA"}
    e.update(env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e, timeout=600)


def test_the_loaded_flavour_is_the_best_this_cpu_runs():
    built = _core.flavors_built
    assert _core.flavor in built
    forced = os.environ.get("RIADA_ISA")
    expected = forced or next(f for f in ORDER if f in built and _cpu.runs(f))
    assert _core.flavor == expected
    # and what it says of itself matches the flavour
    vectors = {"generic": "generic", "avx2": "avx2", "avx512": "avx512"}
    if _core.flavor in vectors:
        assert _core.hit_filter == vectors[_core.flavor]
    assert _cpu.runs("generic")


def test_riada_isa_forces_a_flavour_and_refuses_one_not_built():
    r = child("from riada import _core; print(_core.flavor, _core.hit_filter, _core.target)", RIADA_ISA="generic")
    if "generic" not in _core.flavors_built:
        pytest.skip("this build has no generic flavour (a RIADA_NATIVE=ON build)")
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["generic", "generic", "default"]
    r = child("import riada", RIADA_ISA="sse9")
    assert r.returncode != 0 and "RIADA_ISA=sse9: this build has the flavours" in r.stderr


def test_info_names_the_flavour():
    r = child("from riada.cli import main; import sys; sys.argv = ['riada', 'info']; main()", keep_isa=True)
    assert r.returncode == 0, r.stderr
    assert f"flavour {_core.flavor}" in r.stdout


RUN = """
import json, riada
c = riada.load_case('{case}', ['run.t_end=0.3'])
s = riada.Simulation.from_case(c, threads=1)
d = s.advance(0.3)
print(json.dumps(dict(flavor=riada._core.flavor, e_kin=d.e_kin, e_pot=d.e_pot, max_v=d.max_v, steps=d.steps)))
"""


@pytest.mark.parametrize("flavor", ["avx2", "avx512"])
def test_each_fast_flavour_agrees_with_the_generic_one(flavor):
    """The same 2D dam break on two flavours: vector sums in other orders round
    differently, so the energies agree closely, not bit for bit."""
    if flavor not in _core.flavors_built or "generic" not in _core.flavors_built:
        pytest.skip(f"this build lacks the {flavor} or the generic flavour")
    if not _cpu.runs(flavor):
        pytest.skip(f"this CPU does not run the {flavor} flavour")
    out = {}
    for f in ("generic", flavor):
        r = child(RUN.format(case=(CASES / "dam_break_2d.toml").as_posix()), RIADA_ISA=f)
        assert r.returncode == 0, r.stderr
        out[f] = json.loads(r.stdout.strip().splitlines()[-1])
        assert out[f]["flavor"] == f
    a, b = out["generic"], out[flavor]
    assert b["e_kin"] == pytest.approx(a["e_kin"], rel=0.02)
    assert b["e_pot"] == pytest.approx(a["e_pot"], rel=1e-3)
    assert b["steps"] == pytest.approx(a["steps"], rel=0.05)
