"""Parameter sweeps on Dask (issue 6; docs/user/sweeps.md).

A sweep file (TOML) names a base case (or several), the axes to vary and what to
extract from each run:

    base = "dam_break_2d.toml"                  # relative to the sweep file
    [set]                                       # fixed overrides of every run
    "run.t_end" = 1.0
    [axes]
    "physics.dp" = [0.02, 0.015]
    "physics.correction.coef" = {from = 0.1, to = 0.4, n = 4}   # log = true for geometric
    [[extract]]
    name = "E_end"
    column = "e_total"                          # any time-series column
    stat = "final"                              # final | max | min | mean | integral
    [[extract]]
    name = "impacts"
    kind = "impacts"                            # riada.post.run_impacts

Each point of the grid is one run, in `OUT/runs/<key>/`, where key is a hash of the
resolved case (every value that decides the run, whatever the sweep calls it): a
run that has ended by itself there (finished, failed or escaped) is read, not run again,
so a rerun of the same sweep (or another sweep through the same point) computes nothing
twice. Runs are Dask tasks on an embedded LocalCluster, or on an existing cluster given
its scheduler address; a run whose worker dies (or that was cut short) is run again once,
a run that failed is recorded with its error, and the sweep goes on. The results gather into `OUT/results.csv` and `OUT/summary.png`.
"""

from __future__ import annotations

import itertools
import json
import math
import shutil
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from .case.fingerprint import run_fingerprint
from .case.load import CaseError, load_case, read_toml
from .run import resolved_case

STATS = ("final", "max", "min", "mean", "integral")


class Range(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)
    from_: float = Field(alias="from")
    to: float
    n: int = Field(ge=2)
    log: bool = False

    def values(self) -> list[float]:
        if self.log:
            if self.from_ <= 0 or self.to <= 0:
                raise ValueError("a log range needs from > 0 and to > 0")
            return [float(v) for v in np.geomspace(self.from_, self.to, self.n)]
        return [float(v) for v in np.linspace(self.from_, self.to, self.n)]


class Extract(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    kind: Literal["column", "impacts", "probe_peak"] = "column"
    column: str | None = None  # kind = column
    stat: Literal["final", "max", "min", "mean", "integral"] = "final"
    probe: str | None = None  # kind = probe_peak: the probe's name

    @model_validator(mode="after")
    def _needs(self):
        if self.kind == "column" and not self.column:
            raise ValueError(f"extract {self.name!r}: kind = 'column' needs column = '<time-series column>'")
        if self.kind == "probe_peak" and not self.probe:
            raise ValueError(f"extract {self.name!r}: kind = 'probe_peak' needs probe = '<probe name>'")
        return self


class SweepSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = "sweep"
    base: str | list[str]
    set: dict[str, Any] = {}
    axes: dict[str, list[Any] | Range] = {}
    extract: list[Extract] = []
    retries: int = Field(default=1, ge=0)


@dataclass
class Point:
    """One run of the grid."""
    index: int
    case_path: str
    values: dict[str, Any]   # axis -> value ("case" -> the case file)
    overrides: list[str]
    key: str = ""
    cost: float = 1.0       # run_cost: relative, for the order runs start in


@dataclass
class Sweep:
    spec: SweepSpec
    path: Path
    points: list[Point] = field(default_factory=list)

    @property
    def axis_names(self) -> list[str]:
        return ["case"] * isinstance(self.spec.base, list) + list(self.spec.axes)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)




def run_cost(resolved: dict) -> float:
    """Relative cost of a run, (fluid particles) x (steps): fluid volume / dp^dim x t_end / dp
    (dt scales with dp). Only its order matters: the sweep starts the dearest runs first, so
    that a dp = 0.01 point does not start last and run alone while the other workers idle."""
    dim, dp = int(resolved["dim"]), float(resolved["physics"]["dp"])
    volume = 0.0
    for block in resolved.get("fluid", []):
        if "lo" in block and "hi" in block:
            volume += math.prod(max(float(h) - float(lo), 0.0) for lo, h in zip(block["lo"], block["hi"]))
    volume = volume or 1.0  # fluid from a mesh: only dp and t_end count
    return volume / dp**dim * float(resolved["run"]["t_end"]) / dp


