"""Case -> particles: fluid blocks on the lattice, wall particles, initial state.

The lattice of spacing dp is anchored on the first tank's inner corner (else on the
domain's lower corner, else on the origin), and every tank is snapped up to a whole
number of dp (riada.geometry). Fluid nodes are removed where they would sit on or
against a wall: on a tank face (closer than dp/2), inside a solid box or a closed STL
obstacle, or closer than dp/2 to an STL wall particle. A fluid block that reaches out
of every tank is an error, not something to trim silently.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..geometry import Tank, default_domain, fill_box, hydrostatic_density, parse_face
from . import open as open_bc
from . import periodic
from .load import CaseError
from .schema import Case, FluidBox, SolidBox, TankWalls, WallSTL
from .stl import load_stl as _load_stl, subdivision


@dataclass
class Particles:
    """Everything a Simulation is built from, plus what each case item contributed."""

    fluid_pos: np.ndarray
    fluid_vel: np.ndarray
    fluid_rho: np.ndarray
    wall_pos: np.ndarray
    wall_normal: np.ndarray
    domain: tuple[np.ndarray, np.ndarray]
    dummy_pos: np.ndarray | None = None     # physics.boundary = "dummy_adami2012": dummy wall particles
    dummy_normal: np.ndarray | None = None
    dummy_ghost: np.ndarray | None = None   # physics.boundary = "mdbc_english2022": each dummy's ghost node
    periodic: tuple[int, list[float]] = (0, [0.0] * 9)  # domain.periodic for the engine (case/periodic.py)
    zone: np.ndarray | None = None  # open boundaries: 0 fluid, k + 1 boundary k's buffer (case/open.py)
    fluid_counts: list[int] = field(default_factory=list)   # per [[fluid]] table
    wall_counts: list[int] = field(default_factory=list)    # per [[walls]] table
    removed: list[int] = field(default_factory=list)        # fluid nodes carved out, per [[fluid]]
    wall_notes: list[str] = field(default_factory=list)     # per [[walls]]: how the built walls differ from the file


def _stl_walls(w: WallSTL, spacing: float, base: Path, where: str):
    import trimesh

    mesh = _load_stl(base / w.file, w.scale, where)
    # the halvings it takes, known in advance (the size estimate has bounded their count)
    v, f = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces, max_edge=spacing,
                                            max_iter=subdivision(mesh, spacing)[1] + 1)
    fine = trimesh.Trimesh(v, f)  # merges the vertices shared by neighbouring triangles
    nrm = np.asarray(fine.vertex_normals, float)  # outward for a consistently wound mesh
    if w.fluid_side == "inside":
        nrm = -nrm
    return np.asarray(fine.vertices, float), nrm, mesh


def _box_as_built(s: SolidBox, tanks: list[tuple[Tank, Tank]]) -> SolidBox:
    """The box with every face that lies on a face of a tank as given moved with that
    face when the tank was snapped to a whole number of dp (`tanks`: (given, snapped)
    pairs), so that a block spanning a 0.15 m wide tank still spans it at 0.16 m."""
    lo, hi = np.asarray(s.lo, float), np.asarray(s.hi, float)
    for given, built in tanks:
        for d in range(len(lo)):
            for face, g, b in ((lo, given.lo[d], built.lo[d]), (hi, given.hi[d], built.hi[d])):
                if abs(face[d] - g) <= 1e-9 * (1 + abs(g)):
                    face[d] = b
    return s.model_copy(update={"lo": lo.tolist(), "hi": hi.tolist()})


def _axis(d: int, dim: int) -> str:
    """The name of axis d: x, y, z in 3D; x, z in 2D (the x-z plane)."""
    return ("xz" if dim == 2 else "xyz")[d]


def _moved(given, built) -> str:
    """What building changed in a tank or box: '' or a note naming each face moved."""
    moves = [f"{side} {_axis(d, len(gv))} {g:g} -> {b:g} m"
             for side, gv, bv in (("lo", given.lo, built.lo), ("hi", given.hi, built.hi))
             for d, (g, b) in enumerate(zip(gv, bv)) if abs(g - b) > 1e-9 * (1 + abs(g))]
    return "faces moved: " + ", ".join(moves) if moves else ""


def _solid_box_walls(s: SolidBox, spacing: float, tanks: list[Tank]):
    """Wall particles on the faces of a solid box, normals pointing out of it. A face
    (part) that lies on a tank wall is left to the tank: its particles would point out
    of the box, i.e. into the tank's solid, and confuse the wall-crossing check."""
    pos, nrm = Tank(tuple(s.lo), tuple(s.hi), open_top=False).wall_particles(spacing)
    keep = np.ones(len(pos), bool)
    for t in tanks:
        lo, hi = np.asarray(t.lo, float), np.asarray(t.hi, float)
        inside = np.all((pos >= lo - 1e-9) & (pos <= hi + 1e-9), axis=1)
        for axis, side in t._faces():
            plane = (lo if side == 0 else hi)[axis]
            keep &= ~(inside & (np.abs(pos[:, axis] - plane) <= 1e-9 * (1 + abs(plane))))
    return pos[keep], -nrm[keep]


