"""riada.Simulation: the Python face of the C++ engine.

Built from numpy arrays (fluid positions and velocities, wall particles and their
normals) plus typed parameters. ``advance(t_end)`` and ``step(n)`` run the time loop
in C++ with the GIL released; ``fields`` gives views of the particle data (zero-copy
on the CPU backends, copies on a GPU); ``diagnostics`` is refreshed after every call.
"""

from __future__ import annotations

from dataclasses import dataclass, fields as dc_fields

import numpy as np

from . import _core
from . import backends as _backends
from .errors import SimulationError
from .geometry import default_domain
from .params import PhysicsParams

_REAL = np.dtype(_core.real_dtype)
# U_corr's books, saved with the state (get_state / set_state) and zeroed by settle: the
# state key, the solver's property and its setter, and the value of a fresh run (E0 NaN:
# taken from the state when the next corrected step begins; docs/theory/ucorr.md)
_BOOKS = (("e_injected", "injected_energy", "set_injected_energy", 0.0),
          ("e_withheld", "withheld_energy", "set_withheld_energy", 0.0),
          ("e_viscous", "viscous_heat", "set_viscous_heat", 0.0),
          ("e_lost", "numerical_loss", "set_numerical_loss", 0.0),
          ("e_periodic", "periodic_energy", "set_periodic_energy", 0.0),
          ("e_bound", "energy_bound", "set_energy_bound", float("nan")))


@dataclass(frozen=True)
class Diagnostics:
    """State of the run after the last engine call (SI units, fluid only)."""

    t: float
    dt: float
    cs: float
    steps: int
    e_kin: float
    e_pot: float
    max_v: float
    rho_mean: float
    rho_std: float
    n_fluid: int
    n_boundary: int
    n_out: int
    n_behind_wall: int
    n_crossed_ever: int
    vort_mean: float = 0.0   # vorticity of the last RK stage, alpha_vor only (1/s)
    vort_max: float = 0.0
    e_injected: float = 0.0  # kinetic energy added by U_corr since t = 0 (J)
    e_withheld: float = 0.0  # U_corr dissipation, bounded: energy the bound E <= E0 kept back (J)
    e_viscous: float = 0.0   # U_corr dissipation (any coef): the artificial viscosity's heat since t = 0 (J)
    e_lost: float = 0.0      # U_corr loss (any coef): the fall of E_kin + E_pot + E_wall over the steps since t = 0 (J)
    e_elastic: float = 0.0   # elastic energy the Tait EOS holds at this cs, sum m e(rho) (J)
    e_wall: float = 0.0      # energy the Lennard-Jones walls hold, sum m Phi(r) (J)
    # fluid force on the walls facing +x, -x, +y, -y(, +z, -z) (N), pushing outwards:
    # [0] the upstream end wall (x low), [1] the downstream one, [2*dim-2] the floor
    wall_load: tuple = (0.0,) * 6

    @property
    def e_total(self) -> float:
        return self.e_kin + self.e_pot

    def as_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in dc_fields(self)}
        d["e_total"] = self.e_total
        return d


def _periodic(spec, dim: int) -> tuple[int, list[float]]:
    """(bit mask, row-major 3 x 3 shifts) of Simulation's `periodic` argument; the
    (mask, shifts) pair of case/periodic.py passes through."""
    if spec is None:
        return 0, [0.0] * 9
    if isinstance(spec, tuple) and len(spec) == 2 and isinstance(spec[0], int) and not isinstance(spec[1], int):
        return spec[0], list(map(float, spec[1]))
    items = spec.items() if isinstance(spec, dict) else ((a, None) for a in spec)
    mask, shift = 0, np.zeros((3, 3))
    for a, v in items:
        if not isinstance(a, (int, np.integer)) or not 0 <= a < dim:
            raise ValueError(f"periodic: {a!r} is not an axis index of a {dim}D run (0..{dim - 1})")
        mask |= 1 << int(a)
        if v is not None:
            v = np.asarray(v, float)
            if v.shape != (dim,) or not np.all(np.isfinite(v)):
                raise ValueError(f"periodic[{a}]: the shift needs {dim} finite numbers, got {v.tolist()}")
            shift[a, :dim] = v
            shift[a, a] = 0.0
    return mask, shift.ravel().tolist()


