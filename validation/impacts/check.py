"""Impacts in 10 s with and without the calibrated U_corr (SOURCE.md)."""

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from _common import REPO, load, run_cached
from riada import _core
from riada.post import energy_budget, run_impacts

from .margin import HIGH, ensemble_brackets, margin

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
PHYSICAL = {30: 7, 60: 9}
BASE = ["preset=paper", "physics.viscosity=alpha_vor"]


def rows():
    table = pd.read_csv(HERE / "coefficients.csv", comment="#")
    dps = [float(x) for x in os.environ.get("RIADA_VALIDATION_DPS", "0.02").split()]
    return [r for r in table.to_dict("records") if any(abs(r["dp"] - d) < 1e-9 for d in dps)]


# The calibrations of sessions 3-5 ran in the open-topped tank (walls 0.60 m high); the
# case files have a lid since session 6 (docs/theory/geometry.md). A row says which.
OPEN_TOP = ["walls.0.open_top=true", "walls.0.hi=[1.6, 0.15, 0.6]"]


def run_of(H, dp, kind="none", coef=0.0, tank="closed"):
    case = load(REPO / "cases" / f"lobovsky_h{H}_dp{dp:g}.toml",
                [*BASE, *(OPEN_TOP if tank == "open" else []), f"physics.correction.kind={kind}",
                 f"physics.correction.coef={coef!r}"])
    name = f"impacts_h{H}_dp{dp:g}_{kind}_{coef:g}" + ("_open" if tank == "open" else "")
    return run_cached(case, name, threads=case.run.threads)


@pytest.mark.parametrize("row", rows(), ids=lambda r: f"H{r['H']}_dp{r['dp']:g}_{r['kind']}_{r['tank']}")
def test_calibrated_correction_reaches_the_physical_count(row):
    H, dp = int(row["H"]), float(row["dp"])
    plain = run_of(H, dp, tank=row["tank"])
    corr = run_of(H, dp, row["kind"], float(row["coef"]), tank=row["tank"])
    n0, n1 = run_impacts(plain), run_impacts(corr)
    b0, b1 = energy_budget(plain.timeseries), energy_budget(corr.timeseries)
    print(f"H{H} dp {dp}: uncorrected {n0.count} impacts {[round(t, 2) for t in n0.times]}, "
          f"E_pi {b0.E0:.3f} J, int E dt {b0.E_integral:.1f} J s; {row['kind']} {row['coef']}: {n1.count} impacts "
          f"{[round(t, 2) for t in n1.times]}, int E dt {b1.E_integral:.1f} J s, int dE dt {b1.dE_integral:.1f} J s "
          f"(physical model {PHYSICAL[H]})")
    assert plain.info["status"] == "finished" and n0.count < PHYSICAL[H]
    assert corr.info["status"] == "finished", f"the corrected run {corr.info['status']}: {corr.info['message']}"
    # On the build that calibrated the row the run is the calibration's own, bit for bit, and
    # must give the count exactly. Another CPU target sums the pairs in another order, and the
    # count is round-off-sensitive: perturbed reruns at one coefficient give 7, 7 and 6 (ucorr.md,
    # session 5), and of the five dp = 0.02 rows two give one fewer on rocketlake than where they
    # were calibrated (SOURCE.md, session 9). There, one impact either way is the spread.
    same_build = row["build_target"] == _core.target
    print(f"  calibrated on {row['build_target']}, this build {_core.target}: "
          + ("exact" if n1.count == PHYSICAL[H] else f"{n1.count - PHYSICAL[H]:+d}"))
    if same_build:
        assert n1.count == PHYSICAL[H]
    else:
        assert abs(n1.count - PHYSICAL[H]) <= 1, f"{n1.count} impacts, outside the round-off spread of +-1"


