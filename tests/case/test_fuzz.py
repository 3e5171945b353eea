"""The case-file fuzzer (tests/case/fuzz_cases.py) in a child process under a 3 GiB
address-space limit: every mutated case is accepted or refused with a CaseError that
names a key; a traceback, a crash or a memory blow-up fails. In the suite a bounded
run (RIADA_FUZZ_EXAMPLES, default 1500: about 15 s) of the same examples every time, so
that CI's gate is deterministic; `-m fuzz` runs 3000 new ones each time (what it finds
becomes a test in test_bad_input.py, as the denormal cs_min of session 14 did)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

FUZZER = Path(__file__).with_name("fuzz_cases.py")


def _fuzz(examples: int, timeout: float, fixed: bool) -> None:
    p = subprocess.run([sys.executable, str(FUZZER), str(examples), "3", *(["--fixed"] if fixed else [])],
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, f"exit {p.returncode}\n{p.stdout[-6000:]}\n{p.stderr[-6000:]}"
    assert f"fuzz: {examples} examples" in p.stdout


def test_fuzzed_cases_are_accepted_or_refused_with_a_key():
    _fuzz(int(os.environ.get("RIADA_FUZZ_EXAMPLES", "1500")), timeout=600, fixed=True)


@pytest.mark.fuzz
def test_fuzzed_cases_long():
    _fuzz(3000, timeout=3600, fixed=False)
