"""Thesis-beside-ours tables: the one way every command reports a reproduction.

A :class:`Comparison` is one number of the thesis next to ours with a tolerance; a
:class:`ComparisonTable` prints them as Markdown (terminal and file alike). Where the thesis
figure is qualitative (a shape, an order), give it as text and set ``verdict`` yourself.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from learners.episodes import ValidationRun
from sim import atomic


@dataclass(frozen=True)
class Comparison:
    """One reproduced quantity.

    Attributes:
        item: what is compared, e.g. ``"UCB"`` or ``"Table 2.11.1 row 3"``.
        params: the settings that produced it, e.g. ``"c=2"`` (may be empty).
        thesis: the thesis's value (number or text); ``None`` when the thesis has none.
        ours: our value (number or text).
        tolerance: the allowed absolute difference; ``None`` when not a numeric comparison.
        verdict: explicit pass/fail for qualitative rows; derived from the tolerance otherwise.
        note: a short explanation (why it differs, what the thesis did).
    """

    item: str
    params: str
    thesis: float | str | None
    ours: float | str
    tolerance: float | None = None
    verdict: bool | None = None
    note: str = ""

    @property
    def difference(self) -> float | None:
        """Ours − thesis, when both are numbers."""
        if isinstance(self.thesis, int | float) and isinstance(self.ours, int | float):
            return float(self.ours) - float(self.thesis)
        return None

    @property
    def within(self) -> bool | None:
        """Whether ours agrees with the thesis (``None``: nothing to judge)."""
        if self.verdict is not None:
            return self.verdict
        diff = self.difference
        if diff is None or self.tolerance is None or math.isnan(diff):
            return None
        return abs(diff) <= self.tolerance + 1e-12


def _breaking(c: str) -> bool:
    """A control character (C0, DEL, C1) or a line/paragraph separator (a line break to some readers)."""
    return c < " " or "\x7f" <= c <= "\x9f" or c in "\u2028\u2029"


def md_text(text: str) -> str:
    r"""``text`` for one line of a Markdown file: control characters and line separators escaped.

    ``\n`` and ESC are written as ``\n`` and ``\x1b``, so a name cannot add a row, a heading or a
    colour; every other character stays as it is (normal names keep their bytes).
    """
    if not any(map(_breaking, text)):
        return text
    return "".join(c.encode("unicode_escape").decode("ascii") if _breaking(c) else c for c in text)


def _fmt(value: float | str | None, digits: int) -> str:
    if value is None:
        return "—"
    if isinstance(value, str):
        return value
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    return f"{value:.{digits}f}"


def verdict_text(within: bool | None) -> str:
    """Markdown word for a verdict."""
    return {True: "yes", False: "**no**", None: "n/a"}[within]


@dataclass
class ComparisonTable:
    """A titled table of :class:`Comparison` rows.

    Attributes:
        title: e.g. ``"Table 2.7.1: % optimal action at T = 10000"``.
        rows: the comparisons.
        digits: decimals for numbers.
        unit: unit of the compared values, shown in the headers (e.g. ``"%"``).
        columns: header names for (item, params).
        notes: free text lines printed under the table.
    """

    title: str
    rows: list[Comparison] = field(default_factory=list)
    digits: int = 2
    unit: str = ""
    columns: tuple[str, str] = ("item", "parameters")
    notes: list[str] = field(default_factory=list)

    def add(self, *args: object, **kwargs: object) -> Comparison:
        """Append ``Comparison(*args, **kwargs)`` and return it."""
        row = Comparison(*args, **kwargs)  # type: ignore[arg-type]
        self.rows.append(row)
        return row

    @property
    def passed(self) -> int:
        """Rows judged within tolerance."""
        return sum(1 for r in self.rows if r.within is True)

    @property
    def failed(self) -> int:
        """Rows judged outside tolerance."""
        return sum(1 for r in self.rows if r.within is False)

    def markdown(self) -> str:
        """The table as Markdown, title first, notes after."""
        u = f" [{self.unit}]" if self.unit else ""
        head = [self.columns[0], self.columns[1], f"thesis{u}", f"ours{u}", "difference",
                "tolerance", "within tolerance", "note"]
        cells = []
        for r in self.rows:
            tol = "—" if r.tolerance is None else f"±{_fmt(r.tolerance, self.digits)}"
            row = [r.item, r.params or "—", _fmt(r.thesis, self.digits), _fmt(r.ours, self.digits),
                   _fmt(r.difference, self.digits), tol, verdict_text(r.within), r.note]
            cells.append([c.replace("|", "\\|") for c in row])
        lines = [f"### {md_text(self.title)}", "", *table_lines(head, cells)]
        if self.notes:
            lines.append("")
            lines.extend(self.notes)
        return "\n".join(lines) + "\n"

    def write(self, path: str | Path) -> Path:
        """Write the Markdown atomically to ``path``."""
        return atomic.write_text(path, self.markdown())


def markdown_grid(title: str, row_labels: list[str], col_labels: list[str],
                  cells: list[list[str]], corner: str = "") -> str:
    """A plain Markdown grid (e.g. a visit-count or policy table over an aggregation)."""
    rows = [[label, *row] for label, row in zip(row_labels, cells, strict=True)]
    return "\n".join([f"### {md_text(title)}", "", *table_lines([corner, *col_labels], rows)]) + "\n"


def table_lines(head: list[str], rows: Iterable[list[str]]) -> list[str]:
    """Lines of a plain Markdown table: the header, its rule, one line per row (cells :func:`md_text`)."""
    return ["| " + " | ".join(map(md_text, head)) + " |", "|" + "---|" * len(head),
            *("| " + " | ".join(map(md_text, row)) + " |" for row in rows)]


def share_text(ok: int, n: int) -> str:
    """``29/36 (81 %)``: ``ok`` of ``n`` runs and the percentage (``round``, half to even; 0 % if n = 0)."""
    return f"{ok}/{n} ({round(100 * ok / n) if n else 0} %)"


def write_summary(out_dir: Path, title: str, lines: Iterable[str]) -> Path:
    """``summary.md``: the report lines as a Markdown list (indented lines nested) under ``title``."""
    text = f"# {md_text(title)}\n\n" + summary_list(lines) + "\n"
    return atomic.write_text(Path(out_dir) / "summary.md", text)


def summary_list(lines: Iterable[str]) -> str:
    """Report lines as a Markdown list: a line indented by two spaces becomes a nested item.

    Each report line stays one item (a line break inside it is escaped, :func:`md_text`).
    """
    return "\n".join(f"- {md_text(line)}" if not line.startswith("  ") else f"  - {md_text(line.strip())}"
                     for line in lines)


def transfer_moves(models: Sequence[str], mean: Mapping[tuple[str, str], float], unit: str) -> str:
    """One line per pair of models: how a policy's mean ``unit`` changes moving from one to the other.

    ``mean[learnt on, validated on]``; the lines of a transfer matrix's Markdown.
    """
    lines = [f"- A policy learnt on {a}: on {b} its mean changes by {mean[a, b] - mean[a, a]:+.2f} {unit}."
             for a in models for b in models if a != b]
    return "\n".join(lines) + "\n"


def run_dt(run: ValidationRun) -> float | None:
    """The run's Δt [s] from its recorded snapshots (None when the run kept none)."""
    last = run.trajectory[-1] if run.trajectory else None
    return last.time / last.step if last is not None and last.step > 0 else None


def steps_text(steps: int, dt: float | None) -> str:
    """``"100 steps (10.0 s)"``: decision steps and, with the step's Δt [s], the seconds."""
    return f"{steps} steps" + (f" ({steps * dt:.1f} s)" if dt else "")
