"""Shared helpers of the validation checks (run on demand: pytest -m validation).

Runs are cached under validation/_runs/<name>/ (git-ignored; <name>_set<hash>/ for a run
under RIADA_VALIDATION_SET physics overrides): a check reuses a finished
run whose resolved case has the same fingerprint and runs the case otherwise. Extra
case overrides for every check come from the environment variable
RIADA_VALIDATION_SET, e.g. RIADA_VALIDATION_SET="physics.dp=0.02 run.threads=2".
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

import pandas as pd

import riada
from riada.case.fingerprint import run_fingerprint
from riada.run import resolved_case

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
RUNS = HERE / "_runs"


def shared_data(name: str) -> pd.DataFrame:
    """A reference CSV of ../shared/validation (comment lines start with #)."""
    for base in (REPO.parent / "shared" / "validation", REPO / "shared" / "validation"):
        if (base / name).exists():
            return pd.read_csv(base / name, comment="#")
    raise FileNotFoundError(f"{name}: the shared validation data (../shared/validation/) is not here")


def env_overrides() -> list[str]:
    return os.environ.get("RIADA_VALIDATION_SET", "").split()


def load(case_path: Path, overrides: list[str] | None = None):
    return riada.load_case(case_path, [*(overrides or []), *env_overrides()])


def run_cached(case, name: str, threads: int | None = None) -> riada.io.RunResult:
    """The run of `case` under _runs/<name>/ (run now if absent, different or cut short).
    A run that ended early by itself (failed, escaped) is its result too: it is kept."""
    # runs under RIADA_VALIDATION_SET overrides get their own folder, so that trying a
    # variant never deletes the default's cached run (run.threads changes no result)
    physics_set = sorted(o for o in env_overrides() if not o.startswith("run.threads="))
    if physics_set:
        name += "_set" + hashlib.sha1(" ".join(physics_set).encode()).hexdigest()[:8]
    out = RUNS / name
    fp = run_fingerprint(resolved_case(case), trajectory=True)
    if (out / "run.json").exists():
        r = riada.read_run(out)
        status = r.info.get("status")
        done = status in ("failed", "escaped") or (status == "finished" and r.info["t"] >= case.run.t_end - 1e-9)
        if done and r.info.get("fingerprint") == fp:
            return r
        shutil.rmtree(out)
    riada.Simulation.from_case(case, threads=threads).run(out)
    return riada.read_run(out)


def save_figure(fig, run: riada.io.RunResult, name: str) -> Path:
    """Save a check's figure next to its run (validation/_runs/<run>/<name>.png)."""
    path = run.path / f"{name}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"figure: {path}")
    return path


def plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as p

    return p
