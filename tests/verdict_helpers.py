"""The one-verdict check (issue 27): console, summary.md and page lead with ``verdict.json``'s headline."""

from __future__ import annotations

import html as html_lib
import json
import re
from pathlib import Path

from sim.pages import markdown
from sim.report import Verdict

_H1 = re.compile(r'<h1 id="verdict" class="verdict (\w+)">(.*?)</h1>', re.S)


def _first_heading(page: Path) -> tuple[str, str]:
    html = page.read_text(encoding="utf-8")
    first = re.search(r"<h([1-6])[^>]*>", html)
    assert first is not None and first.group(1) == "1"
    m = _H1.search(html)
    assert m is not None and m.start() == first.start(), "the verdict is the page's first heading"
    return m.group(1), html_lib.unescape(m.group(2))


def _check(out: Path, stdout: str) -> Verdict:
    doc = json.loads((out / "verdict.json").read_text(encoding="utf-8"))
    verdict = Verdict.from_dict(doc)
    assert doc["headline"] == verdict.headline()
    lines = [line for line in stdout.splitlines() if line.strip()]
    assert lines[0] == verdict.headline(), "the console leads with the verdict"
    summary = markdown.parse((out / "summary.md").read_text(encoding="utf-8"))
    items = next(b for b in summary if b.kind == "list").items
    assert items[0].text == verdict.headline(), "summary.md leads with the verdict"
    status, heading = _first_heading(out / "index.html")
    assert (status, heading) == (verdict.status, verdict.headline())
    assert 0 <= verdict.finished <= verdict.feasible <= verdict.total
    page = (out / "index.html").read_text(encoding="utf-8")
    for command, _ in verdict.next:
        assert command.startswith("steer ") and command.replace("&", "&amp;") in page
    assert (out / "summary.md").read_text(encoding="utf-8").count("## What next") == int(bool(verdict.next))
    return verdict
