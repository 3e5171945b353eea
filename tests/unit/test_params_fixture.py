"""The parameter file the C++ device check reads (cpp/tests/data/paper_model_params.txt)
is what the schema gives today."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_params_fixture_is_up_to_date():
    spec = importlib.util.spec_from_file_location("make_params_fixture", ROOT / "cpp/tests/make_params_fixture.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.OUT.read_text() == mod.text(), "run: python cpp/tests/make_params_fixture.py"
