"""The `riada` command: run, check, info, schema. A thin layer over the Python API
(riada.load_case, Simulation.from_case, Simulation.run); every case problem is a
one-paragraph message and exit code 2, never a traceback."""

from __future__ import annotations

import time
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from . import __version__, _core
from .case import CaseError, load_case

app = typer.Typer(add_completion=False, no_args_is_help=True, help="riada: weakly-compressible SPH for hydraulic engineering.")
err = Console(stderr=True, soft_wrap=True)
out = Console(soft_wrap=True)

EXIT = {"finished": 0, "failed": 1, "escaped": 1, "io_error": 3, "interrupted": 130}

SetOpt = Annotated[Optional[list[str]], typer.Option("--set", help="override a case key, e.g. --set physics.alpha=0.02")]


def _fail(problem) -> None:
    """A case problem: one paragraph on stderr, exit code 2, no traceback."""
    err.print(f"[bold red]error:[/] {escape(str(problem))}", highlight=False)
    raise typer.Exit(2)


def _load(case: Path, overrides):
    try:
        return load_case(case, overrides)
    except CaseError as e:
        _fail(e)


def _build(c, threads, backend=None):
    from .simulation import Simulation

    try:
        return Simulation.from_case(c, threads=threads, backend=backend)
    except CaseError as e:
        _fail(e)


