"""The small CLI commands: info, schema, check on a valid case."""

import subprocess
import sys
from pathlib import Path

CASES = Path(__file__).resolve().parents[2] / "cases"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "riada.cli", *map(str, args)], capture_output=True, text=True)


def test_info():
    r = cli("info")
    assert r.returncode == 0 and "riada" in r.stdout and "float" in r.stdout and "openmp" in r.stdout


def test_schema_lists_every_section_with_defaults():
    r = cli("schema")
    assert r.returncode == 0
    for key in ("`schema_version`", "`physics.dp`", "`physics.alpha`", "`walls[].open_top`", "`fluid[].velocity`",
                "`run.t_end`", "`output.interval`", "`output.checkpoint_interval`", "`domain.lo`"):
        assert key in r.stdout, key
    assert "| `physics.alpha` | float | 0.01 |" in r.stdout


def test_check_reports_counts():
    r = cli("check", CASES / "lobovsky_h30_dp0.02.toml")
    assert r.returncode == 0 and "3150" in r.stdout and "23857" in r.stdout
