"""The Markdown a run writes, read into blocks a template renders (headings, paragraphs, lists, tables).

Only what Steer's writers produce: ``#`` headings, pipe tables (a header row, a ``|---|`` rule,
body rows), ``-`` list items (two-space indented items nest one level), and paragraphs. The
result is plain strings in dataclasses, never HTML: the template escapes every one of them, so
a file cannot inject markup into a page.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_RULE = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_ITEM = re.compile(r"^(\s*)[-*]\s+(.*)$")


@dataclass
class Table:
    """A pipe table: header cells and rows of cells (rows padded or cut to the header's width)."""

    head: list[str]
    rows: list[list[str]]


@dataclass
class Item:
    """A list item and its nested items."""

    text: str
    children: list[str] = field(default_factory=list)


@dataclass
class Block:
    """One block: ``kind`` is heading (``level`` 1–6), paragraph, list (``items``) or table (``table``)."""

    kind: str
    text: str = ""
    level: int = 0
    items: list[Item] = field(default_factory=list)
    table: Table | None = None


def split_row(line: str) -> list[str]:
    r"""Cells of a pipe-table line: outer pipes dropped, ``\|`` kept as a literal ``|``, cells stripped."""
    body = line.strip()
    if body.startswith("|"):
        body = body[1:]
    if body.endswith("|") and not body.endswith("\\|"):
        body = body[:-1]
    cells = re.split(r"(?<!\\)\|", body)
    return [c.strip().replace("\\|", "|") for c in cells]


def _is_row(line: str) -> bool:
    return line.strip().startswith("|")


def parse(text: str) -> list[Block]:
    """Blocks of ``text`` in order (see the module docstring for what is recognised)."""
    lines = text.splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
            continue
        heading = _HEADING.match(line)
        if heading:
            blocks.append(Block("heading", heading.group(2), level=len(heading.group(1))))
            i += 1
        elif _is_row(line) and i + 1 < len(lines) and _RULE.match(lines[i + 1]):
            i = _table(lines, i, blocks)
        elif _ITEM.match(line):
            i = _list(lines, i, blocks)
        else:
            start = i
            while i < len(lines) and lines[i].strip() and not _HEADING.match(lines[i]) \
                    and not _ITEM.match(lines[i]) and not _is_row(lines[i]):
                i += 1
            i = max(i, start + 1)
            blocks.append(Block("paragraph", " ".join(s.strip() for s in lines[start:i])))
    return blocks


def _table(lines: list[str], i: int, blocks: list[Block]) -> int:
    head = split_row(lines[i])
    i += 2
    rows = []
    while i < len(lines) and _is_row(lines[i]):
        cells = split_row(lines[i])
        rows.append((cells + [""] * len(head))[: len(head)])
        i += 1
    blocks.append(Block("table", table=Table(head, rows)))
    return i


def _list(lines: list[str], i: int, blocks: list[Block]) -> int:
    items: list[Item] = []
    while i < len(lines):
        m = _ITEM.match(lines[i])
        if not m:
            break
        if m.group(1) and items:
            items[-1].children.append(m.group(2))
        else:
            items.append(Item(m.group(2)))
        i += 1
    blocks.append(Block("list", items=items))
    return i


def tables(text: str) -> list[Table]:
    """Only the tables of ``text``."""
    return [b.table for b in parse(text) if b.table is not None]
