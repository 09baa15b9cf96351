"""The run page's playground in headless Chromium, from disk: it loads quietly, the car moves, it learns.

A run folder holding a race (or caravan) policy gets the panel; with the address ending in
``#playground-test`` the panel empties its table and learns at full speed for its budget, then
validates the greedy policy from every start and writes the result into ``data-*`` attributes.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest
from page_browser import CONSOLE, chromium

from learners.policy import Policy, Ties
from sim.pages import write_index
from sim.runtime.experiment import experiment


def _folder(tmp: Path, name: str, ties: Ties = "lowest-index") -> Path:
    """A run folder with an experiment's (empty) policy, as a learning run leaves its policy.json.

    ``ties``: the policy's tie rule (a race run writes "smallest-nudge", version 2; "lowest-index"
    is version 1, as the caravan's and the race's before the rule was stored).
    """
    exp = experiment(name)
    meta = {k: v for k, v in exp.policy.meta.items() if k != "learner"}
    out = tmp / f"{name}-{ties}"
    out.mkdir()
    Policy(exp.policy.grid, exp.policy.actions, exp.policy.q, exp.policy.counts, {**meta, "rule": "egreedy"},
           ties).save(out / "policy.json")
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


@pytest.mark.parametrize(("name", "least", "ties"), [("race_thesis", 20, "smallest-nudge"),
                                                     ("race_thesis", 20, "lowest-index"),
                                                     ("caravan_thesis", 30, "lowest-index")])
def test_pages_playground__learns_in_the_browser(name: str, least: int, ties: Ties, tmp_path: Path) -> None:
    """No console message; the car moved; reset + keep learning reaches the target; a screenshot not blank.

    Race: at least 20 of the 25 starts finish (the issue's acceptance); caravan: 30 of the 36 hold.
    The page's policy loads with its tie rule: a race run's version 2 (smallest nudge) or version 1.
    """
    page = _folder(tmp_path, name, ties)
    html = page.read_text(encoding="utf-8")
    found = re.search(r'id="steer-playground-data">(.*?)</script>', html, re.DOTALL)
    assert found
    data = json.loads(found.group(1))
    assert Policy.from_dict(json.loads(data["policy"])).ties == ties
    assert Policy.from_dict(json.loads(data["empty"])).ties == ("smallest-nudge" if name == "race_thesis"
                                                                else "lowest-index")
    attrs, console, pixels = _visit(page, tmp_path)
    assert console == []
    assert attrs.get("test") == "done", attrs
    assert attrs["ties"] == ties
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
