"""Hydrostatic column: the pressure profile against rho0 g (h - z) at three
resolutions, with the observed convergence (SOURCE.md)."""

import os
from pathlib import Path

import numpy as np
import pytest

from _common import load, run_cached

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
G, RHO, WIDTH = 9.81, 1000.0, 0.30
# RIADA_VALIDATION_DPS="0.02 0.01" checks fewer resolutions (the wall-model table, validation/wall_models.py)
DPS = [float(x) for x in os.environ.get("RIADA_VALIDATION_DPS", "0.02 0.01 0.005").split()]


def profile_error(dp):
    case = load(HERE / "case.toml", [f"physics.dp={dp}"])
    r = run_cached(case, f"hydrostatic_dp{dp:g}")
    p = r.probes
    late = p[p["t"] >= p["t"].iloc[-1] - 0.25]
    z = np.array([pr.at[1] for pr in case.output.probes])
    pm = np.array([late[f"p_{pr.name}"].mean() for pr in case.output.probes])
    # the free surface of the settled column: the top particle layer stands for the
    # water up to dp/2 above it (the lattice's cube around each particle)
    last = r.snapshot(len(r.frames) - 1)["position"]
    h = float(last[:, case.dim - 1].max()) + 0.5 * dp  # snapshots store 3 coordinates
    ref = RHO * G * (h - z)
    return float(np.sqrt(np.mean(((pm - ref) / (RHO * G * h)) ** 2))), pm / (RHO * G * h), z / h


def test_hydrostatic_profile_converges():
    errs = []
    for dp in DPS:
        e, P, zh = profile_error(dp)
        errs.append(e)
        print(f"dp {dp}: RMS error {100 * e:.2f} % of rho0 g h; P* = {np.round(P, 3)} at z/h = {np.round(zh, 3)}")
    orders = [np.log(errs[i] / errs[i + 1]) / np.log(2) for i in range(len(errs) - 1)]
    print("observed orders:", np.round(orders, 2))
    assert errs[-1] < 0.03
    assert errs[-1] <= errs[0]
