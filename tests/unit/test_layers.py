"""The layers of DESIGN.md hold in the source, not only on paper:
* the Python package has no import circle (module-level and lazy imports alike;
  imports under `if TYPE_CHECKING:` are for annotations and do not run);
* the shared C++ layers (physics, particles, neighbours, interactions, integrators)
  include no backend, solver or CPU-only header and no intrinsics or OpenMP, so the
  CUDA backend can compile them as they are;
* no engine source file is over about 400 lines (one job per file)."""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "python" / "riada"
INC = ROOT / "cpp" / "include" / "riada"
SHARED = ("physics", "particles", "neighbors", "interactions", "integrators")


def module_name(path: Path) -> str:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def imports(path: Path) -> set[str]:
    """Modules of the package that `path` imports, wherever in the file."""
    me = module_name(path)
    pkg = me if path.name == "__init__.py" else me.rpartition(".")[0]
    found = set()

    def visit(node):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and is_type_checking(child):
                for sub in child.orelse:
                    visit(sub)
                continue
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    base = pkg.split(".")
                    base = base[: len(base) - (child.level - 1)]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                if target.startswith("riada"):
                    found.add(target)
                    for alias in child.names:  # `from . import geometry` imports a module
                        found.add(f"{target}.{alias.name}")
            elif isinstance(child, ast.Import):
                found.update(a.name for a in child.names if a.name.startswith("riada"))
            visit(child)

    visit(ast.parse(path.read_text()))
    return found


def graph() -> dict[str, set[str]]:
    files = {module_name(p): p for p in PKG.rglob("*.py")}
    g = {}
    for name, path in files.items():
        edges = set()
        for target in imports(path):
            # importing a.b.c runs a.b first; the root package `riada` is where every
            # import starts, not an arrow of one module to another
            parts = target.split(".")
            for k in range(2, len(parts) + 1):
                t = ".".join(parts[:k])
                if t in files and t != name and not name.startswith(t + "."):  # not its own package
                    edges.add(t)
        g[name] = edges
    return g


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    found, state, stack = [], {}, []

    def dfs(u):
        state[u] = 1
        stack.append(u)
        for v in sorted(g[u]):
            if state.get(v) == 1:
                found.append(stack[stack.index(v):] + [v])
            elif v not in state:
                dfs(v)
        stack.pop()
        state[u] = 2

    for u in sorted(g):
        if u not in state:
            dfs(u)
    return found


def test_graph_sees_real_imports():
    g = graph()
    assert "riada.geometry" in g["riada.case.build"]
    assert "riada.case" in g["riada.run"]
    assert "riada.run" in g["riada.simulation"]  # a lazy import, inside Simulation.run


def test_python_package_has_no_import_circle():
    found = cycles(graph())
    assert not found, "import circles: " + "; ".join(" -> ".join(c) for c in found)


def test_cycle_finder_finds_a_circle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]


INCLUDE = re.compile(r'#include\s+[<"]([^>"]+)[>"]')
FORBIDDEN = ("riada/backend/", "riada/solver", "immintrin.h", "omp.h", "x86intrin.h", "arm_neon.h")


def test_shared_headers_include_no_cpu_only_code():
    bad = []
    for d in SHARED:
        for p in (INC / d).rglob("*.hpp"):
            text = p.read_text()
            for inc in INCLUDE.findall(text):
                if inc.startswith(FORBIDDEN):
                    bad.append(f"{p.relative_to(ROOT)} includes {inc}")
            if "#pragma omp" in text or "_mm512_" in text or "_mm256_" in text:
                bad.append(f"{p.relative_to(ROOT)} holds OpenMP pragmas or intrinsics")
    assert not bad, bad


def test_engine_files_stay_small():
    files = list((ROOT / "cpp").rglob("*.hpp")) + list((ROOT / "cpp").rglob("*.cpp"))
    assert files
    long = {str(p.relative_to(ROOT)): n for p in files if (n := len(p.read_text().splitlines())) > 450}
    assert not long, long
