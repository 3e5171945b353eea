"""The build backend (build_support/) tells a wheel to install here from one to
distribute by the frontend's command line, and the installed build is what it says."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from riada import _core, _cpu

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("riada_frontend", ROOT / "build_support" / "riada_frontend.py")
frontend = importlib.util.module_from_spec(spec)
spec.loader.exec_module(frontend)


@pytest.mark.parametrize("argv, verb", [
    (["/venv/bin/python", "/venv/bin/pip", "install", "."], ("pip", "install")),
    (["/venv/bin/pip", "install", "-q", ".[test]"], ("pip", "install")),
    (["python3", "-m", "pip", "wheel", ".", "--no-deps", "-w", "dist"], ("pip", "wheel")),
    (["/usr/bin/pip3.11", "-v", "wheel", "."], ("pip", "wheel")),
    (["python", "-m", "build", "--wheel"], ("build", "build")),
    (["/venv/bin/pyproject-build"], ("build", "build")),
    (["/home/u/.cargo/bin/uv", "pip", "install", "."], ("uv", "install")),
    (["uv", "build"], ("uv", "build")),
    (["/venv/bin/python", "/tmp/_in_process.py", "build_wheel", "/tmp/x"], None),
    (["bash", "-c", "make"], None),
])
def test_the_frontend_verb_is_read_off_its_command_line(argv, verb):
    assert frontend._verb(argv) == verb


def test_this_process_is_not_taken_for_a_wheel_builder():
    # pytest's ancestors run no pip, uv or build: the local build
    assert frontend.wheel_travels() is False


def test_a_child_of_pip_wheel_is_a_wheel_that_travels(tmp_path):
    """A process whose parent's command line is `pip wheel` (a fake pip: a Python
    script named pip that runs the check in a child, as pip runs the backend's hooks)."""
    fake = tmp_path / "pip"
    fake.write_text("import subprocess, sys\n"
                    f"sys.exit(subprocess.call([sys.executable, '-c', {CHECK!r}]))\n")
    for verb, want in (("wheel", "True"), ("install", "False")):
        r = subprocess.run([sys.executable, str(fake), verb, "."], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert r.stdout.strip() == want, (verb, r.stdout)


CHECK = (f"import importlib.util as u; s = u.spec_from_file_location('f', {str(ROOT / 'build_support' / 'riada_frontend.py')!r}); "
         "m = u.module_from_spec(s); s.loader.exec_module(m); print(m.wheel_travels())")


def test_the_build_holds_what_its_kind_says():
    built = set(_core.flavors_built)
    if _core.build_kind == "local":
        best = next(f for f in ("avx512", "avx2", "generic") if _cpu.runs(f))
        assert built == {best, "generic"}
    elif _core.build_kind == "portable":
        assert {"generic", "avx2", "avx512"} <= built
    elif _core.build_kind == "native":
        assert built == {"native"}
    else:
        assert _core.build_kind in ("generic", "custom")
    if "cuda" not in _core.backends:
        assert _core.cuda_unavailable().startswith("this build has no CUDA backend: ")
