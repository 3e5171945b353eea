"""Every case in cases/ is valid, builds the particle counts it promises (the paper's
Table 2 for the Lobovsky cases, SPEC §4) and runs a few steps."""

from pathlib import Path

import numpy as np
import pytest

from riada import Simulation
from riada.case import build_particles, load_case

CASES = Path(__file__).resolve().parents[2] / "cases"
ALL = sorted(p.stem for p in CASES.glob("*.toml"))

# riada's counts; the paper's Table 2 gives 6090 / 14040 for H60 at 0.02 / 0.015 m
# (docs/theory/geometry.md explains the one-layer difference)
LOBOVSKY = {
    "lobovsky_h30_dp0.02": 3150, "lobovsky_h30_dp0.015": 7200, "lobovsky_h30_dp0.01": 25200,
    "lobovsky_h30_dp0.005": 208800, "lobovsky_h60_dp0.02": 6300, "lobovsky_h60_dp0.015": 14400,
    "lobovsky_h60_dp0.01": 50400, "lobovsky_h60_dp0.005": 417600,
}


def test_the_cases_folder_has_what_the_issue_lists():
    assert set(LOBOVSKY) <= set(ALL)
    assert {"still_water", "dam_break_2d"} <= set(ALL)


def test_every_case_has_a_readme_line():
    readme = (CASES / "README.md").read_text()
    for name in ALL:
        assert f"{name}.toml" in readme, name


@pytest.mark.parametrize("name", sorted(LOBOVSKY))
def test_lobovsky_counts(name):
    p = build_particles(load_case(CASES / f"{name}.toml"))
    assert len(p.fluid_pos) == LOBOVSKY[name]


@pytest.mark.parametrize("name", ALL)
def test_every_case_runs_a_few_steps(name):
    case = load_case(CASES / f"{name}.toml")
    p = build_particles(case)
    if len(p.fluid_pos) > 30000:
        pytest.skip("large case: counts checked above, run on demand")
    sim = Simulation.from_case(case)
    d = sim.step(3)
    assert d.steps == 3 and d.n_out == 0 and d.n_behind_wall == 0
    assert np.isfinite(d.e_total)


def test_a_solid_box_on_the_tank_floor_leaves_the_floor_to_the_tank():
    """dam_break_obstacle_3d: the block stands on the floor and spans the width; its
    faces on the floor and the side walls carry no particles of their own."""
    p = build_particles(load_case(CASES / "dam_break_obstacle_3d.toml"))
    n_tank = p.wall_counts[0]
    box, box_n = p.wall_pos[n_tank:], p.wall_normal[n_tank:]
    assert len(box) > 0
    assert box[:, 2].min() > 1e-9  # nothing on the floor plane z = 0
    assert np.all((box[:, 1] > 1e-9) & (box[:, 1] < 0.16 - 1e-9))  # nor on the side walls (tank snapped to 0.16)
    assert np.all(box_n[:, 2] >= -1e-9)  # so no normal points down into the floor
