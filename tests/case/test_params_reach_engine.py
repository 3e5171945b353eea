"""Each parameter is declared once: the schema (riada.params) holds its name, default,
range and description, and the engine's SolverParams carries the same names
(cpp/include/riada/solver/params.hpp, one X-macro list, no defaults of its own)."""

import typing

import pytest

from riada import _core
from riada.params import ENGINE_EXCLUDED, AlphaVorParams, CorrectionParams, PhysicsParams

NESTED = {"alpha_vor": AlphaVorParams, "correction": CorrectionParams}


def schema_keys() -> set[str]:
    keys = set()
    for name in PhysicsParams.model_fields:
        if name in NESTED:
            keys |= {f"{name}_{k}" for k in NESTED[name].model_fields}
        elif name not in ENGINE_EXCLUDED:
            keys.add(name)
    return keys


def test_every_physics_key_is_an_engine_field_and_back():
    engine = set(_core.SolverParams.physics_fields)
    assert schema_keys() - engine == set(), "schema keys the engine does not have"
    assert engine - schema_keys() == set(), "engine fields with no schema key"


def options(model, name) -> tuple[str, ...]:
    ann = model.model_fields[name].annotation
    for t in (ann, *typing.get_args(ann)):
        if typing.get_origin(t) is typing.Literal:
            return typing.get_args(t)
    return ()


def test_every_value_reaches_the_engine_under_its_own_name():
    # a value off its default for every scalar key, each different
    base = PhysicsParams(dp=0.02, cs_min=7.0)
    changes, k = {}, 0
    for name, f in PhysicsParams.model_fields.items():
        if name in NESTED or name in ENGINE_EXCLUDED or options(PhysicsParams, name) or name == "gravity":
            continue
        k += 1
        d = getattr(base, name)
        changes[name] = (not d) if isinstance(d, bool) else (d + 1 if isinstance(d, int) else
                                                            (d or 0.01) * (1 + 0.01 * k))
    changes["h_factor"] = 1.31
    changes["lj_r0"] = 0.019
    changes["lj_p1"] = 5
    changes["xsph_eps"] = 0.4
    changes["shifting_max"] = 0.2
    changes["kernel_correction_lo"], changes["kernel_correction_hi"] = 0.71, 0.93  # both in [0, 1], lo < hi
    changes["tensile_eps"] = 0.3
    changes["dummy_p_min"] = -1234.5  # at most 0 (a positive floor is refused: a wall that pushes)
    changes["viscosity"] = "alpha_vor"
    changes["density_filter"] = "delta_sph_fourtakas2019"
    changes["alpha_vor"] = {"c_min": 0.021, "c_max": 0.031, "exponent": -1.6, "alpha_low": 0.002, "slope": 2.5}
    changes["correction"] = {"kind": "energy", "coef": 0.3, "v_floor": 2e-6}
    p = PhysicsParams(**{**base.model_dump(), **changes})
    core = p.to_core(3, (0, 0, 0), (1, 1, 1))
    values = p.engine_values(3)
    for name in _core.SolverParams.physics_fields:
        got = getattr(core, name)
        want = values[name]
        if isinstance(want, str):
            assert got.name == want, name
        elif name == "gravity":
            assert list(got) == list(want)
        else:
            assert got == pytest.approx(want, rel=0, abs=0), name
    assert core.alpha_vor_c_min == 0.021 and core.correction_v_floor == 2e-6 and core.h == p.h


@pytest.mark.parametrize("model,name", [(PhysicsParams, n) for n in PhysicsParams.model_fields if options(PhysicsParams, n)]
                         + [(CorrectionParams, "kind")])
def test_every_option_has_a_cpp_counterpart(model, name):
    opts = options(model, name)
    assert opts
    if name == "kernel":
        for backend in _core.backends:
            for dim in (2, 3):
                for k in opts:
                    assert hasattr(getattr(_core, backend), f"Solver{dim}D_{k}"), (backend, dim, k)
        return
    field = "correction_kind" if model is CorrectionParams else name
    enum = type(getattr(_core.SolverParams(), field))
    assert {m.name for m in enum} == set(opts), field
