"""run.perturb_velocity / perturb_seed: an ensemble member is the same case with
reproducible noise on the initial fluid velocities, and a different run key."""

from pathlib import Path

import numpy as np
import pytest

from riada.case import CaseError, build_particles, load_case
from riada.run import resolved_case
from riada.case.fingerprint import run_fingerprint

CASE = Path(__file__).parents[2] / "cases" / "dam_break_2d.toml"


def _vel(*overrides):
    return build_particles(load_case(CASE, ["physics.dp=0.04", *overrides])).fluid_vel


def test_noise_is_bounded_reproducible_and_seeded():
    v0 = _vel()
    v1 = _vel("run.perturb_velocity=1e-6", "run.perturb_seed=3")
    assert np.array_equal(v0, np.zeros_like(v0))
    d = v1 - v0
    assert np.abs(d).max() <= 1e-6 and np.abs(d).max() > 0.5e-6
    assert abs(d.mean()) < 1e-7  # centred
    assert np.array_equal(v1, _vel("run.perturb_velocity=1e-6", "run.perturb_seed=3"))
    assert not np.array_equal(v1, _vel("run.perturb_velocity=1e-6", "run.perturb_seed=4"))


def test_each_seed_is_its_own_run_and_negative_noise_is_refused():
    k = {s: run_fingerprint(resolved_case(load_case(CASE, ["run.perturb_velocity=1e-6", f"run.perturb_seed={s}"])))
         for s in (1, 2)}
    assert k[1] != k[2]
    with pytest.raises(CaseError, match="perturb_velocity"):
        load_case(CASE, ["run.perturb_velocity=-1"])