def build_particles(case: Case) -> Particles:
    """Particles of `case`; a problem raises CaseError naming the case file and the item.
    A case too big for run.max_particles or for this machine's memory is refused from
    its estimate (case/estimate.py) before anything is built."""
    from .estimate import check_size

    check_size(case)
    try:
        return _build(case)
    except CaseError as e:
        raise CaseError(f"{case._source}: {e}") from None


def _build(case: Case) -> Particles:
    p = case.physics
    dp, dim = p.dp, case.dim
    base = case._base_dir
    tanks = [(i, Tank(tuple(w.lo), tuple(w.hi), w.open_top, frozenset(parse_face(f, dim) for f in w.open)).snapped(dp))
             for i, w in enumerate(case.walls) if isinstance(w, TankWalls)]
    if tanks:
        origin = np.asarray(tanks[0][1].lo, float)
    elif case.domain.lo is not None:
        origin = np.asarray(case.domain.lo, float)
    else:
        origin = np.zeros(dim)

    # walls
    wall_pos, wall_nrm, wall_counts, obstacles, stl_solids, stl_pos = [], [], [], [], [], []
    tank_of = dict(tanks)
    given_built = [(Tank(tuple(case.walls[i].lo), tuple(case.walls[i].hi)), t) for i, t in tanks]
    boxes = {i: _box_as_built(w, given_built) for i, w in enumerate(case.walls) if isinstance(w, SolidBox)}
    notes = [_moved(w, tank_of[i]) if i in tank_of else _moved(w, boxes[i]) if i in boxes else ""
             for i, w in enumerate(case.walls)]
    for i, w in enumerate(case.walls):
        spacing = w.spacing or dp / 2
        if isinstance(w, TankWalls):
            pos, nrm = tank_of[i].wall_particles(spacing)
        elif isinstance(w, SolidBox):
            pos, nrm = _solid_box_walls(boxes[i], spacing, [t for _, t in tanks])
            obstacles.append((np.asarray(boxes[i].lo) - 0.5 * dp, np.asarray(boxes[i].hi) + 0.5 * dp))
        else:
            pos, nrm, mesh = _stl_walls(w, spacing, base, f"walls[{i}]")
            stl_pos.append(pos)
            if w.fluid_side == "outside":
                if not mesh.is_watertight:
                    raise CaseError(f"walls[{i}].file: {w.file} is not a closed surface, so its inside is not "
                                    "defined; close it, or set fluid_side = 'inside' for a vessel")
                stl_solids.append(mesh)
        if case.domain.periodic:  # into one period; a node reached from both ends once
            pos, nrm = periodic.wrap(case, pos, nrm)[0], nrm
            keep = periodic.unique_rows(pos, 1e-3 * spacing)
            pos, nrm = pos[keep], nrm[keep]
        wall_pos.append(pos)
        wall_nrm.append(nrm)
        wall_counts.append(len(pos))
    dummy_pos, dummy_nrm, dummy_ghost = _dummies(case, tanks, boxes, notes) if p.uses_dummies else (None, None, None)
    wall_pos = np.concatenate(wall_pos) if wall_pos else np.zeros((0, dim))
    wall_nrm = np.concatenate(wall_nrm) if wall_nrm else np.zeros((0, dim))
    # tanks and boxes are carved analytically; STL walls by distance to their particles
    near_wall = None
    if stl_pos:
        from scipy.spatial import cKDTree  # here, not at import: scipy costs 0.45 s of every start-up

        near_wall = cKDTree(np.concatenate(stl_pos))

    def clear(pts):
        """Mask of the lattice nodes a fluid particle may take: inside a tank and clear of
        its walls, outside solid boxes and closed STL obstacles, dp/2 from STL walls."""
        ok = np.ones(len(pts), bool)
        if tanks:
            ok = np.zeros(len(pts), bool)
            for _, t in tanks:
                ok |= t.clear_of_walls(pts, 0.5 * dp)
        for lo, hi in obstacles:
            ok &= ~np.all((pts > lo) & (pts < hi), axis=1)
        for mesh in stl_solids:
            if ok.any():
                ok[ok] = ~mesh.contains(pts[ok])
        if near_wall is not None and ok.any():
            d, _ = near_wall.query(pts[ok])
            ok[ok] = d >= 0.5 * dp
        return ok

    # fluid
    fpos, fvel, frho, counts, removed = [], [], [], [], []
    g = abs(p.gravity[-1])
    for i, f in enumerate(case.fluid):
        where = f"fluid[{i}]"
        if isinstance(f, FluidBox):
            pts = fill_box(f.lo, f.hi, dp, origin=origin)
        else:
            mesh = _load_stl(base / f.file, f.scale, where)
            if not mesh.is_watertight:
                raise CaseError(f"{where}.file: {f.file} is not a closed surface: its inside cannot be filled")
            lo, hi = mesh.bounds
            pts = fill_box(lo, hi, dp, origin=origin)
            pts = pts[mesh.contains(pts)] if len(pts) else pts
        if case.domain.periodic and len(pts):  # the lattice node on hi is the one on lo
            pts = periodic.wrap(case, pts)[0]
        n0 = len(pts)
        if tanks and n0:
            inside = np.zeros(n0, bool)
            for _, t in tanks:
                inside |= np.all((pts >= np.asarray(t.lo) - 1e-9) & (pts <= np.asarray(t.hi) + 1e-9), axis=1)
            if not inside.all():
                k = int(np.argmin(inside))
                raise CaseError(f"{where}: {int((~inside).sum())} of its {n0} particles lie outside every tank, "
                                f"e.g. at {np.round(pts[k], 6).tolist()}: the fluid overlaps the tank walls "
                                f"(tank {[round(float(x), 6) for x in tanks[0][1].lo]} .. {[round(float(x), 6) for x in tanks[0][1].hi]} "
                                "after snapping to dp)")
        pts = pts[clear(pts)] if len(pts) else pts
        if len(pts) == 0:
            raise CaseError(f"{where}: no fluid particles: the block is thinner than dp = {dp} m or lies "
                            "entirely inside a solid")
        vel = np.zeros_like(pts) if f.velocity is None else np.tile(np.asarray(f.velocity, float), (len(pts), 1))
        if f.density == "hydrostatic":
            surface = pts[:, -1].max() + 0.5 * dp  # the top layer stands for the cube up to z + dp/2
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                rho = hydrostatic_density(pts, surface, p.rho0, p.cs_min, g, p.gamma)
            if not np.all(np.isfinite(rho)):  # B = rho0 cs_min^2 / gamma underflows or overflows
                raise CaseError(f"{where}.density = 'hydrostatic': the initial densities are not finite with "
                                f"physics.cs_min = {p.cs_min!r} m/s (rho0 {p.rho0:g}, gamma {p.gamma:g}): the "
                                "sound speed is out of range for this depth; give a cs_min of a few sqrt(g H)")
        else:
            rho = np.full(len(pts), p.rho0)
        fpos.append(pts)
        fvel.append(vel)
        frho.append(rho)
        counts.append(len(pts))
        removed.append(n0 - len(pts))
    _check_coincident(fpos, origin, dp)
    fluid_pos = np.concatenate(fpos)
    _check_clear_of_walls(fluid_pos, counts, wall_pos, wall_counts, dp)
    fluid_vel = np.concatenate(fvel)
    fluid_rho = np.concatenate(frho)
    zone = None
    if case.open_boundaries:  # the buffers: fluid nodes in them, and the lattice below each level
        def hydrostatic(pts, level):
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                return hydrostatic_density(pts, level, p.rho0, p.cs_min, g, p.gamma)

        fluid_pos, fluid_vel, fluid_rho, zone, dropped = open_bc.buffers(
            case, fluid_pos, fluid_vel, fluid_rho, lambda lo, hi: fill_box(lo, hi, dp, origin=origin), clear, hydrostatic)
        open_bc.check_sides(case, fluid_pos, zone, wall_pos)

    # domain
    if case.domain.lo is not None:
        lo, hi = np.asarray(case.domain.lo, float), np.asarray(case.domain.hi, float)
        for what, pts in (("fluid", fluid_pos), ("wall", wall_pos), ("dummy wall", dummy_pos)):
            if pts is None:
                continue
            out = ~np.all((pts >= lo) & (pts < hi), axis=1) if len(pts) else np.zeros(0, bool)
            if out.any():
                k = int(np.argmax(out))
                raise CaseError(f"domain.lo / domain.hi: {int(out.sum())} {what} particles lie outside the domain "
                                f"box {lo.tolist()} .. {hi.tolist()}, e.g. at {np.round(pts[k], 6).tolist()}: widen "
                                "the domain, or leave both keys out for the default")
        domain = (lo, hi)
    else:
        domain = default_domain(np.concatenate([fluid_pos, wall_pos] + ([] if dummy_pos is None else [dummy_pos])), p.h)
    if case.run.perturb_velocity > 0:  # an ensemble member: the same case, other round-off
        rng = np.random.default_rng(case.run.perturb_seed)
        fluid_vel = fluid_vel + rng.uniform(-case.run.perturb_velocity, case.run.perturb_velocity, fluid_vel.shape)
    return Particles(fluid_pos, fluid_vel, fluid_rho, wall_pos, wall_nrm, domain, dummy_pos, dummy_nrm,
                     dummy_ghost, periodic.engine_periodic(case), zone, counts, wall_counts, removed, notes)


