"""Scenario specs: TOML files loaded into frozen, typed, documented dataclasses.

A spec class is a ``@dataclass(frozen=True)`` whose fields are all made with :func:`param`
(doc, unit, default, range). :func:`load` reads a TOML file, converts and checks every field,
collects *all* problems and raises one :class:`ScenarioError` listing them, one line each::

    tracks/bad.toml:7: pieces[1].radius: must be > 0, got -2.0

Supported field types: ``float`` (integers accepted; booleans, NaN and ±inf rejected), ``int``,
``bool``, ``str``, ``Literal[...]``, ``tuple[T, ...]`` and fixed ``tuple[T1, T2]`` (TOML arrays),
a nested spec class (a TOML table), ``tuple[Spec, ...]`` (an array of tables), unions of spec
classes (chosen by a ``Literal`` field they share, e.g. ``kind = "bend"``) and ``T | None``
(absent → the default). Unknown keys are errors, but a table with nothing else wrong is still
built and cross-checked (a misspelt key standing in for its nearest spelling), so an author sees
typos and geometry problems together. A spec class may define
``problems(self) -> list[tuple[str, str]]`` returning cross-field ``(key, message)`` problems
(keys relative to that table; a tuple of keys reports under the first one the file sets); it
runs once every field of the table (and below) is valid.

Spec classes must live at module level (their annotations are resolved with
``typing.get_type_hints``).
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import operator
import tomllib
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, NamedTuple, TypeGuard, Union

from learners.errors import InputError
from learners.reading import read_bytes
from sim.scenario.lines import key_lines, line_of

MISSING = dataclasses.MISSING
_BAD = object()  # conversion failed (a problem has been recorded)
MAX_TEXT = 200  # [characters] of any string value (names, file references)

__all__ = ["MISSING", "Problem", "ScenarioError", "param", "load", "loads", "read_toml", "parse_toml",
           "from_mapping", "fields_of", "broken_bound", "described",
           "type_name"]


class Problem(NamedTuple):
    """One thing wrong with a scenario file; ``line`` 0 means unknown, ``key`` "" the whole file."""

    file: str
    line: int
    key: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        text = f"{where}: {self.key}: {self.message}" if self.key else f"{where}: {self.message}"
        return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)


class ScenarioError(InputError):
    """Every problem found in a scenario file; ``str()`` is one line per problem."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


def param(doc: str, unit: str = "", *, default: Any = MISSING, gt: float | None = None,
          ge: float | None = None, lt: float | None = None, le: float | None = None,
          min_items: int | None = None, max_items: int | None = None,
          ref: str | None = None) -> Any:
    """A dataclass field carrying its documentation, unit and allowed range.

    Args:
        doc: one-sentence meaning of the field (goes into ``scenarios/README.md``).
        unit: unit in display form, e.g. ``"m"``, ``"°"``, ``"s"`` ("" for none).
        default: value when the key is absent; ``MISSING`` makes the key required.
        gt: exclusive lower bound for a number (each element of a numeric array).
        ge: inclusive lower bound.
        lt: exclusive upper bound.
        le: inclusive upper bound.
        min_items: least number of items of an array.
        max_items: most number of items of an array.
        ref: for a string naming another scenario file, its kind ("tracks", "rigs",
            "experiments"): the loader checks that the file exists.
    """
    meta = {"doc": doc, "unit": unit, "gt": gt, "ge": ge, "lt": lt, "le": le,
            "min_items": min_items, "max_items": max_items, "ref": ref}
    if default is MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def is_spec(tp: Any) -> TypeGuard[type]:
    """Whether ``tp`` is a spec class (a dataclass type, not an instance)."""
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def fields_of(cls: Any) -> tuple[tuple[dataclasses.Field, Any], ...]:
    """(field, resolved type) pairs of a spec class, in declaration order (cached per class)."""
    return _fields(cls)


@functools.cache
def _fields(cls: Any) -> tuple[tuple[dataclasses.Field, Any], ...]:
    hints = typing.get_type_hints(cls)
    return tuple((f, hints[f.name]) for f in dataclasses.fields(cls) if f.init)


