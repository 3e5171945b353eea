"""riada._core: the engine, as the compiled flavour best suited to this CPU (runtime
dispatch, issue 20; docs/theory/performance.md).

A build holds one extension per CPU flavour, ``riada._core_<flavour>``: "native" (a
RIADA_NATIVE=ON build, -march=native), or "avx512" (x86-64-v4), "avx2" (x86-64-v3) and
"generic" (baseline x86-64) in a portable build or wheel. Importing riada._core loads the
first of native, avx512, avx2, generic that this build has and this CPU runs (asked of
the baseline module riada._cpu), and replaces itself by it in sys.modules: every other
module keeps writing ``from . import _core``. ``RIADA_ISA=<flavour>`` forces one (tests
run the generic path on any CPU with it). ``_core.flavor`` names the one loaded,
``_core.flavors_built`` those the build has.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys

ORDER = ("native", "avx512", "avx2", "generic")


def _built() -> list[str]:
    return [f for f in ORDER if importlib.util.find_spec(f"{__package__}._core_{f}") is not None]


def _choose(built: list[str]) -> str:
    from . import _cpu

    if not built:
        raise ImportError("riada was built without an engine module (riada._core_<flavour>): reinstall it")
    forced = os.environ.get("RIADA_ISA") or None
    if forced:
        if forced not in built:
            raise ImportError(f"RIADA_ISA={forced}: this build has the flavours {', '.join(built)}")
        if not _cpu.runs(forced):
            raise ImportError(f"RIADA_ISA={forced}: this CPU lacks instructions that flavour was compiled for")
        return forced
    for f in built:
        if _cpu.runs(f):
            return f
    raise ImportError(f"this CPU runs none of the engine flavours built ({', '.join(built)})")


_flavors = _built()
_engine = importlib.import_module(f"{__package__}._core_{_choose(_flavors)}")
_engine.flavors_built = tuple(_flavors)
sys.modules[__name__] = _engine
