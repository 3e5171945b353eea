"""How big a case is, from its geometry and dp alone, before any array is built
(issue 21): particle counts per item and the memory the build and the run will take.
A case larger than `run.max_particles` or than the memory this machine has free is
refused with the estimate and the keys to change, instead of exhausting the machine
part-way through the build.

The counts are upper bounds: close for tanks and boxes (their wall grids are regular;
fluid blocks count one node more per axis, +35 % on a 30-node block, +3 % at 300), and
within about 2x for STL surfaces and solids (their area and bounding box).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .load import CaseError
from .schema import Case, FluidBox, SolidBox, TankWalls
from .stl import load_stl, subdivision

# bytes per particle, measured (benchmarks/RESULTS.md): the engine's buffers for the
# fluid (the paper model, the largest), and what the build's numpy arrays peak at
ENGINE_FLUID_B = 200
ENGINE_WALL_B = 32
ENGINE_DUMMY_B = 40
BUILD_FLUID_B = 160   # float64 lattice, masks, velocities and densities while carving
BUILD_WALL_B = 120    # positions, normals and de-duplication of the wall grids


@dataclass
class Estimate:
    fluid: list[float] = field(default_factory=list)   # per [[fluid]] table, upper bound
    walls: list[float] = field(default_factory=list)   # per [[walls]] table
    dummies: float = 0.0

    @property
    def particles(self) -> float:
        return sum(self.fluid) + sum(self.walls) + self.dummies

    @property
    def bytes(self) -> float:
        """Peak memory of the build plus the engine's buffers (both are held at once)."""
        nf, nw = sum(self.fluid), sum(self.walls) + self.dummies
        return nf * (ENGINE_FLUID_B + BUILD_FLUID_B) + nw * (ENGINE_WALL_B + BUILD_WALL_B)

    def describe(self) -> str:
        return (f"about {_num(sum(self.fluid))} fluid + {_num(sum(self.walls) + self.dummies)} wall particles, "
                f"about {_size(self.bytes)} of memory")


def _num(n: float) -> str:
    return f"{n:.3g}" if n >= 1e6 else f"{n:.0f}"


def _size(b: float) -> str:
    return f"{b / 2**30:.3g} GiB" if b >= 2**30 else f"{b / 2**20:.0f} MiB"


def _box_nodes(lo, hi, open_top: bool, spacing: float) -> float:
    """Nodes of grids of `spacing` on the faces of a box (edges counted on both faces
    that share them: an upper bound)."""
    e = [(h - l) / spacing for l, h in zip(lo, hi)]
    if len(e) == 2:
        x, z = e
        return (1 if open_top else 2) * (x + 1) + 2 * (z + 1)
    x, y, z = e
    return (1 if open_top else 2) * (x + 1) * (y + 1) + 2 * (x + 1) * (z + 1) + 2 * (y + 1) * (z + 1)


def estimate(case: Case) -> Estimate:
    p = case.physics
    dp, dim = p.dp, case.dim
    est = Estimate()
    for i, f in enumerate(case.fluid):
        if isinstance(f, FluidBox):
            est.fluid.append(math.prod(max(h - l, 0.0) / dp + 1 for l, h in zip(f.lo, f.hi)))
        else:
            lo, hi = _stl_mesh(case, f, f"fluid[{i}]").bounds
            est.fluid.append(math.prod(float(h - l) / dp + 1 for l, h in zip(lo, hi)))
    layers = p.resolved_dummy_layers if p.uses_dummies else 0
    for i, w in enumerate(case.walls):
        spacing = w.spacing or dp / 2
        if isinstance(w, (TankWalls, SolidBox)):
            open_top = isinstance(w, TankWalls) and w.open_top
            est.walls.append(_box_nodes(w.lo, w.hi, open_top, spacing))
            est.dummies += layers * _box_nodes(w.lo, w.hi, open_top, dp)
        else:
            mesh = _stl_mesh(case, w, f"walls[{i}]")
            est.walls.append(max(2.0 * float(mesh.area) / spacing**2, subdivision(mesh, spacing)[0]))
    return est


def _stl_mesh(case: Case, item, where: str):
    return load_stl(case._base_dir / item.file, item.scale, where)


def available_memory() -> float | None:
    """Bytes this process can still allocate: the machine's available memory, or the
    room left under the address-space limit (RLIMIT_AS) if that is less; None where
    neither is known."""
    avail = None
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    avail = float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, ValueError, OSError):
        return avail
    if soft != resource.RLIM_INFINITY:
        used = _address_space_used() or 0.0
        room = max(soft - used, 0.0)
        avail = room if avail is None else min(avail, room)
    return avail


def _largest(case: Case, est: Estimate) -> str:
    """", 1.2e+08 of them from walls[2] (...)": the item a too-big case should change first."""
    items = [(n, "fluid", i) for i, n in enumerate(est.fluid)] + [(n, "walls", i) for i, n in enumerate(est.walls)]
    if not items:
        return ""
    n, table, i = max(items, key=lambda x: x[0])
    if n < 0.5 * est.particles:
        return ""
    where = f"{table}[{i}]"
    if table == "fluid":
        return f", {n:.3g} of them from {where}"
    w = case.walls[i]
    spacing = w.spacing or case.physics.dp / 2
    why = "; its triangles are subdivided until no edge exceeds the spacing" if w.kind == "stl" else ""
    return f", {n:.3g} of them from {where} ({w.kind}, {where}.spacing = {spacing:g} m{why})"


def _address_space_used() -> float | None:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmSize:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def check_size(case: Case) -> Estimate:
    """The estimate of `case`; raises CaseError when the case exceeds run.max_particles
    or the memory available, naming the estimate and what to change."""
    try:
        est = estimate(case)
    except CaseError as e:
        raise CaseError(f"{case._source}: {e}") from None
    n, limit = est.particles, case.run.max_particles
    if not math.isfinite(n) or n > limit:
        raise CaseError(f"{case._source}: the case would make {est.describe()}, more than run.max_particles = "
                        f"{limit:.3g}{_largest(case, est)}: raise physics.dp (the count grows as dp^-{case.dim}) or "
                        "shrink the geometry, or raise run.max_particles if this machine can hold it")
    avail = available_memory()
    if avail is not None and est.bytes > avail:
        raise CaseError(f"{case._source}: the case would make {est.describe()}, but only {_size(avail)} are "
                        "available here: raise physics.dp or shrink the geometry (nothing was built)")
    return est
