"""Calibration of one case parameter against a target wall-impact count (issue 4):
the paper's "run whole simulations until the coefficient fits", automated.

`calibrate(case_path, target, param)` runs the case to its t_end with the parameter
(e.g. physics.correction.coef) set to trial values and counts the end-wall impacts
of each run (riada.post.run_impacts). It assumes the count does not decrease as the
parameter grows (more correction, more energy, more impacts); a run that blows up or
sends fluid out of the domain counts as over-corrected.

1. Bracketing: from `start`, multiply by `grow` until the count reaches the target
   (upper end); the lower end is the largest trial below the target (0 if none was
   run: the first trial at 0 is always run to have the uncorrected count).
2. Bisection (geometric mean, since the coefficients span decades) until the bracket
   [lo, hi] is narrower than `rtol` relative (hi - lo <= rtol hi), or `max_runs`.
The result is the upper end hi: the smallest tried value that reaches the target
count; `exact` says whether some tried value gave exactly the target. Every run keeps
its own run folder under `out`, and results.csv lists them all.

Ensembles (issue 24): a single run's count is a coin toss near a step (H30 at dp 0.02
with its calibrated coefficient gave 7, 7, 6 under 1e-6 m/s of initial noise), so
bisection on single runs cannot resolve a coefficient more finely than that spread.
With `ensemble = N` > 1 every trial value runs N members, each with its own
`run.perturb_seed` (1..N) and `run.perturb_velocity = perturb` of noise on the initial
velocities (the same physics, other round-off), in <param>_<value>/member_<k>/. The
trial's count is the members' median (a member that blew up or escaped counts as
over-corrected, above every count), and it reaches the target when that median does,
or, with `need = p`, when at least the fraction p of its members do. The result is
still a bracket [lo, hi]; results.csv gives every member's count, so the spread at both
ends is read off it (Calibration.spread). `max_runs` counts trial values: each costs N
whole runs.

Batches (issue 6): with `batch = k` > 1 each round evaluates k values at once (on a
Dask cluster: `riada calibrate --workers k` or `--scheduler`): bracketing tries k
successive powers of `grow` per round (the first round starts with 0), bisection k
points spaced geometrically inside [lo, hi], after which the bracket shrinks to the
neighbours of the smallest point that reaches the target. batch = 1 is the serial
search above, trial for trial.
"""

from __future__ import annotations

import csv
import math
import os
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from .case import CaseError, load_case


@dataclass
class Trial:
    value: float
    impacts: int | None    # None: the run blew up or escaped (counts as over-corrected)
    status: str
    run_dir: str
    wall_s: float = 0.0
    e_injected: float = 0.0
    members: list[int | None] | None = None  # an ensemble trial: each member's count (None: blew up/escaped)
    need: float | None = None                # ensemble: the fraction of members that must reach; None: the median

    def reaches(self, target: int) -> bool:
        if self.members is not None and self.need is not None:
            return self.reaching(target) >= self.need - 1e-12
        return self.impacts is None or self.impacts >= target

    def reaching(self, target: int) -> float:
        """The fraction of the members (1 or 0 for a single run) that reach `target`."""
        counts = self.members if self.members is not None else [self.impacts]
        return sum(c is None or c >= target for c in counts) / len(counts)


def ensemble_trial(value: float, members: list[Trial], need: float | None = None, run_dir: str = "") -> Trial:
    """One trial of an ensemble from its members' runs: the median count (the lower
    median for an even N; a member that blew up or escaped ranks above every count, and
    is the median's None if the median falls on one), the wall time summed, the median
    injected energy, and the status 'finished' or how many members did not finish."""
    counts = [m.impacts for m in members]
    med = statistics.median_low([math.inf if c is None else c for c in counts])
    bad = sum(m.status != "finished" for m in members)
    others = ", ".join(sorted({m.status for m in members if m.status != "finished"}))
    status = f"{bad} of {len(members)} not finished ({others})" if bad else "finished"
    return Trial(value, None if med == math.inf else int(med), status, run_dir, sum(m.wall_s for m in members),
                 statistics.median(m.e_injected for m in members), counts, need)


