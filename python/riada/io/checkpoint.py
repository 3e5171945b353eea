"""HDF5 checkpoints (h5py): the evolving state in original particle order plus the
run's bookkeeping.

A new checkpoint is written to a temporary file, flushed to the disk, and only then
renamed over `checkpoint.h5`; the one it replaces is kept beside it as
`checkpoint.prev.h5`. So a kill or a full disk mid-write leaves the last complete
checkpoint in place, and a checkpoint damaged afterwards (a bad copy, a failing disk)
still has an intact predecessor that `--resume --previous` continues from. The price is
the disk space of two checkpoints, and a copy of one in memory while it is written."""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import h5py
import numpy as np

from ..errors import DamagedRunFile
from .atomic import atomic_path

# 2: the particles' ids, the next id and crossed_removed (particles come and go); 1 is
# read as ids 0..n-1
FORMAT = "riada-checkpoint-2"
_READABLE = ("riada-checkpoint-1", FORMAT)
_ARRAYS = ("position", "velocity", "density")  # what every checkpoint holds, at least
_SCALARS = ("t", "steps")


def previous_path(path: str | Path) -> Path:
    """Where the checkpoint before `path` is kept."""
    path = Path(path)
    return path.with_name(path.stem + ".prev" + path.suffix)


def write_checkpoint(path: str | Path, state: dict, meta: dict) -> None:
    """`state`: arrays and scalars from Simulation.get_state(); `meta`: JSON-able."""
    path = Path(path)
    # HDF5 is built in memory and written in one plain write: HDF5's own writes report a
    # full disk only when its objects are freed, and then crash the process
    image = io.BytesIO()
    with h5py.File(image, "w") as f:
        f.attrs["format"] = FORMAT
        f.attrs["meta"] = json.dumps(meta)
        g = f.create_group("state")
        for k, v in state.items():
            if isinstance(v, np.ndarray):
                g.create_dataset(k, data=v)
            else:
                g.attrs[k] = v
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(image.getbuffer())
            fh.flush()
            os.fsync(fh.fileno())  # complete on the disk before it replaces anything
        if path.exists():
            _keep_previous(path)


def _keep_previous(path: Path) -> None:
    """checkpoint.h5 -> checkpoint.prev.h5, leaving checkpoint.h5 in place until the new
    one is renamed over it (a hard link: no moment without a checkpoint.h5)."""
    prev = previous_path(path)
    tmp = prev.with_name(f".{prev.name}.tmp{os.getpid()}")
    try:
        os.link(path, tmp)
        os.replace(tmp, prev)
    except OSError:  # no hard links on this file system: a rename (a short gap)
        tmp.unlink(missing_ok=True)
        os.replace(path, prev)


def read_checkpoint(path: str | Path) -> tuple[dict, dict]:
    """(state, meta) of a checkpoint; DamagedRunFile, naming the file and the fault,
    when it is not a complete riada checkpoint."""
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") not in _READABLE:
                raise DamagedRunFile(f"{path}: not a riada checkpoint (format {f.attrs.get('format')!r})")
            meta = json.loads(f.attrs["meta"])
            g = f["state"]
            state = {k: np.array(g[k]) for k in g}
            state.update({k: (v.item() if hasattr(v, "item") else v) for k, v in g.attrs.items()})
    except (DamagedRunFile, FileNotFoundError):
        raise
    except (OSError, KeyError, ValueError, TypeError) as e:  # h5py: truncated, not HDF5, a part missing
        raise DamagedRunFile(f"{path} is damaged and cannot be read ({type(e).__name__}: {e})") from None
    missing = [k for k in _ARRAYS + _SCALARS if k not in state] + [k for k in ("fingerprint", "e0", "frame")
                                                                    if k not in meta]
    if missing:
        raise DamagedRunFile(f"{path} is damaged: it lacks {', '.join(missing)}")
    n = len(state["position"])
    bad = [k for k in _ARRAYS if len(state[k]) != n or not np.all(np.isfinite(state[k]))]
    if bad:
        raise DamagedRunFile(f"{path} is damaged: {', '.join(bad)} is cut short or not finite")
    return state, meta


def checkpoint_time(path: str | Path) -> float | None:
    """The time of a readable checkpoint, None when it is missing or damaged."""
    try:
        return float(read_checkpoint(path)[0]["t"])
    except (DamagedRunFile, FileNotFoundError):
        return None
