"""Reading a case file: TOML -> validated `Case`, with errors a user can act on.

Every problem is reported as a `CaseError` naming the file, the key and what is wrong
(an unknown key gets a did-you-mean), all problems of a file at once, never a Python
traceback. `--set key=value` overrides are applied to the raw TOML before validation,
so they are checked exactly like the file.
"""

from __future__ import annotations

import difflib
import tomllib
import typing
from pathlib import Path

from pydantic import BaseModel, ValidationError

from .schema import Case


class CaseError(ValueError):
    """A case file (or an override) that cannot be run; the message says where and why."""


_TAGS = {"box", "tank", "stl"}  # discriminator tags pydantic puts in the location of a union member


def _loc_str(loc) -> str:
    out = ""
    prev = None
    for part in loc:
        if isinstance(prev, int) and part in _TAGS:
            prev = part
            continue
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
        prev = part
    return out


def _model_at(loc) -> type[BaseModel] | None:
    """The schema model that holds the last key of `loc` (for did-you-mean)."""
    model: typing.Any = Case
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        if isinstance(model, list):  # a union: this part is the discriminator tag
            model = next((m for m in model if part in typing.get_args(m.model_fields["kind"].annotation)), None)
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return None
        if part in model.model_fields:
            ann = model.model_fields[part].annotation
            # unwrap list[X], X | None, Annotated[Union[...]]
            while True:
                origin = typing.get_origin(ann)
                if origin in (list, typing.Union) or str(origin) == "<class 'types.UnionType'>":
                    args = [a for a in typing.get_args(ann) if a is not type(None)]
                    if origin is list or len(args) == 1:
                        ann = args[0]
                        continue
                    model = args  # a union: the next loc part is the discriminator tag
                    break
                if origin is typing.Annotated:
                    ann = typing.get_args(ann)[0]
                    continue
                model = ann
                break
        else:
            return None
    if isinstance(model, type) and issubclass(model, BaseModel):
        return model
    return None


def _describe(err: dict) -> str:
    loc = tuple(err["loc"])
    where = _loc_str(loc) or "(top level)"
    kind = err["type"]
    if kind == "extra_forbidden":
        model = _model_at(loc)
        known = list(model.model_fields) if model else []
        close = difflib.get_close_matches(str(loc[-1]), known, n=1, cutoff=0.6)
        hint = f"; did you mean '{close[0]}'?" if close else (f"; known keys: {', '.join(known)}" if known else "")
        return f"{where}: unknown key{hint}"
    if kind == "missing":
        return f"{where}: required key is missing"
    msg = err["msg"]
    inp = err.get("input")
    if kind in ("float_parsing", "int_parsing", "float_type", "int_type") and isinstance(inp, str):
        return (f"{where}: expected a plain number in SI units, got {inp!r} "
                f"(write e.g. 0.02 for 2 cm: units are not parsed)")
    if kind == "union_tag_invalid":
        return f"{where}: {msg}"
    if kind == "value_error":
        msg = msg.removeprefix("Value error, ")
    return f"{where}: {msg}" + (f" (got {inp!r})" if kind not in ("value_error", "model_type") and not isinstance(inp, dict) and inp is not None else "")


def _parse_value(text: str):
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word: a string


def apply_overrides(raw: dict, overrides: list[str] | None, source: str = "--set") -> dict:
    """Apply `key.sub=value` overrides (value in TOML syntax; bare words are strings)."""
    for item in overrides or []:
        if "=" not in item:
            raise CaseError(f"{source} {item!r}: expected key=value, e.g. physics.alpha=0.02")
        key, text = item.split("=", 1)
        parts = [int(p) if p.isdigit() else p for p in key.strip().split(".")]
        node = raw
        for i, part in enumerate(parts[:-1]):
            try:
                node = node[part] if isinstance(part, int) else node.setdefault(part, {})
            except (IndexError, KeyError, TypeError, AttributeError):
                raise CaseError(f"{source} {item!r}: {'.'.join(map(str, parts[: i + 1]))} does not exist") from None
        if isinstance(parts[-1], int) and not (isinstance(node, list) and parts[-1] < len(node)):
            raise CaseError(f"{source} {item!r}: index {parts[-1]} does not exist")
        node[parts[-1]] = _parse_value(text.strip())
    return raw


def validate_case(raw: dict, source: str = "<case>") -> Case:
    try:
        return Case.model_validate(raw)
    except ValidationError as e:
        problems = [_describe(err) for err in e.errors()]
        n = len(problems)
        raise CaseError(f"{source}: {n} problem{'s' if n > 1 else ''} in the case: " + "; ".join(problems)) from None


def read_toml(path: str | Path) -> dict:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(f"{path}: no such case file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise CaseError(f"{path}: cannot read the case file ({e})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: not valid TOML: {e}") from None


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read and validate a case file; `overrides` are ``key=value`` strings."""
    raw = apply_overrides(read_toml(path), overrides)
    case = validate_case(raw, str(path))
    case._base_dir = Path(path).resolve().parent  # STL paths are relative to the case file
    case._source = str(path)
    return case
