"""Which spec class reads a scenario file, and checking one file (``steer scenario check``).

A file's kind comes, in this order, from ``--kind``, from its top-level ``kind = "..."`` key,
or from the folder it sits in (``tracks/`` → track, ``rigs/`` → rig, ``experiments/`` →
experiment). The spec classes are found in :data:`SPEC_MODULES`: every frozen dataclass there
with a ``kind`` field typed ``Literal["<kind>"]`` reads files of that kind.
"""

from __future__ import annotations

import importlib
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from sim.scenario.lines import key_lines, line_of
from sim.scenario.schema import Problem, ScenarioError, fields_of, from_mapping, is_spec, read_toml, show

SPEC_MODULES = ("sim.track.spec", "sim.caravan.spec", "sim.race.spec", "sim.dynamics.tyre",
                "sim.caravan.park.spec", "sim.race.lap.car", "sim.race.lap.spec")
FOLDERS = {"tracks": "track", "rigs": "rig", "experiments": "experiment", "surfaces": "surface",
           "pitches": "pitch", "cars": "car"}


def spec_kinds(modules: tuple[str, ...] | None = None) -> dict[str, type]:
    """Kind name → spec class, from the spec modules that exist (missing modules are skipped)."""
    found: dict[str, type] = {}
    for name in SPEC_MODULES if modules is None else modules:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name and name.startswith(error.name):
                continue  # that area has not been written (yet)
            raise
        for value in vars(module).values():
            kind = _kind_of(value)
            if kind and value.__module__ == module.__name__:
                found.setdefault(kind, value)
    nested = {inner for cls in found.values() for inner in _nested(cls)}
    return {kind: cls for kind, cls in found.items() if cls not in nested}


def _nested(cls: type) -> set[type]:
    """Spec classes used inside ``cls`` (pieces, start poses): tables, not files."""
    out: set[type] = set()
    stack = [tp for _, tp in fields_of(cls)]
    while stack:
        tp = stack.pop()
        if is_spec(tp) and tp not in out:
            out.add(tp)
            stack += [t for _, t in fields_of(tp)]
        stack += [a for a in typing.get_args(tp) if isinstance(a, type) or typing.get_origin(a)]
    return out


def _kind_of(value: Any) -> str | None:
    if not is_spec(value):
        return None
    try:
        types = dict((f.name, tp) for f, tp in fields_of(value))
    except (NameError, TypeError):
        return None
    tp = types.get("kind")
    if typing.get_origin(tp) is Literal and len(typing.get_args(tp)) == 1:
        return str(typing.get_args(tp)[0])
    return None


@dataclass
class Checked:
    """The outcome of checking one file."""

    path: Path
    kind: str = ""
    spec: Any = None
    problems: list[Problem] = field(default_factory=list)
    references: dict[str, Any] = field(default_factory=dict)  # key → checked spec of each file it names


def detect_kind(path: Path, data: dict, text: str, kinds: dict[str, type],
                forced: str | None = None) -> tuple[str | None, list[Problem]]:
    """The kind of a parsed file, or the problem saying why it cannot be told."""
    names = ", ".join(f'"{k}"' for k in sorted(kinds)) or "none available"
    if forced:
        if forced in kinds:
            return forced, []
        return None, [Problem(str(path), 0, "", f"no spec class for kind {forced} is available")]
    declared = data.get("kind")
    if declared is not None:
        if isinstance(declared, str) and declared in kinds:
            return declared, []
        line = line_of(key_lines(text), "kind", 1)
        return None, [Problem(str(path), line, "kind", f"must be one of {names}, got {show(declared)}")]
    by_folder = FOLDERS.get(path.resolve().parent.name)
    if by_folder in kinds:
        return by_folder, []
    return None, [Problem(str(path), 1, "kind", f"cannot tell the kind of scenario: add kind = one of "
                          f"{names} at the top, put the file under tracks/, rigs/ or experiments/, "
                          "or pass --kind")]


def check_file(path: str | Path, kinds: dict[str, type], forced: str | None = None,
               depth: int = 0) -> Checked:
    """Load and validate one scenario file (and the files it names), collecting every problem."""
    result = Checked(Path(path))
    try:
        text, data = read_toml(result.path)
    except ScenarioError as error:
        result.problems = error.problems
        return result
    kind, problems = detect_kind(result.path, data, text, kinds, forced)
    if kind is None:
        result.problems = problems
        return result
    result.kind = kind
    try:
        result.spec = from_mapping(kinds[kind], data, source=str(result.path), text=text,
                                   base=result.path.parent, quote=depth == 0)  # a named file: no values
    except ScenarioError as error:
        result.problems = error.problems
        return result
    if depth == 0:
        result.problems = list(_referenced_problems(result, kinds))
    return result


def referenced_files(checked: Checked) -> list[tuple[str, Path]]:
    """(key, path) of every scenario file a valid spec names through ``param(ref=...)``."""
    from sim.scenario.files import resolve

    out = []
    for f, _ in fields_of(type(checked.spec)):
        ref, value = f.metadata.get("ref"), getattr(checked.spec, f.name)
        if ref and isinstance(value, str):
            local = checked.path.parent / value
            out.append((f.name, local if local.is_file() else resolve(value, ref)))
    return out


def _referenced_problems(checked: Checked, kinds: dict[str, type]):
    """Problems of the files a spec names, and a named file of the wrong kind; keeps their specs."""
    refs = {f.name: f.metadata.get("ref") for f, _ in fields_of(type(checked.spec))}
    for key, target in referenced_files(checked):
        wanted = FOLDERS.get(refs[key] or "")
        sub = check_file(target, kinds, wanted if wanted in kinds else None, depth=1)
        if sub.spec is not None and not sub.problems:
            checked.references[key] = sub.spec
        yield from sub.problems