# The loss kind (ucorr.md, "Kind loss"; issue 24): one coefficient, calibrated by ensemble on
# H30 at dp 0.02, for every dp and both columns. The goal is the ensemble's median at the
# physical count, with no member above E_pi at 10 s. ensemble.csv holds the calibrations (one row
# marked calibrated per setting) and what the other rows measured; RIADA_VALIDATION_DPS picks the
# dp, as above, and RIADA_VALIDATION_LOSS_SETTING the setting (default riada: the riada preset as
# the case files have it, what a user gets).
ENSEMBLE = pd.read_csv(HERE / "ensemble.csv", comment="#")
LOSS_SET = ["physics.correction.kind=loss", "run.perturb_velocity=1e-6"]
SETTING = {"paper_ccv1": [*BASE, "physics.C_cv=1.0"],
           "paper_limits": [*BASE, "physics.C_cv=1.0", "physics.C_lj=1.0", "physics.C_ac=1.0"],
           "riada": [],
           # the riada preset of sessions 13-21: plain XSPH (docs/theory/xsph.md)
           "riada_s13": ["physics.xsph_continuity=false"]}


def loss_calibration(setting: str) -> float:
    """The calibrated coefficient of the loss kind with the settings `setting` (ensemble.csv)."""
    cal = ENSEMBLE[(ENSEMBLE["kind"] == "loss") & (ENSEMBLE["role"] == "calibrated") & (ENSEMBLE["setting"] == setting)]
    assert len(cal) == 1, f"ensemble.csv: one calibrated row of the loss kind with setting {setting}"
    return float(cal["coef"].iloc[0])


def loss_members(H, dp, coef, setting, n):
    out = []
    for seed in range(1, n + 1):
        case = load(REPO / "cases" / f"lobovsky_h{H}_dp{dp:g}.toml",
                    [*SETTING[setting], *LOSS_SET, f"physics.correction.coef={coef!r}", f"run.perturb_seed={seed}"])
        name = f"impacts_h{H}_dp{dp:g}_loss_{coef:g}_{setting}_seed{seed}"
        out.append(run_cached(case, name, threads=case.run.threads))
    return out