def start_order(points: list[Point]) -> dict[str, int]:
    """Dask priority of each run key: the dearest run gets the highest (starts first)."""
    by_cost = sorted({p.key: p.cost for p in points}.items(), key=lambda kv: kv[1])
    return {key: rank for rank, (key, _) in enumerate(by_cost)}


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file and every point of its grid (each point's case
    is validated here, so a bad value fails before any run starts)."""
    path = Path(path)
    raw = read_toml(path)
    try:
        spec = SweepSpec.model_validate(raw)
    except ValidationError as e:
        lines = [f"  {'.'.join(str(p) for p in err['loc'])}: {err['msg']}" for err in e.errors()]
        raise CaseError(f"{path}: invalid sweep file\n" + "\n".join(lines)) from None
    bases = spec.base if isinstance(spec.base, list) else [spec.base]
    axes: list[tuple[str, list[Any]]] = []
    for name, vals in spec.axes.items():
        try:
            values = vals.values() if isinstance(vals, Range) else list(vals)
        except ValueError as e:
            raise CaseError(f"{path}: axis {name!r}: {e}") from None
        if not values:
            raise CaseError(f"{path}: axis {name!r} has no values")
        axes.append((name, values))
    fixed = [f"{k}={_toml_value(v)}" for k, v in spec.set.items()]
    sweep = Sweep(spec, path)
    combos = itertools.product(bases, *[v for _, v in axes])
    for i, combo in enumerate(combos):
        base, vals = combo[0], combo[1:]
        case_path = str((path.parent / base).resolve())
        values = ({"case": base} if isinstance(spec.base, list) else {}) | {n: v for (n, _), v in zip(axes, vals)}
        overrides = fixed + [f"{n}={_toml_value(v)}" for (n, _), v in zip(axes, vals)]
        try:
            case = load_case(case_path, overrides)
        except CaseError as e:
            raise CaseError(f"{path}: point {i} ({values}): {e}") from None
        resolved = resolved_case(case)
        sweep.points.append(Point(i, case_path, values, overrides, run_fingerprint(resolved), run_cost(resolved)))
    return sweep


# ---- one run (executed on a worker) ----

class RunFailed(RuntimeError):
    """A run that did not finish (blew up, escaped, collapsed); Dask retries it."""


def _stat(t: np.ndarray, y: np.ndarray, stat: str) -> float:
    if len(y) == 0:
        return math.nan
    if stat == "final":
        return float(y[-1])
    if stat == "max":
        return float(np.nanmax(y))
    if stat == "min":
        return float(np.nanmin(y))
    if stat == "mean":
        return float(np.nanmean(y))
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t))) if len(y) > 1 else 0.0  # integral


def extract_values(run_dir: str | Path, extracts: list[Extract]) -> dict[str, float]:
    """The sweep's extracts from one finished run folder."""
    from .io import read_run
    from .post import run_impacts

    r = read_run(run_dir)
    out: dict[str, float] = {}
    ts = r.timeseries
    for ex in extracts:
        if ex.kind == "column":
            if ex.column not in ts:
                raise CaseError(f"extract {ex.name!r}: no time-series column {ex.column!r} "
                                f"(columns: {', '.join(ts.columns)})")
            out[ex.name] = _stat(ts["t"].to_numpy(), ts[ex.column].to_numpy(dtype=float), ex.stat)
        elif ex.kind == "impacts":
            out[ex.name] = float(run_impacts(r).count)
        else:
            col = f"p_{ex.probe}"
            if r.probes is None or col not in r.probes:
                raise CaseError(f"extract {ex.name!r}: the run has no probe {ex.probe!r}")
            out[ex.name] = float(r.probes[col].max())
    return out


