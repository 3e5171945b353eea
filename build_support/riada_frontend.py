"""Which kind of wheel the PEP 517 frontend above this build backend is making: one to
install on this machine (`pip install`, `uv pip install`) or one to distribute (`pip
wheel`, `python -m build`, `uv build`, cibuildwheel). The hooks do not say, so this
reads the command lines of the processes above (Linux /proc; elsewhere: to install).
No third-party imports: the test suite loads it by path (tests/unit/test_build_frontend.py).
"""

from __future__ import annotations

import os
from pathlib import Path


def _ancestors(limit: int = 6) -> list[list[str]]:
    """argv of the processes above this one, nearest first ([] where /proc is absent)."""
    out, pid = [], os.getppid()
    for _ in range(limit):
        proc = Path("/proc") / str(pid)
        try:
            argv = [a for a in (proc / "cmdline").read_bytes().decode(errors="replace").split("\0") if a]
            pid = int((proc / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            break
        out.append(argv)
        if pid <= 1:
            break
    return out


def _verb(argv: list[str]) -> tuple[str, str] | None:
    """(tool, subcommand) where argv runs pip, uv or build, else None."""
    names = [os.path.basename(a) for a in argv]
    for i, n in enumerate(names):
        tool = None
        if n.startswith("pip") and not n.endswith(".py"):
            tool = "pip"
        elif n in ("uv", "uv.exe"):
            tool = "uv"
        elif n == "pyproject-build":
            return "build", "build"
        elif n == "-m" and i + 1 < len(names) and names[i + 1] in ("pip", "build"):
            tool = names[i + 1]
            i += 1
        if tool == "build":
            return "build", "build"
        if tool:
            rest = [a for a in argv[i + 1:] if not a.startswith("-") and a != "pip"]
            return tool, rest[0] if rest else ""
    return None


def wheel_travels() -> bool:
    """True where the frontend builds a wheel to distribute, not to install here."""
    if os.environ.get("CIBUILDWHEEL") == "1":
        return True
    for argv in _ancestors():
        v = _verb(argv)
        if v is not None:
            return v[1] in ("wheel", "build")
    return False
