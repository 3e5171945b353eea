"""`riada schema`: every key of the case file with its type, default and meaning,
generated from the schema models, so the documentation cannot drift from the code."""

from __future__ import annotations

import typing

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from .schema import Case


def _type_name(ann) -> str:
    s = str(ann).replace("typing.", "").replace("<class '", "").replace("'>", "")
    return s.replace("riada.case.schema.", "").replace("riada.params.", "")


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
            default = "(table)" if sub else repr(f.default_factory())
        else:
            default = "derived" if f.default is None and not sub else repr(f.default) if f.default is not PydanticUndefined else ""
        if sub:
            is_list = typing.get_origin(f.annotation) is list
            rows.append((key, "array of tables" if is_list else "table", default, f.description or ""))
            for m in sub:
                kind = m.model_fields.get("kind")
                tag = f" (kind = {typing.get_args(kind.annotation)[0]!r})" if kind is not None else ""
                if tag:
                    rows.append((f"{key}[]{tag}", m.__name__, "", (m.__doc__ or "").strip().splitlines()[0]))
                rows += describe(m, f"{key}{'[].' if is_list else '.'}")
        else:
            rows.append((key, _type_name(f.annotation), default, f.description or ""))
    return rows


def schema_markdown() -> str:
    lines = ["| key | type | default | meaning |", "|---|---|---|---|"]
    for k, t, d, m in describe():
        cells = [f"`{k}`", t, d, m]
        lines.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    return "\n".join(lines)