# The ends a run reaches by itself: run again, it ends the same way (the engine is deterministic
# on one build), so a retry or a rerun of the sweep reads them instead of repeating an hour-long
# run that blew up. Interrupted or io_error runs (and folders without run.json) are run again.
ENDED_BY_ITSELF = ("finished", "failed", "escaped")


def run_point(case_path: str, overrides: list[str], run_dir: str, extracts: list[dict],
              threads: int | None = None) -> dict:
    """Run (or read, when it has already ended by itself) one point; returns its extracts.
    Raises RunFailed for a run that did not finish, so that the sweep records it (and the
    scheduler retries it: a run cut short is run again, one that failed is read again)."""
    from .io import read_run
    from .simulation import Simulation

    rd = Path(run_dir)
    exs = [Extract.model_validate(e) for e in extracts]
    status = read_run(rd).info.get("status") if (rd / "run.json").exists() else None
    reused = status in ENDED_BY_ITSELF
    t0 = time.perf_counter()
    if not reused:
        if rd.exists():
            shutil.rmtree(rd)  # cut short (killed worker, interrupted, a write error): start again
        Simulation.from_case(load_case(case_path, overrides), threads=threads).run(rd)
    info = read_run(rd).info
    if info.get("status") != "finished":
        raise RunFailed(f"{info.get('status')}: {info.get('message', '')}")
    return {"status": "finished", "reused": reused, "wall_s": time.perf_counter() - t0,
            "run_wall_s": float(info.get("wall_s", math.nan)), **extract_values(rd, exs)}


# ---- the whole sweep ----

