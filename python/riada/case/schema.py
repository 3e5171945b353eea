"""The case file schema (TOML, SI units), version 1.

A case is one TOML file:

    schema_version = 1
    name = "lobovsky_h30_dp0.02"
    dim = 3
    preset = "riada"            # or "paper" (presets.py)

    [physics]                   # riada.PhysicsParams: dp and cs_min are required
    dp = 0.02
    cs_min = 7.0

    [[walls]]                   # boundary particles: a tank, a solid box, an STL surface
    kind = "tank"
    lo = [0.0, 0.0, 0.0]
    hi = [1.6, 0.15, 0.6]

    [[fluid]]                   # fluid blocks: a box or a closed STL solid, on the lattice
    kind = "box"
    lo = [0.0, 0.0, 0.0]
    hi = [0.6, 0.15, 0.3]

    [run]
    t_end = 10.0

    [output]
    interval = 0.05

Every key has one documented default (`riada schema` prints them all). Unknown keys
are errors (with a did-you-mean), so a typo never silently falls back to a default.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

from ..params import Model, PhysicsParams
from .presets import PRESETS, preset_values

SCHEMA_VERSION = 1

# every coordinate finite (Model) and within 100 km of the origin: beyond that float32
# positions cannot resolve a particle spacing, and sizes overflow the builders
MAX_COORD = 1e5
Coords = list[Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD)]]


class _Strict(Model):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class _BoxShape(_Strict):
    lo: Coords = Field(description="lower corner (m), dim coordinates")
    hi: Coords = Field(description="upper corner (m), dim coordinates")

    @model_validator(mode="after")
    def _box(self):
        if len(self.lo) != len(self.hi):
            raise ValueError(f"lo has {len(self.lo)} coordinates but hi has {len(self.hi)}")
        if len(self.lo) not in (2, 3):
            raise ValueError(f"lo and hi need 2 or 3 coordinates, got {len(self.lo)}")
        bad = [d for d in range(len(self.lo)) if self.hi[d] <= self.lo[d]]
        if bad:
            raise ValueError(f"hi must exceed lo on every axis (not on axis {'xyz'[bad[0]]}: "
                             f"lo = {self.lo[bad[0]]}, hi = {self.hi[bad[0]]})")
        return self


class FluidBox(_BoxShape):
    """A block of fluid filling the box (lo, hi] on the lattice of spacing dp."""

    kind: Literal["box"] = Field(description="a rectangular block of fluid")
    velocity: Coords | None = Field(None, description="initial velocity (m/s); default at rest")
    density: Literal["hydrostatic", "uniform"] = Field(
        "hydrostatic", description="initial density: hydrostatic below the block's own top, or rho0 everywhere")


class FluidSTL(_Strict):
    """The lattice nodes inside a closed (watertight) STL surface, 3D only."""

    kind: Literal["stl"] = Field(description="fluid inside a closed STL surface")
    file: str = Field(description="STL file, relative to the case file")
    scale: float = Field(1.0, gt=0, description="factor applied to the STL coordinates (e.g. 0.001 for mm)")
    velocity: Coords | None = Field(None, description="initial velocity (m/s); default at rest")
    density: Literal["hydrostatic", "uniform"] = Field(
        "hydrostatic", description="initial density: hydrostatic below the block's own top, or rho0 everywhere")


class TankWalls(_BoxShape):
    """The walls of a rectangular tank: its inner box is [lo, hi]."""

    kind: Literal["tank"] = Field(description="an open or closed rectangular tank")
    open_top: bool = Field(True, description="no wall on the top face")
    open: list[Literal["x-", "x+", "y-", "y+", "z-", "z+"]] = Field(
        default_factory=list, description="more faces without walls, e.g. [\"x-\", \"x+\"] for a channel periodic "
        "along x (2D: x and z)")
    spacing: float | None = Field(None, gt=0, description="wall particle spacing (m); default dp/2")


class SolidBox(_BoxShape):
    """A solid obstacle: wall particles on its outer faces; fluid inside it is removed."""

    kind: Literal["box"] = Field(description="a solid rectangular obstacle")
    spacing: float | None = Field(None, gt=0, description="wall particle spacing (m); default dp/2")


class WallSTL(_Strict):
    """Wall particles on an STL surface (its triangles subdivided to the spacing), 3D only."""

    kind: Literal["stl"] = Field(description="walls sampled from an STL surface")
    file: str = Field(description="STL file, relative to the case file")
    scale: float = Field(1.0, gt=0, description="factor applied to the STL coordinates (e.g. 0.001 for mm)")
    fluid_side: Literal["outside", "inside"] = Field(
        "outside", description="which side of the surface the fluid is on (sets the wall normals); "
        "'outside' for an obstacle, 'inside' for a vessel")
    spacing: float | None = Field(None, gt=0, description="wall particle spacing (m); default dp/2")


Fluid = Annotated[Union[FluidBox, FluidSTL], Field(discriminator="kind")]
Walls = Annotated[Union[TankWalls, SolidBox, WallSTL], Field(discriminator="kind")]


class Domain(_Strict):
    """The box fluid particles must stay in; a particle leaving it is counted and frozen."""

    lo: Coords | None = Field(None, description="lower corner (m); default: everything's bounding box - 4h")
    hi: Coords | None = Field(None, description="upper corner (m); default: bounding box + 4h, plus its "
                              "height again upwards (room for jets)")
    periodic: list[Literal["x", "y", "z"]] = Field(
        default_factory=list, description="axes along which the domain box is one period: a particle leaving at hi "
        "re-enters at lo, and particles near one end see those near the other (2D: x and z)")
    shift: dict[Literal["x", "y", "z"], Coords] = Field(
        default_factory=dict, description="per periodic axis, what crossing it (from lo to hi) adds to the "
        "coordinates (m): e.g. x = [0, 0, -0.05] for a channel whose bed falls 5 cm over one period; "
        "its own component must be 0")


class OpenBoundary(_Strict):
    """An inflow or outflow boundary (docs/theory/open_boundaries.md): the plane through
    `at` with the normal `normal` into the domain, and a buffer of `layers` dp behind it
    within the box [lo, hi] (its bottom the bed's surface)."""

    name: str = Field("", max_length=40, pattern=r"^[A-Za-z0-9_]*$",
                      description="a name for its columns in the time series (default inlet0, outlet1, ...)")
    kind: Literal["inlet", "outlet"] = Field(description="'inlet': water enters through it; 'outlet': water leaves")
    at: Coords = Field(description="a point of the boundary's plane (m)")
    normal: Coords = Field(description="the plane's normal, pointing into the domain (normalised here)")
    lo: Coords = Field(description="lower corner of the box the buffer lies in (m)")
    hi: Coords = Field(description="upper corner of that box (m)")
    layers: int | None = Field(None, ge=1, le=20, description="buffer depth in particle layers; default the kernel "
                               "support, ceil(2h / dp)")
    velocity: float | Literal["extrapolated"] | None = Field(
        None, description="inlet: the speed into the domain along the normal (m/s); outlet: 'extrapolated' (the default)")
    velocity_table: str | None = Field(None, description="inlet: a CSV file of t (s), u (m/s) rows, the speed in "
                                       "time (linear between rows), relative to the case file")
    discharge: float | None = Field(None, gt=0, description="inlet: the discharge (m^3/s; 2D: m^2/s per metre of "
                                    "width), from which the speed follows over the section below `level`")
    ramp: float = Field(0.0, ge=0, description="inlet: seconds over which velocity or discharge rises linearly "
                        "from 0 (a soft start: no surge from fluid at rest); 0: at once")
    density: Literal["hydrostatic", "extrapolated"] | None = Field(
        None, description="'hydrostatic' below `level`, or 'extrapolated' from the fluid; default hydrostatic at an "
        "inlet, extrapolated at an outlet")
    level: float | None = Field(None, ge=-MAX_COORD, le=MAX_COORD, description="the water level at the boundary (m, "
                                "last axis): the hydrostatic density, the inlet's initial buffer and its section")


class Run(_Strict):
    t_end: float = Field(gt=0, description="simulated time to run to (s)")
    settle: float = Field(0.0, ge=0, description="seconds of dynamic relaxation before t = 0 (a fluid at rest "
                          "finds its equilibrium against the walls); 0 = release at once, as a dam break")
    threads: int | None = Field(None, ge=1, le=1024, description="OpenMP threads; default all processors "
                                "(at most 4 per processor)")
    backend: Literal["cpu", "cuda"] | None = Field(
        None, description="where the engine runs: cpu (OpenMP threads) or cuda (one NVIDIA GPU); default cpu, or "
        "$RIADA_BACKEND. Not part of the run's fingerprint: a checkpoint resumes on either")
    max_particles: float = Field(
        5e7, gt=0, description="refuse a case whose particle estimate (fluid + walls, from the geometry and dp, "
        "before anything is built) exceeds this, and stop a run whose inlets take it past this (as failed, keeping "
        "its last checkpoint); a case that needs more memory than is available is refused too")
    max_out_fraction: float = Field(
        0.01, ge=0, le=1, description="stop the run when more than this fraction of the fluid has left the domain")
    perturb_velocity: float = Field(
        0.0, ge=0, description="add uniform noise in [-a, a] (m/s) to every initial fluid velocity component: "
        "reruns with other perturb_seed values measure how much a result depends on round-off (with settle > 0 "
        "the noise perturbs the settling, whose velocities are then zeroed: the released state differs)")
    perturb_seed: int = Field(0, ge=0, description="seed of the perturb_velocity noise")
    max_energy_gain: float = Field(
        0.05, ge=0, description="energy watch: warn when E_kin + E_pot + E_elastic + E_wall, less what a correction "
        "handed back, rises this fraction above E0 (measured from the domain's lowest point): a closed flow only "
        "loses energy (riada/energy_watch.py)")
    stop_energy_gain: float = Field(
        0.3, gt=0, description="energy watch: stop the run as failed beyond this gain, keeping its last checkpoint")

    @model_validator(mode="after")
    def _energy_limits(self):
        if self.stop_energy_gain <= self.max_energy_gain:
            raise ValueError(f"run.stop_energy_gain ({self.stop_energy_gain:g}) must exceed run.max_energy_gain "
                             f"({self.max_energy_gain:g}): the run warns first, then stops")
        return self


class Probe(_Strict):
    """A pressure probe (docs/theory/analysis.md), written to probes.csv as column
    p_<name> (Pa): the SPH interpolation of the fluid pressure at a point, or the load of
    the fluid on a patch of wall over the patch's area."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="probe name (letters, digits, _ . -)")
    at: Coords = Field(description="position (m), dim coordinates; for kind = 'wall' a point on the wall face")
    kind: Literal["interpolate", "wall"] = Field(
        "interpolate", description="'interpolate': the SPH interpolation of the fluid pressure at the point; "
        "'wall': the Lennard-Jones load of the fluid on the wall particles within `radius` of the point (on the "
        "face of the wall particle nearest to it) over their area, what a transducer in the wall measures; next "
        "to Lennard-Jones walls it also feels the first fluid layer bouncing on the wall spring "
        "(validation/lobovsky_h300_first_impact/SOURCE.md)")
    radius: float | None = Field(None, gt=0, description="wall probes: patch radius (m); default dp")
    normal: Coords | None = Field(None, description="wall probes: the wall face's normal into the fluid; default "
                                  "the nearest wall particle's (on an edge or corner, their mean: give it there)")

    @model_validator(mode="after")
    def _patch_keys_for_walls(self):
        for key in ("radius", "normal"):
            if getattr(self, key) is not None and self.kind != "wall":
                raise ValueError(f"probe {self.name!r}: {key} is for kind = 'wall' probes only")
        if self.normal is not None and not any(self.normal):
            raise ValueError(f"probe {self.name!r}: normal is zero")
        return self


class Gauge(_Strict):
    """A water-depth gauge (docs/theory/analysis.md "Water-depth gauges"), written to
    gauges.csv as column h_<name>: the depth of water (m) above the bed's surface on the
    vertical line through `at`. The default reading follows the water column up from the
    bed, as a resistive wave gauge does, so a jet passing over a dry bed reads 0;
    kind = "highest_wet" reads the highest point where the SPH fluid fraction crosses 0.5."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="gauge name (letters, digits, _ . -)")
    at: Coords = Field(description="horizontal position (m): x in 2D, (x, y) in 3D")
    kind: Literal["column", "highest_wet"] = Field(
        "column", description="'column': the water column connected to the bed; 'highest_wet': the highest "
        "point where the fluid fraction crosses 0.5, a jet above a dry bed included")
    z_range: tuple[Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD)],
                   Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD)]] | None = Field(
        None, description="vertical extent of the gauge (m), [bottom, top]: the bed is looked for in it, and "
        "the line ends at its top; default the whole domain")
    bed: Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD)] | None = Field(
        None, description="elevation of the bed's surface (m) the depth is measured from; default the top "
        "layer of the upward-facing wall under the gauge + dp/2 (run.json says which)")

    @model_validator(mode="after")
    def _range_order(self):
        if self.z_range is not None and not self.z_range[0] < self.z_range[1]:
            raise ValueError(f"gauge {self.name!r}: z_range must be [bottom, top] with bottom < top")
        return self


