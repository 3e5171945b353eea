"""`riada schema` prints types, units and ranges as the docs would write them, not
Python's reprs of the schema models (riada/case/describe.py)."""

import re
import subprocess
import sys

import pytest

from riada.case.describe import describe, schema_markdown

# what a Python repr of a pydantic annotation or default looks like
REPRS = re.compile(r"Annotated|FieldInfo|NoneType|Optional|Union|typing|metadata|<class|PydanticUndefined"
                   r"|\b(Literal|list|tuple|dict)\[|\b(Ge|Gt|Le|Lt)\(|\briada\.|\b(True|False|None)\b")
MODEL_NAME = re.compile(r"\b[A-Z][a-z]+[A-Z][A-Za-z]*\b")  # CorrectionParams, FluidBox, ...
ROWS = describe()


@pytest.mark.parametrize("key, type_, default", [(k, t, d) for k, t, d, _ in ROWS], ids=[r[0] for r in ROWS])
def test_every_row_is_free_of_python_reprs(key, type_, default):
    for cell in (type_, default):
        assert not REPRS.search(cell), f"{key}: {cell!r}"
        assert not MODEL_NAME.search(cell), f"{key}: {cell!r}"
    assert type_, f"{key} has no type"


def test_types_units_and_ranges_read_as_the_docs_write_them():
    rows = {k: (t, d) for k, t, d, _ in ROWS}
    assert rows["physics.dp"] == ("number > 0 (m)", "required")
    assert rows["fluid[].lo"][0] == "a list of numbers (m), each within ±100 km"
    assert rows["output.gauges[].z_range"][0] == "2 numbers (m), each within ±100 km"
    assert rows["physics.kernel"] == ("one of 'wendland_c2', 'cubic_spline'", '"wendland_c2"')
    assert rows["physics.cs_keep_pressure"] == ("true or false", "false")
    assert rows["run.threads"][0] == "integer from 1 to 1024"
    assert rows["physics.gravity"][1] == "[0, 0, -9.81]"
    assert rows["run.backend"][0] == "one of 'cpu', 'cuda'"


def test_the_command_prints_the_table():
    r = subprocess.run([sys.executable, "-m", "riada.cli", "schema"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == schema_markdown().strip()
    assert "| `physics.dp` | number > 0 (m) | required |" in r.stdout