def _check_coincident(blocks: list[np.ndarray], origin, dp: float) -> None:
    """Fluid blocks share one lattice, so two that overlap put particles on the same
    nodes: refuse that, naming the two tables (never start a run with two particles at
    one point)."""
    if len(blocks) < 2:
        return
    seen: dict[tuple, int] = {}
    for i, pts in enumerate(blocks):
        nodes = np.round((pts - origin) / dp).astype(np.int64)
        uniq, idx = np.unique(nodes, axis=0, return_index=True)
        for j, prev in seen.items():
            both = np.intersect1d(prev.view([("", prev.dtype)] * prev.shape[1]).ravel(),
                                  uniq.view([("", uniq.dtype)] * uniq.shape[1]).ravel())
            if len(both):
                raise CaseError(f"fluid[{j}] and fluid[{i}] overlap: {len(both)} of their particles would sit on "
                                "the same lattice nodes; make the blocks disjoint (or merge them into one)")
        seen[i] = uniq


def _check_clear_of_walls(fluid_pos: np.ndarray, counts: list[int], wall_pos: np.ndarray, wall_counts: list[int],
                          dp: float) -> None:
    """No fluid particle on a wall: the carving keeps fluid dp/2 off tanks, boxes and
    STL walls, so a fluid particle within dp/4 of a wall particle means a block placed
    on walls that no carving covers (e.g. the walls of a second vessel)."""
    if not len(wall_pos) or not len(fluid_pos):
        return
    from scipy.spatial import cKDTree

    d, k = cKDTree(wall_pos).query(fluid_pos, distance_upper_bound=0.25 * dp)
    on = np.isfinite(d)
    if on.any():
        a = int(np.argmax(on))
        fi = int(np.searchsorted(np.cumsum(counts), a, side="right"))
        wi = int(np.searchsorted(np.cumsum(wall_counts), int(k[a]), side="right"))
        raise CaseError(f"fluid[{fi}] lies on walls[{wi}]: {int(on.sum())} fluid particles within dp/4 of its wall "
                        f"particles, e.g. at {np.round(fluid_pos[a], 6).tolist()}; move the block off the wall")


