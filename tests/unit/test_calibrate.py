"""riada.calibrate's search (bracketing + bisection) on a synthetic count(value)
function standing in for whole runs; the CLI on a real, tiny 2D case."""

import subprocess
import sys
from pathlib import Path

import pytest

from riada.calibrate import Trial, calibrate

CASE = Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml"


def fake(threshold_values):
    """count(v) = number of thresholds below v (non-decreasing step function)."""
    calls = []

    def ev(v):
        calls.append(v)
        return Trial(v, sum(v >= x for x in threshold_values), "finished", "")

    return ev, calls


def test_bracket_and_bisect_to_the_step(tmp_path):
    # 7 impacts from v = 2.7 on
    ev, calls = fake([0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 2.7, 9.0])
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.05, max_runs=20, evaluate=ev)
    assert calls[0] == 0.0 and calls[1] == 1.0 and calls[2] == 4.0  # the bracket [1, 4]
    assert res.lo < 2.7 <= res.hi and res.hi - res.lo <= 0.05 * res.hi
    assert res.exact
    assert (tmp_path / "results.csv").read_text().count("\n") == len(calls) + 1


def test_blow_up_counts_as_over_corrected(tmp_path):
    def ev(v):
        return Trial(v, None if v > 3 else 2, "failed" if v > 3 else "finished", "")

    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.1, max_runs=20, evaluate=ev)
    assert 3 <= res.hi <= 3.4 and not res.exact


def test_count_jumping_over_the_target_is_reported(tmp_path):
    ev, _ = fake([0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0])  # 6 -> 8 at v = 2
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.05, evaluate=ev)
    assert not res.exact and res.lo < 2.0 <= res.hi


def test_target_never_reached_within_max_runs(tmp_path):
    ev, calls = fake([0.0])
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=2.0, max_runs=4, evaluate=ev)
    assert res.hi is None and len(calls) == 4


def test_bad_param_fails_before_any_run(tmp_path):
    from riada import CaseError

    ev, calls = fake([0.0])
    with pytest.raises(CaseError, match="correctoin"):
        calibrate(CASE, 7, param="physics.correctoin.coef", out=tmp_path, evaluate=ev)
    assert calls == []


def cli_calibrate(tmp_path, *options):
    """`riada calibrate` on the tiny 2D case: dp = 0.04, 1 s, the front hits the
    downstream wall once, so target 1 needs no correction."""
    return subprocess.run([sys.executable, "-m", "riada.cli", "calibrate", str(CASE), "--target-impacts", "1",
                           "--out", str(tmp_path / "cal"), "--threads", "1", *options, "--set", "physics.dp=0.04",
                           "--set", "run.t_end=1.0", "--set", "physics.correction.kind=energy"],
                          capture_output=True, text=True)


def test_cli_calibrates_a_tiny_2d_case(tmp_path):
    r = cli_calibrate(tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "calibrated" in r.stdout and "= 0 " in r.stdout
    assert (tmp_path / "cal" / "results.csv").exists()


@pytest.mark.parametrize("batch", [2, 3, 4])
def test_batched_rounds_find_the_same_step_in_fewer_rounds(tmp_path, batch):
    thresholds = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 2.7, 9.0]
    ev1, calls1 = fake(thresholds)
    calibrate(CASE, 7, out=tmp_path / "s", start=1.0, grow=4.0, rtol=0.05, max_runs=40, evaluate=ev1)
    ev, calls = fake(thresholds)
    rounds = []

    def many(values):
        rounds.append(list(values))
        return [ev(v) for v in values]

    res = calibrate(CASE, 7, out=tmp_path / "b", start=1.0, grow=4.0, rtol=0.05, max_runs=40, batch=batch,
                    evaluate_many=many)
    assert rounds[0][:2] == [0.0, 1.0] and len(rounds[0]) == batch  # the uncorrected run comes first
    assert all(len(r) == batch for r in rounds)
    assert res.lo < 2.7 <= res.hi and res.hi - res.lo <= 0.05 * res.hi and res.exact
    assert len(rounds) < len(calls1)  # serial: one trial a round
    assert (tmp_path / "b" / "results.csv").read_text().count("\n") == len(calls) + 1


def test_batch_1_is_the_serial_search(tmp_path):
    thresholds = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 2.7, 9.0]
    ev1, calls1 = fake(thresholds)
    calibrate(CASE, 7, out=tmp_path / "s", start=1.0, grow=4.0, rtol=0.05, max_runs=40, evaluate=ev1)
    ev2, calls2 = fake(thresholds)
    calibrate(CASE, 7, out=tmp_path / "b", start=1.0, grow=4.0, rtol=0.05, max_runs=40, batch=1,
              evaluate_many=lambda vs: [ev2(v) for v in vs])
    assert calls1 == calls2


