"""The case-file fuzzer (issue 21), run by tests/case/test_fuzz.py in a child process
whose address space is limited (RLIMIT_AS), so that a memory blow-up fails the test
instead of taking the machine.

Hypothesis mutates a valid case (the 2D dam break at dp 0.05 m): it sets keys to
values of any TOML type (huge, tiny, non-finite, of the wrong shape, nested deep),
deletes keys, adds unknown ones, and gives raw `--set` overrides. Every case must be
either accepted (loaded, estimated, built and put into the engine) or refused with a
CaseError whose message names a case key. Anything else (another exception, a crash,
MemoryError) is a failure, and hypothesis prints the smallest case that makes it.

    python tests/case/fuzz_cases.py EXAMPLES [ADDRESS_SPACE_GIB]
"""

from __future__ import annotations

import copy
import re
import resource
import sys
import tempfile
import tomllib
from pathlib import Path

CASE = Path(__file__).resolve().parents[2] / "cases" / "dam_break_2d.toml"


def _key_names() -> set[str]:
    """Every key a case file can have, at any depth (the schema's field names)."""
    from pydantic import BaseModel

    from riada.case.schema import Case

    names, todo, seen = set(), [Case], set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        for name, f in m.model_fields.items():
            names.add(f.alias or name)
            for t in _types_in(f.annotation):
                if isinstance(t, type) and issubclass(t, BaseModel):
                    todo.append(t)
    return names


def _types_in(annotation):
    import typing

    args = typing.get_args(annotation)
    if not args:
        return [annotation]
    out = []
    for a in args:
        out += _types_in(a)
    return out


def _paths(d, prefix=()):
    """Every key path of a nested dict/list (lists by index)."""
    if isinstance(d, dict):
        for k, v in d.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


def main(examples: int, gib: float, fixed: bool = False) -> None:
    """`fixed`: the same examples every time (hypothesis' derandomize), so that the
    suite's gate does not fail on whichever new input one CI run happens to draw; the
    long run (`-m fuzz`) draws new ones each time."""
    lim = int(gib * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (lim, lim))

    import tomli_w
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    import riada
    from riada.case import CaseError, build_particles, load_case
    from riada.case.estimate import estimate

    base = tomllib.loads(CASE.read_text())
    base["physics"]["dp"] = 0.05
    base.setdefault("run", {})["threads"] = 1
    names = _key_names()
    paths = sorted(set(_paths(base)), key=str) + [
        ("physics", "alpha"), ("physics", "correction", "kind"), ("physics", "correction", "coef"),
        ("physics", "boundary"), ("physics", "viscosity"), ("physics", "h_factor"), ("run", "max_particles"),
        ("run", "backend"), ("run", "settle"), ("walls", 0, "open_top"), ("walls", 0, "spacing"), ("dim",),
        ("output", "probes"), ("fluid", 0, "velocity"), ("fluid", 1), ("walls", 1), ("no_such_key",)]

    scalars = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True), st.floats(-2.0, 2.0),
        st.sampled_from([0.0, -0.0, 1e-300, 1e-12, 1e300, 5e-324, -1.0, 0.6, 1.6, 1e5, 1e6]),
        st.integers(-2**70, 2**70), st.booleans(), st.text(max_size=12),
        st.sampled_from(["tank", "box", "stl", "cuda", "dummy_adami2012", "alpha_vor", "energy", "../x", ""]))
    values = st.recursive(scalars, lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(["lo", "hi", "kind", "x", "at", "name"]),
                                                     inner, max_size=3)), max_leaves=12)
    deep = st.integers(1, 60).map(lambda n: _nest(n))
    op = st.one_of(
        st.tuples(st.just("set"), st.sampled_from(paths), st.one_of(values, deep)),
        st.tuples(st.just("del"), st.sampled_from(paths), st.none()),
        st.tuples(st.just("override"), st.sampled_from(paths), st.one_of(values, st.text(max_size=30))))

    seen = {"accepted": 0, "refused": 0, "not TOML": 0}

    def accept_or_refuse(case_dict, overrides, keys, folder):
        path = Path(folder) / "case.toml"
        try:
            path.write_text(tomli_w.dumps(case_dict))
        except (TypeError, ValueError):  # not TOML-writable (a None inside): not a case file
            seen["not TOML"] += 1
            return
        try:
            case = load_case(path, overrides)
            estimate(case)
            build_particles(case)
            riada.Simulation.from_case(case, threads=1)
            seen["accepted"] += 1
        except CaseError as e:
            seen["refused"] += 1
            msg = str(e)
            touched = {str(k[-1]) for k in keys} | {o.split("=", 1)[0].strip() for o in overrides}
            assert names_a_key(msg, names | touched), \
                f"a refusal that names no key: {msg!r}"
            assert len(msg) < 4000, f"a refusal too long to read ({len(msg)} characters)"

    @settings(max_examples=examples, deadline=None, database=None, derandomize=fixed,
              suppress_health_check=list(HealthCheck))
    @given(st.lists(op, min_size=1, max_size=4))
    def fuzz(ops):
        d, overrides = copy.deepcopy(base), []
        for kind, key, value in ops:
            if kind == "set":
                _set(d, key, value)
            elif kind == "del":
                _del(d, key)
            else:
                text = value if isinstance(value, str) and not value.startswith("'") else _toml_value(value)
                if text is not None:
                    overrides.append(".".join(map(str, key)) + "=" + text)
        with tempfile.TemporaryDirectory() as folder:
            accept_or_refuse(d, overrides, [k for _, k, _ in ops], folder)

    fuzz()
    print(f"fuzz: {examples} examples, each accepted or refused with a key named, under {gib:g} GiB "
          f"(cases tried, shrinking included: {seen})")