def load(cls: type, path: str | Path, *, quote: bool = True) -> Any:
    """Read the TOML file ``path`` into a ``cls`` instance; ScenarioError listing every problem.

    ``quote=False`` for a file named by another scenario file: messages name its keys, never its
    values (see :func:`from_mapping`).
    """
    text, data = read_toml(path)
    return from_mapping(cls, data, source=str(path), text=text, base=Path(path).parent, quote=quote)


def read_toml(path: str | Path) -> tuple[str, dict[str, Any]]:
    """(text, parsed table) of a TOML file; ScenarioError for a missing, binary or malformed file."""
    path = Path(path)
    source = str(path)
    if path.is_dir():
        raise ScenarioError([Problem(source, 0, "", "is a folder, not a file")])
    if not path.exists() and not path.is_symlink():
        raise ScenarioError([Problem(source, 0, "", "no such file")])
    try:
        raw = read_bytes(path, "scenario")
    except InputError as error:  # not a regular file, too big, unreadable: the reason after the name
        raise ScenarioError([Problem(source, 0, "", str(error).removeprefix(f"{path}: "))]) from None
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark (Windows editors add one) is not TOML
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise ScenarioError([Problem(source, line, "", "not UTF-8 text")]) from None
    return text, parse_toml(text, source)


