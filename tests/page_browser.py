"""Open a page from disk in headless Chromium (Debian's ``chromium``) and list what is wrong with it.

One browser run per page: ``--dump-dom`` after ``--virtual-time-budget`` (the page's script has
then written ``data-duration`` on each film, ``data-error`` on anything that failed to load, and
a line in ``#problems``), ``--screenshot`` of the same load, and the console read from
``--enable-logging=stderr`` (every console message of the page, which logs nothing itself).
The DOM's ``href``/``src`` are resolved against the page's folder and must exist.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import numpy as np

CONSOLE = re.compile(r":CONSOLE[:(]\d*\)?\]?\s*(.*)")
LINKED = {("a", "href"), ("img", "src"), ("video", "src"), ("source", "src"), ("link", "href"),
          ("script", "src")}


def chromium() -> str:
    """The browser's path; a missing browser fails the test (it does not skip)."""
    path = shutil.which("chromium")
    assert path, ("headless Chromium is missing: apt-get install -y --no-install-recommends chromium "
                  "(.ci/run does)")
    return path


class _Dom(HTMLParser):
    """Links, films, failed elements and the ``#problems`` lines of a dumped DOM."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[str] = []
        self.films: list[dict[str, str]] = []
        self.errors: list[str] = []
        self.problems: list[str] = []
        self.headings: list[tuple[str, str]] = []  # (h1 … h6, text) in document order
        self._in_problems = 0
        self._heading = ""

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        self.links += [a[name] for t, name in LINKED if t == tag and a.get(name)]
        if tag == "video":
            self.films.append(a)
        if "data-error" in a:
            self.errors.append(f"<{tag}> {a.get('src', '')}: {a['data-error']}")
        if re.fullmatch(r"h[1-6]", tag):
            self._heading = tag
            self.headings.append((tag, ""))
        if a.get("id") == "problems":
            self._in_problems = 1
        elif self._in_problems and tag == "li":
            self.problems.append("")

    def handle_endtag(self, tag: str) -> None:
        if tag == self._heading:
            self._heading = ""
            self.headings[-1] = (tag, " ".join(self.headings[-1][1].split()))
        if tag == "ul" and self._in_problems:
            self._in_problems = 0

    def handle_data(self, data: str) -> None:
        if self._heading:
            self.headings[-1] = (self._heading, self.headings[-1][1] + data)
        if self._in_problems and self.problems:
            self.problems[-1] += data


@dataclass
class Visit:
    """What one browser run saw."""

    page: Path
    console: list[str]
    dom: _Dom
    screenshot: np.ndarray
    problems: list[str] = field(default_factory=list)


def missing_links(page: Path, links: list[str]) -> list[str]:
    """Relative links of ``page`` whose file does not exist (fragments and queries ignored)."""
    missing = []
    for link in links:
        parts = urlsplit(link)
        if parts.scheme or parts.netloc or not parts.path:
            if parts.scheme not in ("", "file"):
                missing.append(f"not a local link: {link}")
            continue
        if not (page.parent / unquote(parts.path)).exists():
            missing.append(f"missing file: {link}")
    return sorted(set(missing))


def visit(page: Path, budget_ms: int = 6000, size: tuple[int, int] = (1200, 1600)) -> Visit:
    """Open ``page`` from disk; ``problems`` lists console messages, broken links and media, films without
    a duration, and a blank screenshot."""
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "shot.png"
        cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--mute-audio",
               "--no-first-run", f"--user-data-dir={tmp}/profile", "--enable-logging=stderr", "--v=0",
               f"--window-size={size[0]},{size[1]}", f"--virtual-time-budget={budget_ms}",
               f"--screenshot={shot}", "--dump-dom", page.resolve().as_uri()]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
        assert done.returncode == 0, f"chromium failed ({done.returncode}): {done.stderr[-2000:]}"
        import imageio.v3 as iio

        pixels = iio.imread(shot)
    console = [m.group(1) for m in CONSOLE.finditer(done.stderr)]
    dom = _Dom()
    dom.feed(done.stdout)
    v = Visit(page, console, dom, pixels)
    v.problems += [f"console: {c}" for c in console]
    v.problems += missing_links(page, dom.links)
    v.problems += [f"media failed: {e}" for e in dom.errors]
    v.problems += [f"page reported: {p.strip()}" for p in dom.problems]
    for film in dom.films:
        duration = film.get("data-duration", "")
        if not (re.fullmatch(r"\d+(\.\d+)?", duration) and float(duration) > 0):
            v.problems.append(f"film without a duration: {film.get('src', '')} ({duration or 'none'})")
    grey = pixels[..., :3].astype(float).mean(axis=2)
    if grey.std() < 5:
        v.problems.append(f"blank screenshot (grey level std {grey.std():.2f})")
    return v