def names_a_key(msg: str, names: set[str]) -> bool:
    """True when `msg` names a key: a key path from one of `names` (the schema's keys
    and the ones the mutation touched: `physics.beta`, `fluid[0].lo[1]`,
    `physics.no_such_key`), or one of them followed by a colon (`fluid: required key is
    missing`). A key name used as a word ("at", "name") does not count."""
    for m in re.finditer(r"[A-Za-z_]\w*(?:\[\d+\]|\.\w+)*", msg):
        token = m.group(0)
        parts = [p for p in re.split(r"[.\[\]]+", token) if p and not p.isdigit()]
        if parts and parts[0] in names and (len(parts) > 1 or "[" in token
                                             or msg[m.end():m.end() + 1] == ":"):
            return True
    return False


def _nest(n: int):
    v = 1.0
    for i in range(n):
        v = [v] if i % 2 else {"x": v}
    return v


def _toml_value(v) -> str | None:
    import tomli_w

    try:
        return tomli_w.dumps({"v": v})[4:].strip()
    except (TypeError, ValueError):
        return None


def _walk(d, key):
    for k in key[:-1]:
        if isinstance(d, dict) and k in d:
            d = d[k]
        elif isinstance(d, list) and isinstance(k, int) and k < len(d):
            d = d[k]
        else:
            return None
    return d


def _set(d, key, value):
    parent = _walk(d, key)
    k = key[-1]
    if isinstance(parent, dict) and isinstance(k, str):
        parent[k] = value
    elif isinstance(parent, list) and isinstance(k, int):
        if k < len(parent):
            parent[k] = value
        elif k == len(parent):
            parent.append(value)


def _del(d, key):
    parent = _walk(d, key)
    k = key[-1]
    if isinstance(parent, dict) and k in parent:
        del parent[k]
    elif isinstance(parent, list) and isinstance(k, int) and k < len(parent):
        del parent[k]


if __name__ == "__main__":
    main(int(sys.argv[1]), float(sys.argv[2]) if len(sys.argv) > 2 else 3.0, "--fixed" in sys.argv[3:])
