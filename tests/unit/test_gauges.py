"""Water-height gauges (riada/post/gauges.py, issue 23): the highest point on a vertical
line where the SPH fluid fraction crosses 0.5.

- In a still tank the gauges read the known level (the top layer + dp/2) to within dp/2,
  in 2D and 3D; a dry line reads its bottom.
- On a tilted surface (a lattice cut by a plane) each gauge follows the plane.
- A run with [[output.gauges]] writes gauges.csv at output.gauge_interval, read back by
  riada.read_run(dir).gauges, and a resumed run rewrites exactly the rows after its
  checkpoint."""

from pathlib import Path

import numpy as np
import pytest

import riada
from riada.geometry import fill_box
from riada.post.gauges import water_height

CASE = Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml"


def _block(dim, depth, dp, length=0.4):
    lo = [0.0] * dim
    hi = [length] * (dim - 1) + [depth]
    return fill_box(lo, hi, dp, origin=lo)  # nodes dp/2 .. from the corner, the top layer at depth - dp/2


@pytest.mark.parametrize("dim", [2, 3])
def test_a_still_level_is_read_to_within_half_a_dp(dim):
    dp, h = 0.01, 0.013
    pos = _block(dim, 0.2, dp, length=0.2 if dim == 3 else 0.4)
    level = pos[:, -1].max() + 0.5 * dp
    rho = np.full(len(pos), 1000.0)
    mass = 1000.0 * dp**dim
    for x in (0.05, 0.1, 0.15):
        at = [x] if dim == 2 else [x, 0.1]
        z = water_height(pos, rho, mass, at, (0.0, 0.5), dp, h)
        assert abs(z - level) < 0.5 * dp, (x, z, level)
    dry = [0.7] if dim == 2 else [0.7, 0.1]
    assert water_height(pos, rho, mass, dry, (0.0, 0.5), dp, h) == 0.0


def test_a_tilted_surface_is_followed():
    dp, h = 0.005, 0.0065
    pos = _block(2, 0.3, dp, length=0.6)
    surface = lambda x: 0.1 + 0.2 * x  # noqa: E731  (a 1:5 slope)
    pos = pos[pos[:, 1] < surface(pos[:, 0])]
    rho = np.full(len(pos), 1000.0)
    for x in (0.1, 0.25, 0.4, 0.5):
        z = water_height(pos, rho, 1000.0 * dp**2, [x], (0.0, 0.5), dp, h)
        assert abs(z - surface(x)) < dp, (x, z, surface(x))


def test_gauges_are_written_during_the_run_and_survive_a_resume(tmp_path):
    gauges = "output.gauges=[{name = 'H1', at = [0.3]}, {name = 'H4', at = [1.35]}, {name = 'top', at = [0.1], z_range = [0.2, 0.6]}]"
    case = riada.load_case(CASE, ["physics.dp=0.02", "output.gauge_interval=0.02", "output.checkpoint_interval=0.1",
                                  gauges])
    out = tmp_path / "run"
    riada.Simulation.from_case(case, threads=1).run(out, t_end=0.2)
    g = riada.read_run(out).gauges
    assert list(g.columns) == ["t", "h_H1", "h_H4", "h_top"]
    np.testing.assert_allclose(g["t"], np.arange(0, 0.2001, 0.02), atol=1e-9)
    assert g["h_H1"].iloc[0] == pytest.approx(0.30, abs=0.01)  # the column: H = 0.3 m
    assert g["h_H4"].iloc[0] == 0.0  # dry at t = 0 (the floor)
    assert g["h_H1"].iloc[-1] < g["h_H1"].iloc[0] - 0.02  # the column falls
    assert g["h_top"].iloc[0] == pytest.approx(0.30, abs=0.01) and g["h_top"].min() >= 0.2
    riada.Simulation.from_case(case, threads=1).run(out, t_end=0.3, resume=True)
    g2 = riada.read_run(out).gauges
    assert len(g2) == len(g) + 5
    np.testing.assert_array_equal(g2.iloc[: len(g)].to_numpy(), g.to_numpy())


def test_a_gauge_needs_the_horizontal_coordinates_only():
    with pytest.raises(riada.CaseError, match=r"output.gauges\[0\].at has 2 coordinates .* needs 1"):
        riada.load_case(CASE, ["output.gauges=[{name = 'a', at = [0.3, 0.1]}]"])
    with pytest.raises(riada.CaseError, match="z_range"):
        riada.load_case(CASE, ["output.gauges=[{name = 'a', at = [0.3], z_range = [0.5, 0.1]}]"])
