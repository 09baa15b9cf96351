"""The Markdown a run writes, through one Markdown library (markdown-it-py, CommonMark with tables).

Two uses: :func:`html` renders a file for a page (emphasis, code, lists and tables show as such:
a page never shows ``**``), and :func:`parse` reads it into blocks (headings, paragraphs, lists,
tables) for the parts of a page that read values (the envelope's cells, a P̄21 column). Raw
HTML in a file is never passed through: markdown-it escapes it (``html`` off), and its link
check refuses ``javascript:``, ``vbscript:``, ``file:`` and ``data:`` links, so a file cannot
inject markup or script into a page.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

from markupsafe import Markup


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


@functools.cache
def _md() -> Any:  # noqa: ANN401 - markdown_it.MarkdownIt, imported lazily
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": False, "typographer": False}).enable("table")


def html(text: str, shift: int = 0) -> Markup:
    """``text`` as HTML (escaped, safe to insert); headings moved down ``shift`` levels (at most h6)."""
    tokens = _md().parse(text)
    for t in tokens:
        if t.type in ("heading_open", "heading_close"):
            t.tag = f"h{min(6, int(t.tag[1]) + shift)}"
    return Markup(_md().renderer.render(tokens, _md().options, {}))


def plain(text: str) -> str:
    """The words of one line of Markdown, without its markup (``**36/36**`` → ``36/36``)."""
    tokens = _md().parseInline(text)
    return "".join(c.content for t in tokens for c in (t.children or [])
                   if c.type in ("text", "code_inline")) if tokens else ""


def parts(text: str) -> list[str]:
    """``text`` cut before each heading: the Markdown of each part, in order.

    Text before the first heading is a part of its own.
    """
    lines = text.splitlines(keepends=True)
    starts = sorted({t.map[0] for t in _md().parse(text) if t.type == "heading_open" and t.map} | {0})
    cuts = [*starts, len(lines)]
    return [p for p in ("".join(lines[a:b]) for a, b in zip(cuts, cuts[1:], strict=False)) if p.strip()]


def _inline(tokens: list[Any], i: int) -> str:
    return plain(tokens[i].content) if i < len(tokens) and tokens[i].type == "inline" else ""


def parse(text: str) -> list[Block]:
    """Blocks of ``text`` in order: headings, paragraphs, lists (one level of nesting) and tables."""
    tokens = _md().parse(text)
    blocks: list[Block] = []
    i, depth = 0, 0
    items: list[Item] = []
    while i < len(tokens):
        t = tokens[i]
        if t.type == "heading_open":
            blocks.append(Block("heading", _inline(tokens, i + 1), level=int(t.tag[1])))
        elif t.type == "paragraph_open" and depth == 0:
            blocks.append(Block("paragraph", _inline(tokens, i + 1)))
        elif t.type in ("bullet_list_open", "ordered_list_open"):
            depth += 1
            if depth == 1:
                items = []
        elif t.type in ("bullet_list_close", "ordered_list_close"):
            depth -= 1
            if depth == 0:
                blocks.append(Block("list", items=items))
        elif t.type == "list_item_open" and depth >= 1:
            text_of = _inline(tokens, i + 2)
            if depth == 1 or not items:
                items.append(Item(text_of))
            else:
                items[-1].children.append(text_of)
        elif t.type == "table_open":
            i = _table(tokens, i, blocks)
        i += 1
    return blocks


def _table(tokens: list[Any], i: int, blocks: list[Block]) -> int:
    head: list[str] = []
    rows: list[list[str]] = []
    row: list[str] = []
    in_head = False
    while tokens[i].type != "table_close":
        t = tokens[i]
        if t.type == "thead_open":
            in_head = True
        elif t.type == "thead_close":
            in_head = False
        elif t.type == "tr_open":
            row = []
        elif t.type in ("th_open", "td_open"):
            row.append(_inline(tokens, i + 1))
        elif t.type == "tr_close":
            if in_head:
                head = row
            else:
                rows.append((row + [""] * len(head))[: len(head)])
        i += 1
    blocks.append(Block("table", table=Table(head, rows)))
    return i


def tables(text: str) -> list[Table]:
    """Only the tables of ``text``."""
    return [b.table for b in parse(text) if b.table is not None]