@pytest.mark.slow
def test_cli_calibrates_in_rounds_on_a_local_dask_cluster(tmp_path):
    # as above, with rounds of 2 trials on 2 Dask workers: the first round is (0, start)
    r = cli_calibrate(tmp_path, "--workers", "2")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "rounds of 2 trials" in r.stdout and "calibrated" in r.stdout and "= 0 " in r.stdout
    rows = (tmp_path / "cal" / "results.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[1].startswith("0.0,1,finished")


def test_results_table_names_run_folders_relative_to_itself(tmp_path):
    # the Dask evaluator hands back absolute run folders; the table must not keep them
    def ev(v):
        return Trial(v, 7 if v >= 1.0 else 2, "finished", str((tmp_path / "cal" / f"coef_{v:g}").resolve()))
    calibrate(CASE, 7, out=tmp_path / "cal", start=1.0, grow=4.0, rtol=0.5, evaluate=ev)
    rows = (tmp_path / "cal" / "results.csv").read_text().splitlines()[1:]
    dirs = [r.split(",")[-1] for r in rows]
    assert len(dirs) >= 3 and dirs[:2] == ["coef_0", "coef_0.25"]
    assert all(d.startswith("coef_") and "/" not in d for d in dirs), dirs


def members_fake(step, spread=0.05, blow_up_member=None):
    """Member k of 5 reaches 7 impacts from v = step * (1 + spread (k - 3)) on (6 below):
    the median member is k = 3, the fourth-easiest k = 4 (seeds 1..5, a noisy step)."""
    calls = []

    def member(v, k):
        calls.append((v, k))
        if k == blow_up_member and v > 0:
            return Trial(v, None, "failed", "")
        return Trial(v, 7 if v >= step * (1 + spread * (k - 3)) else 6, "finished", "", wall_s=1.0)

    return member, calls


def test_ensemble_calibration_brackets_the_median_member(tmp_path):
    """--ensemble 5: every trial value runs members 1..5; the count is their median, so
    the bracket holds the median member's step, and results.csv lists every member."""
    member, calls = members_fake(2.7)
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.02, max_runs=20, ensemble=5,
                    evaluate_member=member)
    assert res.lo < 2.7 <= res.hi and res.hi - res.lo <= 0.02 * res.hi
    values = sorted({v for v, _ in calls})
    assert len(calls) == 5 * len(values) and sorted(k for v, k in calls if v == 0.0) == [1, 2, 3, 4, 5]
    hi = next(t for t in res.trials if t.value == res.hi)
    assert hi.impacts == 7 and hi.members.count(7) >= 3 and hi.wall_s == 5.0
    assert f"at {res.hi:.6g}: " in res.spread() and "% reach 7" in res.spread()
    rows = (tmp_path / "results.csv").read_text().splitlines()
    assert rows[0].endswith(",members") and rows[1].startswith("0.0,6,finished") and rows[1].endswith(",6 6 6 6 6")


def test_ensemble_with_need_brackets_that_fraction(tmp_path):
    """need = 0.8: 4 of the 5 members must reach the target, so the step is member 4's."""
    member, _ = members_fake(2.7)
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.01, max_runs=30, ensemble=5, need=0.8,
                    evaluate_member=member)
    assert res.lo < 2.7 * 1.05 <= res.hi and res.hi - res.lo <= 0.01 * res.hi


def test_an_ensemble_member_that_blows_up_counts_as_over_corrected(tmp_path):
    member, _ = members_fake(2.7, blow_up_member=5)
    res = calibrate(CASE, 7, out=tmp_path, start=1.0, grow=4.0, rtol=0.02, max_runs=20, ensemble=5,
                    evaluate_member=member)
    # member 5 (whose step was the highest) ranks above every count wherever v > 0, so the
    # median reaches 7 once two of members 1-4 do: from member 2's step, 2.7 * 0.95, on
    assert res.lo < 2.7 * 0.95 <= res.hi < 2.7
    hi = next(t for t in res.trials if t.value == res.hi)
    assert None in hi.members and hi.status.startswith("1 of 5 not finished")
    assert " x" in (tmp_path / "results.csv").read_text()


def test_ensemble_options_are_checked(tmp_path):
    from riada import CaseError

    with pytest.raises(CaseError, match="--ensemble"):
        calibrate(CASE, 7, out=tmp_path, ensemble=0)
    with pytest.raises(CaseError, match="--need"):
        calibrate(CASE, 7, out=tmp_path, ensemble=3, need=1.5)


@pytest.mark.slow
def test_cli_calibrates_a_tiny_2d_case_by_ensemble(tmp_path):
    # as test_cli_calibrates_a_tiny_2d_case with 2 members: each in its own perturbed run folder
    r = cli_calibrate(tmp_path, "--ensemble", "2")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "calibrated" in r.stdout and "members 1 1" in r.stdout and "spread: at 0: 1 1 (100 % reach 1)" in r.stdout
    import json

    for k in (1, 2):
        info = json.loads((tmp_path / "cal" / "coef_0" / f"member_{k}" / "run.json").read_text())
        assert info["status"] == "finished"
    resolved = (tmp_path / "cal" / "coef_0" / "member_2" / "case.resolved.toml").read_text()
    assert "perturb_seed = 2" in resolved and "perturb_velocity = 1e-06" in resolved
