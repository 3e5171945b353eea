"""Pictures (issue 23): snapshot strips in `riada report` and a movie from
`riada render`, looked at by the test as arrays: the panels show water where the
particles are and nothing where they are not, the walls in grey, and the movie has one
frame per snapshot at the asked size."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import riada
from riada.pictures import RunPictures, binned, lobovsky_front

CASES = Path(__file__).resolve().parents[2] / "cases"


@pytest.fixture(scope="module")
def run2d(tmp_path_factory):
    out = tmp_path_factory.mktemp("pic") / "run"
    case = riada.load_case(CASES / "dam_break_2d.toml", ["physics.dp=0.02", "output.interval=0.1",
                                                         "physics.viscosity=alpha_vor"])
    riada.Simulation.from_case(case, threads=1).run(out, t_end=0.4)
    return out


def test_binned_puts_each_particle_in_its_pixel():
    x, z = np.array([0.05, 0.15, 0.15]), np.array([0.05, 0.05, 0.05])
    img = binned(x, z, np.array([1.0, 2.0, 4.0]), (0.0, 0.2, 0.0, 0.1), 0.1)  # no smoothing
    assert img.shape == (1, 2) and img[0, 0] == 1.0 and img[0, 1] == 3.0
    img = binned(x, z, np.ones(3), (0.0, 0.3, 0.0, 0.1), 0.1)
    assert np.isnan(img[0, 2])  # no particle: transparent


def test_a_panel_shows_the_water_column_at_t0(run2d):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pics = RunPictures(run2d)
    fig, ax = plt.subplots()
    im = pics.draw(ax, 0, 0.0, 1.0)
    a = im.get_array()
    x0, x1, z0, z1 = pics.extent()
    px = pics.dp / 2  # the pixel
    col = int((0.3 - x0) / px), int((0.15 - z0) / px)   # inside the column
    air = int((1.2 - x0) / px), int((0.45 - z0) / px)   # above the dry floor
    assert not np.ma.is_masked(a[col[1], col[0]]) and np.isfinite(a[col[1], col[0]])
    assert np.ma.is_masked(a[air[1], air[0]]) or np.isnan(a[air[1], air[0]])
    assert len(ax.images) == 2  # the walls, then the field
    plt.close(fig)


def test_report_draws_snapshot_strips_and_the_time_step(run2d, tmp_path):
    p = subprocess.run([sys.executable, "-m", "riada.cli", "report", str(run2d), "--out", str(tmp_path / "rep"),
                        "--times", "0 0.2 0.4", "--field", "vorticity"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    page = (tmp_path / "rep" / "report.md").read_text()
    assert "snapshots_run.png" in page and "time_step.png" in page
    from PIL import Image

    img = np.asarray(Image.open(tmp_path / "rep" / "snapshots_run.png"))
    assert img.shape[0] > img.shape[1] / 3  # three panels stacked
    p = subprocess.run([sys.executable, "-m", "riada.cli", "report", str(run2d), "--out", str(tmp_path / "r2"),
                        "--field", "colour"], capture_output=True, text=True)
    assert p.returncode == 2 and "--field" in p.stderr


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_render_writes_one_frame_per_snapshot(run2d, tmp_path, suffix):
    movie = tmp_path / f"run{suffix}"
    p = subprocess.run([sys.executable, "-m", "riada.cli", "render", str(run2d), "--out", str(movie)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import imageio.v2 as imageio

    frames = [f for f in imageio.get_reader(movie)]
    assert len(frames) == len(riada.read_run(run2d).frames)
    assert frames[0].shape[1] == 1280 and frames[0].shape[0] % 16 == 0
    assert not np.array_equal(frames[0], frames[-1])  # the water moved


def test_the_lobovsky_front_is_where_the_experiment_has_it():
    case = {"fluid": [{"kind": "box", "lo": [0.0, 0.0], "hi": [0.6, 0.3]}]}
    x = lobovsky_front(case, 0.3)  # T = 1.72
    assert 0.9 < x < 1.5
    assert lobovsky_front({"fluid": [{"kind": "box", "lo": [0, 0], "hi": [0.5, 0.3]}]}, 0.3) is None
