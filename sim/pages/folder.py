"""What a run folder holds, sorted for a page: films, figures, tables, the policy, an envelope.

Generic over the commands: nothing here knows which command wrote the folder; each part is
found by its file name (``*.mp4`` with a same-name ``*.gif``, ``*.png``, ``*.md``, ``policy.json``,
``envelope.md`` with ``cells/<speed>_<grip>.mp4``). Paths are relative to the folder, with
forward slashes, so the page's links work from disk.

Only the files named to :func:`scan` are looked at (the run's outputs; without names, the
folder's own regular files), each read through the capped reader and linked through
:func:`sim.pages.reading.href` (:mod:`sim.pages.reading`).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from learners.errors import InputError
from learners.policy import Policy, Ties
from sim.pages import markdown
from sim.pages.reading import href, is_file, read_text

FILM_ORDER = ("learning", "validation")  # these first, then the rest by name
SUMMARY = "summary.md"
ENVELOPE = "envelope.md"
_NUMBER = re.compile(r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?")
_SHARE = re.compile(r"(\d+)\s*(?:/|of)\s*(\d+)")  # "21 of 23 feasible" (or "21/25")
_INFEASIBLE = re.compile(r"(\d+) infeasible")


@dataclass
class Film:
    """An MP4 (``src``) with its same-name GIF (``gif``, "" if none); ``caption`` its file stem."""

    src: str
    gif: str
    caption: str


@dataclass
class Section:
    """A Markdown file as blocks (and its text, which the page renders), titled by its file name."""

    name: str
    blocks: list[markdown.Block]
    text: str = ""


@dataclass
class PolicyCell:
    """One state of the policy table: the greedy action's label, a colour and whether it was learnt."""

    text: str
    colour: str
    visited: bool


@dataclass
class PolicyTable:
    """The greedy policy over a 2-D grid: rows by the first axis shown, columns by the other."""

    title: str
    corner: str
    columns: list[str]
    rows: list[tuple[str, list[PolicyCell]]]
    legend: list[tuple[str, str]]


@dataclass
class EnvelopeCell:
    """One setting of a robustness grid: the share text, its colour (x/F), a film of the cell if written.

    ``hatched``: why, where some start is infeasible at that setting ("" where every start is feasible).
    """

    text: str
    colour: str
    film: str
    passes: bool
    hatched: str = ""


@dataclass
class Envelope:
    """The robustness grid of ``envelope.md`` (rows speed, columns grip) with links to cell films."""

    corner: str
    columns: list[str]
    rows: list[tuple[str, list[EnvelopeCell]]]
    missing_films: int


@dataclass
class RunFolder:
    """Everything a run page shows."""

    films: list[Film] = field(default_factory=list)
    gifs: list[str] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)
    summary: list[markdown.Block] = field(default_factory=list)
    summary_text: str = ""
    sections: list[Section] = field(default_factory=list)
    policy: PolicyTable | None = None
    envelope: Envelope | None = None
    files: list[str] = field(default_factory=list)
    names: set[str] = field(default_factory=set)  # every file of the folder the page may read


def _film_key(name: str) -> tuple[int, str]:
    stem = name.split(".")[0]
    return (FILM_ORDER.index(stem) if stem in FILM_ORDER else len(FILM_ORDER), name)


def readable(root: Path, files: Iterable[str] | None = None) -> set[str]:
    """The names (relative, posix) of ``files`` that are regular files under ``root``, links not followed.

    Without ``files``: the regular files in ``root`` and ``root/cells`` whose names start with no dot.
    """
    if files is None:
        files = [*_listing(root, ""), *_listing(root / "cells", "cells/")]
    return {n for n in files
            if n and not n.startswith("/") and ".." not in n.split("/") and is_file(root / n)}


def _listing(folder: Path, prefix: str) -> list[str]:
    try:
        return [prefix + e.name for e in os.scandir(folder) if not e.name.startswith(".")]
    except OSError:
        return []


def scan(root: Path, files: Iterable[str] | None = None) -> RunFolder:
    """What the page of ``root`` shows of ``files`` (names relative to ``root``; None: its own files).

    Files directly in ``root`` are shown, and ``cells/`` films of an envelope.
    """
    names = readable(root, files)
    top = sorted(n for n in names if "/" not in n and not n.startswith("."))
    run = RunFolder(names=names)
    for name in sorted((n for n in top if n.endswith(".mp4")), key=_film_key):
        stem = name[:-len(".mp4")]
        gif = f"{stem}.gif"
        run.films.append(Film(href(name), href(gif) if gif in names else "", stem))
    run.gifs = [href(n) for n in sorted(top, key=_film_key)
                if n.endswith(".gif") and f"{n[:-len('.gif')]}.mp4" not in names]
    run.figures = [href(n) for n in top if n.endswith(".png")]
    for name in top:
        if not name.endswith(".md"):
            continue
        text = read_text(root / name)
        if text is None:  # not a regular file any more, or too big to show
            continue
        if name == SUMMARY:
            run.summary, run.summary_text = markdown.parse(text), text
        elif name == ENVELOPE:
            run.envelope = envelope(text, root, names)
        else:
            run.sections.append(Section(name, markdown.parse(text), text))
    if "policy.json" in names:
        run.policy = policy_table(root / "policy.json")
    shown = {"index.html", "glossary.html"}
    run.files = [href(n) for n in top if not n.endswith((".mp4", ".gif", ".png")) and n not in shown]
    return run