def dask_client(scheduler: str | None, workers: int | None, threads_per_run: int):
    """(client, cluster): a client of the scheduler at `scheduler`, or of a new
    LocalCluster (cluster is then returned too, for closing) with `workers` one-thread
    workers (default: cores / threads per run)."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    import os

    n = workers or max(1, (os.cpu_count() or 1) // max(1, threads_per_run))
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")  # any free port
    return Client(cluster), cluster


def run_sweep(path: str | Path, out: str | Path | None = None, scheduler: str | None = None,
              workers: int | None = None, threads_per_run: int = 1, progress: bool = True) -> pd.DataFrame:
    """Run every point of a sweep file; returns (and writes) the results table."""
    from distributed import as_completed

    sweep = load_sweep(path)
    out = Path(out) if out else Path(f"{sweep.spec.name}_sweep")
    (out / "runs").mkdir(parents=True, exist_ok=True)
    extracts = [e.model_dump() for e in sweep.spec.extract]
    by_key: dict[str, list[Point]] = {}
    for p in sweep.points:
        by_key.setdefault(p.key, []).append(p)  # two points with the same resolved case: one run
    client, cluster = dask_client(scheduler, workers, threads_per_run)
    rows: dict[str, dict] = {}
    try:
        futures = {}
        priority = start_order(sweep.points)
        for key in sorted(by_key, key=priority.get, reverse=True):  # the order they arrive in, too
            p = by_key[key][0]
            f = client.submit(run_point, p.case_path, p.overrides, str((out / "runs" / key).resolve()), extracts,
                              threads_per_run, key=f"riada-run-{key}", retries=sweep.spec.retries, pure=False,
                              priority=priority[key])
            futures[f] = key
        bar = _Progress(len(futures), client) if progress else None
        # matplotlib's import (0.5 s) would otherwise sit between the last run and the end
        threading.Thread(target=_import_pyplot, daemon=True).start()
        for f in as_completed(futures):
            key = futures[f]
            try:
                rows[key] = f.result()
            except Exception as e:  # noqa: BLE001 - any failure of a run is recorded, the sweep goes on
                rows[key] = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
            if bar:
                bar.update(rows[key])
        if bar:
            bar.close()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    table = []
    for p in sweep.points:
        r = rows[p.key]
        table.append({"point": p.index, **p.values, "key": p.key, "run_dir": str(Path("runs") / p.key), **r})
    df = pd.DataFrame(table)
    df.to_csv(out / "results.csv", index=False)
    _summary_plot(df, sweep, out / "summary.png")
    return df


class _Progress:
    """A rich progress line: runs done / running / failed, and the ETA."""

    def __init__(self, total: int, client):
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        self.client, self.done, self.failed, self.total, self.t0 = client, 0, 0, total, time.monotonic()
        self.p = Progress(TextColumn("[bold]sweep"), BarColumn(), TextColumn("{task.completed}/{task.total} done"),
                          TextColumn("{task.fields[state]}"), TimeElapsedColumn(), TextColumn("ETA"),
                          TimeRemainingColumn())
        self.p.start()
        self.task = self.p.add_task("sweep", total=total, state=self._state())

    def _state(self) -> str:
        try:
            running = sum(len(v) for v in self.client.processing().values())
        except Exception:  # noqa: BLE001 - the scheduler may be gone at the end
            running = 0
        return f"running {running}, failed {self.failed}"

    def update(self, row: dict) -> None:
        self.done += 1
        self.failed += row.get("status") != "finished"
        state = self._state()
        self.p.update(self.task, completed=self.done, state=state)
        if not self.p.console.is_terminal:  # a log file gets a line per run instead of a live bar
            el = time.monotonic() - self.t0
            eta = el / self.done * (self.total - self.done)
            what = "reused" if row.get("reused") else row.get("status", "?")
            self.p.console.print(f"sweep: {self.done}/{self.total} done ({what}), {state}, "
                                 f"elapsed {el:.0f} s, ETA {eta:.0f} s", highlight=False)

    def close(self) -> None:
        self.p.stop()


def _import_pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


ENSEMBLE_AXIS = "run.perturb_seed"  # an axis of ensemble members: plotted as mean and range, not as lines


def _summary_plot(df: pd.DataFrame, sweep: Sweep, path: Path) -> None:
    """Each extract against the first numeric axis, one line per value of the others; over
    a run.perturb_seed axis (an ensemble) the mean with the members' range as error bars."""
    names = [e.name for e in sweep.spec.extract]
    members = ENSEMBLE_AXIS in sweep.axis_names and ENSEMBLE_AXIS in df
    axes = [a for a in sweep.axis_names
            if a in df and a != ENSEMBLE_AXIS and pd.api.types.is_numeric_dtype(df[a])]
    if not names or not axes or df.empty:
        return
    plt = _import_pyplot()
    x = axes[0]
    others = [a for a in sweep.axis_names if a not in (x, ENSEMBLE_AXIS) and a in df]
    listed = [a for a in others if df[a].map(lambda v: isinstance(v, (list, tuple))).any()]
    if listed:  # an axis over a list-valued key (a velocity, a corner): group by its text
        df = df.assign(**{a: df[a].map(str) for a in listed})
    fig, axs = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.6), squeeze=False)
    groups = df.groupby(others) if others else [((), df)]
    for ax, name in zip(axs[0], names):
        for g, sub in groups:
            if name not in sub:
                continue
            label = ", ".join(f"{o}={v}" for o, v in zip(others, g if isinstance(g, tuple) else (g,)))
            if members:
                st = sub.groupby(x)[name].agg(["mean", "min", "max", "count"]).reset_index()
                ax.errorbar(st[x], st["mean"], yerr=[st["mean"] - st["min"], st["max"] - st["mean"]], fmt="o-",
                            capsize=3, label=(label + ", " if label else "") + f"mean, range of {st['count'].max()}")
            else:
                sub = sub.sort_values(x)
                ax.plot(sub[x], sub[name], "o-", label=label or None)
        ax.set_xlabel(x)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        if others or members:
            ax.legend(fontsize=7)
    fig.suptitle(f"{sweep.spec.name}: {len(df)} runs, {int((df['status'] != 'finished').sum())} failed")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