@pytest.mark.parametrize("H", [30, 60])
@pytest.mark.parametrize("dp", [float(x) for x in os.environ.get("RIADA_VALIDATION_DPS", "0.02").split()])
def test_loss_kind_one_coefficient_gives_the_physical_count(H, dp):
    setting = os.environ.get("RIADA_VALIDATION_LOSS_SETTING", "riada")
    coef = loss_calibration(setting)
    members = loss_members(H, dp, coef, setting, int(os.environ.get("RIADA_VALIDATION_MEMBERS", "5")))
    counts = [run_impacts(r).count for r in members]
    e_ratio = [energy_budget(r.timeseries).E_end / energy_budget(r.timeseries).E0 for r in members]
    median = sorted(counts)[len(counts) // 2]
    print(f"H{H} dp {dp}: loss kind C_L {coef} ({setting}): impacts {counts}, median {median} (physical model {PHYSICAL[H]}); "
          f"E(10 s) / E_pi {[round(e, 3) for e in e_ratio]}")
    assert all(r.info["status"] == "finished" for r in members), [r.info["message"] for r in members]
    assert max(e_ratio) <= 1.0, "a corrected member holds more than E_pi at 10 s"
    assert median == PHYSICAL[H]


def loss_bracket(H: int, dp: float, setting: str) -> tuple[float, float]:
    """The tried coefficients around the calibration at (H, dp) (ensemble.csv): the largest whose
    median fell short of the physical count and the smallest above it whose median reached it."""
    b = ensemble_brackets(ENSEMBLE, "loss", setting)
    b = b[(b["H"] == H) & ((b["dp"] - dp).abs() < 1e-9)]
    assert len(b), f"ensemble.csv: no trial of setting {setting} reached {PHYSICAL[H]} at H{H} dp {dp}"
    lo, hi = float(b["lo"].iloc[0]), float(b["coef"].iloc[0])
    assert np.isfinite(lo), f"ensemble.csv: no trial below C_L {hi} that fell short at H{H} dp {dp}: no bracket"
    return lo, hi


def loss_crossing(dp: float, setting: str, n: int) -> float:
    """The C_L at which the ensemble's median peak load of H30's seventh impact (margin.py) crosses
    the count's 2 F_rest, linear between the two tried values around it."""
    medians = {}
    for c in loss_bracket(30, dp, setting):
        m = [margin(r.timeseries, imp.F_rest, imp.times, PHYSICAL[30])
             for r in loss_members(30, dp, c, setting, n) for imp in [run_impacts(r)]]
        medians[c] = float(np.nanmedian(m)) if np.isfinite(m).any() else float("nan")
    (c0, m0), (c1, m1) = sorted(medians.items())
    print(f"H30 dp {dp}: median peak load of the seventh impact / F_rest: {m0:.3f} at C_L {c0}, {m1:.3f} at {c1}")
    assert np.isfinite(m0) and m0 < HIGH <= m1, f"the margins {m0}, {m1} do not bracket {HIGH} (margin.py)"
    return c0 + (HIGH - m0) * (c1 - c0) / (m1 - m0)


@pytest.mark.parametrize("dp", [float(x) for x in os.environ.get("RIADA_VALIDATION_DPS", "0.02").split()])
def test_loss_kind_calibrates_within_1p5x_at_every_dp(dp):
    """Issue 24's second goal: the coefficient calibrated on H30 at this dp lies within 1.5x of the
    one at dp 0.02. Calibrated here as the C_L at which the seventh impact's median peak load
    crosses the count's threshold (finer than the bracket of counts; margin.py), from the members
    at the two tried values around it (ensemble.csv)."""
    setting = os.environ.get("RIADA_VALIDATION_LOSS_SETTING", "riada")
    n = int(os.environ.get("RIADA_VALIDATION_MEMBERS", "5"))
    ref, here = loss_crossing(0.02, setting, n), loss_crossing(dp, setting, n)
    print(f"H30: calibrated C_L {here:.3f} at dp {dp}, {ref:.3f} at dp 0.02: ratio {ref / here:.2f}")
    assert 1 / 1.5 < ref / here < 1.5


@pytest.mark.parametrize("H", [30, 60])
@pytest.mark.parametrize("dp", [0.02, 0.015, 0.01])
@pytest.mark.parametrize("kind", ["loss", "energy", "paper"])
def test_every_kind_is_bracketed_with_its_evidence_saved(kind, H, dp):
    """Issue 24's table: each kind's coefficient on the riada preset is bracketed by ensemble at
    three dp for H30 and H60 (ensemble.csv; the uncorrected rows are coefficient 0 of every kind),
    and every row of the bracket has its members saved (calibration/<evidence>/, save_runs.py).
    Reads the files only; the members themselves are rerun by the tests above."""
    b = ensemble_brackets(ENSEMBLE, kind)
    b = b[(b["H"] == H) & ((b["dp"] - dp).abs() < 1e-9)]
    assert len(b), f"ensemble.csv: no {kind} coefficient reached {PHYSICAL[H]} at H{H} dp {dp}"
    lo, hi = float(b["lo"].iloc[0]), float(b["coef"].iloc[0])
    assert np.isfinite(lo), f"ensemble.csv: no {kind} trial below {hi} (nor an uncorrected one) fell short at H{H} dp {dp}"
    rows = ENSEMBLE[(ENSEMBLE["setting"] == "riada") & (ENSEMBLE["H"] == H) & ((ENSEMBLE["dp"] - dp).abs() < 1e-9)
                    & ENSEMBLE["coef"].isin([lo, hi]) & ((ENSEMBLE["kind"] == kind) | (ENSEMBLE["coef"] == 0))]
    print(f"{kind} H{H} dp {dp}: {lo:g} < C <= {hi:g}, counts at {hi:g}: {b['counts'].iloc[0]}")
    for r in rows.itertuples():
        assert (HERE / "calibration" / r.evidence).is_dir(), f"ensemble.csv row {kind} {r.coef}: no {r.evidence}/"