def diverging(value: float, span: float) -> str:
    """A light CSS colour for ``value`` in [−span, span]: blue below 0, white at 0, red above."""
    t = 0.0 if span <= 0 else max(-1.0, min(1.0, value / span))
    fade = round(255 - 135 * abs(t))
    return f"rgb(255,{fade},{fade})" if t > 0 else f"rgb({fade},{fade},255)"


def share_colour(ok: int, n: int) -> str:
    """A CSS colour for a share: red at 0, yellow at half, green at all."""
    t = ok / n if n else 0.0
    red, green = (255, round(510 * t)) if t < 0.5 else (round(510 * (1 - t)), 200)
    return f"rgb({red},{green},90)"


def policy_table(path: Path) -> PolicyTable | None:
    """The greedy action of every state, coloured by its value (None for a grid that is not 2-D).

    The racing car's ties go to the smallest nudge (an unlearnt state keeps its heading), the
    caravan's to the lowest index, as their validations do. Rows are shown with the larger
    value on top (v = +0.8 m/s above −0.8 m/s), as the figures show them.
    """
    try:
        policy = Policy.load(path)
    except InputError:
        return None
    grid = policy.grid
    if len(grid.axes) != 2:
        return None
    ties: Ties = "smallest-nudge" if policy.meta.get("task") == "race" else "lowest-index"
    values = policy.actions.values
    span = max(abs(v) for v in values) or 1.0
    first, second = grid.axes
    on_rows, on_cols = (second, first) if policy.meta.get("task") == "race" else (first, second)
    row_axis = grid.axes.index(on_rows)
    rows = []
    for r in reversed(range(on_rows.cells)):
        cells = []
        for c in range(on_cols.cells):
            cell = (r, c) if row_axis == 0 else (c, r)
            state = cell[0] * grid.shape[1] + cell[1]
            a = policy.greedy(state, ties)
            visited = bool(policy.counts[state].sum() > 0)
            cells.append(PolicyCell(f"{values[a]:+g}", diverging(values[a], span), visited))
        rows.append((on_rows.describe(r), cells))
    unit = policy.actions.unit
    name = policy.actions.name
    legend = [(f"{v:+g} {unit}".strip(), diverging(v, span)) for v in sorted(values)]
    return PolicyTable(f"learnt steering: the nudge {name} [{unit}] chosen in each state (greedy, 3.7.2)",
                       f"{on_rows.name} \\ {on_cols.name}",
                       [on_cols.describe(c) for c in range(on_cols.cells)], rows, legend)


def _number(text: str) -> float | None:
    m = _NUMBER.search(text)
    return float(m.group(0)) if m else None


def cell_films(root: Path, names: Iterable[str] | None = None) -> dict[tuple[float, float], str]:
    """``cells/<speed>_<grip>.mp4`` (or ``.gif`` where no MP4 was written) by (speed, grip)."""
    found = {}
    cells = sorted(n for n in readable(root, names) if n.startswith("cells/") and n.count("/") == 1)
    mp4s = [n for n in cells if n.endswith(".mp4")]
    gifs = [n for n in cells if n.endswith(".gif") and f"{n[:-len('.gif')]}.mp4" not in cells]
    for name in mp4s + gifs:
        parts = name[len("cells/"):].rsplit(".", 1)[0].rsplit("_", 1)
        if len(parts) != 2:
            continue
        speed, grip = _number(parts[0]), _number(parts[1])
        if speed is not None and grip is not None:
            found[(speed, grip)] = href(name)
    return found


def envelope(text: str, root: Path, names: Iterable[str] | None = None,
             passing: float = 0.8) -> Envelope | None:
    """The first table of ``envelope.md`` as a heatmap; ``passing`` the share drawn as the boundary.

    Cell films are looked for among ``names`` (None: the files in ``root/cells``).
    """
    found = markdown.tables(text)
    if not found:
        return None
    table = found[0]
    films = cell_films(root, names)
    grips = [_number(h) for h in table.head[1:]]
    rows, missing = [], 0
    for row in table.rows:
        speed = _number(row[0])
        cells = []
        for grip, cell in zip(grips, row[1:], strict=False):
            m = _SHARE.search(cell)
            ok, n = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
            film = ""
            if speed is not None and grip is not None:
                film = next((f for (s, g), f in films.items() if math.isclose(s, speed, abs_tol=1e-9)
                             and math.isclose(g, grip, abs_tol=1e-9)), "")
            short = _INFEASIBLE.search(cell)
            why = (f"{short.group(1)} start(s) here cannot be saved by any steering; the share counts the "
                   f"{n} feasible ones") if short else ""
            cells.append(EnvelopeCell(cell, share_colour(ok, n) if m else "", film,
                                      bool(m) and n > 0 and ok / n >= passing, why))
            missing += not film and bool(m)
        rows.append((row[0], cells))
    return Envelope(table.head[0], table.head[1:], rows, missing)