@dataclass
class Calibration:
    param: str
    target: int
    lo: float
    hi: float | None       # None: never reached within max_runs
    exact: bool
    trials: list[Trial] = field(default_factory=list)

    @property
    def value(self) -> float | None:
        return self.hi

    def spread(self) -> str:
        """The members' counts at both ends of the bracket (ensembles), e.g.
        'at 0.2: 7 7 7 6 7 (80 % reach 7); at 0.17: 6 6 7 6 6 (20 %)'."""
        out = []
        for v in (self.hi, self.lo):
            t = next((t for t in self.trials if v is not None and t.value == v), None)
            if t is None:
                continue
            counts = " ".join("x" if c is None else str(c) for c in (t.members or [t.impacts]))
            out.append(f"at {v:.6g}: {counts} ({100 * t.reaching(self.target):.0f} % reach {self.target})")
        return "; ".join(out)


def _fmt(v: float) -> str:
    return f"{v:.6g}"


def trial_dir(out: Path, param: str, value: float) -> Path:
    return out / f"{param.split('.')[-1]}_{_fmt(value)}"


def run_trial(case_path: Path, overrides: list[str], param: str, value: float, out: Path, threads: int | None,
              impact_kw: dict | None = None, callback=None, member: int | None = None,
              perturb: float = 1e-6) -> Trial:
    """One whole run with `param` = value, in out/<param>_<value>/ (an ensemble's
    member k: in out/<param>_<value>/member_<k>/, with run.perturb_seed = k and
    run.perturb_velocity = perturb); an existing finished run there is read instead of
    run again."""
    from .io import read_run
    from .simulation import Simulation

    run_dir = trial_dir(out, param, value)
    overrides = [*overrides, f"{param}={value!r}"]
    if member is not None:
        run_dir = run_dir / f"member_{member}"
        overrides += [f"run.perturb_velocity={perturb!r}", f"run.perturb_seed={member}"]
    case = load_case(case_path, overrides)
    if not (run_dir / "run.json").exists() or read_run(run_dir).info.get("status") != "finished":
        if run_dir.exists():
            import shutil

            shutil.rmtree(run_dir)  # an unfinished trial: start it again
        Simulation.from_case(case, threads=threads).run(run_dir, callback=callback)
    t = read_trial(run_dir, value, impact_kw)
    if t.status == "interrupted":  # Ctrl-C or SIGTERM during the trial: stop the calibration, not just the trial
        raise KeyboardInterrupt(f"the trial {param} = {value:.6g} was interrupted ({run_dir}); the finished trials "
                                "are kept, and the same --out continues the calibration")
    return t


def read_trial(run_dir: Path, value: float, impact_kw: dict | None = None) -> Trial:
    """The Trial of a run folder: its impact count (None unless it finished), status,
    wall time and injected energy."""
    from .io import read_run
    from .post import run_impacts

    r = read_run(run_dir)
    status = r.info.get("status", "?")
    impacts = run_impacts(r, **(impact_kw or {})).count if status == "finished" else None
    e_inj = float(r.timeseries["e_injected"].iloc[-1]) if "e_injected" in r.timeseries else 0.0
    return Trial(value, impacts, status, str(run_dir), float(r.info.get("wall_s", 0.0)), e_inj)


