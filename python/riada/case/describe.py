"""`riada schema`: every key of the case file with its type, default and meaning,
generated from the schema models, so the documentation cannot drift from the code."""

from __future__ import annotations

import re
import types
import typing

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from .schema import Case


# the units the descriptions name in parentheses, e.g. "initial particle spacing (m)"
_UNIT = re.compile(r"\((m|s|m/s|m/s\^2|Pa|N|J|kg/m\^3|1/s|kg|m\^2/s\^2|m\^2/s)\)")
_PY_TYPES = {float: "number", int: "integer", bool: "true or false", str: "text"}


def _number(v: float, unit: str) -> str:
    return f"{v / 1000:g} km" if unit == "m" and abs(v) >= 1000 else f"{v:g}"


def _bounds(metadata, unit: str) -> str:
    """The range pydantic's constraints (Gt, Ge, Lt, Le) put on a value, in words."""
    lo = hi = None
    for c in metadata:
        for c in getattr(c, "metadata", [c]):  # a FieldInfo inside Annotated holds its constraints
            for name, side in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
                v = getattr(c, name, None)
                if v is not None:
                    lo, hi = ((side, v), hi) if side[0] == ">" else (lo, (side, v))
    if lo and hi:
        if lo[0] == ">=" and hi[0] == "<=" and lo[1] == -hi[1]:
            return f"within ±{_number(hi[1], unit)}"
        if lo[0] == ">=" and hi[0] == "<=":
            return f"from {_number(lo[1], unit)} to {_number(hi[1], unit)}"
        return f"{lo[0]} {_number(lo[1], unit)} and {hi[0]} {_number(hi[1], unit)}"
    if lo or hi:
        side, v = lo or hi
        return f"{side} {_number(v, unit)}"
    return ""


def _words(ann, metadata=(), unit: str = "") -> str:
    """A type as the docs would write it: "number > 0 (m)", "one of 'a', 'b'",
    "a list of numbers (m), each within ±100 km"."""
    origin, args = typing.get_origin(ann), typing.get_args(ann)
    if origin is typing.Annotated:
        return _words(args[0], [*metadata, *ann.__metadata__], unit)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_words(a, metadata, unit) for a in args if a is not type(None))
    if origin is typing.Literal:
        return ("one of " if len(args) > 1 else "") + ", ".join(
            f"'{a}'" if isinstance(a, str) else str(a).lower() if isinstance(a, bool) else str(a) for a in args)
    if origin in (list, tuple):
        items = args[:1] if origin is list or (len(args) == 2 and args[1] is Ellipsis) else args
        if len(set(map(str, items))) > 1:
            return f"{len(items)} values: " + "; ".join(_words(a, (), unit) for a in items)
        count = "a list of" if len(items) == 1 and (origin is list or args[-1] is Ellipsis) else str(len(items))
        item = items[0] if items else float
        base = typing.get_args(item)[0] if typing.get_origin(item) is typing.Annotated else item
        cons = _bounds(item.__metadata__ if typing.get_origin(item) is typing.Annotated else (), unit)
        noun = {float: "numbers", int: "integers", bool: "true/false values", str: "texts"}.get(base, "values")
        return f"{count} {noun}" + (f" ({unit})" if unit else "") + (f", each {cons}" if cons else "")
    if ann in _PY_TYPES:
        cons = _bounds(metadata, unit) if ann in (float, int) else ""
        return _PY_TYPES[ann] + (f" {cons}" if cons else "") + (f" ({unit})" if unit else "")
    return getattr(ann, "__name__", str(ann))


def _type_words(f) -> str:
    unit = m.group(1) if (m := _UNIT.search(f.description or "")) else ""
    return _words(f.annotation, f.metadata, unit)


def _default_words(v) -> str:
    """A default as a case file would write it (TOML)."""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_default_words(x) for x in v) + "]"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _models_in(ann) -> list[type[BaseModel]]:
    out = []
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [ann]
    for a in typing.get_args(ann):
        out += _models_in(a)
    return out


def describe(model: type[BaseModel] = Case, prefix: str = "") -> list[tuple[str, str, str, str]]:
    """(key, type, default, description) rows, nested tables expanded."""
    rows = []
    for name, f in model.model_fields.items():
        key = f"{prefix}{name}"
        sub = _models_in(f.annotation)
        if f.is_required():
            default = "required"
        elif f.default_factory is not None:
            default = "(table)" if sub else _default_words(f.default_factory())
        else:
            default = "derived" if f.default is None and not sub else _default_words(f.default) if f.default is not PydanticUndefined else ""
        if sub:
            is_list = typing.get_origin(f.annotation) is list
            rows.append((key, "array of tables" if is_list else "table", default, f.description or ""))
            for m in sub:
                kind = m.model_fields.get("kind")
                if kind is not None and len(sub) > 1:  # one of several kinds of table: say which
                    tag = f" (kind = {typing.get_args(kind.annotation)[0]!r})"
                    rows.append((f"{key}[]{tag}" if is_list else f"{key}{tag}", "table", "",
                                 (m.__doc__ or "").strip().splitlines()[0]))
                rows += describe(m, f"{key}{'[].' if is_list else '.'}")
        else:
            rows.append((key, _type_words(f), default, f.description or ""))
    return rows


def schema_markdown() -> str:
    lines = ["| key | type | default | meaning |", "|---|---|---|---|"]
    for k, t, d, m in describe():
        cells = [f"`{k}`", t, d, m]
        lines.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    return "\n".join(lines)
