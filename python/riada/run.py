"""The run loop between outputs: advance the engine from one output event to the next
and write the run folder (io/rundir.py) as it goes.

Events sit at whole multiples of their intervals (snapshots, time-series rows,
checkpoints) and at t_end; the engine lands exactly on each. A resumed run therefore
advances through the same event times as an uninterrupted one, and since the engine
is deterministic, ends in the same state bit for bit (tests/smoke/test_resume.py).

A run stops early, keeping its last good checkpoint and snapshot, when the engine
reports a non-finite state or a collapsing time step (SimulationError), when more than
run.max_out_fraction of the fluid has left the domain, or on Ctrl-C (a checkpoint of
the current state is written first). run.json says which, when and where.
"""

from __future__ import annotations

import contextlib
import math
import os
import platform
import re
import shutil
import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np

from . import __version__, _core
from .case import Case, CaseError
from .case.fingerprint import run_fingerprint
from .energy_watch import EnergyGainError, EnergyWatch, budget, energy_scale
from .post import front_position
from .post.dam_break import flow_direction
from .post.gauges import gauge_depths, gauge_lines
from .io import PvdSeries, RunDir, TimeSeriesWriter, read_checkpoint, write_checkpoint, write_particles
from .errors import DamagedRunFile, RunInterrupted, RunWriteError, SimulationError, write_error
from .io.checkpoint import checkpoint_time, previous_path

if TYPE_CHECKING:
    from .simulation import Simulation

# Time-series columns (README, docs/theory/analysis.md): dt is the last step before the row,
# often cut short to land on the output time; dt_mean is the mean step since the previous
# row (simulated time / steps), the one to read a time-step collapse from. Energies of the fluid (J; e_injected =
# Delta E, the kinetic energy U_corr has added since t = 0; e_withheld, what the bound E <= E0 of
# the dissipation and loss kinds kept back; e_viscous, with the dissipation kind, the artificial viscosity's
# heat since t = 0, its energy budget's viscous loss; e_lost, with the loss kind, the fall of
# E_kin + E_pot + E_wall over the steps since t = 0, all the numerical loss; e_elastic, the
# elastic energy the Tait EOS holds at the row's cs, the budget's third term; e_wall, the energy the
# Lennard-Jones walls hold, its fourth), vorticity of the last RK
# stage (alpha_vor only, 1/s, and times dp as in the paper's Fig. 5), and the fluid
# loads on every wall face (N; 2D: per metre of width) facing +x (F_xlo: the end wall at x
# low, and any obstacle face facing +x), -x (F_xhi: the end wall at x high, and obstacle
# faces facing -x) and +z (F_floor); front_x is the wave-front position along x
# (riada.post.front_position, over the first tank's floor, running toward +x or -x as the
# water starts at the low or the high end: riada.post.dam_break.flow_direction; empty
# without a tank).
TIMESERIES_COLUMNS = ["t", "dt", "dt_mean", "cs", "steps", "e_kin", "e_pot", "e_total", "e_injected", "e_withheld", "e_viscous", "e_lost", "e_elastic", "e_wall", "max_v", "rho_mean",
                      "rho_std", "vort_mean", "vort_max", "vort_mean_dp", "vort_max_dp", "F_xlo", "F_xhi", "F_floor",
                      "front_x", "n_out", "n_behind_wall", "n_crossed_ever", "wall_s"]
_EPS = 1e-9  # relative tolerance on event times


def resolved_case(case: Case) -> dict:
    """The case with every default filled in (derived defaults made explicit)."""
    d = case.model_dump(mode="json")
    p = case.physics
    d["physics"]["lj_r0"] = p.resolved_lj_r0
    d["physics"]["shifting_fs"] = p.shifting_fs if p.shifting_fs is not None else (2.75 if case.dim == 3 else 1.5)
    d["physics"]["shifting_isolated"] = (p.shifting_isolated if p.shifting_isolated is not None
                                         else (1.0 if case.dim == 3 else 0.7))
    return d




def build_info(backend: str = "openmp") -> dict:
    return {"version": __version__, "real": _core.real_dtype, "openmp": bool(_core.openmp), "backend": backend,
            "python": platform.python_version(), "machine": platform.machine(), "processors": _core.num_procs(),
            # what the engine was compiled for: another target may round, and so end, differently
            "flavor": _core.flavor, "target": _core.target, "simd": _core.simd, "hit_filter": _core.hit_filter,
            "compiler": _core.compiler}