def parse_toml(text: str, source: str = "<text>") -> dict[str, Any]:
    """Parse TOML text; ScenarioError ``SOURCE:LINE: TOML syntax: ...`` if it is malformed."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError([_syntax_problem(source, error)]) from None
    except RecursionError:
        raise ScenarioError([Problem(source, 0, "", "TOML nested too deeply")]) from None
    except (ValueError, OverflowError) as error:  # e.g. an integer of more than 4300 digits
        reason = (str(error).splitlines() or [type(error).__name__])[0]
        raise ScenarioError([Problem(source, 0, "", f"TOML value out of range ({reason})")]) from None


def loads(cls: type, text: str, *, source: str = "<text>", base: Path | None = None) -> Any:
    """Like :func:`load`, from TOML text (``source`` names it in messages)."""
    return from_mapping(cls, parse_toml(text, source), source=source, text=text, base=base)


def _syntax_problem(source: str, error: tomllib.TOMLDecodeError) -> Problem:
    message = str(error)
    line = 0
    if "(at line " in message:
        message, _, where = message.rpartition(" (at line ")
        head = where.split(",")[0].rstrip(")")
        line = int(head) if head.isdigit() else 0
    elif message.endswith("(at end of document)"):
        message = message.removesuffix(" (at end of document)")
    return Problem(source, line, "", f"TOML syntax: {message}")


def from_mapping(cls: type, data: Any, *, source: str = "<dict>", text: str | None = None,
                 base: Path | None = None, cross_check: bool = True, strict: bool = True,
                 quote: bool = True) -> Any:
    """Build a ``cls`` instance from parsed TOML ``data``; ScenarioError listing every problem.

    ``text`` (the TOML source) gives line numbers; ``base`` is the folder that relative file
    references (``param(ref=...)``) are resolved against. ``cross_check=False`` skips the specs'
    ``problems()`` and ``strict=False`` tolerates unknown keys (a misspelt key stands in for its
    nearest spelling): together they give the instance an author meant, to draw it with its
    problems marked; ScenarioError still when a field itself is wrong. ``quote=False`` (a file
    that another scenario names, not the user: a mistyped path may name a file of secrets)
    says what a wrong value is (:func:`described`) instead of showing it.
    """
    loader = _Loader(source, text, base, quote)
    loader.cross_check = cross_check
    loader.default_line = 1 if text is not None else 0
    value = loader.convert(cls, data, "", None)
    if not strict and value is not _BAD and not loader.hard:
        return value
    if loader.problems:
        wrong_kind = [p for p in loader.problems if p.key == "kind"]
        # a file of another kind: its other keys are not mistakes, only the kind is
        raise ScenarioError(wrong_kind or sorted(loader.problems, key=lambda p: p.line))
    return value


class _Loader:
    """Converts nested TOML data, recording problems instead of stopping at the first."""

    def __init__(self, source: str, text: str | None, base: Path | None, quote: bool = True) -> None:
        self.source, self.text, self.base = source, text, base
        self.show = show if quote else described  # a file named by another: its values stay out
        self._lines: dict[str, int] | None = None  # scanned from the text at the first problem
        self.problems: list[Problem] = []
        self.hard = 0  # problems that stop a table from being built (an unknown key does not)
        self.default_line = 0
        self.cross_check = True

    def fail(self, key: str, message: str, *, soft: bool = False) -> object:
        """Record a problem; a ``soft`` one (an unknown key) still lets the table be built and checked."""
        if self._lines is None:
            self._lines = key_lines(self.text) if self.text else {}
        self.problems.append(Problem(self.source, line_of(self._lines, key, self.default_line), key, message))
        self.hard += not soft
        return _BAD

    def convert(self, tp: Any, value: Any, key: str, meta: Mapping | None) -> Any:
        """Convert ``value`` to type ``tp``; record problems under ``key`` and return _BAD."""
        origin = typing.get_origin(tp)
        if origin in (Union, types.UnionType):
            return self.union(typing.get_args(tp), value, key, meta)
        if origin is Literal:
            choices = typing.get_args(tp)
            if value in choices and type(value) in {type(c) for c in choices}:
                return value
            names = ", ".join(show(c) for c in choices)  # the spec's own choices, not the file's
            return self.fail(key, f"must be one of {names}, got {self.show(value)}")
        if origin is tuple:
            return self.array(typing.get_args(tp), value, key, meta or {})
        if is_spec(tp):
            return self.table(tp, value, key)
        return self.scalar(tp, value, key, meta or {})

    def scalar(self, tp: Any, value: Any, key: str, meta: Mapping) -> Any:
        if tp is bool:
            if not isinstance(value, bool):
                return self.fail(key, f"expected true or false, got {self.show(value)}")
            return value
        if tp is str:
            if not isinstance(value, str):
                return self.fail(key, f"expected a string, got {self.show(value)}")
            if len(value) > MAX_TEXT:
                return self.fail(key, f"must be at most {MAX_TEXT} characters, got {len(value)}")
            ref = meta.get("ref")
            if not ref and any(c < " " or "\x7f" <= c <= "\x9f" or c in "\u2028\u2029" for c in value):
                return self.fail(key, "must not hold control characters (a line break, tab or escape byte)")
            return self.reference(value, key, ref) if ref else value
        if tp is int:
            if isinstance(value, bool) or not isinstance(value, int):
                return self.fail(key, f"expected an integer, got {self.show(value)}")
            return self.bounded(value, key, meta)
        if tp is float:
            if isinstance(value, bool) or not isinstance(value, int | float):
                return self.fail(key, f"expected a number, got {self.show(value)}")
            try:
                value = float(value)
            except OverflowError:  # an integer of 309 digits or more: say so, not "inf"
                return self.fail(key, f"must be a finite number, got an integer of {len(str(abs(value)))} "
                                 "digits (beyond any float)")
            if not math.isfinite(value):
                return self.fail(key, f"must be a finite number, got {self.show(value)}")
            return self.bounded(value, key, meta)
        raise TypeError(f"spec field {key!r}: unsupported type {tp!r}")

    def bounded(self, value: float, key: str, meta: Mapping) -> Any:
        if broken_bound(value, meta) is not None:
            return self.fail(key, f"must be {range_text(meta)}, got {self.show(value)}")
        return value

    def reference(self, value: str, key: str, kind: str) -> Any:
        from sim.scenario.files import resolve

        try:
            resolve(value, kind, beside=self.base)
        except InputError as error:
            return self.fail(key, str(error).removeprefix(f"{value}: "))
        except (OSError, ValueError):
            return self.fail(key, f"not a usable file name: {self.show(value)}")
        return value

    def array(self, args: tuple, value: Any, key: str, meta: Mapping) -> Any:
        if not isinstance(value, list):
            return self.fail(key, f"expected an array, got {self.show(value)}")
        if len(args) == 2 and args[1] is Ellipsis:
            item_types = (args[0],) * len(value)
            lo, hi = meta.get("min_items"), meta.get("max_items")
            if (lo is not None and len(value) < lo) or (hi is not None and len(value) > hi):
                return self.fail(key, f"expected {items_text(lo, hi)}, got {len(value)}")
        else:
            item_types = args
            if len(value) != len(args):
                return self.fail(key, f"expected {len(args)} items, got {len(value)}")
        inner = {k: meta.get(k) for k in ("gt", "ge", "lt", "le", "ref")}
        out = [self.convert(tp, item, f"{key}[{i}]", inner)
               for i, (tp, item) in enumerate(zip(item_types, value, strict=True))]
        return _BAD if any(v is _BAD for v in out) else tuple(out)

    def union(self, args: tuple, value: Any, key: str, meta: Mapping | None) -> Any:
        arms = [a for a in args if a is not type(None)]
        if len(arms) == 1:
            return self.convert(arms[0], value, key, meta)
        if all(is_spec(a) for a in arms):
            return self.tagged(arms, value, key)
        for arm in arms:  # scalar unions: the first arm that takes the value without complaint
            trial = _Loader(self.source, None, self.base, self.show is show)  # problems discarded: no lines
            trial.default_line = self.default_line
            converted = trial.convert(arm, value, key, meta)
            if not trial.problems:
                return converted
        names = " or ".join(type_name(a) for a in arms)
        return self.fail(key, f"expected {names}, got {self.show(value)}")

    def tagged(self, arms: list[type], value: Any, key: str) -> Any:
        if not isinstance(value, dict):
            return self.fail(key, f"expected a table, got {self.show(value)}")
        tag = discriminator(tuple(arms))
        if tag is None:
            raise TypeError(f"spec field {key!r}: union of specs without a shared Literal field")
        choices = {c: arm for arm in arms for c in typing.get_args(_field_type(arm, tag))}
        where, names = join(key, tag), ", ".join(show(c) for c in choices)
        if tag not in value:
            return self.fail(where, f"required key missing (one of {names})")
        chosen = value[tag]
        if isinstance(chosen, bool) or not isinstance(chosen, str | int) or chosen not in choices:
            return self.fail(where, f"must be one of {names}, got {self.show(chosen)}")
        return self.table(choices[chosen], value, key)

    def table(self, cls: type, value: Any, key: str) -> Any:
        if not isinstance(value, dict):
            return self.fail(key, f"expected a table, got {self.show(value)}")
        before = self.hard
        specs = fields_of(cls)
        names = [f.name for f, _ in specs]
        stand_in: dict[str, str] = {}  # field → the misspelt key whose value stands in for it
        for extra in (k for k in value if k not in names):
            self.fail(join(key, extra), unknown_text(extra, names), soft=True)
            close = difflib.get_close_matches(extra, names, n=1)
            if close and close[0] not in value and close[0] not in stand_in:
                stand_in[close[0]] = extra
        kwargs = {}
        for f, tp in specs:
            sub = join(key, f.name)
            if f.name in value:
                kwargs[f.name] = self.convert(tp, value[f.name], sub, f.metadata)
            elif f.name in stand_in:  # a typo: check the rest of the file as if it were spelt right
                kwargs[f.name] = self.convert(tp, value[stand_in[f.name]], join(key, stand_in[f.name]),
                                              f.metadata)
            elif f.default is MISSING and f.default_factory is MISSING:
                kwargs[f.name] = self.fail(sub, "required key missing")
        if self.hard > before:
            return _BAD
        try:
            instance = cls(**kwargs)
        except (InputError, ValueError, TypeError, ArithmeticError) as error:
            return self.fail(key, str(error))
        self.cross_checks(instance, key, value)
        return _BAD if self.hard > before else instance

    def cross_checks(self, instance: Any, key: str, value: Mapping) -> None:
        check = getattr(instance, "problems", None)
        if not callable(check) or not self.cross_check:
            return
        try:
            found = list(check())
        except Exception as error:  # noqa: BLE001 - a crashing check must not become a traceback
            found = [("", f"check failed: {type(error).__name__}: {error}")]
        for sub, message in found:
            if isinstance(sub, tuple):  # candidate keys: the first the file sets (else the first)
                sub = next((k for k in sub if k in value), sub[0])
            self.fail(join(key, sub), message)


def _field_type(cls: type, name: str) -> Any:
    return dict((f.name, tp) for f, tp in fields_of(cls))[name]


@functools.cache
def discriminator(arms: tuple[type, ...]) -> str | None:
    """The field name whose ``Literal`` type tells the union's spec classes apart."""
    common = set.intersection(*({f.name for f, tp in fields_of(a) if typing.get_origin(tp) is Literal}
                                for a in arms))
    return min(common) if common else None


