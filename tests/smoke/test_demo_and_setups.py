"""Smoke: the README's demo runs and writes what it says; every set-up and kernel
variant takes a few steps."""

import csv

import numpy as np
import pytest

import riada
from riada import demo


def test_demo_writes_a_run_folder(tmp_path, capsys):
    out = tmp_path / "demo"
    assert demo.main(["--out", str(out), "--t-end", "0.04", "--dp", "0.04"]) == 0
    rows = list(csv.DictReader((out / "timeseries.csv").open()))
    assert len(rows) == 5 and float(rows[-1]["t"]) == pytest.approx(0.04)
    assert {"e_kin", "e_pot", "e_total", "cs", "dt", "n_out", "n_crossed_ever"} <= rows[0].keys()
    r = riada.read_run(out)
    assert r.times == pytest.approx([0.0, 0.02, 0.04])
    assert r.snapshot(-1)["position"].shape == (r.info["particles"]["fluid"], 3)
    text = capsys.readouterr().out
    assert "wrote" in text and "particles.pvd" in text
    # running it again replaces the demo's own folder, and only that
    assert demo.main(["--out", str(out), "--t-end", "0.02", "--dp", "0.04"]) == 0
    other = tmp_path / "other"
    other.mkdir()
    (other / "run.json").write_text('{"case": "mine"}')
    assert demo.main(["--out", str(other), "--t-end", "0.02", "--dp", "0.04"]) == 2
    assert (other / "run.json").read_text() == '{"case": "mine"}'


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
@pytest.mark.parametrize("density_filter", ["sigma_clip", "delta_sph_molteni2009", "none"])
def test_dam_break_variants_step(dim, kernel, density_filter):
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.04, dim=dim, kernel=kernel, density_filter=density_filter)
    d = sim.step(10)
    assert d.steps == 10 and d.t > 0 and d.e_kin > 0
    assert d.n_out == 0 and d.n_crossed_ever == 0
    assert np.isfinite(d.e_pot) and d.cs >= sim.params.cs_min


def test_h60_uses_paper_sound_speed():
    sim = riada.setups.lobovsky_dam_break(H=0.6, dp=0.04)
    assert sim.params.cs_min == 10.0
    assert riada.setups.lobovsky_dam_break(H=0.3, dp=0.04).params.cs_min == 7.0
