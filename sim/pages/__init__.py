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
:mod:`sim.pages.reading`). A page leads with the run's verdict
(``verdict.json``, :class:`sim.report.Verdict`: the same words as the console's first line and
``summary.md``'s first item), then its films, then what to run next, then the tables under
their thesis names in words. A run folder inside a media folder (one holding the demo's mark,
or named ``media``) also refreshes that folder's index of every run (:func:`write_media_index`).
"""

from __future__ import annotations

import functools
import html as html_lib
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from markupsafe import Markup

from learners.errors import InputError
from sim import atomic
from sim.pages import folder, markdown, playground, reading
from sim.pages import headline as found
from sim.pages.glossary import ENTRIES
from sim.report import Verdict, read_verdict, summary_list

INDEX = "index.html"
DEMO_MARK = ".steer-demo"  # in a folder of runs (the demo's, steer pages DIR): pages link up to its index
GLOSSARY = "glossary.html"
THUMBS = ".thumbs"  # the media index's thumbnails (one frame of each run's film)
THUMB_WIDTH = 240  # [px] at most


@functools.cache
def _environment():  # noqa: ANN202 - jinja2.Environment, imported lazily (commands that never write pages)
    import jinja2

    return jinja2.Environment(loader=jinja2.PackageLoader("sim.pages", "templates"),
                              autoescape=True, undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)


def render(template: str, **context: object) -> str:
    """Render one template of ``sim/pages/templates`` (autoescaped)."""
    return _environment().get_template(template).render(**context)


def write_glossary(out_dir: Path, nav: Sequence[tuple[str, str]] = ()) -> Path:
    """``glossary.html`` in ``out_dir``: every word a page uses, plain language first; ``nav`` links back."""
    page = render("glossary.html.j2", title="Glossary: what the words mean", nav=list(nav), entries=ENTRIES,
                  glossary=False)
    return atomic.write_text(out_dir / GLOSSARY, page)


SECTION_WORDS = {  # file stem → what the table shows, in words (the thesis's number goes first)
    "table": "how often each rule picks the best arm",
    "table_2_11_1": "the chance the best-looking action is the best (PMSMMPM)",
    "p21": "how sure the learner is of its best action in each state",
    "table_4_3_1_visits": "how often learning visited each state",
    "table_4_3_2_policy": "the steering learnt in each state",
    "table_4_3_3_validation": "the policy from every start",
    "table_5_5_1_linear": "the linear policy",
    "table_5_5_2_reference_policy": "the thesis's reference policy",
    "table_5_7_1_p21": "how sure the learner is in each state (P21)",
    "table_5_7_2_policy": "the steering learnt in each state",
    "table_5_8_3_convergence": "whether learning has converged (P̄21)",
    "validation": "every start, one row each",
    "transfer": "learnt on one model, validated on another",
}
_NUMBERED = re.compile(r"^(table|fig)_(\d+)_(\d+)_(\d+)(?:_(.*))?$")


def section_title(name: str, blocks: Sequence[markdown.Block] = ()) -> str:
    """``Table 5.7.1 — how sure the learner is in each state (P21)``: a file's title in words."""
    stem = Path(name).stem
    words = SECTION_WORDS.get(stem)
    m = _NUMBERED.match(stem)
    if stem == "table" and any("2.7.1" in b.text for b in blocks if b.kind == "heading"):
        return f"Table 2.7.1 — {words}"
    if m:
        kind = "Table" if m.group(1) == "table" else "Fig."
        what = words or (m.group(5) or "").replace("_", " ")
        return f"{kind} {m.group(2)}.{m.group(3)}.{m.group(4)} — {what}"
    if words:
        return words[0].upper() + words[1:]
    heading = next((b.text for b in blocks if b.kind == "heading"), "")
    return heading or stem.replace("_", " ")


def figure_caption(name: str) -> str:
    """``Fig. 5.7.3 — validation`` from ``fig_5_7_3_validation.png``; other names as they are."""
    m = _NUMBERED.match(Path(name).stem)
    if not m:
        return name
    kind = "Table" if m.group(1) == "table" else "Fig."
    return f"{kind} {m.group(2)}.{m.group(3)}.{m.group(4)} — {(m.group(5) or '').replace('_', ' ')}"


def _groups(section: folder.Section) -> list[list[Markup]]:
    """A file's parts (cut at headings) as HTML; a part titled "thesis" goes beside the part before it."""
    groups: list[list[Markup]] = []
    for part in markdown.parts(section.text):
        first = markdown.parse(part)[:1]
        thesis = bool(first) and first[0].kind == "heading" and "thesis" in first[0].text.lower()
        if groups and thesis and len(groups[-1]) == 1:
            groups[-1].append(markdown.html(part, shift=1))
        else:
            groups.append([markdown.html(part, shift=1)])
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


def _figures(out_dir: Path, run: folder.RunFolder, report: Sequence[str],
             verdict: Verdict | None) -> dict[str, str]:
    """The facts under the verdict: the verdict's own (one source), else what the report printed."""
    if verdict is not None:
        return dict(verdict.facts)
    meta = found.read_json(out_dir / "policy.json").get("meta", {}) if "policy.json" in run.names else {}
    return found.figures(_report_lines(run, report), meta if isinstance(meta, dict) else {})


def write_index(out_dir: Path, title: str, *, headline: Mapping[str, str] | None = None,
                report: Sequence[str] = (), files: Iterable[str] | None = None) -> Path:
    """Write ``out_dir/index.html`` (and ``glossary.html`` beside it) for what ``out_dir`` holds.

    Args:
        out_dir: a run's ``--out`` folder.
        title: the page title, e.g. ``"steer caravan learn (seed 2026)"``.
        headline: label → value shown first; by default the run's ``verdict.json`` facts, else
            found in its report (``report``, else ``summary.md``) (:mod:`sim.pages.headline`).
        report: the run's report lines, for a folder without ``summary.md`` (shown as its report).
        files: the files the run wrote (relative to ``out_dir``), the only ones the page reads;
            None: the regular files in ``out_dir`` (and ``cells/``), for a folder no run wrote.
    """
    out_dir = Path(out_dir)
    page = _write(out_dir, title, headline, report, files)[0]
    media = out_dir.resolve().parent
    if _is_media(media):
        write_media_index(media)
    return page


def _is_media(folder_: Path) -> bool:
    return (folder_ / DEMO_MARK).is_file() or folder_.name == "media"


def _write(out_dir: Path, title: str, headline: Mapping[str, str] | None,
           report: Sequence[str], files: Iterable[str] | None = None) -> tuple[Path, dict[str, str]]:
    run = folder.scan(out_dir, files)
    if report and not run.summary:
        run.summary_text = summary_list(report) + "\n"
        run.summary = markdown.parse(run.summary_text)
    verdict = read_verdict(out_dir)
    figures = dict(headline) if headline is not None else _figures(out_dir, run, report, verdict)
    sections = [{"name": section_title(s.name, s.blocks), "file": s.name, "groups": _groups(s)}
                for s in run.sections]
    nav = [("all runs", "../index.html")] if _is_media(out_dir.resolve().parent) else []
    write_glossary(out_dir, [("back to the run", INDEX), *nav])
    html = render("run.html.j2", title=title, nav=nav, headline=figures, run=run, sections=sections,
                  verdict=verdict, report=markdown.html(_without_next(run.summary_text), shift=2),
                  figure_caption=figure_caption, glossary=True)
    html = playground.insert(html, out_dir)  # the live panel of a race or caravan run (its own module)
    return atomic.write_text(out_dir / INDEX, html), figures


def _without_next(text: str) -> str:
    """``summary.md`` without its "What next" part (the page shows the verdict's own)."""
    return "".join(p for p in markdown.parts(text) if not p.lstrip("#").strip().startswith("What next"))


def verdict_line(out_dir: Path) -> str:
    """The run's verdict headline, or "" without a ``verdict.json``."""
    verdict = read_verdict(out_dir)
    return verdict.headline() if verdict is not None else ""


def write_demo_index(media: Path, runs: Sequence[tuple[str, Path]], title: str = "steer demo",
                     files: Mapping[Path, Iterable[str]] | None = None) -> tuple[Path, list[dict[str, str]]]:
    """A page in each run folder of ``runs`` (title, folder), and ``media/index.html`` listing every run.

    ``files``: per run folder, the files the demo wrote there (the only ones its page reads; a
    folder left out: its own regular files). Returns the index page and each run's headline
    figures (label → value), in ``runs``' order.
    """
    media = Path(media)
    media.mkdir(parents=True, exist_ok=True)
    atomic.write_text(media / DEMO_MARK, "the run folders beside this file link back to index.html\n")
    headlines = [_write(Path(out_dir), name, None, (), (files or {}).get(Path(out_dir)))[1]
                 for name, out_dir in runs]
    return write_media_index(media, title), headlines


_TITLE = re.compile(r"<title>(.*?)</title>", re.S)


def page_title(out_dir: Path) -> str:
    """The title of the run's page as written, else the folder's name."""
    text = reading.read_text(out_dir / INDEX)  # capped, no links followed
    m = _TITLE.search(text[:4000]) if text is not None else None
    return html_lib.unescape(m.group(1)).strip() if m else out_dir.name


def run_folders(media: Path) -> list[Path]:
    """Folders directly under ``media`` that hold a run (a page, a summary, a verdict or run.json)."""
    marks = (INDEX, "summary.md", "run.json", "verdict.json")
    return sorted(p for p in media.iterdir() if p.is_dir() and not p.name.startswith(".")
                  and any((p / m).is_file() for m in marks))


def _kind(out_dir: Path, verdict: Verdict | None) -> str:
    """``race learn``: the verdict's kind, else the command of ``run.json``, else from the page title."""
    if verdict is not None:
        return verdict.kind
    command = found.read_json(out_dir / "run.json").get("command")
    if isinstance(command, str) and command:
        return command
    words = page_title(out_dir).lower().removeprefix("steer ").split()
    if words and words[0] == "bandit":
        return "bandit"
    return " ".join(words[:2]) if len(words) >= 2 and words[0] in ("race", "caravan") else "other"


def _when(out_dir: Path) -> float:
    """When the run wrote its results (newest first): not its page, which ``steer pages`` rewrites."""
    for name in ("run.json", "verdict.json", "summary.md", INDEX):
        try:
            return (out_dir / name).stat().st_mtime
        except OSError:
            continue
    return 0.0


def thumbnail(out_dir: Path, media: Path) -> str:
    """A frame of the run's validation film (else any film, else a figure) as a small PNG; "" if none."""
    own = reading.is_file  # regular files only: a link (to a device, a huge file) is never decoded
    films = sorted((p for p in out_dir.glob("*.mp4") if own(p)),
                   key=lambda p: (p.stem != "validation", p.name))
    films += sorted(p for p in out_dir.glob("*.gif") if own(p) and not p.with_suffix(".mp4").is_file())
    if not films:
        pngs = sorted((p for p in out_dir.glob("*.png") if own(p)),
                      key=lambda p: ("validation" not in p.name, p.name))
        return reading.href(Path(os.path.relpath(pngs[0], media)).as_posix()) if pngs else ""
    film = films[0]
    thumb = media / THUMBS / f"{out_dir.name}.png"
    if not thumb.is_file() or thumb.stat().st_mtime < film.stat().st_mtime:
        from sim.render.writer import last_frame, write_png

        try:
            frame = last_frame(film)
        except (OSError, RuntimeError, StopIteration):
            return ""
        step = max(1, -(-frame.shape[1] // THUMB_WIDTH))
        thumb.parent.mkdir(parents=True, exist_ok=True)
        write_png(thumb, frame[::step, ::step])
    return reading.href(Path(os.path.relpath(thumb, media)).as_posix())


def write_media_index(media: Path, title: str = "steer: every run") -> Path:
    """``media/index.html``: every run folder under ``media``, by kind, newest first, with its verdict."""
    media = Path(media)
    rows: dict[str, list[dict[str, Any]]] = {}
    for out_dir in sorted(run_folders(media), key=_when, reverse=True):
        verdict = read_verdict(out_dir)
        page = out_dir / INDEX
        link = f"{out_dir.name}/{INDEX}" if page.is_file() else f"{out_dir.name}/"
        rows.setdefault(_kind(out_dir, verdict), []).append({
            "title": page_title(out_dir), "page": reading.href(link), "verdict": verdict,
            "thumb": thumbnail(out_dir, media), "name": out_dir.name})
    kinds = sorted(rows, key=lambda k: (k.startswith("bandit") or k == "other", k))
    write_glossary(media, [("all runs", INDEX)])
    return atomic.write_text(media / INDEX, render("demo.html.j2", title=title, nav=[],
                                                   kinds=[(k, rows[k]) for k in kinds], glossary=True))


def write_pages(root: Path) -> Path:
    """``steer pages DIR``: the page of ``DIR`` (a run folder) or of every run folder in it, and the index."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"{root}: not a folder")
    inner = run_folders(root)
    if not inner:
        _write(root, page_title(root), None, ())
        return root / INDEX
    atomic.write_text(root / DEMO_MARK, "the run folders beside this file link back to index.html\n")
    for out_dir in inner:  # the mark first: each page links back to the index, later runs refresh it
        _write(out_dir, page_title(out_dir), None, ())
    return write_media_index(root)