def join(key: str, sub: str) -> str:
    """``pieces[2]`` + ``radius`` → ``pieces[2].radius``."""
    if not sub:
        return key
    return f"{key}.{sub}" if key else sub


def show(value: Any) -> str:
    """A value as TOML would spell it, cut to 40 characters."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, str):
        text = '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    elif isinstance(value, float):
        text = "nan" if math.isnan(value) else repr(value)
    elif isinstance(value, dict):
        text = "a table"
    elif isinstance(value, list):
        text = "[" + ", ".join(show(v) for v in value[:5]) + (", …]" if len(value) > 5 else "]")
    else:
        text = str(value)
    text = text.encode("unicode_escape").decode("ascii") if not text.isprintable() else text
    return text if len(text) <= 40 else text[:39] + "…"


def described(value: Any) -> str:
    """What a value is, never the value: ``a string of 14 characters``, ``a number``, ``an array of 3 items``.

    Messages about a file that another scenario names use it (a mistyped path may name a file of
    secrets: its values never reach the terminal).
    """
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return f"a string of {len(value)} character{'s' * (len(value) != 1)}"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a number"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return f"an array of {_items(len(value))}"
    return f"a {type(value).__name__}"


def broken_bound(value: float, meta: Mapping) -> tuple[str, float] | None:
    """The first bound of a field's metadata that ``value`` breaks, as (``">"``, bound) etc., or None.

    Checked in the order gt, ge, lt, le (a NaN breaks the first bound there is).
    """
    for key, word in (("gt", ">"), ("ge", "≥"), ("lt", "<"), ("le", "≤")):
        bound = meta.get(key)
        if bound is not None and not _HOLDS[key](value, bound):
            return word, bound
    return None


_HOLDS = {"gt": operator.gt, "ge": operator.ge, "lt": operator.lt, "le": operator.le}


def range_text(meta: Mapping) -> str:
    """``> 0``, ``≤ 180`` or ``in (0, 180]`` from a field's bounds ("" if unbounded)."""
    gt, ge, lt, le = (meta.get(k) for k in ("gt", "ge", "lt", "le"))
    low = (gt, "(") if gt is not None else (ge, "[") if ge is not None else None
    high = (lt, ")") if lt is not None else (le, "]") if le is not None else None
    if low and high:
        return f"in {low[1]}{_num(low[0])}, {_num(high[0])}{high[1]}"
    if low:
        return f"{'>' if low[1] == '(' else '≥'} {_num(low[0])}"
    if high:
        return f"{'<' if high[1] == ')' else '≤'} {_num(high[0])}"
    return ""


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(x)


