"""A corpus of hostile policy files: what a careless or malicious sharer of a policy could send.

Each entry is (name, bytes of the file). Names with each language's metacharacters and control
bytes, deep nesting, huge and odd numbers (big integers, ``"1_0"``, full-width digits, 1e400),
one-edge axes, many-axis grids whose integer product overflows 64 bits with an empty table,
empty tables, NaN, bad UTF-8, duplicate keys, and valid files next to each. The runners'
answers are compared with the Python runner's; no entry says what the answer must be.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hostile_names import CANARY, NAMES

DATA = Path(__file__).resolve().parent / "data"


def _base() -> dict[str, Any]:
    return json.loads((DATA / "race_policy.json").read_text(encoding="utf-8"))


def _dump(doc: Any) -> bytes:
    return json.dumps(doc, ensure_ascii=False).encode("utf-8")


def _edit(change: Callable[[dict[str, Any]], Any]) -> bytes:
    doc = _base()
    result = change(doc)
    return _dump(doc if result is None else result)


def _text(change: Callable[[str], str]) -> bytes:
    return change(json.dumps(_base(), ensure_ascii=False)).encode("utf-8")


def _grid(cells: list[int], q: list[Any] | None = None, values: tuple[float, ...] = (-1.0, 1.0)) -> bytes:
    axes = [{"name": f"x{k}", "unit": "m", "edges": [float(i) for i in range(c + 1)]}
            for k, c in enumerate(cells)]
    doc = {"format": "steer-policy", "version": 1, "grid": {"axes": axes, "outside": "clip"},
           "actions": {"name": "a", "unit": "", "values": list(values)}, "q": q if q is not None else [],
           "counts": [], "meta": {}}
    return _dump(doc)


def _nested(levels: int, tail: str = "") -> bytes:
    """The race policy with ``meta.deep`` nested so the document is ``levels`` containers deep."""
    text = json.dumps(_base())
    inner = "[" * (levels - 2) + "0" + tail + "]" * (levels - 2)
    return text.replace('"meta": {', '"meta": {"deep": ' + inner + ", ", 1).encode("utf-8")


def _names(name: str) -> bytes:
    def change(d: dict[str, Any]) -> None:
        d["grid"]["axes"][0]["name"] = name
        d["grid"]["axes"][1]["unit"] = name
        d["actions"]["name"] = name
        d["meta"][name] = name
    return _edit(change)


def _set(path: str, value: Any) -> bytes:
    """The race policy with the item at a dotted path (``q.3.1``) set to ``value``."""
    def change(d: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node: Any = d
        for p in parents:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node[int(last) if isinstance(node, list) else last] = value
    return _edit(change)


def _pop(path: str) -> bytes:
    def change(d: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node: Any = d
        for p in parents:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node.pop(int(last) if isinstance(node, list) else last)
    return _edit(change)


def _raw_number(path: str, text: str) -> bytes:
    """The race policy with a number written as ``text`` (JSON number syntax, any size) at ``path``."""
    marker = "@NUMBER@"
    return _set(path, marker).replace(f'"{marker}"'.encode(), text.encode())


def _tied(version: Any, ties: Any) -> bytes:
    """Two rows of a race-like table tied in different ways, with ``version`` and ``ties``."""
    rows = [[1.0, 1.0, 1.0, 0.5], [0.0, 2.0, 2.0, 2.0]]
    doc = json.loads(_grid([2], rows, values=(-20.0, 0.0, -0.0, 20.0)))
    doc["version"] = version
    if ties is not None:
        doc["ties"] = None if ties == "@NULL@" else ties
    return _dump(doc)


def corpus() -> list[tuple[str, bytes]]:
    """The hostile policies (name, file bytes): at least 50."""
    base = _dump(_base())
    race_text = (DATA / "race_policy.json").read_bytes()
    out: list[tuple[str, bytes]] = [
        ("race as written", race_text),
        ("caravan as written", (DATA / "caravan_policy.json").read_bytes()),
        ("race re-encoded", base),
    ]
    out += [(f"names {i}: {name[:20]!r}", _names(name)) for i, name in enumerate(NAMES)]
    out += [
        # nesting
        ("64 levels deep", _nested(64)),
        ("65 levels deep", _nested(65)),
        ("100000 levels deep", _nested(100_000)),
        ("deep, after a syntax error", _text(lambda t: t.replace('"format"', '"format" x', 1))
         .replace(b'"meta": {', b'"meta": {"deep": ' + b"[" * 70 + b"0" + b"]" * 70 + b", ", 1)),
        ("deep, then a syntax error", _nested(70, tail=" x")),
        ("deep, after NaN", _text(lambda t: t.replace('"meta": {', '"meta": {"n": NaN, "deep": '
                                                       + "[" * 70 + "0" + "]" * 70 + ", ", 1))),
        ("65 deep only by brackets in strings", _set("meta.s", "[" * 200)),
        # NaN and other numbers
        ("NaN in counts", _text(lambda t: t.replace("[[", "[[NaN, ", 1))),
        ("Infinity edge", _raw_number("grid.axes.0.edges.0", "Infinity")),
        ("-Infinity edge", _raw_number("grid.axes.0.edges.0", "-Infinity")),
        ("1e400 in q", _raw_number("q.2.1", "1e400")),
        ("1.7976931348623159e308 in values", _raw_number("actions.values.0", "1.7976931348623159e308")),
        ("1.7976931348623157e308 last edge", _raw_number("grid.axes.1.edges.5", "1.7976931348623157e308")),
        ("1e-400 in q", _raw_number("q.0.0", "1e-400")),
        ("big integer 10^400 value", _raw_number("actions.values.2", "1" + "0" * 400)),
        ("big integer 10^5000 in q", _raw_number("q.1.1", "9" * 5000)),
        ("big integer 10^30 in q", _raw_number("q.4.2", "1" + "0" * 30)),
        ("integer -0 and float -0.0 values",
         _raw_number("actions.values.1", "-0").replace(b"-20.0", b"-0.0")),
        ("version 1.0000000000000000001", _raw_number("version", "1.0000000000000000001")),
        ("exponent forms", _raw_number("grid.axes.0.edges.1", "1E-1").replace(b"0.2,", b"2e-1,", 1)),
        ('"1_0" edge', _set("grid.axes.0.edges.5", "1_0")),
        ("full-width digits edge", _set("grid.axes.0.edges.5", "\uff11\uff10")),
        ("full-width digits as a number", _raw_number("q.0.0", "\uff11")),
        ('"1e3" edge', _set("grid.axes.0.edges.5", "1e3")),
        ('" +inf" edge', _set("grid.axes.0.edges.5", " +inf")),
        ('"Infinity" edge', _set("grid.axes.0.edges.5", "Infinity")),
        ('"inf" and "-inf" edges', _set("grid.axes.1.edges.5", "inf").replace(b"-1.0,", b'"-inf",', 1)),
        ('"+inf" first edge', _set("grid.axes.0.edges.0", "+inf")),
        ('"-inf" last edge', _set("grid.axes.0.edges.5", "-inf")),
        ("leading zero", _raw_number("q.0.0", "01")),
        ("bare minus", _raw_number("q.0.0", "-")),
        (".5", _raw_number("q.0.0", ".5")),
        ("5.", _raw_number("q.0.0", "5.")),
        # shapes
        ("one-edge axis", _set("grid.axes.1.edges", [0.0])),
        ("no-edge axis", _set("grid.axes.1.edges", [])),
        ("equal edges", _set("grid.axes.0.edges.2", 0.1)),
        ("decreasing edges", _set("grid.axes.0.edges.5", -1.0)),
        ("no axes, empty table", _grid([], [])),
        ("70 axes of 2 cells, empty table (2^70 states)", _grid([2] * 70)),
        ("64 axes of 2 cells, empty table (2^64 wraps to 0)", _grid([2] * 64)),
        ("32 axes of 4 cells, one row", _grid([4] * 32, [[0.0, 1.0]])),
        ("1000 axes of 1 cell, one row", _grid([1] * 1000, [[0.0, 1.0]])),
        ("3 axes of 1 cell, one tied row", _grid([1, 1, 1], [[2.0, 2.0]], values=(3.0, -3.0))),
        ("q one row short", _edit(lambda d: d["q"].pop() and None)),
        ("q one row long", _edit(lambda d: d["q"].append([0.0, 0.0, 0.0]))),
        ("q row too long", _edit(lambda d: d["q"][3].append(0.0))),
        ("q row too short", _edit(lambda d: d["q"][3].pop() and None)),
        ("q row a number", _set("q.3", 0.0)),
        ("q empty", _set("q", [])),
        ("q a string", _set("q", "[]")),
        ('Q value "1.0"', _set("q.1.1", "1.0")),
        ("Q value true", _set("q.1.1", True)),
        ("Q value null", _set("q.1.1", None)),
        ("no action values", _set("actions.values", [])),
        ('action value "20"', _set("actions.values.2", "20")),
        ("all Q tied", _edit(lambda d: d.update(q=[[0.0] * 3 for _ in d["q"]]))),
        # the document
        ("version 2", _set("version", 2)),
        ('version "1"', _set("version", "1")),
        ("version true", _set("version", True)),
        ("version 1.0", _raw_number("version", "1.0")),
        ("no format", _pop("format")),
        ("format with NUL", _set("format", "steer-policy\x00")),
        ("format escaped", _text(lambda t: t.replace('"steer-policy"', '"steer\\u002dpolicy"', 1))),
        ("an array", _dump([1, 2])),
        ("a string", _dump("steer-policy")),
        ("empty file", b""),
        ("only spaces", b"  \n"),
        ("byte order mark", b"\xef\xbb\xbf" + base),
        ("bad UTF-8 in a name", base.replace(b'"name": "d"', b'"name": "d\xff"', 1)),
        ("encoded surrogate", base.replace(b'"name": "d"', b'"name": "d\xed\xa0\x80"', 1)),
        ("overlong UTF-8", base.replace(b'"name": "d"', b'"name": "d\xc0\xaf"', 1)),
        ("4-byte UTF-8 name", base.replace(b'"name": "d"', "\"name\": \"d\U0001f600\"".encode(), 1)),
        ("raw NUL after the document", base + b"\x00"),
        ("trailing garbage", base + b" x"),
        ("two documents", base + b" " + base),
        ("raw tab in a string", base.replace(b'"name": "d"', b'"name": "d\tx"', 1)),
        ("form feed between tokens", base.replace(b'"q": ', b'"q":\x0c ', 1)),
        ("bad \\u escape", base.replace(b'"name": "d"', b'"name": "\\u12g4"', 1)),
        ("signed \\u escape", base.replace(b'"name": "d"', b'"name": "\\u-123"', 1)),
        ("lone surrogate escape", base.replace(b'"name": "d"', b'"name": "\\ud800"', 1)),
        ("duplicate q, last good", base.replace(b'"q": [', b'"q": 5, "q": [', 1)),
        ("duplicate q, last bad", base[:-1] + b', "q": 5}'),
        ("a key with NUL beside grid", base.replace(b'"grid": {', b'"grid\\u0000": 1, "grid": {', 1)),
        ("grid a list", _set("grid", [1, 2])),
        ("axes an object", _set("grid.axes", {})),
        ("axis a number", _set("grid.axes.1", 3)),
        ("no edges", _pop("grid.axes.1.edges")),
        ("no grid", _pop("grid")),
        ("no actions", _pop("actions")),
        ("actions a list", _set("actions", [1.0])),
        ("no q", _pop("q")),
        ("no counts (the runners do not read them)", _pop("counts")),
        ("shell in meta", _set("meta.task", f"$(touch {CANARY})")),
        # the tie rule (version 2)
        ("version 2, smallest-nudge, all tied", _tied(2, "smallest-nudge")),
        ("version 2, lowest-index, all tied", _tied(2, "lowest-index")),
        ("version 2, smallest-nudge, race", _edit(lambda d: d.update(version=2, ties="smallest-nudge"))),
        ("version 2.0, smallest-nudge", _tied(2.0, "smallest-nudge")),
        ("version 1 with a tie rule (not read)", _tied(1, "smallest-nudge")),
        ("version 2, no tie rule", _tied(2, None)),
        ('version 2, ties "smallest nudge"', _tied(2, "smallest nudge")),
        ("version 2, ties 1", _tied(2, 1)),
        ("version 2, ties null", _tied(2, "@NULL@")),
        ("version 2, ties with NUL", _tied(2, "smallest-nudge\x00")),
        ("version 3", _tied(3, "smallest-nudge")),
    ]
    return out
