"""The small CLI commands: info, schema, check on a valid case."""

import subprocess
import sys
from pathlib import Path

CASES = Path(__file__).resolve().parents[2] / "cases"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "riada.cli", *map(str, args)], capture_output=True, text=True)


def test_info():
    r = cli("info")
    assert r.returncode == 0 and "riada" in r.stdout and "float" in r.stdout and "openmp" in r.stdout
    assert "compiled for" in r.stdout and "vectors" in r.stdout


def test_schema_lists_every_section_with_defaults():
    r = cli("schema")
    assert r.returncode == 0
    for key in ("`schema_version`", "`physics.dp`", "`physics.alpha`", "`walls[].open_top`", "`fluid[].velocity`",
                "`run.t_end`", "`output.interval`", "`output.checkpoint_interval`", "`domain.lo`"):
        assert key in r.stdout, key
    assert "| `physics.alpha` | number >= 0 | 0.01 |" in r.stdout


def test_check_reports_counts():
    r = cli("check", CASES / "lobovsky_h30_dp0.02.toml")
    assert r.returncode == 0 and "3150" in r.stdout and "26946" in r.stdout
    r = cli("check", CASES / "lobovsky_h30_dp0.02.toml", "--set", "physics.boundary=dummy_adami2012",
            "--set", "physics.density_filter=delta_sph_molteni2009")
    assert r.returncode == 0 and "dummy walls" in r.stdout and "14452" in r.stdout


def test_schema_lists_the_paper_models():
    r = cli("schema")
    for key in ("`physics.viscosity`", "`physics.alpha_vor.c_min`", "`physics.correction.kind`",
                "`physics.correction.coef`", "`output.probes[].at`", "`output.probe_interval`"):
        assert key in r.stdout, key


def test_run_with_paper_models_and_report(tmp_path):
    """A short 2D dam break with alpha_vor, U_corr and two probes, then `riada report` on it."""
    out = tmp_path / "run"
    r = cli("run", CASES / "dam_break_2d.toml", "--out", out, "--threads", "1", "--t-end", "0.6",
            "--set", "physics.dp=0.02", "--set", "physics.viscosity=alpha_vor",
            "--set", "physics.correction.kind=energy", "--set", "physics.correction.coef=0.2",
            # S1 1.5 dp above the floor: within dp/2 of a dummy wall the fluid keeps off the face
            # (it packed onto it only under plain XSPH, docs/theory/xsph.md), and the probe reads dry there
            "--set", "output.probes=[{name = 'S1', at = [1.6, 0.03]}, {name = 'S2', at = [1.6, 0.1]}, "
            "{name = 'W1', at = [1.6, 0.02], kind = 'wall', radius = 0.04}]")
    assert r.returncode == 0, r.stderr
    import pandas as pd

    ts = pd.read_csv(out / "timeseries.csv")
    for col in ("e_injected", "vort_mean", "vort_max", "vort_max_dp", "F_xlo", "F_xhi", "F_floor", "front_x"):
        assert col in ts, col
    assert ts["front_x"].iloc[0] < 0.7 and ts["front_x"].max() > 1.5  # the surge runs to the far wall
    assert ts["e_injected"].iloc[-1] > 0 and ts["vort_max"].max() > 0 and ts["F_xhi"].max() > 0
    pr = pd.read_csv(out / "probes.csv")
    assert list(pr.columns) == ["t", "p_S1", "p_S2", "p_W1"] and pr["p_S1"].max() > 0  # the front reached the wall
    assert pr["p_W1"].iloc[0] == 0.0 and pr["p_W1"].max() > 0  # dry at first, loaded when the surge arrives
    rep = tmp_path / "rep"
    r = cli("report", out, "--out", rep)
    assert r.returncode == 0, r.stderr
    page = (rep / "report.md").read_text()
    assert "| run |" in page and "energy" in page
    for png in ("energy.png", "vorticity.png", "wall_loads.png", "probes_run.png"):
        assert (rep / png).stat().st_size > 10_000, png
    r = cli("report", tmp_path / "nothing", "--out", rep)
    assert r.returncode == 2 and "not a riada run folder" in r.stderr


def test_a_wall_probe_off_every_wall_face_is_refused_by_name(tmp_path):
    """Issue 22 item 5: a wall probe that finds no wall particle is refused by check and
    by run with the probe's name, and run leaves no folder behind."""
    case = tmp_path / "c.toml"
    case.write_text(
        (CASES / "dam_break_2d.toml").read_text()
        + '\n[[output.probes]]\nname = "gate"\nat = [0.3, 0.2]\nkind = "wall"\n')
    for cmd in (["check", case], ["run", case, "--out", tmp_path / "run"]):
        r = cli(*cmd)
        assert r.returncode == 2, r.stdout + r.stderr
        assert "output.probes[0] (gate): no wall particle within its radius" in " ".join((r.stdout + r.stderr).split())
        assert "Traceback" not in r.stderr
    assert not (tmp_path / "run").exists()