def _dummies(case: Case, tanks, boxes: dict, notes: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Dummy wall particles of every tank and solid box (physics.boundary =
    "dummy_adami2012" or "mdbc_english2022"): the lattice nodes on their faces and
    behind them, their normals and, for mDBC, their ghost nodes. A tank's dummies are
    nodes of the fluid lattice; a box's lie on its own lattice, anchored on its faces
    as built (`boxes`), so that every face is where the case puts it. Where two items
    meet (a box standing on a tank's floor) a dummy closer than dp/2 to one of an earlier
    item is left out, with its ghost node. STL walls have no lattice to fill behind them.
    A box whose dummy spacing differs from dp gets a note (`notes`, per [[walls]])."""
    from scipy.spatial import cKDTree  # here, not at import (start-up time)

    p = case.physics
    dp, layers = p.dp, p.resolved_dummy_layers
    tank_of = dict(tanks)
    pos, nrm, ghost = [], [], []
    for i, w in enumerate(case.walls):
        if isinstance(w, TankWalls):
            q, n = tank_of[i].dummy_particles(dp, layers)
            g = tank_of[i].ghost_nodes(q, dp)
        elif isinstance(w, SolidBox):
            q, n, spacing = _solid_box_dummies(boxes[i], dp, layers, f"walls[{i}]")
            g = _solid_box_ghosts(boxes[i], q, dp, floors=[t.lo[-1] for t in tank_of.values()])
            if np.any(np.abs(spacing / dp - 1) > 1e-6):
                notes[i] = "; ".join(x for x in (notes[i], "dummy spacing " + " x ".join(f"{x:.4g}" for x in spacing)
                                                  + f" m (dp {dp:g}), so that every face lies on the box") if x)
        else:
            raise CaseError(f"walls[{i}]: physics.boundary = {p.boundary!r} supports tanks and solid boxes, "
                            "not STL walls (use boundary = 'lennard_jones')")
        if case.domain.periodic and len(q):  # into one period; a node reached from both ends once
            q, g = periodic.wrap(case, q, g)
            keep = periodic.unique_rows(q, 1e-3 * dp)
            q, n, g = q[keep], n[keep], g[keep]
        if pos and len(q):
            d, _ = cKDTree(np.concatenate(pos)).query(q, distance_upper_bound=0.5 * dp)
            fresh = ~np.isfinite(d)
            q, n, g = q[fresh], n[fresh], g[fresh]
        pos.append(q)
        nrm.append(n)
        ghost.append(g)
    mdbc = p.boundary == "mdbc_english2022"
    if not pos:
        return np.zeros((0, case.dim)), np.zeros((0, case.dim)), np.zeros((0, case.dim)) if mdbc else None
    return np.concatenate(pos), np.concatenate(nrm), np.concatenate(ghost) if mdbc else None


def _solid_box_ghosts(s: SolidBox, points: np.ndarray, dp: float, floors=()) -> np.ndarray:
    """mDBC ghost nodes of the dummies inside a solid box: each one mirrored across the
    boundary interface, the box grown by dp/2, through its nearest wetted face (a dummy
    as near to two faces, on the diagonal of a convex edge, through the edge). A bottom
    face standing on a tank's floor (within dp/2 of it) is not wetted: nothing mirrors
    through it into the floor."""
    lo, hi = np.asarray(s.lo, float) - 0.5 * dp, np.asarray(s.hi, float) + 0.5 * dp
    d_lo, d_hi = points - lo, hi - points  # depth behind each face of the interface, >= 0
    if any(s.lo[-1] <= f + 0.5 * dp for f in floors):
        d_lo[:, -1] = np.inf
    depth = np.minimum(d_lo, d_hi)
    nearest = depth <= depth.min(axis=1, keepdims=True) + 1e-6 * dp
    out_lo = nearest & (d_lo <= d_hi)
    out_hi = nearest & ~out_lo
    return points - 2.0 * np.where(out_lo, d_lo, 0.0) + 2.0 * np.where(out_hi, d_hi, 0.0)


def _solid_box_dummies(s: SolidBox, dp: float, layers: int, where: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dummies of a solid box: the nodes of a lattice anchored on its faces, within
    `layers` planes of them (the faces included), with unit normals out of the box
    towards its nearest face(s), and the lattice's spacing per axis. Each axis holds a
    whole number of spacings, the one nearest dp: a box 0.12 m long at dp 0.025 gets
    0.024 m, every face on the geometry (docs/theory/walls.md "Solid boxes")."""
    lo, hi = np.asarray(s.lo, float), np.asarray(s.hi, float)
    n = np.maximum(1, np.round((hi - lo) / dp)).astype(int)  # spacings per axis
    spacing = (hi - lo) / n
    thin = np.flatnonzero(spacing < 0.5 * dp)
    if len(thin):
        d = int(thin[0])
        raise CaseError(f"{where}: the box is {hi[d] - lo[d]:g} m thick along {_axis(d, len(lo))}, under dp/2 = {0.5 * dp:g} m: "
                        "dummy walls cannot stand for it at this dp; make it thicker, use a smaller dp, or "
                        "physics.boundary = 'lennard_jones'")
    k = np.meshgrid(*[np.arange(m + 1) for m in n], indexing="ij")
    idx = np.stack([a.ravel() for a in k], axis=1)
    d_lo, d_hi = idx, n - idx  # planes behind each face
    depth = np.minimum(d_lo, d_hi).min(axis=1)
    keep = depth < layers
    idx, d_lo, d_hi, depth = idx[keep], d_lo[keep], d_hi[keep], depth[keep]
    pts = lo + idx * spacing
    nrm = np.zeros_like(pts)
    nrm -= (d_lo == depth[:, None]) * 1.0  # nearest faces: out of the box is -e_d at lo, +e_d at hi
    nrm += (d_hi == depth[:, None]) * 1.0
    zero = np.linalg.norm(nrm, axis=1) == 0
    nrm[zero, -1] = 1.0
    return pts, nrm / np.linalg.norm(nrm, axis=1, keepdims=True), spacing


def wall_spacing_near(case: Case, built: Particles | None, point) -> float:
    """The particle spacing of the [[walls]] table whose particles come nearest to
    `point` (a wall probe's patch area is its particle count times spacing^(dim-1))."""
    default = case.physics.dp / 2
    if built is None or not len(built.wall_pos):
        return default
    i = int(np.argmin(np.sum((built.wall_pos - np.asarray(point, float)) ** 2, axis=1)))
    table = int(np.searchsorted(np.cumsum(built.wall_counts), i, side="right"))
    return case.walls[table].spacing or default


def check_wall_probes(case: Case, built: Particles) -> None:
    """A wall probe (kind = "wall") reads the wall particles within its radius on the
    face of the wall particle nearest to it (dummies with dummy walls). One with no
    wall particle near enough for that is refused here, by name, before a run writes
    anything: the nearest must lie within sqrt(radius^2 + tol^2), tol being the engine's
    off-face tolerance (solver/probes.hpp)."""
    dp = case.physics.dp
    dummies = case.physics.uses_dummies
    walls = built.dummy_pos if dummies else built.wall_pos
    for j, pr in enumerate(case.output.probes):
        if pr.kind != "wall":
            continue
        where = f"output.probes[{j}] ({pr.name})"
        if walls is None or not len(walls):
            raise CaseError(f"{where}: a wall probe needs wall particles, and the case has none")
        at = np.asarray(pr.at, float)
        d2 = np.sum((walls - at) ** 2, axis=1)
        k = int(np.argmin(d2))
        R = pr.radius or dp
        tol = 0.25 * (dp if dummies else wall_spacing_near(case, built, at))
        if d2[k] > R * R + tol * tol:
            moved = [n for n in built.wall_notes if n]
            raise CaseError(f"{where}: no wall particle within its radius ({R:g} m) of {np.round(at, 6).tolist()}: "
                            f"the nearest is {np.sqrt(d2[k]):.4g} m away, at {np.round(walls[k], 6).tolist()}; put "
                            "the probe on a wall face as built" + (f" ({'; '.join(moved)})" if moved else ""))