@dataclass
class RunProgress:
    """What a callback gets after every chunk of the run."""

    t: float
    t_start: float
    t_end: float
    wall_s: float
    particle_steps_per_s: float
    diagnostics: object
    e0: float
    phase: str = "run"  # "settle" while settling
    warning: str | None = None  # a warning raised in this chunk (the energy watch), once


class Runner:
    """Runs a Simulation built from a case into a run folder."""

    def __init__(self, sim: Simulation, case: Case, out: str | Path):
        self.sim, self.case = sim, case
        self.dir = RunDir(out)
        self.resolved = resolved_case(case)
        self.fingerprint = run_fingerprint(self.resolved, trajectory=True)
        self.pairs: list[int] = []
        tanks = [w for w in case.walls if w.kind == "tank"]
        self.floor = float(tanks[0].lo[-1]) if tanks else None  # for front_x
        self.direction = flow_direction(case.model_dump(mode="json"))  # which way front_x runs
        self.gauge_lines = []
        self.warnings: list[str] = []
        # open boundaries (docs/theory/open_boundaries.md): the fluid's mass in the domain, and per
        # boundary the mass in and out since t = 0 and the discharge over the interval before the row
        self.open_names = list(getattr(sim, "open_names", []))
        self.open_columns = (["m_fluid"] + [f"{c}_{b}" for b in self.open_names for c in ("m_in", "m_out", "Q")]
                             if self.open_names else [])
        self._last_books = None
        self.m_fluid0 = sim.fluid_mass() if self.open_names else None

    # ---- bookkeeping ----
    def _meta(self, wall_s: float) -> dict:
        return {"fingerprint": self.fingerprint, "frame": self.frame, "wall_s": wall_s, "e0": self.e0,
                "e_budget0": self.watch.e_budget0, "warnings": self.warnings, "version": __version__}

    def _write_frame(self) -> None:
        f = self.sim.fields_by_id()
        data = {"velocity": f["velocity"], "density": f["density"], "pressure": f["pressure"],
                "id": f["id"].astype(np.int64)}
        if "vorticity" in f:  # alpha_vor runs
            data["vorticity"] = f["vorticity"]
        name = self.dir.frame(self.frame)
        with _writing(name):
            write_particles(name, f["position"], data)
        with _writing(self.dir.pvd):
            self.pvd.add(self.sim.time, str(name.relative_to(self.dir.path)))
        self.frame += 1

    def _write_row(self, wall_s: float) -> None:
        diag = self.sim.diagnostics
        d = diag.as_dict()
        dp, dim = self.sim.params.dp, self.sim.dim
        d["vort_mean_dp"], d["vort_max_dp"] = diag.vort_mean * dp, diag.vort_max * dp
        d["F_xlo"], d["F_xhi"], d["F_floor"] = diag.wall_load[0], diag.wall_load[1], diag.wall_load[2 * (dim - 1)]
        if self.floor is not None:
            d["front_x"] = front_position(self.sim.fields["position"], dp, floor=self.floor, direction=self.direction)
        d["wall_s"] = round(wall_s, 3)
        t_prev, steps_prev = self._last_row
        if diag.steps > steps_prev:
            d["dt_mean"] = (diag.t - t_prev) / (diag.steps - steps_prev)
        if self.open_names:
            books = self.sim.open_books()
            d["m_fluid"] = self.sim.fluid_mass()
            rho0 = self.sim.params.rho0
            for k, name in enumerate(self.open_names):
                d[f"m_in_{name}"], d[f"m_out_{name}"] = books["mass_in"][k], books["mass_out"][k]
                if self._last_books is not None and diag.t > t_prev:
                    net = (books["mass_in"][k] - self._last_books["mass_in"][k]
                           - books["mass_out"][k] + self._last_books["mass_out"][k])
                    # the discharge in the boundary's own direction: into the domain at an inlet, out at an outlet
                    sign = 1.0 if self.case.open_boundaries[k].kind == "inlet" else -1.0
                    d[f"Q_{name}"] = sign * net / (rho0 * (diag.t - t_prev))
            self._last_books = {k: list(v) for k, v in books.items()}
        with _writing(self.series.path):
            self.series.write(d)
        self._last_row = (diag.t, diag.steps)

    def _write_gauges(self) -> None:
        if self.gauges is None:
            return
        h = gauge_depths(self.sim, self.gauge_lines)
        with _writing(self.gauges.path):
            self.gauges.write(dict(zip(self.gauges.columns, [self.sim.time, *h])))

    def _drain_probes(self) -> None:
        if self.probes is None:
            return
        with _writing(self.probes.path):
            for row in self.sim.take_probe_samples():
                self.probes.write(dict(zip(self.probes.columns, row.tolist())))

    def _checkpoint(self, wall_s: float) -> None:
        self.pairs.append(self.sim.count_pairs())  # for interactions/s (paper Tables 2-3)
        with _writing(self.dir.checkpoint):
            write_checkpoint(self.dir.checkpoint, self.sim.get_state(), self._meta(wall_s))

    def _info(self, status: str, wall_s: float, steps0: int, t0: float, message: str = "", write: bool = True) -> dict:
        d = self.sim.diagnostics
        steps = d.steps - steps0
        info = {
            "case": self.case.name, "status": status, "message": message, "t": d.t, "t_end": self.t_end,
            "steps": d.steps, "build": build_info(self.sim.backend), "threads": self.sim.threads,
            "device": self.sim.device, "bytes_allocated": self.sim.bytes_allocated,
            "particles": {"fluid": self.sim.n_fluid, "boundary": d.n_boundary},
            # fluid behind a wall now, ever crossed a wall, out of the domain: reported whatever their number
            "leaks": {"behind_wall": d.n_behind_wall, "crossed_ever": d.n_crossed_ever, "out": d.n_out},
            "wall_s": round(wall_s, 3),
            "this_segment": {"from_t": t0, "steps": steps, "wall_s": round(self.segment_wall, 3),
                             "particle_steps_per_s": steps * self.sim.n_fluid / self.segment_wall
                             if self.segment_wall > 0 else None},
            "fingerprint": self.fingerprint,
            # fluid-fluid pairs within 2h + fluid-wall pairs within r0, mean over this segment's checkpoints
            "pairs_mean": float(np.mean(self.pairs)) if self.pairs else None,
        }
        if self.warnings:
            info["warnings"] = self.warnings
        if self.gauge_lines:  # what each gauge's depth is measured from
            info["gauges"] = [g.as_dict() for g in self.gauge_lines]
        if self.open_names:  # the mass balance: what the domain holds against what came in and went out
            books = self.sim.open_books()
            m, m_in, m_out = self.sim.fluid_mass(), sum(books["mass_in"]), sum(books["mass_out"])
            info["mass_balance"] = {
                "fluid_mass_0": self.m_fluid0, "fluid_mass": m, "mass_in": m_in, "mass_out": m_out,
                "imbalance": (m - self.m_fluid0 - m_in + m_out) / self.m_fluid0 if self.m_fluid0 else None,
                "boundaries": {name: {"mass_in": books["mass_in"][k], "mass_out": books["mass_out"][k],
                                      "energy_in": books["e_in"][k], "energy_out": books["e_out"][k]}
                               for k, name in enumerate(self.open_names)},
                "energy_watch": "off: the buffers' pressure work on the fluid is not booked yet"}
        if write:
            with _writing(self.dir.run_json):
                self.dir.write_info(info)
        return info

    # ---- the loop ----
    def run(self, t_end: float | None = None, resume: bool = False,
            callback: Callable[[RunProgress], None] | None = None) -> dict:
        with contextlib.ExitStack() as held:  # the folder's lock, from when it exists to the end
            return self._run(held, t_end, resume, callback)

    def _run(self, held: contextlib.ExitStack, t_end, resume, callback) -> dict:
        sim, case, rd = self.sim, self.case, self.dir
        self.t_end = float(t_end if t_end is not None else case.run.t_end)
        out = case.output
        wall_before = 0.0
        built = getattr(sim, "built", None)
        if out.probes and built is not None:
            from .case.build import check_wall_probes

            check_wall_probes(case, built)  # before anything is written
        if resume:
            if rd.path.is_dir():
                with _writing(rd.lock_file):
                    held.enter_context(rd.lock())
            wall_before = self._resume(previous=resume == "previous")
            existed = True
        else:
            if rd.holds_a_run():
                raise CaseError(f"{rd.path} already holds a run: pass --resume to continue it, "
                                "or choose another output folder (nothing was written)")
            if case.run.settle > 0:  # before anything is written: Ctrl-C here leaves nothing to clean up
                t_settle = time.perf_counter()
                try:
                    sim.settle(duration=case.run.settle)
                except KeyboardInterrupt:
                    raise RunInterrupted(f"interrupted while settling, before t = 0: nothing was written to "
                                         f"{rd.path}; run the same command again to start over") from None
                wall_before += time.perf_counter() - t_settle
            existed = rd.path.exists()
            with _writing(rd.path):
                rd.create()
                held.enter_context(rd.lock())
            if rd.holds_a_run():  # another run got here first
                raise CaseError(f"{rd.path} already holds a run: pass --resume to continue it, "
                                "or choose another output folder")
            try:
                self._start_folder()
            except RunWriteError as e:
                self._discard(e, existed)
        self.series = self.probes = self.gauges = None
        if not resume:
            self._last_row = (sim.time, sim.diagnostics.steps)
        try:
            with _writing(rd.timeseries):
                self.series = TimeSeriesWriter(rd.timeseries, TIMESERIES_COLUMNS + self.open_columns)
        except RunWriteError as e:
            if resume:
                raise
            self._discard(e, existed)
        if out.probes:
            from .case.build import wall_spacing_near

            built = getattr(sim, "built", None)
            try:
                sim.set_probes([p.at for p in out.probes], out.probe_interval, out.probe_dry_S,
                               kinds=[p.kind for p in out.probes],
                               radius=[p.radius or case.physics.dp for p in out.probes],
                               wall_spacing=[wall_spacing_near(case, built, p.at) for p in out.probes],
                               normals=[p.normal for p in out.probes])
            except (RuntimeError, ValueError) as e:  # the engine's refusal, named as the case names it
                m = re.match(r"wall probe (\d+): (.*)", str(e))
                if not m:
                    raise
                if not resume:
                    rd.discard(remove_folder=not existed)
                j = int(m.group(1))
                raise CaseError(f"output.probes[{j}] ({out.probes[j].name}): {m.group(2)}; put the probe on a "
                                f"wall face as built (riada check shows the faces moved); nothing was kept in {rd.path}"
                                if not resume else f"output.probes[{j}] ({out.probes[j].name}): {m.group(2)}") from None
            with _writing(rd.probes):
                self.probes = TimeSeriesWriter(rd.probes, ["t"] + [f"p_{p.name}" for p in out.probes])
        if out.gauges:
            self.gauge_lines = gauge_lines(sim, out.gauges)
            with _writing(rd.gauges):
                self.gauges = TimeSeriesWriter(rd.gauges, ["t"] + [f"h_{g.name}" for g in out.gauges])
        steps0, t0 = sim.diagnostics.steps, sim.time
        start = time.perf_counter()
        self.segment_wall = 0.0
        wall = lambda: wall_before + (time.perf_counter() - start)  # noqa: E731
        if not resume:
            try:  # the state at t = 0, up to the first checkpoint: the folder holds a run from then on
                self._write_frame()
                self._write_row(wall())
                self._write_gauges()
                self._checkpoint(wall())
            except RunWriteError as e:
                self._close_series()
                self._discard(e, existed)
        status, message = "finished", ""
        # SIGTERM (a scheduler, `kill`) ends the run as Ctrl-C does: checkpoint, status, exit.
        # Python runs the handler between engine calls, i.e. at the next output event.
        on_main = threading.current_thread() is threading.main_thread()
        old_term = signal.signal(signal.SIGTERM, _raise_terminated) if on_main else None
        try:
            self._info("running", wall(), steps0, t0)
            advanced = False
            while sim.time < self.t_end * (1 - _EPS):
                advanced = True
                target = min(self._next(out.interval), self._next(out.timeseries_interval),
                             self._next(out.checkpoint_interval), self.t_end,
                             self._next(out.gauge_interval) if out.gauges else math.inf)
                try:
                    sim.advance(target)
                finally:
                    self._drain_probes()
                self.segment_wall = time.perf_counter() - start
                d = sim.diagnostics
                if self._due(out.timeseries_interval) or sim.time >= self.t_end * (1 - _EPS):
                    self._write_row(wall())
                n_all = sim.n_fluid + d.n_boundary + sim.n_dummy
                if n_all > case.run.max_particles:  # inlets add particles; before this state is saved
                    raise SimulationError(
                        f"the run holds {sim.n_fluid} fluid + {d.n_boundary + sim.n_dummy} wall particles at t = "
                        f"{sim.time:.4f} s, more than run.max_particles = {case.run.max_particles:.6g} (its inlets "
                        "made more than its outlets took): the last checkpoint is kept; raise run.max_particles, "
                        "or check that the outlets let the water out")
                # after the row (it shows the gain), before a snapshot or checkpoint of a state that may be bad
                warning = self.watch.check(d)
                if warning:
                    self.warnings.append(warning)
                    self._info("running", wall(), steps0, t0)
                if self._due(out.interval):
                    self._write_frame()
                if out.gauges and (self._due(out.gauge_interval) or sim.time >= self.t_end * (1 - _EPS)):
                    self._write_gauges()
                if self._due(out.checkpoint_interval):
                    self._checkpoint(wall())
                if callback:
                    rate = (d.steps - steps0) * sim.n_fluid / self.segment_wall if self.segment_wall > 0 else 0.0
                    callback(RunProgress(sim.time, t0, self.t_end, wall(), rate, d, self.e0, warning=warning))
                if d.n_out > case.run.max_out_fraction * sim.n_fluid:
                    f = sim.fields
                    where = np.round(f["position"][-1], 4).tolist()  # out-of-box particles sort last
                    raise _Escaped(f"{d.n_out} of {sim.n_fluid} fluid particles have left the domain box by "
                                   f"t = {d.t:.4f} s (limit run.max_out_fraction = {case.run.max_out_fraction}), "
                                   f"e.g. one at {where}")
            if advanced or not resume:
                if not self._due(out.interval):
                    self._write_frame()  # the state at t_end
                self._checkpoint(wall())
        except (SimulationError, EnergyGainError) as e:
            status, message = "failed", str(e)
        except _Escaped as e:
            status, message = "escaped", str(e)
        except RunWriteError as e:
            status, message = "io_error", self._kept(e)
        except (KeyboardInterrupt, _Terminated) as e:
            how = "terminated (SIGTERM)" if isinstance(e, _Terminated) else "interrupted"
            try:
                self._checkpoint(wall())
                status, message = "interrupted", f"{how} at t = {sim.time:.6g} s; checkpoint written"
            except RunWriteError as w:
                status, message = "interrupted", f"{how} at t = {sim.time:.6g} s; {self._kept(w)}"
        finally:
            if on_main:
                signal.signal(signal.SIGTERM, old_term)
            self._close_series()
        self.segment_wall = time.perf_counter() - start
        try:
            return self._info(status, wall(), steps0, t0, message)
        except RunWriteError as e:
            if status != "io_error":  # the run ended well but its record cannot be written
                status, message = "io_error", self._kept(e)
            info = self._info(status, wall(), steps0, t0, message, write=False)
            info["message"] += " (run.json could not be updated either; it still says \"running\")"
            return info

    def _start_folder(self) -> None:
        """What a new run writes before its first step."""
        sim, rd, out = self.sim, self.dir, self.case.output
        with _writing(rd.case):
            rd.write_case(self.resolved)
        if out.walls and len(sim.walls[0]):
            with _writing(rd.walls):
                write_particles(rd.walls, sim.walls[0], {"normal": sim.walls[1]})
        if out.walls and sim.n_dummy:
            with _writing(rd.dummies):
                write_particles(rd.dummies, sim.dummies, {})
        self.pvd = PvdSeries(rd.pvd)
        self.frame = 0
        self.e0 = sim.diagnostics.e_total
        self._watch(budget(sim.diagnostics))

    def _watch(self, e_budget0: float) -> None:
        sim, r = self.sim, self.case.run
        scale = energy_scale(e_budget0, sim.n_fluid * sim.mass, sim.params.gravity[: sim.dim], sim.domain)
        # with open boundaries the fluid's energy changes by what comes and goes, and by the
        # buffers' pressure work, which is not booked: the watch could only cry wolf
        off = bool(self.open_names)
        self.watch = EnergyWatch(e_budget0, scale, math.inf if off else r.max_energy_gain,
                                 math.inf if off else r.stop_energy_gain)

    def _close_series(self) -> None:
        for f in (self.series, self.probes, self.gauges):
            if f is not None:
                with contextlib.suppress(OSError):  # a full disk may refuse the buffered rest
                    f.close()

    def _discard(self, e: RunWriteError, existed: bool):
        """A write fault before the first checkpoint: nothing to resume from, so leave no
        half-written folder behind (it would block a rerun)."""
        self.dir.discard(remove_folder=not existed)
        raise RunWriteError(f"{e}. Nothing was kept in {self.dir.path}; make room (or choose another --out) "
                            "and run the same command again") from None

    def _kept(self, e: RunWriteError) -> str:
        """The message of a run stopped by a write fault: the fault and what is kept."""
        t = checkpoint_time(self.dir.checkpoint)
        kept = (f"the last complete checkpoint (t = {t:.6g} s) and every snapshot written are kept; "
                "make room and continue with --resume" if t is not None else "no checkpoint was completed")
        return f"stopped at t = {self.sim.time:.6g} s: {e}; {kept}"

    def _next(self, interval: float) -> float:
        k = math.floor(self.sim.time / interval * (1 + _EPS) + _EPS) + 1
        return k * interval

    def _due(self, interval: float) -> bool:
        k = round(self.sim.time / interval)
        return k > 0 and abs(self.sim.time - k * interval) <= _EPS * max(1.0, self.sim.time)

    def _resume(self, previous: bool = False) -> float:
        """Put the folder's checkpoint (or, with `previous`, the one before it) into the
        engine and cut the folder's files back to its time."""
        rd = self.dir
        ck, prev = rd.checkpoint, previous_path(rd.checkpoint)
        if previous:
            if not prev.exists():
                raise CaseError(f"{rd.path}: no previous checkpoint ({prev.name}) to resume from")
            read_checkpoint(prev)  # damaged too: say so before anything is moved
            with _writing(ck):  # keep the damaged one for inspection; the previous becomes the current
                if ck.exists():
                    os.replace(ck, ck.with_name("checkpoint.damaged.h5"))
                shutil.copy2(prev, ck)
        if not ck.exists():
            hint = f"; {prev.name} is there: --resume --previous continues from it" if prev.exists() else ""
            raise CaseError(f"{rd.path}: no checkpoint.h5 to resume from{hint}")
        try:
            state, meta = read_checkpoint(ck)
        except DamagedRunFile as e:
            t = checkpoint_time(prev)
            offer = (f" The previous checkpoint, {prev.name} (t = {t:.6g} s), is intact: run the same command "
                     "with --resume --previous to continue from it." if t is not None
                     else " There is no intact previous checkpoint: the run must start over in another folder.")
            raise DamagedRunFile(f"{e}.{offer}") from None
        if meta.get("fingerprint") != self.fingerprint:
            raise CaseError(f"{rd.path}: the checkpoint belongs to a different case (or different settings) "
                            f"than the one given: compare with {rd.case}; only run.t_end and run.threads may change")
        try:
            self.sim.set_state(state)
        except (ValueError, KeyError) as e:
            raise DamagedRunFile(f"{ck} does not fit the case's particles ({e})") from None
        self.e0 = meta["e0"]
        self._watch(float(meta.get("e_budget0", self.e0)))
        self.warnings = list(meta.get("warnings", []))
        self.watch.warned = bool(self.warnings)
        self.frame = int(meta["frame"])
        with _writing(rd.path):
            TimeSeriesWriter.truncate_after(rd.timeseries, self.sim.time)
            self._last_row = _last_row(rd.timeseries, self.sim.time, self.sim.diagnostics.steps)
            # probe rows are samples at step starts: the one at the checkpoint time itself is taken again
            TimeSeriesWriter.truncate_after(rd.probes, self.sim.time - 2e-9)
            TimeSeriesWriter.truncate_after(rd.gauges, self.sim.time)
            self.pvd = PvdSeries.read(rd.pvd)
            for f in self.pvd.truncate_after(self.sim.time):
                (rd.path / f).unlink(missing_ok=True)
            self.pvd.frames = self.pvd.frames[: self.frame]
            self.pvd.write()
        return float(meta.get("wall_s", 0.0))


def _last_row(path: Path, t: float, steps: int) -> tuple[float, int]:
    """(t, steps) of the last row of a time series (a resumed run's dt_mean continues from
    it); (t, steps) given when there is none."""
    import csv

    if path.exists():
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        if rows:
            return float(rows[-1]["t"]), int(float(rows[-1]["steps"]))
    return t, steps


@contextlib.contextmanager
def _writing(what: Path):
    """An OSError while writing `what` becomes a RunWriteError naming it and why."""
    try:
        yield
    except OSError as e:
        raise write_error(e, str(what)) from None


class _Terminated(BaseException):
    """SIGTERM arrived: stop as Ctrl-C does (a BaseException, like KeyboardInterrupt,
    so that no `except Exception` on the way swallows it)."""


def _raise_terminated(signum, frame):
    raise _Terminated()


class _Escaped(Exception):
    pass
