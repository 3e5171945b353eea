"""The README's Python examples run as written (issue 21: a README that raises
AttributeError after `import riada` teaches nothing). Each ```python block of README.md
and docs/user/*.md is executed in a fresh interpreter, in a scratch folder that holds
the repository's cases/ (the examples use paths relative to the repository root).
Blocks that are fragments (a TOML table, a shell line) are not Python and are left out
by their fence's language."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs" / "user").glob("*.md"))]


def python_blocks():
    for doc in DOCS:
        text = doc.read_text(encoding="utf-8")
        for k, m in enumerate(re.finditer(r"^```python\n(.*?)^```", text, flags=re.S | re.M)):
            line = text[: m.start()].count("\n") + 1
            yield pytest.param(m.group(1), id=f"{doc.relative_to(ROOT)}:{line}")


BLOCKS = list(python_blocks())


def test_the_docs_have_python_examples():
    assert len(BLOCKS) >= 3


@pytest.mark.slow
@pytest.mark.parametrize("code", BLOCKS)
def test_a_python_example_runs(code, tmp_path):
    (tmp_path / "cases").symlink_to(ROOT / "cases", target_is_directory=True)
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"the example failed:\n{code}\n--- stderr:\n{r.stderr[-3000:]}"


def test_riada_post_comes_with_import_riada():
    r = subprocess.run([sys.executable, "-c", "import riada; print(riada.post.run_impacts.__name__)"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and "run_impacts" in r.stdout, r.stderr
