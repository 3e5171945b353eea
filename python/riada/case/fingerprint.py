"""One fingerprint of a resolved case (`riada.run.resolved_case`), shared by the run
folder (resume checks that a checkpoint belongs to the case) and the sweeps (a finished
run is reused by it): a hash of everything that decides the result, not the name,
description, thread count (results are identical across thread counts) or backend (a
checkpoint written on one backend resumes on another; run.json records which ran), nor
run.max_particles."""

from __future__ import annotations

import hashlib
import json


def run_fingerprint(resolved: dict, *, trajectory: bool = False) -> str:
    """16 hex digits. trajectory=True leaves t_end out too: the hash of the trajectory,
    which a longer run continues (what a resumed run must match)."""
    d = json.loads(json.dumps(resolved))
    for k in ("name", "description"):
        d.pop(k, None)
    d.get("run", {}).pop("threads", None)
    d.get("run", {}).pop("backend", None)
    d.get("run", {}).pop("max_particles", None)  # a guard on the size, not part of the result
    if trajectory:
        d.get("run", {}).pop("t_end", None)
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]
