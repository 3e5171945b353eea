"""The README's and docs/user's shell examples run (issue 21), on small cases: every
line of every ```bash block, in order, in one scratch folder per block (later lines
use the run folders of earlier ones), with the repository's cases/ beside it.

To keep the suite short, each command is shrunk the way a user trying it out would:
`riada run` and the demo get `--t-end 0.02`, `riada calibrate` one run to 0.02 s.
A line is left out only when it cannot run here, and the reason is listed below:
installing and building (what CI's install does), the test suite itself, lines with
placeholders (SWEEP.toml, HOST), and a Dask cluster started by hand. A `--backend cuda`
line must run where a GPU is usable and otherwise exit 2 with the reason."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

import riada

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs" / "user").glob("*.md"))]
NOT_HERE = {  # first words (or a placeholder anywhere) -> why the line is not run
    "pip": "installing is what CI's install step does",
    "cmake": "the C++ build is CI's install step",
    "dask": "a cluster started by hand (background daemons)",
    "SWEEP.toml": "a placeholder for the user's own sweep file",
    "HOST": "a placeholder for the user's own cluster",
}
SHRINK = {"run": ["--t-end", "0.02"], "calibrate": ["--set", "run.t_end=0.02", "--max-runs", "1"]}
CUDA_USABLE = "cuda" in riada._core.backends and not riada._core.cuda_unavailable()


def commands(text: str):
    """(line number, words) of each command in a bash block: continuations joined,
    comments and `&&` chains split."""
    for m in re.finditer(r"^```bash\n(.*?)^```", text, flags=re.S | re.M):
        first = text[: m.start()].count("\n") + 2
        body = m.group(1).replace("\\\n", " ")
        lines = []
        for k, line in enumerate(body.splitlines()):
            for part in _split_and(shlex.split(line, comments=True)):
                lines.append((first + k, part))
        yield first - 1, lines


def _split_and(words: list[str]) -> list[list[str]]:
    out, cur = [], []
    for w in words:
        if w == "&&":
            out.append(cur)
            cur = []
        else:
            cur.append(w)
    return out + [cur] if cur else out


def blocks():
    for doc in DOCS:
        for line, cmds in commands(doc.read_text(encoding="utf-8")):
            yield pytest.param(cmds, id=f"{doc.relative_to(ROOT)}:{line}")


BLOCKS = list(blocks())


def test_the_docs_have_shell_examples():
    assert sum(len(b.values[0]) for b in BLOCKS) >= 10


def why_not_here(words: list[str]) -> str | None:
    if words[0] in NOT_HERE:
        return NOT_HERE[words[0]]
    if words[:3] == ["python", "-m", "pytest"]:
        return "the test suite itself"
    return next((why for w in words for key, why in NOT_HERE.items() if key in w and key[0].isupper()), None)


def shrunk(words: list[str]) -> list[str]:
    if words[0] == "riada":
        return [sys.executable, "-m", "riada.cli", *words[1:], *SHRINK.get(words[1], [])]
    if words[:3] == ["python", "-m", "riada.demo"]:
        return [sys.executable, *words[1:], "--t-end", "0.02"]
    return words


@pytest.mark.slow
@pytest.mark.parametrize("cmds", BLOCKS)
def test_a_shell_example_runs(cmds, tmp_path):
    (tmp_path / "cases").symlink_to(ROOT / "cases", target_is_directory=True)
    ran = 0
    for line, words in cmds:
        if why_not_here(words):
            continue
        if words[0] not in ("riada", "python"):
            pytest.fail(f"line {line}: {' '.join(words)}: a command this test does not know how to run")
        r = subprocess.run(shrunk(words), cwd=tmp_path, capture_output=True, text=True, timeout=600)
        text = r.stdout + r.stderr
        assert "Traceback" not in text, f"line {line}: {' '.join(words)}\n{text[-3000:]}"
        if "--backend" in words and words[words.index("--backend") + 1] == "cuda" and not CUDA_USABLE:
            assert r.returncode == 2 and "cuda" in text.lower(), f"line {line}: {' '.join(words)}\n{text[-3000:]}"
        elif words[:2] == ["riada", "calibrate"]:  # one short run cannot reach 7 impacts: exit 1, "not reached"
            assert r.returncode in (0, 1) and ("calibrated" in text or "not reached" in text), text[-3000:]
        else:
            assert r.returncode == 0, f"line {line}: {' '.join(words)}\n{text[-3000:]}"
        ran += 1
    if not ran:
        pytest.skip("every line of this block is one that cannot run here: " +
                    "; ".join(sorted({why_not_here(w) for _, w in cmds})))