class Output(_Strict):
    interval: float = Field(0.05, gt=0, description="particle snapshot interval (s of simulated time)")
    timeseries_interval: float = Field(0.01, gt=0, description="time-series row interval (s)")
    checkpoint_interval: float = Field(0.5, gt=0, description="checkpoint interval (s); the last one is kept")
    format: Literal["vtu"] = Field("vtu", description="particle snapshot format: VTK XML unstructured grid "
                                   "per frame plus a .pvd series (ParaView opens it directly)")
    walls: bool = Field(True, description="write the wall particles once, as walls.vtu")
    probes: list[Probe] = Field(default_factory=list, description="pressure probes ([[output.probes]] tables)")
    probe_interval: float = Field(
        0.0, ge=0, description="probe sampling interval (s): a sample at the start of the first step at or "
        "after each multiple; 0 = every step. Probes never shorten a step")
    gauges: list[Gauge] = Field(default_factory=list, description="water-height gauges ([[output.gauges]] tables)")
    gauge_interval: float = Field(0.01, gt=0, description="water-height gauge interval (s): one gauges.csv row "
                                  "at every multiple")
    probe_dry_S: float = Field(
        0.1, ge=0, description="a probe whose kernel sum S = sum (m/rho) W is below this is dry and reads 0 "
        "(S is about 1 inside the fluid and 0.5 on a wall face)")

    @field_validator("probes", "gauges")
    @classmethod
    def _unique_names(cls, v, info):
        names = [p.name for p in v]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"{info.field_name[:-1]} names must be unique, {dup} repeats")
        return v


