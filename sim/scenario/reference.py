"""Markdown reference pages generated from spec classes (``scenarios/README.md``)."""

from __future__ import annotations

import dataclasses
import inspect
import types
import typing
from typing import Any, Union

from sim.report import table_lines
from sim.scenario.schema import (
    MISSING,
    discriminator,
    fields_of,
    is_spec,
    items_text,
    range_text,
    show,
    type_name,
)


def _spec_classes(tp: Any) -> tuple[list[type], bool]:
    """Spec classes inside a field type, and whether they come as an array of tables."""
    origin = typing.get_origin(tp)
    if is_spec(tp):
        return [tp], False
    if origin in (Union, types.UnionType):
        found: list[type] = [a for a in typing.get_args(tp) if is_spec(a)]
        if found:
            return found, False
        inner = [_spec_classes(a) for a in typing.get_args(tp) if a is not type(None)]
        return (inner[0] if len(inner) == 1 else ([], False))
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            classes, _ = _spec_classes(args[0])
            return classes, True
    return [], False


def _default(field: dataclasses.Field) -> str:
    if field.default is MISSING and field.default_factory is MISSING:
        return "required"
    value = field.default if field.default is not MISSING else field.default_factory()  # type: ignore[misc,operator]
    if value is None:
        return "absent"
    if dataclasses.is_dataclass(value):
        return "see table"
    if isinstance(value, tuple):
        return "`[" + ", ".join(show(v) for v in value) + "]`" if len(value) <= 8 else f"{len(value)} values"
    return "`" + show(value) + "`"


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _rows(cls: type) -> list[str]:
    rows = []
    for field, tp in fields_of(cls):
        meta = field.metadata
        allowed = range_text(meta)
        lo, hi = meta.get("min_items"), meta.get("max_items")
        if lo is not None or hi is not None:
            count = items_text(lo, hi)
            allowed = f"{allowed}; {count}" if allowed else count
        if meta.get("ref"):
            allowed = f"a {meta['ref'][:-1]} file (path or shipped name)"
        tname = type_name(tp).replace(" \\| ", " | ")
        rows.append([f"`{field.name}`", *map(_cell, (tname, meta.get("unit", ""), _default(field), allowed,
                                                     meta.get("doc", "")))])
    return table_lines(["key", "type", "unit", "default", "allowed", "meaning"], rows)


def _summary(cls: type) -> str:
    doc = inspect.getdoc(cls) or ""
    if doc.startswith(cls.__name__ + "("):  # dataclass's generated signature: no docstring
        return ""
    return doc.split("\n\n")[0].replace("\n", " ")


def _sections(cls: type, where: str, heading: str, out: list[str], depth: int) -> None:
    if depth > 6:  # recursive specs: stop rather than loop
        return
    out += [f"### {heading}", ""]
    summary = _summary(cls)
    if summary:
        out += [summary, ""]
    out += _rows(cls) + [""]
    for field, tp in fields_of(cls):
        classes, is_array = _spec_classes(tp)
        path = f"{where}.{field.name}" if where else field.name
        tag = discriminator(tuple(classes)) if len(classes) > 1 else None
        for sub in classes:
            head = f"`[[{path}]]`" if is_array else f"`[{path}]`"
            if tag:
                value = typing.get_args(dict((f.name, t) for f, t in fields_of(sub))[tag])
                head += f" with `{tag} = {show(value[0])}`"
            head += f" ({sub.__name__})"
            _sections(sub, path, head, out, depth + 1)


def markdown(cls: type, title: str) -> str:
    """A reference section for spec ``cls``: field tables with type, unit, default, range, meaning."""
    out = [f"## {title}", ""]
    _sections(cls, "", f"Top-level keys ({cls.__name__})", out, 0)
    return "\n".join(out).rstrip() + "\n"
