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
    """``summary.md``: the report lines as a Markdown list (indented lines nested) under ``title``.

    With a ``verdict.json`` in ``out_dir`` (:class:`Verdict`), its commands follow as "What next".
    """
    text = f"# {md_text(title)}\n\n" + summary_list(lines) + "\n"
    verdict = read_verdict(out_dir)
    if verdict is not None and verdict.next:
        text += "\n## What next\n\n" + "".join(f"- `{command}`: {why}\n" for command, why in verdict.next)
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


VERDICT = "verdict.json"  # beside summary.md: the run's headline, read by its page and the media index


@dataclass(frozen=True)
class Verdict:
    """What a run found, in the words its console report, ``summary.md`` and page lead with.

    One record (``verdict.json``) per run folder: the console's first line, ``summary.md``'s first
    item and the page's first heading are all :meth:`headline` of it, so they cannot disagree.
    Feasible starts (those some policy could save: the race's turning-radius test 5.7.1, the
    caravan's strongest correcting steering) are the denominator; infeasible ones are named apart.

    Attributes:
        kind: the command, e.g. ``"race learn"``.
        finished: feasible starts the policy finished (race) or kept from jack-knifing (caravan).
        feasible: starts some policy could save.
        total: every start validated.
        done: the verb for a start that succeeded: ``"finished"`` / ``"survived"``.
        why_infeasible: why a start is infeasible (``"tighter than the car can turn, 5.7.1"``).
        facts: label → value shown after the headline (learning time, P̄21, the model validated on).
        next: commands that follow from this result, each with a short reason (``(command, why)``).
        unit: what is counted: ``"start"``, or ``"setting"`` for a robustness envelope's cells.
        rule: when one counts, in words, appended to the headline (``"≥ 80 % of its feasible starts"``).
    """

    kind: str
    finished: int
    feasible: int
    total: int
    done: str = "finished"
    why_infeasible: str = ""
    facts: tuple[tuple[str, str], ...] = ()
    next: tuple[tuple[str, str], ...] = ()
    unit: str = "start"
    rule: str = ""

    @property
    def status(self) -> str:
        """``all`` (every feasible start), ``some``, ``none`` (nothing succeeded) or ``impossible``."""
        if self.feasible == 0:
            return "impossible"
        if self.finished >= self.feasible:
            return "all"
        return "none" if self.finished == 0 else "some"

    @property
    def infeasible(self) -> int:
        """Starts no policy can save."""
        return self.total - self.feasible

    def headline(self) -> str:
        """``every feasible start finished (23 of 23; 2 starts are infeasible: …)``, ``nothing finished``."""
        unit, units = self.unit, f"{self.unit}s"
        aside = ""
        if self.infeasible:
            why = f": {self.why_infeasible}" if self.why_infeasible else ""
            are = f"{units} are" if self.infeasible != 1 else f"{unit} is"
            aside = f"; {self.infeasible} {are} infeasible{why}"
        rule = f" — {self.rule}" if self.rule else ""
        feasible = "feasible " if self.infeasible else ""
        if self.status == "impossible":
            return f"no {unit} is feasible (0 of {self.total}{aside.replace('; ', ': ', 1)}){rule}"
        if self.status == "all":
            return f"every {feasible}{unit} {self.done} ({self.finished} of {self.feasible}{aside}){rule}"
        if self.status == "none":
            nothing = "nothing" if unit == "start" else f"no {unit}"
            return f"{nothing} {self.done} (0 of {self.feasible} {feasible}{units}{aside}){rule}"
        aside = aside.replace(";", " —", 1)
        return f"{self.finished} of {self.feasible} {feasible}{units} {self.done}{aside}{rule}"

    def to_dict(self) -> dict[str, object]:
        """The JSON object of ``verdict.json`` (the headline included, for readers without Python)."""
        return {"kind": self.kind, "headline": self.headline(), "status": self.status,
                "finished": self.finished, "feasible": self.feasible, "total": self.total, "done": self.done,
                "why_infeasible": self.why_infeasible, "facts": [list(f) for f in self.facts],
                "next": [list(n) for n in self.next],
                "unit": self.unit, "rule": self.rule}

    @classmethod
    def from_dict(cls, doc: Mapping[str, object]) -> Verdict:
        """The verdict of a ``verdict.json`` object; ValueError when a field is missing or mistyped."""
        def pairs(key: str) -> tuple[tuple[str, str], ...]:
            value = doc.get(key, [])
            ok = isinstance(value, list) and all(
                isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) for x in p) for p in value)
            if not ok or not isinstance(value, list):
                raise ValueError(f"{key}: a list of [text, text] pairs")
            return tuple((p[0], p[1]) for p in value)

        counts: list[int] = []
        for key in ("finished", "feasible", "total"):
            c = doc.get(key)
            if not isinstance(c, int) or isinstance(c, bool) or c < 0:
                raise ValueError(f"{key}: a count ≥ 0")
            counts.append(c)
        texts = [doc.get(k, "") for k in ("kind", "done", "why_infeasible", "unit", "rule")]
        if not all(isinstance(t, str) for t in texts):
            raise ValueError("kind, done, why_infeasible, unit, rule: text")
        kind, done, why, unit, rule = (str(t) for t in texts)
        return cls(kind, counts[0], counts[1], counts[2],
                   done or "finished", why, pairs("facts"), pairs("next"), unit or "start", rule)

    def write(self, out_dir: Path) -> Path:
        """``out_dir/verdict.json``."""
        import json

        return atomic.write_text(Path(out_dir) / VERDICT, json.dumps(self.to_dict(), indent=1,
                                                                     ensure_ascii=False) + "\n")


def read_verdict(out_dir: Path) -> Verdict | None:
    """The run's ``verdict.json``, or None when it has none or it is not a verdict."""
    import json

    path = Path(out_dir) / VERDICT
    try:
        if not path.is_file() or path.stat().st_size > 1_000_000:
            return None
        doc = json.loads(path.read_text(encoding="utf-8"))
        return Verdict.from_dict(doc) if isinstance(doc, dict) else None
    except (OSError, ValueError):
        return None


def wilson(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval of a share ``successes``/``n`` (95 % at the default z).

    (p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n), p̂ = successes/n; (0, 1) when n = 0.
    Unlike p̂ ± z·√(p̂(1−p̂)/n) it stays inside [0, 1] and is not empty at 0 or n successes.
    """
    if n <= 0:
        return 0.0, 1.0
    p = successes / n
    z2 = z * z
    centre = p + z2 / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    lo, hi = (centre - half) / (1 + z2 / n), (centre + half) / (1 + z2 / n)
    return max(0.0, lo if successes else 0.0), min(1.0, hi if successes < n else 1.0)


POOLED = ("The pooled share counts every seed's feasible starts together, with its 95 % Wilson interval "
          "(the starts taken as independent trials).")


def interval_text(successes: int, n: int) -> str:
    """``47 of 50 (94 %; 95 % interval 84–98 %)``: a share with its Wilson interval."""
    lo, hi = wilson(successes, n)
    share = round(100 * successes / n) if n else 0
    return f"{successes} of {n} ({share} %; 95 % interval {100 * lo:.0f}–{100 * hi:.0f} %)"
