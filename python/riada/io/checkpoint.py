"""HDF5 checkpoints (h5py): the evolving state in original particle order plus the
run's bookkeeping, written to a temporary file and renamed, so a kill mid-write
leaves the previous checkpoint intact."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from .atomic import atomic_path

FORMAT = "riada-checkpoint-1"


def write_checkpoint(path: str | Path, state: dict, meta: dict) -> None:
    """`state`: arrays and scalars from Simulation.get_state(); `meta`: JSON-able."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["meta"] = json.dumps(meta)
            g = f.create_group("state")
            for k, v in state.items():
                if isinstance(v, np.ndarray):
                    g.create_dataset(k, data=v)
                else:
                    g.attrs[k] = v


def read_checkpoint(path: str | Path) -> tuple[dict, dict]:
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise ValueError(f"{path}: not a riada checkpoint")
        meta = json.loads(f.attrs["meta"])
        g = f["state"]
        state = {k: np.array(g[k]) for k in g}
        state.update({k: (v.item() if hasattr(v, "item") else v) for k, v in g.attrs.items()})
    return state, meta
