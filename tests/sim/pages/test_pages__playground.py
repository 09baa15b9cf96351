"""The run page's playground in headless Chromium, from disk: it loads quietly, the car moves, it learns.

A run folder holding a race (or caravan) policy gets the panel; with the address ending in
``#playground-test`` the panel empties its table and learns at full speed for its budget, then
validates the greedy policy from every start and writes the result into ``data-*`` attributes.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
from page_browser import CONSOLE, chromium

from sim.pages import write_index
from sim.runtime.experiment import experiment


def _folder(tmp: Path, name: str) -> Path:
    """A run folder with an experiment's (empty) policy, as a learning run leaves its policy.json."""
    exp = experiment(name)
    meta = {k: v for k, v in exp.policy.meta.items() if k != "learner"}
    out = tmp / name
    out.mkdir()
    type(exp.policy)(exp.policy.grid, exp.policy.actions, exp.policy.q, exp.policy.counts,
                     {**meta, "rule": "egreedy"}).save(out / "policy.json")
    write_index(out, f"steer {name}")
    return out / "index.html"


def _visit(page: Path, tmp: Path) -> tuple[dict[str, str], list[str], object]:
    shot = tmp / "shot.png"
    cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--mute-audio",
           "--no-first-run", f"--user-data-dir={tmp}/profile", "--enable-logging=stderr", "--v=0",
           "--window-size=1000,1300", "--virtual-time-budget=30000", f"--screenshot={shot}", "--dump-dom",
           page.resolve().as_uri() + "#playground-test"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    tag = re.search(r'<section id="playground"[^>]*>', done.stdout)
    assert tag, "no playground panel in the page"
    attrs = dict(re.findall(r'data-([a-z]+)="([^"]*)"', tag.group(0)))
    import imageio.v3 as iio

    return attrs, [m.group(1) for m in CONSOLE.finditer(done.stderr)], iio.imread(shot)


@pytest.mark.parametrize(("name", "least"), [("race_thesis", 20), ("caravan_thesis", 30)])
def test_pages_playground__learns_in_the_browser(name: str, least: int, tmp_path: Path) -> None:
    """No console message; the car moved; reset + keep learning reaches the target; a screenshot not blank.

    Race: at least 20 of the 25 starts finish (the issue's acceptance); caravan: 30 of the 36 hold.
    """
    page = _folder(tmp_path, name)
    attrs, console, pixels = _visit(page, tmp_path)
    assert console == []
    assert attrs.get("test") == "done", attrs
    assert attrs["moved"] == "true" and int(attrs["moves"]) > 1000
    passed, total = map(int, attrs["validation"].split("/"))
    assert total == (25 if name == "race_thesis" else 36) and passed >= least, attrs
    grey = pixels[..., :3].astype(float).mean(axis=2)  # type: ignore[index]
    assert grey.std() > 5


def test_pages_playground__only_for_policies_it_can_show(tmp_path: Path) -> None:
    """A folder without a policy gets no panel; a race policy's panel comes before the policy table."""
    plain = tmp_path / "plain"
    plain.mkdir()
    (plain / "summary.md").write_text("# a run\n\n- nothing learnt\n", encoding="utf-8")
    assert "steer-playground-data" not in write_index(plain, "plain").read_text(encoding="utf-8")
    page = _folder(tmp_path, "race_thesis").read_text(encoding="utf-8")
    assert page.count('id="steer-playground-data"') == 1 and page.index('id="playground"') < page.index(
        '<section id="policy">')