class Case(_Strict):
    """A riada case: geometry, physics, run and output settings."""

    schema_version: Literal[1] = Field(description="version of this schema; 1")
    name: str = Field("case", max_length=100, pattern=r"^[A-Za-z0-9_.+=-]+$",
                      description="name of the case (used in file and folder names and reports): letters, "
                      "digits and _ . + = -, no path separator")
    description: str = Field("", description="free text")
    dim: Literal[2, 3] = Field(description="2 (the x-z plane) or 3")
    preset: Literal["riada", "paper"] = Field("riada", description="physics defaults to start from (presets.py)")
    physics: PhysicsParams = Field(description="physics and numerics (riada.PhysicsParams)")
    fluid: list[Fluid] = Field(description="fluid blocks ([[fluid]] tables)")
    walls: list[Walls] = Field(default_factory=list, description="boundary particles ([[walls]] tables)")
    domain: Domain = Field(default_factory=Domain, description="the box particles must stay in")
    run: Run = Field(description="how long to run")
    output: Output = Field(default_factory=Output, description="what to write and when")
    open_boundaries: list[OpenBoundary] = Field(default_factory=list, description="inflow and outflow boundaries "
                                                "([[open_boundaries]] tables)")
    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)  # STL paths are relative to it
    _source: str = PrivateAttr("<case>")  # the file it came from, for messages

    @model_validator(mode="before")
    @classmethod
    def _apply_preset(cls, data):
        """physics = preset values under the keys the case sets; gravity follows dim."""
        if not isinstance(data, dict):
            return data
        preset = data.get("preset", "riada")
        phys = data.get("physics")
        if isinstance(phys, dict) and isinstance(preset, str) and preset in PRESETS:  # else the preset key's error
            merged = {**preset_values(preset, data), **phys}
            if "gravity" not in phys and data.get("dim") in (2, 3):
                merged["gravity"] = (0.0, -9.81) if data["dim"] == 2 else (0.0, 0.0, -9.81)
            data = {**data, "physics": merged}
        return data

    @field_validator("name")
    @classmethod
    def _not_a_folder_step(cls, v):
        if v in (".", ".."):
            raise ValueError(f"{v!r} would name the folder itself or its parent")
        return v

    @field_validator("fluid")
    @classmethod
    def _some_fluid(cls, v):
        if not v:
            raise ValueError("the case has no fluid: add at least one [[fluid]] table")
        return v

    @model_validator(mode="after")
    def _dims(self):
        def check(where, coords):
            if coords is not None and len(coords) != self.dim:
                raise ValueError(f"{where} has {len(coords)} coordinates but the case is {self.dim}D")

        check("physics.gravity", self.physics.gravity)
        for i, f in enumerate(self.fluid):
            for k in ("lo", "hi", "velocity"):
                check(f"fluid[{i}].{k}", getattr(f, k, None))
            if f.kind == "stl" and self.dim != 3:
                raise ValueError(f"fluid[{i}]: STL fluid needs dim = 3")
        for i, w in enumerate(self.walls):
            for k in ("lo", "hi"):
                check(f"walls[{i}].{k}", getattr(w, k, None))
            if w.kind == "stl" and self.dim != 3:
                raise ValueError(f"walls[{i}]: STL walls need dim = 3")
        for i, g in enumerate(self.output.gauges):
            if len(g.at) != self.dim - 1:
                raise ValueError(f"output.gauges[{i}].at has {len(g.at)} coordinates but a gauge in {self.dim}D "
                                 f"needs {self.dim - 1} (the horizontal position: {'x' if self.dim == 2 else 'x, y'})")
        for i, pr in enumerate(self.output.probes):
            check(f"output.probes[{i}].at", pr.at)
            if pr.normal is not None:
                check(f"output.probes[{i}].normal", pr.normal)
        check("domain.lo", self.domain.lo)
        check("domain.hi", self.domain.hi)
        if (self.domain.lo is None) != (self.domain.hi is None):
            raise ValueError("domain: give both lo and hi, or neither")
        self._periodic_checks()
        self._open_checks()
        return self

    def _open_checks(self):
        """[[open_boundaries]]: coordinates, what each imposes, inside the domain, no overlaps."""
        import numpy as np

        for i, b in enumerate(self.open_boundaries):
            w = f"open_boundaries[{i}]"
            for k in ("at", "normal", "lo", "hi"):
                if len(getattr(b, k)) != self.dim:
                    raise ValueError(f"{w}.{k} has {len(getattr(b, k))} coordinates but the case is {self.dim}D")
            if any(h <= l for l, h in zip(b.lo, b.hi)):
                raise ValueError(f"{w}: hi must exceed lo on every axis")
            n = np.asarray(b.normal, float)
            if not np.linalg.norm(n) > 0:
                raise ValueError(f"{w}.normal is zero: give the direction into the domain")
            given = [k for k in ("velocity", "velocity_table", "discharge") if getattr(b, k) is not None
                     and not (k == "velocity" and b.velocity == "extrapolated")]
            if b.kind == "inlet":
                if len(given) != 1:
                    raise ValueError(f"{w}: an inlet imposes its velocity by one of velocity (a number), "
                                     f"velocity_table or discharge; {'none' if not given else ' and '.join(given)} given")
                if b.velocity == "extrapolated":
                    raise ValueError(f"{w}.velocity = 'extrapolated': an inlet imposes its velocity")
                if isinstance(b.velocity, float) and b.velocity <= 0:
                    raise ValueError(f"{w}.velocity = {b.velocity}: an inlet's speed into the domain must be positive")
                if b.level is None:
                    raise ValueError(f"{w}: an inlet needs level, the water level its buffer is filled to")
            elif given:
                raise ValueError(f"{w}: an outlet extrapolates its velocity; {given[0]} is for inlets")
            density = b.density or ("hydrostatic" if b.kind == "inlet" else "extrapolated")
            if density == "hydrostatic" and b.level is None:
                raise ValueError(f"{w}.density = 'hydrostatic' needs level")
            if b.discharge is not None:
                axis = np.flatnonzero(np.abs(n) > 1e-9)
                if len(axis) != 1 or axis[0] == self.dim - 1:
                    raise ValueError(f"{w}.discharge needs a horizontal normal along an axis (the section is then "
                                     "the box's width times the depth below level); give velocity instead")
                if b.level <= b.lo[-1]:
                    raise ValueError(f"{w}.level = {b.level} is not above the box's bottom lo[{self.dim - 1}] = "
                                     f"{b.lo[-1]}: the section is dry")
            if self.domain.lo is not None:
                lo, hi = np.asarray(self.domain.lo), np.asarray(self.domain.hi)
                if np.any(np.asarray(b.lo) < lo) or np.any(np.asarray(b.hi) > hi):
                    raise ValueError(f"{w}: its box {b.lo} .. {b.hi} reaches outside the domain {list(lo)} .. {list(hi)}")
            for j, c in enumerate(self.open_boundaries[:i]):
                if all(max(b.lo[d], c.lo[d]) < min(b.hi[d], c.hi[d]) for d in range(self.dim)):
                    raise ValueError(f"{w}: its box overlaps open_boundaries[{j}]'s; the buffers would mix")
        if self.open_boundaries and self.physics.correction.kind != "none":
            raise ValueError("open_boundaries with physics.correction.kind = "
                             f"{self.physics.correction.kind!r}: the correction's energy books do not yet take "
                             "the water that comes and goes; use kind = 'none'")

    def _periodic_checks(self):
        """domain.periodic and domain.shift against the axes, the box, the lattice and the tanks."""
        from ..geometry import FACE_NAMES, parse_face

        names = FACE_NAMES[self.dim]
        for i, w in enumerate(self.walls):
            for f in getattr(w, "open", []):
                try:
                    parse_face(f, self.dim)
                except ValueError as e:
                    raise ValueError(f"walls[{i}].open: {e}") from None
        for key, axes in (("domain.periodic", self.domain.periodic), ("domain.shift", list(self.domain.shift))):
            for a in axes:
                if a not in names:
                    raise ValueError(f"{key}: {a!r} is not an axis of a {self.dim}D case ({', '.join(names)})")
        if len(set(self.domain.periodic)) != len(self.domain.periodic):
            raise ValueError(f"domain.periodic names an axis twice: {self.domain.periodic}")
        for a, v in self.domain.shift.items():
            d = names.index(a)
            if a not in self.domain.periodic:
                raise ValueError(f"domain.shift.{a}: axis {a} is not in domain.periodic {self.domain.periodic}")
            check = len(v) == self.dim
            if not check:
                raise ValueError(f"domain.shift.{a} has {len(v)} coordinates but the case is {self.dim}D")
            if v[d] != 0:
                raise ValueError(f"domain.shift.{a}[{d}] = {v[d]}: the shift along the periodic axis itself is the "
                                 "period, domain.hi - domain.lo; give 0 there")
        if not self.domain.periodic:
            return
        if self.domain.lo is None:
            raise ValueError(f"domain.periodic = {self.domain.periodic}: give domain.lo and domain.hi, whose "
                             "difference along each periodic axis is the period")
        dp = self.physics.dp
        cell = 2.0 * self.physics.h * self.physics.cell_factor
        for a in self.domain.periodic:
            d = names.index(a)
            L = self.domain.hi[d] - self.domain.lo[d]
            k = L / dp
            if abs(k - round(k)) > 1e-6 * max(1.0, k):
                raise ValueError(f"domain.periodic has {a}, but the period domain.hi[{d}] - domain.lo[{d}] = {L:g} m "
                                 f"is not a whole number of dp = {dp:g} m ({k:.4f}): the lattice would not tile "
                                 f"across the seam; make it {round(k) * dp:g} m")
            if L < 2.0 * cell:
                raise ValueError(f"domain.periodic has {a}, but the period {L:g} m is shorter than two cells "
                                 f"({2 * cell:g} m = 4h): lengthen it")
            for i, w in enumerate(self.walls):
                if w.kind != "tank":
                    continue
                opened = {parse_face(f, self.dim) for f in w.open}
                if w.open_top:
                    opened.add((self.dim - 1, 1))
                walled = [names[d] + s for s, side in (("-", 0), ("+", 1)) if (d, side) not in opened]
                if walled:
                    raise ValueError(f"walls[{i}]: its face{'s' if len(walled) > 1 else ''} {' and '.join(walled)} "
                                     f"{'are' if len(walled) > 1 else 'is'} walled, but domain.periodic has {a}: "
                                     f"water that leaves at one end re-enters at the other; add "
                                     f"open = {sorted(set(w.open) | {a + '-', a + '+'})}")
                if abs(w.lo[d] - self.domain.lo[d]) > 1e-6 * dp or abs(w.hi[d] - self.domain.hi[d]) > 1e-6 * dp:
                    raise ValueError(f"walls[{i}]: a tank open at both ends of periodic axis {a} must span the period: "
                                     f"lo[{d}] = {w.lo[d]:g}, hi[{d}] = {w.hi[d]:g} against domain {self.domain.lo[d]:g} "
                                     f".. {self.domain.hi[d]:g}")
