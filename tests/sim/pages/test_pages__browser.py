"""A real run's page opened from disk in headless Chromium (issue #15 item 5).

The run is ``steer caravan learn`` on a tiny experiment (1 epoch, 3 episodes of ≤ 10 steps,
films), whose command writes ``index.html``. A missing browser fails these tests.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from page_browser import visit

from sim.commands.main import main

TINY = """kind = "caravan-experiment"
name = "tiny"
rig = "thesis_caravan"
epochs = 1
episodes = 3
max_steps = 10
validate_steps = 5
"""


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("browser")
    (root / "tiny.toml").write_text(TINY, encoding="utf-8")
    out = root / "run"
    assert main(["caravan", "learn", "--experiment", str(root / "tiny.toml"), "--seed", "9",
                 "--out", str(out)]) == 0
    return out


def test_pages__browser_run_page_is_clean(run_folder: Path) -> None:
    page = run_folder / "index.html"
    seen = visit(page)
    assert seen.problems == []
    films = {f["src"]: float(f["data-duration"]) for f in seen.dom.films}
    assert set(films) == {"learning.mp4", "validation.mp4"}
    assert all(d > 0 for d in films.values())
    assert "glossary.html" in seen.dom.links and "policy.json" in seen.dom.links
    assert {"fig_4_3_2_episode_length.png", "learning.gif"} <= set(seen.dom.links)
    assert seen.screenshot.shape[0] >= 1000


def test_pages__browser_checker_reports_missing_files_and_console_errors(run_folder: Path,
                                                                         tmp_path: Path) -> None:
    broken = tmp_path / "run"
    shutil.copytree(run_folder, broken)
    (broken / "validation.mp4").unlink()
    (broken / "fig_4_3_3_q_zero.png").unlink()
    page = broken / "index.html"
    html = page.read_text(encoding="utf-8")
    page.write_text(html.replace("</body>", '<script>console.error("deliberate failure 42")</script></body>'),
                    encoding="utf-8")
    problems = visit(page).problems
    assert "missing file: validation.mp4" in problems
    assert "missing file: fig_4_3_3_q_zero.png" in problems
    assert any(p.startswith("console:") and "deliberate failure 42" in p for p in problems)
    assert any(p.startswith("media failed: <video> validation.mp4") for p in problems)
    assert any(p.startswith("media failed: <img> fig_4_3_3_q_zero.png") for p in problems)
    assert "film without a duration: validation.mp4 (none)" in problems
