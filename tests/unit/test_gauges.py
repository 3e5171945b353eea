"""Water-depth gauges (riada/post/gauges.py): the depth above the bed's surface of the
water column connected to the bed (the default), or of the highest wet point.

- Still water of depth d reads d to within dp/4, in 2D and 3D, on a lattice and in a
  real tank (the bed found from the walls); a dry line reads 0.
- A jet over a dry bed reads dry with the column gauge, and its top with highest_wet.
- On a tilted surface (a lattice cut by a plane) each gauge follows the plane.
- A run with [[output.gauges]] writes gauges.csv at output.gauge_interval, read back by
  riada.read_run(dir).gauges, and a resumed run rewrites exactly the rows after its
  checkpoint."""

import json
from pathlib import Path

import numpy as np
import pytest

import riada
from riada.geometry import fill_box
from riada.post.gauges import find_bed, water_depth

CASE = Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml"


def _block(dim, depth, dp, length=0.4, z0=0.0):
    """Still water on a bed whose wall particles stand at z0: lattice layers dp apart from
    z0 + dp up to z0 + depth, which stand for the water from z0 + dp/2 to z0 + depth + dp/2."""
    lo = [0.0] * (dim - 1) + [z0]
    hi = [length] * (dim - 1) + [z0 + depth]
    return fill_box(lo, hi, dp, origin=lo)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("depth", [0.02, 0.05, 0.2])
def test_still_water_of_depth_d_reads_d(dim, depth):
    dp, h = 0.01, 0.013
    pos = _block(dim, depth, dp, length=0.2 if dim == 3 else 0.4, z0=0.1)
    bed = 0.1 + 0.5 * dp
    rho = np.full(len(pos), 1000.0)
    mass = 1000.0 * dp**dim
    for kind in ("column", "highest_wet"):
        for x in (0.05, 0.1, 0.15):
            at = [x] if dim == 2 else [x, 0.1]
            d = water_depth(pos, rho, mass, at, bed, 1.0, dp, h, kind=kind)
            assert abs(d - depth) <= 0.25 * dp, (kind, x, d, depth)
        dry = [0.7] if dim == 2 else [0.7, 0.1]
        assert water_depth(pos, rho, mass, dry, bed, 1.0, dp, h, kind=kind) == 0.0


@pytest.mark.parametrize("dim", [2, 3])
def test_a_jet_over_a_dry_bed_reads_dry(dim):
    """A slab of water 0.1 m thick passing 0.2 m above a dry bed: the column gauge reads 0,
    highest_wet reads the slab's top."""
    dp, h = 0.01, 0.013
    pos = _block(dim, 0.1, dp, length=0.2, z0=0.2)
    rho = np.full(len(pos), 1000.0)
    mass = 1000.0 * dp**dim
    at = [0.1] if dim == 2 else [0.1, 0.1]
    bed = 0.5 * dp  # the bed's wall particles at z = 0
    assert water_depth(pos, rho, mass, at, bed, 1.0, dp, h, kind="column") == 0.0
    top = water_depth(pos, rho, mass, at, bed, 1.0, dp, h, kind="highest_wet")
    assert abs(top - (0.3 + 0.5 * dp - bed)) <= 0.25 * dp
    # the same slab resting on water that reaches the bed is read whole by the column
    under = _block(dim, 0.2, dp, length=0.2)
    both = np.concatenate([under, pos])
    d = water_depth(both, np.full(len(both), 1000.0), mass, at, bed, 1.0, dp, h, kind="column")
    assert abs(d - 0.3) <= 0.25 * dp


def test_a_tilted_surface_is_followed():
    dp, h = 0.005, 0.0065
    pos = _block(2, 0.3, dp, length=0.6)
    surface = lambda x: 0.1 + 0.2 * x  # noqa: E731  (a 1:5 slope)
    pos = pos[pos[:, 1] < surface(pos[:, 0])]
    rho = np.full(len(pos), 1000.0)
    for x in (0.1, 0.25, 0.4, 0.5):
        d = water_depth(pos, rho, 1000.0 * dp**2, [x], 0.5 * dp, 0.5, dp, h)
        assert abs(d - (surface(x) - 0.5 * dp)) < dp, (x, d, surface(x))


def test_the_bed_is_the_top_layer_of_an_upward_facing_wall():
    dp = 0.02
    floor = np.array([[x, z] for x in np.arange(0, 1, dp / 2) for z in (0.0, -dp / 2, -dp)])  # surface + dummies
    side = np.array([[0.0, z] for z in np.arange(0, 0.6, dp / 2)])  # a vertical wall at x = 0
    pos = np.concatenate([floor, side])
    normal = np.concatenate([np.tile([0.0, 1.0], (len(floor), 1)), np.tile([1.0, 0.0], (len(side), 1))])
    bed, what = find_bed(pos, normal, [0.005], (-1.0, 1.0), dp)
    assert bed == pytest.approx(0.5 * dp) and "top layer" in what
    bed, what = find_bed(pos, normal, [2.0], (-1.0, 1.0), dp)  # beyond the floor
    assert bed == -1.0 and "z_range bottom" in what


def test_a_real_tank_reads_its_depth_and_says_what_the_bed_is(tmp_path):
    """The 2D dam break's column (H = 0.3 m at dp 0.02) at t = 0, the bed found from the
    tank's floor: the depth to within dp/4, and run.json names the bed."""
    gauges = "output.gauges=[{name = 'H1', at = [0.3]}, {name = 'dry', at = [1.35]}, {name = 'hw', at = [0.3], kind = 'highest_wet'}]"
    case = riada.load_case(CASE, ["physics.dp=0.02", "output.gauge_interval=0.01", gauges])
    out = tmp_path / "run"
    riada.Simulation.from_case(case, threads=1).run(out, t_end=0.01)
    g = riada.read_run(out).gauges
    assert g["h_H1"].iloc[0] == pytest.approx(0.30, abs=0.25 * 0.02)
    assert g["h_hw"].iloc[0] == pytest.approx(0.30, abs=0.25 * 0.02)
    assert g["h_dry"].iloc[0] == 0.0
    info = json.loads((out / "run.json").read_text())
    floor = case.walls[0].lo[-1]
    for line in info["gauges"]:
        assert line["bed"] == pytest.approx(floor + 0.01) and "top layer" in line["bed_from"]
    assert [line["kind"] for line in info["gauges"]] == ["column", "column", "highest_wet"]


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
    assert g["h_H4"].iloc[0] == 0.0  # dry at t = 0
    assert g["h_H1"].iloc[-1] < g["h_H1"].iloc[0] - 0.02  # the column falls
    # z_range [0.2, 0.6] holds no floor: the depth is measured from 0.2, and the line ends at 0.6
    assert g["h_top"].iloc[0] == pytest.approx(0.10 + 0.01, abs=0.01) and g["h_top"].max() <= 0.4
    riada.Simulation.from_case(case, threads=1).run(out, t_end=0.3, resume=True)
    g2 = riada.read_run(out).gauges
    assert len(g2) == len(g) + 5
    np.testing.assert_array_equal(g2.iloc[: len(g)].to_numpy(), g.to_numpy())


def test_a_gauge_needs_the_horizontal_coordinates_only():
    with pytest.raises(riada.CaseError, match=r"output.gauges\[0\].at has 2 coordinates .* needs 1"):
        riada.load_case(CASE, ["output.gauges=[{name = 'a', at = [0.3, 0.1]}]"])
    with pytest.raises(riada.CaseError, match="z_range"):
        riada.load_case(CASE, ["output.gauges=[{name = 'a', at = [0.3], z_range = [0.5, 0.1]}]"])
