"""Line numbers of keys in TOML text, so scenario problems can say ``FILE:LINE:``.

tomllib does not keep positions, so this scans the text: table headers (``[t]``, and
``[[t]]`` counted into ``t[0]``, ``t[1]``, …), ``key = value`` lines (dotted keys too) and the
elements of arrays (``points[3]``), also across lines. It is a best-effort map: a key it does
not know falls back to its nearest known parent (:func:`line_of`).
"""

from __future__ import annotations

import re

_SEG = r'(?:[A-Za-z0-9_-]+|"(?:[^"\\]|\\.)*"|\'[^\']*\')'
_KEY = re.compile(rf"^\s*({_SEG}(?:\s*\.\s*{_SEG})*)\s*=(.*)$")
_SEGS = re.compile(_SEG)
_PARENT = re.compile(r"(\[\d+\]|\.[^.\[\]]+)$")


def _segments(dotted: str) -> list[str]:
    return [s[1:-1] if s[:1] in "\"'" else s for s in _SEGS.findall(dotted)]


def _join(key: str, sub: str) -> str:
    return f"{key}.{sub}" if key else sub


class _Scanner:
    def __init__(self) -> None:
        self.lines: dict[str, int] = {}
        self.counts: dict[str, int] = {}  # array-of-tables path → number of elements so far
        self.table = ""
        self.stack: list[list] = []  # open brackets: [kind "array"/"table", path, next index, expecting]
        self.mlstring: str | None = None

    def resolve(self, segments: list[str]) -> str:
        path = ""
        for seg in segments:
            path = _join(path, seg)
            if path in self.counts:
                path = f"{path}[{self.counts[path] - 1}]"
        return path

    def header(self, text: str, n: int) -> None:
        if text.startswith("[["):
            segs = _segments(text[2:text.find("]]")])
            if not segs:
                return
            full = _join(self.resolve(segs[:-1]), segs[-1])
            index = self.counts.get(full, 0)
            self.counts[full] = index + 1
            self.table = f"{full}[{index}]"
            self.lines.setdefault(full, n)
        else:
            self.table = self.resolve(_segments(text[1:text.find("]")]))
        self.lines.setdefault(self.table, n)

    def line(self, raw: str, n: int) -> None:
        if self.mlstring:
            if self.mlstring in raw:
                self.mlstring = None
            return
        if self.stack:
            self.value(raw, n)
            return
        text = raw.strip()
        if not text or text.startswith("#"):
            return
        if text.startswith("["):
            self.header(text, n)
            return
        match = _KEY.match(raw)
        if not match:
            return
        segs = _segments(match.group(1))
        for i in range(1, len(segs) + 1):
            self.lines.setdefault(_join(self.table, ".".join(segs[:i])), n)
        full = _join(self.table, ".".join(segs))
        rest = match.group(2).strip()
        for quote in ('"""', "'''"):
            if rest.startswith(quote) and rest.count(quote) == 1:
                self.mlstring = quote
                return
        if rest.startswith("["):
            self.stack.append(["array", full, 0, True])
            self.value(rest[1:], n)

    def value(self, text: str, n: int) -> None:
        """Follow brackets through an array value, recording where each element starts."""
        i = 0
        while i < len(text) and self.stack:
            ch, top = text[i], self.stack[-1]
            if ch == "#":
                return
            if ch in " \t\r\n":
                i += 1
                continue
            if ch in "]}":
                self.stack.pop()
            elif ch == ",":
                top[3] = True
            elif top[0] == "array" and top[3]:
                element = f"{top[1]}[{top[2]}]"
                self.lines.setdefault(element, n)
                top[2], top[3] = top[2] + 1, False
                if ch in "[{":
                    self.stack.append(["array" if ch == "[" else "table", element, 0, True])
            elif ch in "[{":
                self.stack.append(["array" if ch == "[" else "table", top[1], 0, True])
            if ch in "\"'":
                i = _skip_string(text, i)
            else:
                i += 1


def _skip_string(text: str, i: int) -> int:
    quote, j = text[i], i + 1
    while j < len(text):
        if quote == '"' and text[j] == "\\":
            j += 2
            continue
        if text[j] == quote:
            return j + 1
        j += 1
    return j


def key_lines(text: str) -> dict[str, int]:
    """Map key paths (``pieces[2].radius``) to 1-based line numbers in TOML ``text``."""
    scanner = _Scanner()
    for n, raw in enumerate(text.splitlines(), start=1):
        scanner.line(raw, n)
    return scanner.lines


def line_of(lines: dict[str, int], key: str, default: int = 0) -> int:
    """Line of ``key``, else of its nearest parent key; ``default`` if none is known."""
    while key:
        if key in lines:
            return lines[key]
        parent = _PARENT.sub("", key)
        if parent == key:
            break
        key = parent
    return default
