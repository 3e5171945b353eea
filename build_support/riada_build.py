"""riada's build backend: scikit-build-core, told whether the wheel it builds is meant
to travel.

`pip install .` builds a wheel that is installed on this machine and nowhere else, so
it needs only the engine flavour this CPU runs best and the generic fallback, and the
CUDA backend only where this machine can run it (CMakeLists.txt, RIADA_PORTABLE=OFF).
`pip wheel`, `python -m build`, `uv build` and cibuildwheel build a wheel that may be
copied to any x86-64 machine, so it carries every flavour (RIADA_PORTABLE=ON). The PEP
517 hooks do not say which of the two a frontend is doing, so this asks the processes
above the hook which command they run (Linux /proc; elsewhere the local build). An
explicit RIADA_PORTABLE in the environment always wins.
"""

from __future__ import annotations

import os

from riada_frontend import wheel_travels
from scikit_build_core.build import *  # noqa: F403 (the PEP 517 hooks, re-exported)
from scikit_build_core.build import __all__ as _hooks
from scikit_build_core.build import build_wheel as _build_wheel

__all__ = list(_hooks)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    if "RIADA_PORTABLE" not in os.environ and wheel_travels():
        os.environ["RIADA_PORTABLE"] = "ON"
    return _build_wheel(wheel_directory, config_settings, metadata_directory)