def calibrate(case_path: str | Path, target: int, param: str = "physics.correction.coef", out: str | Path = ".",
              overrides: list[str] | None = None, start: float = 1.0, grow: float = 4.0, rtol: float = 0.1,
              max_runs: int = 12, threads: int | None = None,
              evaluate: Callable[[float], Trial] | None = None,
              progress: Callable[[Trial], None] | None = None, run_callback=None, batch: int = 1,
              evaluate_many: Callable[[list[float]], list[Trial]] | None = None,
              ensemble: int = 1, perturb: float = 1e-6, need: float | None = None,
              evaluate_member: Callable[[float, int], Trial] | None = None) -> Calibration:
    case_path, out = Path(case_path), Path(out)
    if target < 1:
        raise CaseError(f"--target-impacts must be >= 1, got {target}")
    if not (start > 0 and grow > 1 and 0 < rtol < 1):
        raise CaseError("need start > 0, grow > 1 and 0 < rtol < 1")
    if batch < 1:
        raise CaseError(f"batch must be >= 1, got {batch}")
    if ensemble < 1 or (ensemble > 1 and not perturb > 0):
        raise CaseError(f"--ensemble must be >= 1 and its --perturb > 0, got {ensemble} and {perturb}")
    if need is not None and not (0 < need <= 1):
        raise CaseError(f"--need must be a fraction in (0, 1], got {need}")
    load_case(case_path, [*(overrides or []), f"{param}={start!r}"])  # fails early on a bad case or param
    out.mkdir(parents=True, exist_ok=True)
    if ensemble > 1 and evaluate is None:
        member = evaluate_member or (lambda v, k: run_trial(case_path, overrides or [], param, v, out, threads,
                                                            callback=run_callback, member=k, perturb=perturb))
        evaluate = lambda v: ensemble_trial(v, [member(v, k) for k in range(1, ensemble + 1)], need,  # noqa: E731
                                            str(trial_dir(out, param, v)))
    ev = evaluate or (lambda v: run_trial(case_path, overrides or [], param, v, out, threads, callback=run_callback))
    many = evaluate_many or (lambda vs: [ev(v) for v in vs])
    trials: list[Trial] = []

    def round_(values: list[float]) -> list[Trial]:
        values = values[: max(0, max_runs - len(trials))]
        ts = many(values) if values else []
        for t in ts:
            trials.append(t)
            if progress:
                progress(t)
        _write_table(out / "results.csv", param, trials)
        return ts

    # bracketing: the first round starts with the uncorrected run
    lo, hi = 0.0, None
    first = [0.0] + [start * grow**j for j in range(batch - 1)]
    ts = round_(first)
    if ts and ts[0].reaches(target):
        return Calibration(param, target, 0.0, 0.0, ts[0].impacts == target, trials)
    v = start
    while True:
        for t in ts:
            if t.value == 0.0:
                continue
            if t.reaches(target):
                hi = t.value
                break
            lo = t.value
        if hi is not None or len(trials) >= max_runs:
            break
        v = lo * grow if lo > 0 else start
        ts = round_([v * grow**j for j in range(batch)])
        if not ts:
            break
    # bisection: batch points spaced geometrically inside (lo, hi)
    while hi is not None and hi - lo > rtol * hi and len(trials) < max_runs:
        k = batch
        if lo > 0:
            mids = [lo * (hi / lo) ** (i / (k + 1)) for i in range(1, k + 1)]
        else:  # no lower end yet: step down from hi by grow
            mids = [hi * grow ** (-(k + 1 - i) / k) for i in range(1, k + 1)]
        ts = round_(mids)
        if not ts:
            break
        reached = [t.value for t in ts if t.reaches(target)]
        if reached:
            hi = min(reached)
        below = [t.value for t in ts if not t.reaches(target) and t.value < hi]
        if below:
            lo = max(lo, max(below))
    exact = any(t.impacts == target for t in trials)
    return Calibration(param, target, lo, hi, exact, trials)


def dask_evaluator(case_path: str | Path, overrides: list[str], param: str, out: str | Path, threads: int | None,
                   client, ensemble: int = 1, perturb: float = 1e-6,
                   need: float | None = None) -> Callable[[list[float]], list[Trial]]:
    """Evaluate a round of trial values as Dask tasks (one whole run each; an ensemble's
    members are tasks of their own, all of a round's at once), results in the order of
    the values. A run whose worker dies is rescheduled by the scheduler."""
    case_path, out = Path(case_path).resolve(), Path(out).resolve()

    def many(values: list[float]) -> list[Trial]:
        if ensemble == 1:
            futs = [client.submit(run_trial, case_path, list(overrides), param, v, out, threads, pure=False)
                    for v in values]
            return client.gather(futs)
        futs = [[client.submit(run_trial, case_path, list(overrides), param, v, out, threads, member=k, perturb=perturb,
                               pure=False) for k in range(1, ensemble + 1)] for v in values]
        return [ensemble_trial(v, client.gather(f), need, str(trial_dir(out, param, v))) for v, f in zip(values, futs)]

    return many


def _write_table(path: Path, param: str, trials: list[Trial]) -> None:
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        ens = any(t.members is not None for t in trials)
        # an ensemble: impacts is the members' median, members each one's count (x: blew up/escaped)
        w.writerow([param, "impacts", "status", "e_injected_J", "wall_s", "run_dir"] + (["members"] if ens else []))
        for t in sorted(trials, key=lambda t: t.value):
            w.writerow([t.value, "" if t.impacts is None else t.impacts, t.status, round(t.e_injected, 4),
                        round(t.wall_s, 1), _relative(t.run_dir, path.parent)]
                       + ([" ".join("x" if c is None else str(c) for c in (t.members or []))] if ens else []))


def _relative(run_dir: str, base: Path) -> str:
    """A trial's folder relative to the table's folder (the Dask evaluator works with
    absolute paths; the table must stay valid when the folder is moved or committed)."""
    if not run_dir:
        return run_dir
    try:
        return Path(os.path.relpath(Path(run_dir).resolve(), base.resolve())).as_posix()
    except ValueError:  # another drive (Windows)
        return run_dir