def _soa(a, dim: int, n: int, what: str) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.shape != (n, dim):
        raise ValueError(f"{what}: expected shape ({n}, {dim}), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: contains non-finite values")
    return np.ascontiguousarray(a.T, dtype=_REAL)




class Simulation:
    """A WCSPH run: particles + parameters + the C++ solver.

    Parameters
    ----------
    fluid_pos : (n, dim) array of fluid particle positions (m)
    wall_pos, wall_normal : (nb, dim) arrays of boundary particles and unit normals
        pointing into the fluid (used to detect particles that cross a wall)
    params : PhysicsParams
    fluid_vel : (n, dim) initial velocities (default zero)
    fluid_rho : (n,) initial densities (default rho0)
    domain : (lo, hi) of the box particles must stay in (default: `default_domain`)
    periodic : axes along which the domain is one period (docs/theory/periodic.md):
        a list of axis indices, or a dict {axis: shift} whose shift (dim numbers) is what
        crossing that axis from lo to hi adds to the other coordinates
    threads : OpenMP threads for this simulation's calls (default: all processors)
    backend : where the engine runs (riada.backends): "cpu" (the OpenMP backend, or
        "serial": one thread, the same bits) or "cuda" (one NVIDIA GPU); default:
        $RIADA_BACKEND, else "cpu". A backend that cannot run here raises BackendError.
    """

    def __init__(self, fluid_pos, wall_pos, wall_normal, params: PhysicsParams, fluid_vel=None, fluid_rho=None,
                 domain=None, threads: int | None = None, dummy_pos=None, dummy_normal=None,
                 backend: str | None = None, dummy_ghost=None, periodic=None):
        backend = _backends.resolve(backend)  # one that cannot run here is refused before anything else
        fluid_pos = np.asarray(fluid_pos, dtype=float)
        if fluid_pos.ndim != 2 or fluid_pos.shape[1] not in (2, 3):
            raise ValueError(f"fluid_pos: expected shape (n, 2) or (n, 3), got {fluid_pos.shape}")
        n, dim = fluid_pos.shape
        if n == 0:
            raise ValueError("fluid_pos: no fluid particles")
        wall_pos = np.asarray(wall_pos, dtype=float).reshape(-1, dim)
        nb = len(wall_pos)
        if fluid_vel is None:
            fluid_vel = np.zeros((n, dim))
        if fluid_rho is None:
            fluid_rho = np.full(n, params.rho0)
        fluid_rho = np.asarray(fluid_rho, dtype=float)
        if fluid_rho.shape != (n,):
            raise ValueError(f"fluid_rho: expected shape ({n},), got {fluid_rho.shape}")
        if (dummy_pos is None) == params.uses_dummies:
            raise ValueError(f"boundary = {params.boundary!r}: "
                             + ("dummy_pos and dummy_normal are needed" if dummy_pos is None else
                                "dummy_pos is given, but the Lennard-Jones walls have no dummies"))
        if dummy_pos is not None:
            dummy_pos = np.asarray(dummy_pos, dtype=float).reshape(-1, dim)
            dummy_normal = np.asarray(dummy_normal, dtype=float).reshape(-1, dim)
        if domain is None:
            domain = default_domain(np.concatenate([fluid_pos, wall_pos] + ([] if dummy_pos is None else [dummy_pos])),
                                    params.h)
        lo, hi = (np.asarray(x, dtype=float) for x in domain)
        if lo.shape != (dim,) or hi.shape != (dim,):
            raise ValueError(f"domain: lo and hi need {dim} coordinates each")
        if threads is not None and threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        if threads is not None and threads > 4 * _core.num_procs():
            # thousands of OpenMP threads exhaust the stacks and crash the process
            raise ValueError(f"threads = {threads} is more than 4 per processor ({_core.num_procs()} here): "
                             "lower run.threads / --threads")
        self.threads = threads or _core.num_procs()
        _core.set_threads(self.threads)
        self.params = params
        self.dim = dim
        self.domain = (lo, hi)
        self.periodic = _periodic(periodic, dim)
        self.backend = backend
        cls = getattr(getattr(_core, backend), f"Solver{dim}D_{params.kernel}")
        self._solver = cls(
            self._core_params(params),
            _soa(fluid_pos, dim, n, "fluid_pos"),
            _soa(fluid_vel, dim, n, "fluid_vel"),
            np.ascontiguousarray(fluid_rho, dtype=_REAL),
            _soa(wall_pos, dim, nb, "wall_pos"),
            _soa(np.asarray(wall_normal, dtype=float).reshape(-1, dim), dim, nb, "wall_normal"),
        )
        if dummy_pos is not None:
            nd = len(dummy_pos)
            if dummy_normal.shape != dummy_pos.shape:
                raise ValueError(f"dummy_normal: expected shape {dummy_pos.shape}, got {dummy_normal.shape}")
            mdbc = params.boundary == "mdbc_english2022"
            if mdbc != (dummy_ghost is not None):
                raise ValueError("dummy_ghost (each dummy's ghost node) goes with boundary = 'mdbc_english2022', "
                                 + ("and is missing" if mdbc else f"not with {params.boundary!r}"))
            ghost = None
            if mdbc:
                dummy_ghost = np.asarray(dummy_ghost, dtype=float).reshape(-1, dim)
                if dummy_ghost.shape != dummy_pos.shape:
                    raise ValueError(f"dummy_ghost: expected shape {dummy_pos.shape}, got {dummy_ghost.shape}")
                ghost = _soa(dummy_ghost, dim, nd, "dummy_ghost")
            self._solver.set_dummy_walls(_soa(dummy_pos, dim, nd, "dummy_pos"), _soa(dummy_normal, dim, nd, "dummy_normal"),
                                         ghost)
        self._diag = self._read_diagnostics()
        self.case = None  # set by from_case

    def _core_params(self, params: PhysicsParams):
        """The engine's SolverParams: the physics, the domain box and its periodic axes."""
        p = params.to_core(self.dim, *self.domain)
        p.periodic, p.periodic_shift = self.periodic
        return p

    @classmethod
    def from_case(cls, case, threads: int | None = None, backend: str | None = None) -> "Simulation":
        """Build the particles of a `riada.case.Case` (see `riada.load_case`) and the
        solver; `threads` and `backend` override the case's run.threads and run.backend."""
        from .case import CaseError, build_particles

        try:  # a backend that cannot run here is refused before the particles are built
            backend = _backends.resolve(backend or case.run.backend)
        except _backends.BackendError as e:
            raise CaseError(f"case {case.name!r}: run.backend: {e}") from None
        p = build_particles(case)
        try:
            sim = cls(p.fluid_pos, p.wall_pos, p.wall_normal, case.physics, fluid_vel=p.fluid_vel,
                      fluid_rho=p.fluid_rho, domain=p.domain, threads=threads or case.run.threads,
                      dummy_pos=p.dummy_pos, dummy_normal=p.dummy_normal, backend=backend,
                      dummy_ghost=p.dummy_ghost, periodic=p.periodic)
        except ValueError as e:
            raise CaseError(f"case {case.name!r}: {e}") from None
        sim.case = case
        sim.built = p
        if p.zone is not None:  # open boundaries: each particle's zone in the engine's order
            from .case import open as open_bc

            sim._solver.set_open_boundaries(open_bc.engine_specs(case),
                                            np.ascontiguousarray(p.zone[np.array(sim._solver.id())], dtype=np.uint8))
            sim.open_names = open_bc.names(case)
            sim._diag = sim._read_diagnostics()
        return sim

    open_names: list[str] = []  # the open boundaries' names (from a case)

    def open_books(self) -> dict[str, list[float]] | None:
        """Per open boundary since t = 0: mass in and out through it (kg), and the energy
        m (|v|^2/2 - g.r) the particles carried across (J); None without open boundaries."""
        if not self._solver.n_open_boundaries:
            return None
        return self._solver.open_books()

    def fluid_mass(self) -> float:
        """The mass of the fluid in the domain (kg): without the open boundaries' buffers."""
        z = self._solver.zone()
        n = self.n_fluid - self.diagnostics.n_out
        if z is None:
            return self.mass * n
        return self.mass * int(np.count_nonzero(np.asarray(z)[:n] == 0))

    def run(self, out, t_end: float | None = None, resume: bool | str = False, callback=None) -> dict:
        """Run to `t_end` (default the case's run.t_end), writing the run folder `out`
        (snapshots, time series, checkpoints: riada.run). `resume` continues from the
        folder's last checkpoint; `resume="previous"` from the one before it, when the
        last is damaged. `callback(progress)` is called after every output event.
        Returns the run.json contents; its "status" says how the run ended ("io_error":
        the folder could not be written on, the last complete checkpoint is kept).
        Raises RunWriteError when the folder cannot be written before the run starts,
        DamagedRunFile when the checkpoint to resume from cannot be read."""
        if self.case is None:
            raise ValueError("run() writes a case's outputs: build the simulation with Simulation.from_case")
        from .run import Runner

        return Runner(self, self.case, out).run(t_end, resume=resume, callback=callback)

    # ---- running ----
    def _check(self, status) -> Diagnostics:
        raw = self._solver.diagnostics()
        self._diag = self._make_diag(raw)
        if status != _core.Status.ok:
            raise SimulationError(f"{status.name}: {raw['message']}")
        return self._diag

    def advance(self, t_end: float, max_steps: int = 2**62) -> Diagnostics:
        """Run until simulated time `t_end` (the last step is shortened to land on it)."""
        if t_end < self.time:
            raise ValueError(f"t_end = {t_end} s lies before the current time {self.time} s")
        _core.set_threads(self.threads)
        return self._check(self._solver.advance(float(t_end), int(max_steps)))

    def step(self, n: int = 1) -> Diagnostics:
        """Run `n` full time steps."""
        _core.set_threads(self.threads)
        return self._check(self._solver.step(int(n)))

    def update_params(self, **changes) -> None:
        """Change runtime physics (alpha, walls, filters, dt coefficients, gravity...).
        dp, h_factor, rho0, gamma, kernel and cell_factor are fixed for a run."""
        fixed = {"dp", "h_factor", "rho0", "gamma", "kernel", "cell_factor"} & changes.keys()
        if fixed:
            raise ValueError(f"cannot change {sorted(fixed)} of a running simulation")
        params = PhysicsParams(**{**self.params.model_dump(), **changes})  # validates, rejects unknown keys
        self._solver.set_params(self._core_params(params))
        self.params = params
        self._diag = self._read_diagnostics()

    def settle(self, duration: float = 5.0, damping: float = 2.0) -> Diagnostics:
        """Let a fluid at rest find its equilibrium against the walls, then start the
        clock: run `duration` seconds with dynamic relaxation (dv/dt -= damping * v,
        which damps every mode at the same rate, unlike a larger viscosity), then zero
        the velocities, the clock and the step count. Lennard-Jones walls give the fluid no kernel
        support, so the layers next to a wall sink a little into the wall potential
        before the fluid is in equilibrium (docs/theory/walls.md)."""
        saved = self.params.damping
        self.update_params(damping=damping)
        try:
            self.advance(self.time + duration)
        finally:
            self.update_params(damping=saved)
        self._solver.set_field("vel", np.zeros((self.dim, self.n_fluid), dtype=_REAL))
        self._solver.set_time(0.0)
        self._solver.set_steps(0)
        for _, _, setter, fresh in _BOOKS:  # the clock starts now: so do U_corr's books (E0: the settled state's)
            getattr(self._solver, setter)(fresh)
        self._solver.sync()
        self._diag = self._read_diagnostics()
        return self._diag

    # ---- reading ----
    @staticmethod
    def _make_diag(raw: dict) -> Diagnostics:
        d = {f.name: raw[f.name] for f in dc_fields(Diagnostics)}
        d["wall_load"] = tuple(d["wall_load"])
        return Diagnostics(**d)

    def _read_diagnostics(self) -> Diagnostics:
        return self._make_diag(self._solver.diagnostics())

    @property
    def diagnostics(self) -> Diagnostics:
        return self._diag

    @property
    def time(self) -> float:
        return self._solver.time

    @property
    def n_fluid(self) -> int:
        return self._solver.n_fluid

    @property
    def mass(self) -> float:
        """Mass of one fluid particle, rho0 dp^dim."""
        return self.params.rho0 * self.params.dp**self.dim

    @property
    def fields(self) -> dict[str, np.ndarray]:
        """The fluid fields in the engine's current (cell-sorted) order; ``id`` maps each
        row to its original particle. On the CPU backends they are views, valid until the
        next advance()/step(); on a GPU, read-only copies."""
        s = self._solver
        f = {
            "id": s.id(),
            "position": s.pos().T,
            "velocity": s.vel().T,
            "density": s.rho(),
            "pressure": s.pressure(),
            "acceleration": s.dvdt().T,
        }
        w = s.vorticity()
        if w is not None:  # alpha_vor: |omega| of the last gather (1/s)
            f["vorticity"] = w
        return f

    def fields_by_id(self) -> dict[str, np.ndarray]:
        """Copies of the fluid fields in ascending particle id (the original order while
        no particle has come or gone), "id" among them."""
        f = self.fields
        order = np.argsort(f["id"], kind="stable")
        return {k: np.array(v[order]) for k, v in f.items()}

    def get_state(self) -> dict[str, np.ndarray | float | int]:
        """The evolving state, in original particle order (copies): enough to continue
        the run bit for bit with `set_state` on a simulation built the same way."""
        s = self._solver
        ids = np.array(s.id())
        order = np.argsort(ids, kind="stable")
        return {"t": s.time, "steps": s.steps, "id": ids[order], "next_id": int(s.next_id),
                "crossed_removed": int(s.crossed_removed), "position": np.array(s.pos()[:, order].T),
                "velocity": np.array(s.vel()[:, order].T), "density": np.array(s.rho()[order]),
                "crossed_ever": np.array(s.crossed_ever()[order]), **{key: getattr(s, prop) for key, prop, _, _ in _BOOKS},
                **({"vorticity": np.array(s.vorticity()[order])} if s.vorticity() is not None else {}),
                **({"xsph_correction": np.array(s.xsph_correction()[:, order].T)}
                   if s.xsph_correction() is not None else {}),
                **({"kernel_correction": np.array(s.kernel_correction()[:, order].T)}
                   if s.kernel_correction() is not None else {}),
                **({"zone": np.array(s.zone()[order]), **{f"open_{k}": np.asarray(v, float)
                                                          for k, v in s.open_books().items()}}
                   if s.zone() is not None else {})}

    def set_state(self, state: dict) -> Diagnostics:
        """Put back a state from `get_state` (same parameters). Its particles may differ in
        number and ids from this simulation's (particles that came and went): the set is
        replaced by the state's. A state without ids (an older checkpoint) has ids 0..n-1."""
        s = self._solver
        dim = self.dim
        m = len(state["id"]) if "id" in state else len(state["position"])
        for key, shape in (("position", (m, dim)), ("velocity", (m, dim)), ("density", (m,))):
            if np.shape(state[key]) != shape:
                raise ValueError(f"set_state: {key} has shape {np.shape(state[key])}, expected {shape}")
        want = np.asarray(state.get("id", np.arange(m)), dtype=np.uint32)
        if len(want) != m or np.any(np.diff(want.astype(np.int64)) <= 0):
            raise ValueError("set_state: id must hold one id per particle, in increasing order")
        if m != self.n_fluid or not np.array_equal(np.sort(np.array(s.id())), want):
            s.reset_particles(want, _soa(state["position"], dim, m, "position"), _soa(state["velocity"], dim, m, "velocity"),
                              np.ascontiguousarray(state["density"], dtype=_REAL))
        s.set_next_id(int(state.get("next_id", max(int(want[-1]) + 1, int(s.next_id)))))
        s.set_crossed_removed(int(state.get("crossed_removed", 0)))
        at = np.searchsorted(want, np.array(s.id()))  # each slot's row of the state

        def put(field, values):  # into the engine's memory, whichever backend's it is
            s.set_field(field, np.ascontiguousarray(values, dtype=np.uint8 if field in ("crossed_ever", "zone") else _REAL))

        put("pos", np.asarray(state["position"]).T[:, at])
        put("vel", np.asarray(state["velocity"]).T[:, at])
        put("rho", np.asarray(state["density"])[at])
        if "crossed_ever" in state:
            put("crossed_ever", np.asarray(state["crossed_ever"])[at])
        if "vorticity" in state and s.vorticity() is not None:  # alpha_vor's lagged state
            put("vorticity", np.asarray(state["vorticity"])[at])
        if "xsph_correction" in state and s.xsph_correction() is not None:  # xsph_continuity's lagged state
            put("xsph_correction", np.asarray(state["xsph_correction"]).T[:, at])
        if "kernel_correction" in state and s.kernel_correction() is not None:  # kernel_correction's lagged B
            put("kernel_correction", np.asarray(state["kernel_correction"]).T[:, at])
        if s.zone() is not None:  # open boundaries: which particles are buffers, and the books
            if "zone" not in state:
                raise ValueError("set_state: the run has open boundaries but the state has no zones")
            put("zone", np.asarray(state["zone"])[at])
            s.set_open_books(*(list(map(float, state[f"open_{k}"])) for k in ("mass_in", "mass_out", "e_in", "e_out")))
        for key, _, setter, fresh in _BOOKS:  # an older checkpoint without one: a fresh run's (E0 from this state)
            getattr(s, setter)(float(state.get(key, fresh)))
        s.set_time(float(state["t"]))
        s.set_steps(int(state["steps"]))
        s.sync()
        self._diag = self._read_diagnostics()
        return self._diag

    # ---- particles that join and leave ----
    def add_particles(self, pos, vel=None, rho=None) -> np.ndarray:
        """Fluid particles join the run (m, dim positions; velocities default 0, densities
        rho0); returns their ids, which no particle had before. Views from `fields` taken
        before are stale after it."""
        pos = np.asarray(pos, dtype=float).reshape(-1, self.dim)
        m = len(pos)
        vel = np.zeros_like(pos) if vel is None else np.asarray(vel, dtype=float).reshape(m, self.dim)
        rho = np.full(m, self.params.rho0) if rho is None else np.asarray(rho, dtype=float).reshape(m)
        if not np.all(np.isfinite(rho)) or np.any(rho <= 0):
            raise ValueError("add_particles: densities must be finite and positive")
        first = int(self._solver.next_id)
        self._solver.add_particles(_soa(pos, self.dim, m, "pos"), _soa(vel, self.dim, m, "vel"),
                                   np.ascontiguousarray(rho, dtype=_REAL))
        self._diag = self._read_diagnostics()
        return np.arange(first, first + m, dtype=np.uint32)

    def remove_particles(self, ids) -> int:
        """The fluid particles of these ids leave the run (ids not present are ignored);
        returns how many are left."""
        gone = np.isin(np.array(self._solver.id()), np.asarray(ids, dtype=np.int64)).astype(np.uint8)
        left = self._solver.remove_particles(gone)
        self._diag = self._read_diagnostics()
        return int(left)

    # ---- pressure probes ----
    def set_probes(self, points, interval: float = 0.0, S_min: float = 0.1, kinds=None, radius=None,
                   wall_spacing=None, normals=None) -> None:
        """Sample pressures at `points` (k, dim), at the start of the first step at or after
        each multiple of `interval` s (0: every step).

        kinds[j] = "interpolate" (the default): the SPH-interpolated fluid pressure at the
        point; a probe whose kernel sum S = sum (m/rho) W is below `S_min` is dry and reads 0.
        kinds[j] = "wall": the Lennard-Jones load of the fluid on the wall particles within
        radius[j] (m) of the point, on the face of the wall particle nearest to it, over
        their area (each stands for wall_spacing[j]^(dim-1)); normals[j] (into the fluid)
        names the face where the nearest wall particle is an edge's; docs/theory/analysis.md."""
        pts = np.asarray(points, dtype=float).reshape(-1, self.dim)
        if interval < 0 or S_min < 0:
            raise ValueError("probe interval and S_min must be >= 0")
        k = len(pts)
        codes = {"interpolate": 0, "wall": 1}
        kinds = ["interpolate"] * k if kinds is None else list(kinds)
        if len(kinds) != k or any(x not in codes for x in kinds):
            raise ValueError(f"probe kinds: one of {sorted(codes)} per probe, got {kinds}")
        wall = [x == "wall" for x in kinds]
        radius = [0.0] * k if radius is None else [float(r) for r in radius]
        wall_spacing = [0.0] * k if wall_spacing is None else [float(s) for s in wall_spacing]
        if any(wall) and (len(radius) != k or len(wall_spacing) != k):
            raise ValueError("wall probes need one radius and one wall spacing per probe")
        nrm = None
        if normals is not None:
            nrm = np.asarray([np.zeros(self.dim) if n is None else n for n in normals], dtype=float)
            if nrm.shape != pts.shape:
                raise ValueError(f"probe normals: one per probe ({self.dim} components or None), got shape {nrm.shape}")
            nrm = np.ascontiguousarray(nrm.T, dtype=_REAL)
        self._solver.set_probes(np.ascontiguousarray(pts.T, dtype=_REAL), float(interval), float(S_min),
                                [codes[x] for x in kinds], radius, wall_spacing, nrm)

    def take_probe_samples(self) -> np.ndarray:
        """Rows (t, p_1, ..., p_k) recorded since the last call (Pa)."""
        return np.array(self._solver.take_probe_samples())

    def probe_now(self) -> np.ndarray:
        """Probe pressures (Pa) for the current state."""
        return np.array(self._solver.probe_now())

    @property
    def walls(self) -> tuple[np.ndarray, np.ndarray]:
        return self._solver.wall_pos().T, self._solver.wall_normal().T

    @property
    def n_dummy(self) -> int:
        """Number of dummy wall particles (0 unless boundary = "dummy_adami2012")."""
        return self._solver.n_dummy

    @property
    def dummies(self) -> np.ndarray:
        """Positions (nd, dim) of the dummy wall particles (boundary = "dummy_adami2012"), sorted by cell."""
        return self._solver.dummy_pos().T

    def dummy_pressure(self) -> np.ndarray:
        """p_w (Pa) of every dummy (order of `dummies`) at the last stage evaluated."""
        return np.array(self._solver.dummy_pressure(), dtype=float)

    def count_pairs(self) -> int:
        """Fluid-fluid pairs within 2h, fluid-wall pairs within r0 and fluid-dummy pairs within 2h (benchmarks)."""
        return self._solver.count_pairs()

    @property
    def bytes_allocated(self) -> int:
        """Bytes of the engine's particle, cell and probe buffers (device memory on a GPU)."""
        return self._solver.bytes_allocated

    @property
    def device(self) -> dict | None:
        """The GPU this simulation runs on and the device memory its buffers take (None on the CPU)."""
        return _backends.device_info(self.backend, self.bytes_allocated)
