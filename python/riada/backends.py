"""Which engine backend a simulation runs on (issue 19; docs/theory/architecture.md).

A case asks for a kind of machine, `run.backend = "cpu"` or `"cuda"`; the engine has
one submodule of Solver classes per compiled backend, `riada._core.<name>`:

- ``cpu``: the host backends, ``openmp`` (all threads; the default) or ``serial`` (one
  thread, the same bits). ``$RIADA_BACKEND=serial`` makes "cpu" mean serial (CI tests
  both host backends with one suite).
- ``cuda``: one NVIDIA GPU (`riada._core.cuda`, built where nvcc was found). Asking for
  it where this build has no CUDA backend, or where the runtime sees no device, is a
  `BackendError` naming why, before anything is allocated.
"""

from __future__ import annotations

import os

from . import _core

HOST = ("openmp", "serial")
KINDS = ("cpu", "cuda")
CPU_HINT = "; run on the CPU with backend = 'cpu' (--backend cpu)"  # what to do where cuda cannot run


class BackendError(ValueError):
    """The backend asked for cannot run here (not built, or no device)."""


def resolve(requested: str | None = None) -> str:
    """The engine backend (a name in `riada._core.backends`) for a request: None (the
    environment's $RIADA_BACKEND, else cpu), a kind ("cpu", "cuda") or a backend name."""
    env = os.environ.get("RIADA_BACKEND") or None
    name = requested or env or "cpu"
    if name == "cpu":
        name = env if env in HOST else "openmp"
    if name not in HOST + ("cuda",):
        raise BackendError(f"backend {name!r}: choose one of {', '.join(KINDS + HOST)}")
    if name not in _core.backends:
        hint = CPU_HINT if name == "cuda" else ""
        raise BackendError(f"backend {name!r}: {_core.cuda_unavailable() if name == 'cuda' else 'not in this build'} "
                           f"(this build has {', '.join(_core.backends)}){hint}")
    if name == "cuda":
        why = _core.cuda_unavailable()
        if why:
            raise BackendError(f"backend 'cuda': {why}{CPU_HINT}")
    return name


def devices() -> list[dict]:
    """The CUDA devices this process sees: index, name, memory_total, memory_free (bytes),
    compute_capability. Empty without a CUDA backend, a driver or a GPU."""
    return list(_core.cuda_devices())


def device_info(backend: str, bytes_allocated: int) -> dict | None:
    """What run.json records of the device a run used: None on the host backends."""
    if backend != "cuda":
        return None
    d = devices()
    dev = d[0] if d else {}
    return {"name": dev.get("name", "unknown"), "compute_capability": dev.get("compute_capability", ""),
            "memory_total": dev.get("memory_total"), "memory_used_by_solver": int(bytes_allocated),
            "cuda_archs": _core.cuda_archs}  # the architectures the backend was compiled for
