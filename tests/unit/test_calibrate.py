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


def test_cli_calibrates_a_tiny_2d_case(tmp_path):
    # 2D, dp = 0.04, 1 s: the front hits the downstream wall once, target 1 needs no correction
    r = subprocess.run([sys.executable, "-m", "riada.cli", "calibrate", str(CASE), "--target-impacts", "1",
                        "--out", str(tmp_path / "cal"), "--threads", "1", "--set", "physics.dp=0.04",
                        "--set", "run.t_end=1.0", "--set", "physics.correction.kind=energy"],
                       capture_output=True, text=True)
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
    r = subprocess.run([sys.executable, "-m", "riada.cli", "calibrate", str(CASE), "--target-impacts", "1",
                        "--out", str(tmp_path / "cal"), "--threads", "1", "--workers", "2", "--set", "physics.dp=0.04",
                        "--set", "run.t_end=1.0", "--set", "physics.correction.kind=energy"],
                       capture_output=True, text=True)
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
