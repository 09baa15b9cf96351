"""One HTML page per run folder (``index.html``), a glossary beside it, and the demo's index of runs.

Pages are static files with relative links that open from disk: no server, no CDN, no framework;
a few lines of plain JavaScript drive the film sliders and report any film or picture that does
not load into the page itself (``#problems``, ``data-error``, ``data-duration``), where a
browser test reads them. They come from Jinja2 templates (``sim/pages/templates``) with
autoescaping on for every template, so text read from a run's files never becomes markup. A
page holds nothing that differs between two runs of the same seed (no times, hosts or executor:
those stay in ``run.json``), so it is as byte-identical as the rest of the folder.

Call :func:`write_index` once at the end of a command with its ``--out`` folder and the files
the run wrote there: the page shows those and reads no other file (:mod:`sim.pages.folder`,
:mod:`sim.pages.reading`).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from sim import atomic
from sim.pages import folder, markdown, playground, reading
from sim.pages import headline as found
from sim.pages.glossary import ENTRIES
from sim.report import summary_list

INDEX = "index.html"
DEMO_MARK = ".steer-demo"  # beside a demo's run folders: their pages link up to its index
GLOSSARY = "glossary.html"


@functools.cache
def _environment():  # noqa: ANN202 - jinja2.Environment, imported lazily (commands that never write pages)
    import jinja2

    return jinja2.Environment(loader=jinja2.PackageLoader("sim.pages", "templates"),
                              autoescape=True, undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)


def render(template: str, **context: object) -> str:
    """Render one template of ``sim/pages/templates`` (autoescaped)."""
    return _environment().get_template(template).render(**context)


def write_glossary(out_dir: Path) -> Path:
    """``glossary.html`` in ``out_dir``: every word a page uses, plain language first."""
    return atomic.write_text(out_dir / GLOSSARY, render("glossary.html.j2", title="Glossary", nav=[],
                                                        entries=ENTRIES))


def _groups(blocks: list[markdown.Block]) -> list[list[list[markdown.Block]]]:
    """Blocks cut at headings into parts; a part titled "thesis" goes beside the part before it."""
    parts: list[list[markdown.Block]] = []
    for b in blocks:
        if b.kind == "heading" or not parts:
            parts.append([])
        parts[-1].append(b)
    groups: list[list[list[markdown.Block]]] = []
    for part in parts:
        first = part[0]
        if groups and first.kind == "heading" and "thesis" in first.text.lower() and len(groups[-1]) == 1:
            groups[-1].append(part)
        else:
            groups.append([part])
    return groups


def _report_lines(run: folder.RunFolder, report: Sequence[str]) -> list[str]:
    if report:
        return list(report)
    lines = []
    for b in run.summary:
        if b.kind == "list":
            for item in b.items:
                lines += [item.text, *item.children]
        elif b.kind == "paragraph":
            lines.append(b.text)
    for s in run.sections:
        lines += [b.text for b in s.blocks if b.kind == "paragraph"]
        lines += _ours_p21_bar(s.blocks)
    return lines


def _ours_p21_bar(blocks: list[markdown.Block]) -> list[str]:
    """``P̄21 = 0.563`` from a thesis-beside-ours table with a P̄21 column (race Table 5.8.3)."""
    lines = []
    for b in blocks:
        t = b.table
        column = next((i for i, h in enumerate(t.head) if "P̄21" in h), None) if t else None
        if t is not None and column is not None:
            lines += [f"P̄21 = {row[column]}" for row in t.rows if "ours" in row]
    return lines


def _figures(out_dir: Path, run: folder.RunFolder, report: Sequence[str]) -> dict[str, str]:
    meta = found.read_json(out_dir / "policy.json").get("meta", {}) if "policy.json" in run.names else {}
    return found.figures(_report_lines(run, report), meta if isinstance(meta, dict) else {})


def write_index(out_dir: Path, title: str, *, headline: Mapping[str, str] | None = None,
                report: Sequence[str] = (), files: Iterable[str] | None = None) -> Path:
    """Write ``out_dir/index.html`` (and ``glossary.html`` beside it) for what ``out_dir`` holds.

    Args:
        out_dir: a run's ``--out`` folder.
        title: the page title, e.g. ``"steer caravan learn (seed 2026)"``.
        headline: label → value shown first; by default found in the run's report (``report``,
            else ``summary.md``), and ``policy.json`` (:mod:`sim.pages.headline`).
        report: the run's report lines, for a folder without ``summary.md`` (shown as its report).
        files: the files the run wrote (relative to ``out_dir``), the only ones the page reads;
            None: the regular files in ``out_dir`` (and ``cells/``), for a folder no run wrote.
    """
    return _write(Path(out_dir), title, headline, report, files)[0]


def _write(out_dir: Path, title: str, headline: Mapping[str, str] | None,
           report: Sequence[str], files: Iterable[str] | None = None) -> tuple[Path, dict[str, str]]:
    run = folder.scan(out_dir, files)
    if report and not run.summary:
        run.summary = markdown.parse(summary_list(report))
    figures = dict(headline) if headline is not None else _figures(out_dir, run, report)
    sections = [{"name": s.name, "groups": _groups(s.blocks)} for s in run.sections]
    write_glossary(out_dir)
    nav = [("all runs of the demo", "../index.html")] if _in_demo(out_dir) else []
    html = render("run.html.j2", title=title, nav=nav, headline=figures, run=run, sections=sections)
    html = playground.insert(html, out_dir)  # the live panel of a race or caravan run (its own module)
    return atomic.write_text(out_dir / INDEX, html), figures


def _in_demo(out_dir: Path) -> bool:
    return (out_dir.parent / DEMO_MARK).is_file()


def write_demo_index(media: Path, runs: Sequence[tuple[str, Path]], title: str = "steer demo",
                     files: Mapping[Path, Iterable[str]] | None = None) -> tuple[Path, list[dict[str, str]]]:
    """A page in each run folder of ``runs`` (title, folder), and ``media/index.html`` linking them all.

    ``files``: per run folder, the files the demo wrote there (the only ones its page reads; a
    folder left out: its own regular files). Returns the index page and each run's headline
    figures (label → value), in ``runs``' order.
    """
    media = Path(media)
    media.mkdir(parents=True, exist_ok=True)
    atomic.write_text(media / DEMO_MARK, "the run folders beside this file link back to index.html\n")
    rows: list[dict[str, Any]] = []
    headlines: list[dict[str, str]] = []
    for name, out_dir in runs:
        page, figures = _write(Path(out_dir), name, None, (), (files or {}).get(Path(out_dir)))
        headlines.append(figures)
        rows.append({"title": name, "page": reading.href(Path(os.path.relpath(page, media)).as_posix()),
                     "headline": figures})
    write_glossary(media)
    index = atomic.write_text(media / INDEX, render("demo.html.j2", title=title, nav=[], runs=rows))
    return index, headlines
