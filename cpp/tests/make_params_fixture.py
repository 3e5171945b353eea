"""Write cpp/tests/data/paper_model_params.txt: the engine's parameters of the paper
model (riada preset + alpha_vor + U_corr energy kind, C_E 0.298) for the Lobovsky
H30/H60 3D dam breaks, one `name value` line per SolverParams field, as
PhysicsParams.engine_values gives them. The C++ device check (cpp/tests/cuda_check.cu)
reads it, so its parameters come from the schema, not from a second copy of the
defaults. `python cpp/tests/make_params_fixture.py` rewrites it;
tests/unit/test_params_fixture.py fails when it is out of date."""

from __future__ import annotations

from pathlib import Path

OUT = Path(__file__).parent / "data" / "paper_model_params.txt"


def text(dp: float = 0.02, cs_min: float = 7.0) -> str:
    from riada import _core
    from riada.params import PhysicsParams

    p = PhysicsParams(dp=dp, cs_min=cs_min, viscosity="alpha_vor", correction={"kind": "energy", "coef": 0.298})
    values = p.engine_values(3)
    lines = ["# written by cpp/tests/make_params_fixture.py from riada.params; do not edit"]
    for name in _core.SolverParams.physics_fields:
        v = values[name]
        if isinstance(v, bool):
            v = int(v)
        elif isinstance(v, (list, tuple)):
            v = " ".join(repr(float(x)) for x in v)
        elif isinstance(v, float):
            v = repr(v)
        lines.append(f"{name} {v}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    OUT.write_text(text())
    print(f"wrote {OUT}")
