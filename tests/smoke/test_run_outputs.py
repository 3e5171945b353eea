"""A case run end to end through the Python API writes a run folder that ParaView
(VTK's own reader), pandas and h5py read back (issue 3, DESIGN house rule 7)."""

import json
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

import riada
from riada import Simulation
from riada.case import load_case, validate_case

CASES = Path(__file__).resolve().parents[2] / "cases"
FAST = ["physics.dp=0.02", "run.t_end=0.2", "output.interval=0.05", "output.checkpoint_interval=0.1"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "dam2d"
    case = load_case(CASES / "dam_break_2d.toml", FAST)
    sim = Simulation.from_case(case, threads=1)
    seen = []
    info = sim.run(out, callback=seen.append)
    assert info["status"] == "finished", info
    assert len(seen) >= 20 and seen[-1].t == pytest.approx(0.2)
    return out, sim


def vtk_read(path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    g = r.GetOutput()
    pd_ = g.GetPointData()
    arrays = {pd_.GetArrayName(i): vtk_to_numpy(pd_.GetArray(i)) for i in range(pd_.GetNumberOfArrays())}
    return vtk_to_numpy(g.GetPoints().GetData()), arrays, g.GetNumberOfCells()


def test_snapshots_open_in_vtk(run_dir):
    out, sim = run_dir
    root = ET.parse(out / "particles.pvd").getroot()
    frames = [(float(e.get("timestep")), e.get("file")) for e in root.iter("DataSet")]
    assert [t for t, _ in frames] == pytest.approx([0.0, 0.05, 0.1, 0.15, 0.2])
    pts, arrays, ncells = vtk_read(out / frames[-1][1])
    assert pts.shape == (sim.n_fluid, 3) and ncells == sim.n_fluid
    assert {"velocity", "density", "pressure", "id"} <= set(arrays)
    final = sim.fields_by_id()
    assert np.allclose(pts[:, :2], final["position"], atol=1e-6)  # 2D: written in the x-y plane
    assert np.allclose(arrays["density"], final["density"])
    wpts, warr, _ = vtk_read(out / "walls.vtu")
    assert len(wpts) == sim.diagnostics.n_boundary and "normal" in warr


def test_timeseries_csv(run_dir):
    out, sim = run_dir
    ts = pd.read_csv(out / "timeseries.csv")
    for col in ("t", "dt", "cs", "e_kin", "e_pot", "e_total", "n_crossed_ever", "n_out"):
        assert col in ts.columns
    assert np.allclose(ts["t"], np.linspace(0, 0.2, 21))
    assert np.allclose(ts["e_total"], ts["e_kin"] + ts["e_pot"])
    assert ts["e_total"].iloc[-1] == pytest.approx(sim.diagnostics.e_total)


def test_run_json_and_resolved_case(run_dir):
    out, sim = run_dir
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "finished" and info["particles"]["fluid"] == sim.n_fluid
    assert info["threads"] == 1 and info["build"]["real"] in ("float32", "float64")
    # which build made the result: a chaotic count can differ on another CPU target (ucorr.md)
    assert info["build"]["simd"] in ("avx512", "avx2", "sse2", "scalar")
    assert info["build"]["target"] not in ("", "unknown") and info["build"]["compiler"] not in ("", "unknown")
    assert info["this_segment"]["particle_steps_per_s"] > 0
    resolved = tomllib.loads((out / "case.resolved.toml").read_text())
    again = validate_case(resolved)  # every default filled in, and still a valid case
    # the riada preset's dummy walls: the Lennard-Jones backstop at dp/2 (walls.md)
    assert again.physics.dp == 0.02 and resolved["physics"]["lj_r0"] == pytest.approx(0.5 * 0.02)
    assert resolved["output"]["timeseries_interval"] == 0.01


def test_checkpoint_is_hdf5(run_dir):
    out, sim = run_dir
    with h5py.File(out / "checkpoint.h5") as f:
        assert f["state/position"].shape == (sim.n_fluid, 2)
        assert f["state"].attrs["t"] == pytest.approx(0.2)


def test_read_run(run_dir):
    out, sim = run_dir
    r = riada.read_run(out)
    assert r.info["status"] == "finished" and len(r.timeseries) == 21
    assert r.times == pytest.approx([0.0, 0.05, 0.1, 0.15, 0.2])
    snap = r.snapshot(-1)
    assert np.allclose(snap["position"][:, :2], sim.fields_by_id()["position"], atol=1e-6)


def test_blow_up_stops_with_a_message_and_keeps_the_last_good_state(tmp_path):
    """dt_min above any real step: the first step 'collapses'. The run stops, says so,
    and keeps the t = 0 snapshot and checkpoint."""
    case = load_case(CASES / "dam_break_2d.toml", FAST + ["physics.dt_min=1.0"])
    sim = Simulation.from_case(case, threads=1)
    info = sim.run(tmp_path / "r")
    assert info["status"] == "failed" and "time step collapsed" in info["message"] and info["t"] == 0.0
    assert (tmp_path / "r" / "checkpoint.h5").exists() and (tmp_path / "r" / "particles" / "frame_000000.vtu").exists()
    r = subprocess.run([sys.executable, "-m", "riada.cli", "run", str(CASES / "dam_break_2d.toml"), "--out",
                        str(tmp_path / "cli"), "--threads", "1", *sum((["--set", s] for s in FAST), []),
                        "--set", "physics.dt_min=1.0"], capture_output=True, text=True)
    assert r.returncode == 1 and "time step collapsed" in r.stderr and "Traceback" not in r.stderr


def test_escaping_fluid_stops_the_run(tmp_path):
    """No walls: the block falls out of the bottom of its domain and the run stops."""
    text = """schema_version = 1
dim = 2
[physics]
dp = 0.02
cs_min = 7.0
[[fluid]]
kind = "box"
lo = [0.0, 0.2]
hi = [0.2, 0.4]
[domain]
lo = [-0.1, 0.0]
hi = [0.3, 0.5]
[run]
t_end = 1.0
"""
    (tmp_path / "fall.toml").write_text(text)
    info = Simulation.from_case(load_case(tmp_path / "fall.toml"), threads=1).run(tmp_path / "r")
    assert info["status"] == "escaped" and "left the domain box" in info["message"], info
    assert 0.15 < info["t"] < 0.4  # free fall from 0.2 m: 0.2 s


def test_dt_mean_is_the_mean_step_between_rows(tmp_path):
    """dt is the last step (cut short to land on the row's time); dt_mean the mean step
    since the previous row, which a reader can trust (issue 23)."""
    case = riada.load_case(Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml",
                           ["physics.dp=0.02", "output.timeseries_interval=0.05"])
    riada.Simulation.from_case(case, threads=1).run(tmp_path / "run", t_end=0.3)
    ts = riada.read_run(tmp_path / "run").timeseries
    assert np.isnan(ts["dt_mean"].iloc[0])  # t = 0: no step yet
    mean = np.diff(ts["t"]) / np.diff(ts["steps"])
    np.testing.assert_allclose(ts["dt_mean"].iloc[1:], mean, rtol=1e-9)
    assert (ts["dt_mean"].iloc[1:] > 0).all()


def test_wall_leaks_are_in_run_json_and_the_report(tmp_path):
    """Fluid behind a wall, crossings and escapes are recorded whatever their number
    (issue 22), in run.json and in the report's run table."""
    case = riada.load_case(Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml", ["physics.dp=0.02"])
    riada.Simulation.from_case(case, threads=1).run(tmp_path / "run", t_end=0.1)
    leaks = json.loads((tmp_path / "run" / "run.json").read_text())["leaks"]
    assert leaks == {"behind_wall": 0, "crossed_ever": 0, "out": 0}
    from riada.report import write_report

    page = write_report([tmp_path / "run"], tmp_path / "rep").read_text()
    assert "crossed a wall" in page and "behind a wall" in page
