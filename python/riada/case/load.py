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
        return (f"{where}: expected a plain number in SI units, got {_short(inp)} "
                f"(write e.g. 0.02 for 2 cm: units are not parsed)")
    if kind == "string_pattern_mismatch":
        allowed = err.get("ctx", {}).get("pattern", "").strip("^$+").strip("[]").replace("A-Za-z0-9", "")
        return f"{where}: use only letters, digits and {' '.join(allowed)} (got {_short(inp)})"
    if kind == "union_tag_invalid":
        return f"{where}: {msg}"
    if kind == "value_error":
        msg = msg.removeprefix("Value error, ")
    return f"{where}: {msg}" + (f" (got {_short(inp)})" if kind not in ("value_error", "model_type") and not isinstance(inp, dict) and inp is not None else "")


MAX_DEPTH = 16  # tables and arrays nested deeper than any case needs (the schema's deepest is 4)
MAX_SHOWN = 80  # characters of a bad value quoted in a message


def _short(v) -> str:
    r = repr(v)
    return r if len(r) <= MAX_SHOWN else r[: MAX_SHOWN - 25] + f"... ({len(r)} characters)"


def _depth(v, limit: int) -> tuple[int, str]:
    """Nesting depth of tables and arrays, counted without recursion, up to limit + 1,
    and the key path where the deepest (or first too deep) node sits."""
    deepest, where, todo = 0, "", [(v, 1, "")]
    while todo:
        node, d, path = todo.pop()
        if isinstance(node, (dict, list)):
            if d > deepest:
                deepest, where = d, path
            if d > limit:
                return d, path
            items = node.items() if isinstance(node, dict) else enumerate(node)
            todo.extend((c, d + 1, f"{path}[{k}]" if isinstance(k, int) else (f"{path}.{k}" if path else str(k)))
                        for k, c in items)
    return deepest, where


def _check_depth(raw, source: str) -> None:
    d, where = _depth(raw, MAX_DEPTH)
    if d > MAX_DEPTH:
        raise CaseError(f"{source}: {_short_key(where)}: tables or arrays nested more than {MAX_DEPTH} deep; "
                        "a case needs at most 4")


def _short_key(path: str) -> str:
    """A key path cut to where the nesting stops meaning anything."""
    return path if len(path) <= MAX_SHOWN else path[:MAX_SHOWN] + "..."


def _parse_value(text: str):
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word: a string
    except RecursionError:
        raise CaseError(f"--set value {_short(text)}: nested too deeply") from None


def apply_overrides(raw: dict, overrides: list[str] | None, source: str = "--set") -> dict:
    """Apply `key.sub=value` overrides (value in TOML syntax; bare words are strings)."""
    for item in overrides or []:
        if "=" not in item:
            raise CaseError(f"{source} {item!r}: expected key=value, e.g. physics.alpha=0.02")
        key, text = item.split("=", 1)
        shown = _short(item)
        if not key.strip() or any(not p for p in key.strip().split(".")):
            raise CaseError(f"{source} {shown}: {key.strip()!r} is not a key (write e.g. physics.alpha=0.02)")
        # an index is ASCII digits only (str.isdigit also takes '²', which int() refuses)
        parts = [int(p) if p.isascii() and p.isdigit() else p for p in key.strip().split(".")]
        node = raw
        for i, part in enumerate(parts[:-1]):
            where = ".".join(map(str, parts[: i + 1]))
            if isinstance(part, int) and not (isinstance(node, list) and part < len(node)):
                raise CaseError(f"{source} {shown}: {where}: does not exist")
            if not isinstance(part, int) and not isinstance(node, dict):
                raise CaseError(f"{source} {shown}: {'.'.join(map(str, parts[:i])) or 'the case'} is not a table, "
                                f"so it has no key {part!r}")
            node = node[part] if isinstance(part, int) else node.setdefault(part, {})
        last = parts[-1]
        if isinstance(last, int) and not (isinstance(node, list) and last < len(node)):
            raise CaseError(f"{source} {shown}: {key.strip()}: index {last} does not exist")
        if not isinstance(last, int) and not isinstance(node, dict):
            where = ".".join(map(str, parts[:-1]))
            kind = "a list (give an index, e.g. " + f"{where}.0.{last})" if isinstance(node, list) else "not a table"
            raise CaseError(f"{source} {shown}: {where} is {kind}, so it has no key {last!r}")
        node[last] = _parse_value(text.strip())
    return raw


def validate_case(raw: dict, source: str = "<case>") -> Case:
    _check_depth(raw, source)
    try:
        return Case.model_validate(raw)
    except RecursionError:
        raise CaseError(f"{source}: values nested too deeply to read") from None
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
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: not valid TOML: {e}") from None
    except RecursionError:
        raise CaseError(f"{path}: tables or arrays nested too deeply to read (a case needs at most 4 levels)") from None
    _check_depth(raw, str(path))
    return raw


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read and validate a case file; `overrides` are ``key=value`` strings."""
    raw = apply_overrides(read_toml(path), overrides)
    case = validate_case(raw, str(path))
    case._base_dir = Path(path).resolve().parent  # STL paths are relative to the case file
    case._source = str(path)
    return case