def items_text(lo: int | None, hi: int | None) -> str:
    """``at least 2 items`` / ``at most 3 items`` / ``2 to 3 items``."""
    if lo is not None and hi is not None:
        return _items(lo) if lo == hi else f"{lo} to {_items(hi)}"
    return f"at least {_items(lo)}" if lo is not None else f"at most {_items(hi)}"


def _items(n: int | None) -> str:
    return f"{n} item" if n == 1 else f"{n} items"


def unknown_text(name: str, allowed: list[str]) -> str:
    """Message for an unknown key, with the closest allowed spelling when one is near."""
    close = difflib.get_close_matches(name, allowed, n=1)
    if close:
        return f'unknown key (did you mean "{close[0]}"?)'
    return f"unknown key (allowed: {', '.join(allowed) or 'none'})"


def type_name(tp: Any) -> str:
    """Human name of a field type, as the reference page and messages print it."""
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        arms = [a for a in typing.get_args(tp) if a is not type(None)]
        return " or ".join(type_name(a) for a in arms)
    if origin is Literal:
        return " \\| ".join(show(c) for c in typing.get_args(tp))
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            tables = [a for a in (typing.get_args(args[0]) or (args[0],)) if is_spec(a)]
            if tables:
                return "array of tables " + " or ".join(a.__name__ for a in tables)
            plural = {float: "numbers", int: "integers", bool: "booleans", str: "strings"}
            return f"array of {plural.get(args[0]) or type_name(args[0])}"
        return "array [" + ", ".join(type_name(a) for a in args) + "]"
    if is_spec(tp):
        return f"table {tp.__name__}"
    names = {float: "number", int: "integer", bool: "boolean", str: "string"}
    return names.get(tp, getattr(tp, "__name__", str(tp)))