class _Reporter:
    """A live progress bar on a terminal; otherwise a log line every `every` wall seconds."""

    def __init__(self, console: Console, every: float = 10.0):
        self.con, self.every, self.last = console, every, -1e30
        self.bar = None
        if console.is_terminal:
            self.bar = Progress(
                TextColumn("[bold]t = {task.fields[t]:.3f} s"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                TextColumn("dt {task.fields[dt]:.1e} s  cs {task.fields[cs]:.1f} m/s  E/E0 {task.fields[e]:.3f}  "
                           "{task.fields[rate]:.2e} particle-steps/s"),
                TimeRemainingColumn(), console=console, transient=False)

    def __enter__(self):
        if self.bar:
            self.bar.__enter__()
            self.task = self.bar.add_task("run", total=1.0, t=0.0, dt=0.0, cs=0.0, e=1.0, rate=0.0)
        return self

    def __exit__(self, *a):
        if self.bar:
            self.bar.__exit__(*a)

    def __call__(self, p):
        if p.warning:
            (self.bar.console if self.bar else self.con).print(f"[yellow]warning:[/yellow] {escape(p.warning)}")
        d = p.diagnostics
        e = d.e_total / p.e0 if p.e0 else float("nan")
        frac = (p.t - p.t_start) / max(p.t_end - p.t_start, 1e-30)
        if self.bar:
            self.bar.update(self.task, completed=frac, t=p.t, dt=d.dt, cs=d.cs, e=e, rate=p.particle_steps_per_s)
        elif time.monotonic() - self.last >= self.every or p.t >= p.t_end:
            self.last = time.monotonic()
            self.con.print(f"t = {p.t:.4f} / {p.t_end:g} s ({100 * frac:.0f} %), dt = {d.dt:.2e} s, cs = {d.cs:.1f} m/s, "
                           f"E/E0 = {e:.4f}, {p.particle_steps_per_s:.3g} particle-steps/s, wall {p.wall_s:.0f} s",
                           highlight=False)


@app.command()
def run(case: Annotated[Path, typer.Argument(help="case file (TOML)")],
        out_dir: Annotated[Optional[Path], typer.Option("--out", help="run folder (default ./<case name>_out)")] = None,
        t_end: Annotated[Optional[float], typer.Option("--t-end", help="simulated time to reach (s)")] = None,
        set_: SetOpt = None,
        threads: Annotated[Optional[int], typer.Option("--threads", min=1, help="OpenMP threads")] = None,
        backend: Annotated[Optional[str], typer.Option(
            "--backend", help="cpu or cuda (default: the case's run.backend, else cpu)")] = None,
        resume: Annotated[bool, typer.Option("--resume", help="continue from the run folder's last checkpoint")] = False,
        previous: Annotated[bool, typer.Option(
            "--previous", help="with --resume: continue from the checkpoint before the last (checkpoint.prev.h5), "
                               "when the last is damaged")] = False):
    """Validate CASE, build its particles, run it and write the run folder."""
    if previous and not resume:
        _fail("--previous goes with --resume (it picks the checkpoint a resumed run continues from)")
    c = _load(case, set_)
    folder = out_dir or Path(f"{c.name}_out")
    from .io import RunDir

    if not resume and RunDir(folder).holds_a_run():
        _fail(f"{folder} already holds a run: pass --resume to continue it, or choose another --out "
              "(nothing was written)")
    sim = _build(c, threads, backend)
    d = sim.diagnostics
    dummies = f" + {sim.n_dummy} dummy" if sim.n_dummy else ""
    where = (f"{sim.device['name']} ({sim.bytes_allocated / 2**20:.0f} MiB of device memory)" if sim.device
             else f"{sim.threads} threads" + (" (serial backend)" if sim.backend == "serial" else ""))
    out.print(f"riada {__version__}: {c.name} ({c.dim}D), {sim.n_fluid} fluid + {d.n_boundary} wall{dummies} particles, "
              f"{where} -> {folder}", highlight=False)
    if c.run.settle > 0 and not resume:
        out.print(f"settling for {c.run.settle:g} s (dynamic relaxation) before t = 0 ...", highlight=False)
    from .errors import DamagedRunFile, RunInterrupted, RunWriteError
    from .io import RunDirBusy

    try:
        with _Reporter(out) as rep:
            info = sim.run(folder, t_end=t_end, resume="previous" if previous else resume, callback=rep)
    except (CaseError, RunDirBusy, DamagedRunFile) as e:
        _fail(e)
    except RunInterrupted as e:
        err.print(f"[bold red]interrupted:[/] {escape(str(e))}", highlight=False, soft_wrap=True)
        raise typer.Exit(130)
    except RunWriteError as e:
        err.print(f"[bold red]cannot write:[/] {escape(str(e))}", highlight=False, soft_wrap=True)
        raise typer.Exit(3)
    seg = info["this_segment"]
    rate = seg["particle_steps_per_s"] or 0.0
    msg = (f"{info['status']} at t = {info['t']:.6g} s: {info['steps']} steps, {info['wall_s']:.1f} s wall in all "
           f"({rate:.3g} particle-steps/s this run); wrote {folder}/particles.pvd, timeseries.csv, run.json")
    if info["status"] == "finished":
        out.print(escape(msg), highlight=False)
    else:
        err.print(f"[bold red]{info['status']}:[/] {escape(info['message'])}", highlight=False, soft_wrap=True)
        err.print(escape(msg) + " (the last good checkpoint and snapshot are kept)", highlight=False)
    raise typer.Exit(EXIT.get(info["status"], 1))


# above this many particles `riada check` reports the estimate instead of building (a
# build takes about 2 s per million particles; the estimate is within a few per cent)
CHECK_BUILD_LIMIT = 2e6


@app.command()
def check(case: Annotated[Path, typer.Argument(help="case file (TOML)")], set_: SetOpt = None,
          build: Annotated[Optional[bool], typer.Option(
              "--build/--estimate", help="count the particles by building them (default: below 2 million "
              "estimated), or report the estimate only")] = None):
    """Validate CASE and report its particle counts, without running it."""
    from .case import build_particles
    from .case.build import check_wall_probes
    from .case.estimate import check_size

    c = _load(case, set_)
    try:
        est = check_size(c)
        out.print(escape(f"estimate before building: {est.describe()} (run.max_particles = {c.run.max_particles:.3g})"),
                  highlight=False)
        if build is None:
            build = est.particles <= CHECK_BUILD_LIMIT
        p = build_particles(c) if build else None
        if p is not None:
            check_wall_probes(c, p)
    except CaseError as e:
        _fail(e)
    t = Table(title=f"{c.name}: valid ({c.dim}D, dp = {c.physics.dp} m, preset {c.preset})")
    t.add_column("item")
    t.add_column("particles", justify="right")
    t.add_column("estimate", justify="right")
    t.add_column("note")
    def built(get):  # the built count, or "-" where only the estimate was made
        return str(get(p)) if p is not None else "-"

    for i, f in enumerate(c.fluid):
        note = f"{p.removed[i]} lattice nodes carved out" if p is not None and p.removed[i] else ""
        t.add_row(f"fluid[{i}] {f.kind}", built(lambda q: q.fluid_counts[i]), f"{est.fluid[i]:.0f}", note)
    for i, w in enumerate(c.walls):
        t.add_row(f"walls[{i}] {w.kind}", built(lambda q: q.wall_counts[i]), f"{est.walls[i]:.0f}",
                  escape(p.wall_notes[i]) if p is not None else "")
    for k, ob in enumerate(c.open_boundaries):  # buffers: counted in the fluid total
        t.add_row(f"open_boundaries[{k}] {ob.kind}",
                  built(lambda q: int((q.zone == k + 1).sum()) if q.zone is not None else 0), "-",
                  f"buffer particles, {escape(ob.name or ob.kind + str(k))}")
    t.add_row("[bold]fluid total", built(lambda q: len(q.fluid_pos)), f"{sum(est.fluid):.0f}", "")
    t.add_row("[bold]walls total", built(lambda q: len(q.wall_pos)), f"{sum(est.walls):.0f}", "")
    if c.physics.uses_dummies and (p is None or p.dummy_pos is not None):
        t.add_row("[bold]dummy walls", built(lambda q: len(q.dummy_pos)), f"{est.dummies:.0f}",
                  f"{c.physics.resolved_dummy_layers} layers behind each face (Adami et al. 2012)")
    out.print(t)
    if p is None:
        out.print(escape(f"counts are estimates: building {est.particles:.3g} particles takes a while; "
                         "`riada check --build` counts them exactly (and checks the wall probes)"), highlight=False)
        return
    lo, hi = p.domain
    out.print(escape(f"domain {lo.round(4).tolist()} .. {hi.round(4).tolist()}; t_end = {c.run.t_end} s"),
              highlight=False)


@app.command()
def calibrate(case: Annotated[Path, typer.Argument(help="case file (TOML); its run.t_end is the calibration time")],
              target_impacts: Annotated[int, typer.Option("--target-impacts", help="end-wall impacts to reach by t_end")],
              param: Annotated[str, typer.Option("--param", help="the case key to calibrate")] = "physics.correction.coef",
              out_dir: Annotated[Optional[Path], typer.Option("--out", help="folder for the trial runs and results.csv")] = None,
              start: Annotated[float, typer.Option(help="first non-zero trial value")] = 1.0,
              grow: Annotated[float, typer.Option(help="bracketing factor")] = 4.0,
              rtol: Annotated[float, typer.Option(help="stop when the bracket is narrower than rtol * its upper end")] = 0.1,
              max_runs: Annotated[int, typer.Option(help="most whole runs to spend")] = 12,
              threads: Annotated[Optional[int], typer.Option(help="OpenMP threads per run")] = None,
              workers: Annotated[Optional[int], typer.Option("--workers", help="run rounds of this many trials at once on a Dask LocalCluster")] = None,
              scheduler: Annotated[Optional[str], typer.Option("--scheduler", help="run the rounds on an existing Dask cluster (tcp://HOST:PORT); one trial per worker")] = None,
              ensemble: Annotated[int, typer.Option("--ensemble", help="members per trial value, each with its own run.perturb_seed; the trial's count is their median")] = 1,
              perturb: Annotated[float, typer.Option("--perturb", help="with --ensemble: the members' initial velocity noise (m/s, run.perturb_velocity)")] = 1e-6,
              need: Annotated[Optional[float], typer.Option("--need", help="with --ensemble: reach the target when this fraction of the members reach it (default: the median)")] = None,
              set_: SetOpt = None):
    """Find the smallest value of PARAM at which CASE reaches TARGET end-wall impacts by
    its t_end (bracketing, then bisection over whole runs; riada/calibrate.py). With
    --workers or --scheduler each round runs several trials in parallel on Dask."""
    from .calibrate import calibrate as run_calibration
    from .calibrate import dask_evaluator

    c = _load(case, set_)
    out_dir = out_dir or Path(f"{c.name}_calibrate")
    out.print(f"riada {__version__}: calibrating {param} of {c.name} for {target_impacts} impacts by "
              f"t = {c.run.t_end} s -> {out_dir}", highlight=False)

    def show(t):
        got = "blew up/escaped" if t.impacts is None else f"{t.impacts} impacts"
        if t.members is not None:
            got = (f"median {got}, members " + " ".join("x" if c is None else str(c) for c in t.members)
                   + f" ({100 * t.reaching(target_impacts):.0f} % reach {target_impacts})")
        out.print(f"  {param} = {t.value:.6g}: {got} ({t.status}, {t.wall_s:.0f} s wall)", highlight=False)

    last = [0.0]

    def running(p):  # one line a minute during a trial: it is a whole run
        if time.monotonic() - last[0] >= 60.0:
            last[0] = time.monotonic()
            out.print(f"    t = {p.t:.2f} / {p.t_end:g} s, E/E0 = {p.diagnostics.e_total / p.e0:.3f}, "
                      f"wall {p.wall_s:.0f} s", highlight=False)

    client = cluster = None
    batch, many = 1, None
    if workers or scheduler:
        from .sweep import dask_client

        client, cluster = dask_client(scheduler, workers, threads or 1)
        batch = max(1, (workers or max(1, len(client.scheduler_info()["workers"]))) // ensemble)
        many = dask_evaluator(case, set_ or [], param, out_dir, threads, client, ensemble, perturb, need)
        out.print(f"  rounds of {batch} trials on {scheduler or 'a LocalCluster'}", highlight=False)
    try:
        res = run_calibration(case, target_impacts, param, out_dir, set_ or [], start=start, grow=grow, rtol=rtol,
                              max_runs=max_runs, threads=threads, progress=show, run_callback=running,
                              batch=batch, evaluate_many=many, ensemble=ensemble, perturb=perturb, need=need)
    except CaseError as e:
        _fail(e)
    except KeyboardInterrupt as e:
        err.print(f"[bold red]interrupted:[/] {escape(str(e) or 'calibration stopped')}", highlight=False, soft_wrap=True)
        raise typer.Exit(130)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    if res.hi is None:
        out.print(f"[bold red]not reached[/]: {target_impacts} impacts not reached up to {param} = {res.lo:.6g} "
                  f"within {max_runs} runs; see {out_dir / 'results.csv'}")
        raise typer.Exit(1)
    note = "" if res.exact else " (no trial gave exactly the target: the count jumps over it)"
    runs = f"{len(res.trials)} runs" if ensemble == 1 else f"{len(res.trials)} trials of {ensemble} members"
    out.print(f"[bold green]calibrated[/]: {param} = {res.hi:.6g} (bracket [{res.lo:.6g}, {res.hi:.6g}], "
              f"{runs}){note}; table: {out_dir / 'results.csv'}", highlight=False)
    if ensemble > 1:
        out.print(f"  spread: {res.spread()}", highlight=False)


@app.command()
def sweep(sweep_file: Annotated[Path, typer.Argument(help="sweep file (TOML): base case, axes, extracts")],
          out_dir: Annotated[Optional[Path], typer.Option("--out", help="folder for runs/, results.csv, summary.png")] = None,
          scheduler: Annotated[Optional[str], typer.Option("--scheduler", help="an existing Dask scheduler, e.g. tcp://HOST:8786 (default: a LocalCluster here)")] = None,
          workers: Annotated[Optional[int], typer.Option("--workers", help="LocalCluster workers (default: cores / threads per run)")] = None,
          threads_per_run: Annotated[int, typer.Option("--threads-per-run", help="OpenMP threads of each run")] = 1):
    """Run every point of a parameter grid as a Dask task (riada/sweep.py): finished runs
    are reused, a failed run is retried once and recorded, the results gather into one table."""
    from .sweep import load_sweep, run_sweep

    try:
        sw = load_sweep(sweep_file)
    except CaseError as e:
        _fail(e)
    out_dir = out_dir or Path(f"{sw.spec.name}_sweep")
    where = scheduler or f"a LocalCluster of {workers or 'auto'} workers"
    out.print(f"riada {__version__}: sweep {sw.spec.name}, {len(sw.points)} runs on {where} -> {out_dir}",
              highlight=False)
    try:
        df = run_sweep(sweep_file, out_dir, scheduler=scheduler, workers=workers, threads_per_run=threads_per_run)
    except CaseError as e:
        _fail(e)
    failed = int((df["status"] != "finished").sum())
    reused = int(df.get("reused", False).fillna(False).astype(bool).sum()) if "reused" in df else 0
    out.print(f"[bold {'red' if failed else 'green'}]done[/]: {len(df)} runs, {failed} failed, {reused} reused; "
              f"table: {out_dir / 'results.csv'}, plot: {out_dir / 'summary.png'}", highlight=False)
    if failed:
        raise typer.Exit(1)


@app.command()
def report(run_dirs: Annotated[list[Path], typer.Argument(help="run folders")],
           out_dir: Annotated[Path, typer.Option("--out", help="folder for report.md and its figures")] = Path("report"),
           times: Annotated[Optional[str], typer.Option(
               "--times", help="snapshot panels at these times (s), e.g. '0.2 0.4 0.6' or 0.2,0.4; default four spread "
                               "over the run")] = None,
           field: Annotated[str, typer.Option(help="snapshot colour: velocity, pressure, density, vorticity")] = "velocity",
           view: Annotated[str, typer.Option(help="3D side view: projected (along y) or slice (mid-width)")] = "projected"):
    """A Markdown page with figures for one or several runs: the paper's tables
    (particles, times, coefficients, energies, impacts) and figures."""
    from .report import write_report

    for d in run_dirs:
        if not (d / "run.json").exists():
            _fail(f"{d}: not a riada run folder (no run.json)")
    try:
        t_list = [float(x) for x in times.replace(",", " ").split()] if times else None
    except ValueError:
        _fail(f"--times {times!r}: expected times in s, e.g. '0.2 0.4 0.6'")
    _check_picture(field, view)
    with _output_errors(out_dir):
        page = write_report(run_dirs, out_dir, times=t_list, field=field, view=view)
    out.print(f"wrote {page}", highlight=False)


def _check_picture(field: str, view: str) -> None:
    from .pictures import FIELDS

    if field not in FIELDS or view not in ("projected", "slice"):
        _fail(f"--field {field!r} / --view {view!r}: the field is one of {', '.join(FIELDS)}; the view projected or slice")


@contextmanager
def _output_errors(where: Path):
    """A damaged run file or a bad value: exit 2; a file that cannot be written: exit 3."""
    from .errors import DamagedRunFile, write_error

    try:
        yield
    except (DamagedRunFile, ValueError) as e:
        _fail(e)
    except OSError as e:
        err.print(f"[bold red]cannot write:[/] {escape(str(write_error(e, str(where))))}", highlight=False)
        raise typer.Exit(3)


@app.command()
def render(run_dir: Annotated[Path, typer.Argument(help="run folder")],
           out_file: Annotated[Path, typer.Option("--out", help="the movie: .mp4 or .gif")] = Path("run.mp4"),
           field: Annotated[str, typer.Option(help="colour: velocity, pressure, density, vorticity")] = "velocity",
           view: Annotated[str, typer.Option(help="3D side view: projected (along y) or slice (mid-width)")] = "projected",
           fps: Annotated[int, typer.Option(min=1, max=120, help="frames per second")] = 20,
           every: Annotated[int, typer.Option(min=1, help="use every n-th snapshot")] = 1):
    """A movie of the run's snapshots (side view, walls grey, one colour scale)."""
    from .render import render as render_movie

    if not (run_dir / "run.json").exists():
        _fail(f"{run_dir}: not a riada run folder (no run.json)")
    _check_picture(field, view)
    with Progress(TextColumn("[bold]render"), BarColumn(), TextColumn("{task.completed}/{task.total} frames"),
                  TimeRemainingColumn(), console=out, transient=not out.is_terminal) as bar:
        task = bar.add_task("render", total=None)
        with _output_errors(out_file):
            path = render_movie(run_dir, out_file, field=field, view=view, fps=fps, every=every,
                                progress=lambda done, total: bar.update(task, completed=done, total=total))
    out.print(f"wrote {path}", highlight=False)


_BUILD_KINDS = {
    "local": "local: this CPU's flavour and the generic fallback (a source install); "
             "`RIADA_PORTABLE=ON pip install .` builds every flavour, as `pip wheel` does",
    "portable": "portable: every CPU flavour (a wheel that runs on any x86-64)",
    "native": "native: one engine tuned for the build machine (RIADA_NATIVE=ON)",
    "generic": "generic: baseline code only (this CPU architecture has no faster flavours)",
    "custom": "custom: the flavours RIADA_FLAVORS named",
}


@app.command()
def info():
    """Version, build options, backends and threads."""
    out.print(f"riada {__version__}")
    out.print(f"  real type   : {_core.real_dtype}")
    out.print(f"  engine      : flavour {_core.flavor} of {', '.join(_core.flavors_built)} (chosen for this CPU; "
              "RIADA_ISA=<flavour> forces one)", highlight=False)
    out.print(f"  build       : {_BUILD_KINDS.get(_core.build_kind, _core.build_kind)}", highlight=False)
    out.print(f"  compiled for: {_core.target} ({_core.simd} vectors, {_core.hit_filter} hit filter), {_core.compiler}")
    omp = "" if _core.openmp else " (built without OpenMP: one thread)"
    out.print(f"  backends    : {', '.join(_core.backends)}{omp}", highlight=False)
    out.print(f"  processors  : {_core.num_procs()}, OpenMP max threads {_core.max_threads()}")
    if "cuda" not in _core.backends:
        out.print(f"  cuda        : {_core.cuda_unavailable()}; `RIADA_CUDA=ON pip install .` builds it "
                  "(needs nvcc)", highlight=False)
    else:
        from .backends import devices

        why = _core.cuda_unavailable()
        out.print(f"  cuda        : compiled for sm_{_core.cuda_archs.replace(';', ', sm_')}"
                  + (f"; {why}" if why else ""), highlight=False)
        for dev in devices():
            out.print(f"  device {dev['index']}    : {dev['name']}, {dev['memory_total'] / 2**30:.1f} GiB "
                      f"({dev['memory_free'] / 2**30:.1f} free), compute capability {dev['compute_capability']}",
                      highlight=False)
    first = getattr(_core, _core.backends[0])
    out.print(f"  variants    : {', '.join(n for n in dir(first) if n.startswith('Solver') and n[6:7].isdigit())}")


@app.command()
def schema():
    """Every case-file key with its type, default and meaning (Markdown table)."""
    from .case.describe import schema_markdown

    out.print(schema_markdown(), highlight=False, markup=False, soft_wrap=True)


def main():
    app()


if __name__ == "__main__":
    main()
