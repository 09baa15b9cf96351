"""Run pages without a browser: escaping, Markdown tables, headline figures, the policy, the envelope."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from sim import pages
from sim.commands.demo import run_folders
from sim.pages import folder, headline, markdown


def test_pages__markdown_tables_lists_and_escaped_pipes() -> None:
    text = "# T\n\n| a | b \\| c |\n|---|---|\n| 1 | 2 |\n| 3 |\n\n- one\n  - one.a\n- two\n\nend line\n"
    blocks = markdown.parse(text)
    assert [b.kind for b in blocks] == ["heading", "table", "list", "paragraph"]
    assert blocks[1].table.head == ["a", "b | c"]
    assert blocks[1].table.rows == [["1", "2"], ["3", ""]]
    assert [(i.text, i.children) for i in blocks[2].items] == [("one", ["one.a"]), ("two", [])]


def test_pages__file_text_is_escaped_never_markup(tmp_path: Path) -> None:
    (tmp_path / "summary.md").write_text("# run\n\n- finished 3/4 (75 %) <script>alert(1)</script>\n",
                                         encoding="utf-8")
    (tmp_path / "t.md").write_text('| x |\n|---|\n| <img src=x onerror="boom"> |\n', encoding="utf-8")
    html = pages.write_index(tmp_path, "<b>title</b>").read_text(encoding="utf-8")
    assert "<script>alert" not in html and "&lt;script&gt;alert(1)&lt;/script&gt;" in html
    assert '<img src=x' not in html and "&lt;img src=x" in html
    assert "&lt;b&gt;title&lt;/b&gt;" in html
    assert (tmp_path / "glossary.html").is_file()
    assert "<dd>3/4 (75 %)</dd>" in html


def test_pages__headline_from_caravan_and_race_report_lines() -> None:
    caravan = ["chosen epoch 2: last-20 mean 150.0; P̄21 0.676; antidiagonal symmetry broken in 3 of 24",
               "validation on physics, each epoch's policy: mean 30.1 (range 20–36) of 36 starts",
               "validation of the policy on physics: 36/36 (100 %) starts reach 100 steps; LQR 36/36 (100 %)"]
    race = ["egreedy on thesis: 200 episodes, stopped at P̄21 ≥ 0.9, 9035 learning steps (thesis 9035)",
            "P21 > 0.95 in 17/25 states (thesis 17/25), P̄21 = 0.916, Σ P21 / S = 0.8",
            "validation: finished 21/25 (84 %), mean length 40"]
    assert headline.starts_finished(caravan) == "36/36 (100 %) on physics"
    assert headline.p21_bar(caravan) == "0.676"
    assert headline.starts_finished(race) == "21/25 (84 %)"
    assert headline.p21_bar(race) == "0.916"
    assert headline.learning(race, {"dt": 0.1}) == "200 episodes, 9035 steps (903.5 s of driving at Δt 0.1 s)"


def _race_policy(path: Path) -> Path:
    grid = Grid([Axis("d", "m", (0.0, 0.25, 0.5)), Axis("v", "m/s", (-1.0, 0.0, 1.0))])
    actions = ActionSet("Δα", "°", (-20.0, 0.0, 20.0))
    q = np.zeros((4, 3))
    q[1, 2] = 1.0  # d low, v high: +20
    q[2, 0] = 1.0  # d high, v low: -20
    counts = np.ones((4, 3), dtype=int)
    counts[0] = 0
    Policy(grid, actions, q, counts, {"task": "race"}).save(path)
    return path


def test_pages__policy_table_rows_larger_value_on_top_race_ties_to_no_nudge(tmp_path: Path) -> None:
    table = folder.policy_table(_race_policy(tmp_path / "policy.json"))
    assert table is not None
    assert [label for label, _ in table.rows] == ["v ∈ [0 m/s, 1 m/s)", "v ∈ [-1 m/s, 0 m/s)"]
    assert table.columns == ["d ∈ [0 m, 0.25 m)", "d ∈ [0.25 m, 0.5 m)"]
    texts = [[c.text for c in cells] for _, cells in table.rows]
    assert texts == [["+20", "+0"], ["+0", "-20"]]
    assert [[c.visited for c in cells] for _, cells in table.rows] == [[True, True], [False, True]]
    assert table.rows[0][1][0].colour == "rgb(255,120,120)"
    assert table.rows[1][1][1].colour == "rgb(120,120,255)"


def test_pages__envelope_cells_link_their_films(tmp_path: Path) -> None:
    (tmp_path / "envelope.md").write_text(
        "### envelope\n\n| speed \\ grip | μ = 0.1 | μ = 1 |\n|---|---|---|\n| 1 m/s | 4/36 | 31/36 |\n"
        "| -2 m/s | 0/36 | 29/36 |\n", encoding="utf-8")
    (tmp_path / "cells").mkdir()
    for name in ("1_0.1.mp4", "-2_1.mp4"):
        (tmp_path / "cells" / name).write_bytes(b"")
    env = folder.scan(tmp_path).envelope
    assert env is not None
    assert [[(c.text, c.film, c.passes) for c in cells] for _, cells in env.rows] == [
        [("4/36", "cells/1_0.1.mp4", False), ("31/36", "", True)],
        [("0/36", "", False), ("29/36", "cells/-2_1.mp4", True)]]
    assert env.missing_films == 2
    html = pages.write_index(tmp_path, "robustness").read_text(encoding="utf-8")
    assert '<a href="cells/-2_1.mp4">29/36</a>' in html


def test_pages__demo_groups_files_by_run_folder(tmp_path: Path) -> None:
    steps = [("a", [tmp_path / "x" / "1.md", tmp_path / "x" / "sub" / "2.png"]),
             ("b", [tmp_path / "y" / "3.md"]), ("c", [tmp_path / "x" / "4.md", tmp_path / "top.md"])]
    assert run_folders(tmp_path, steps) == [("a + c", tmp_path / "x"), ("b", tmp_path / "y")]


def test_pages__steer_pages_writes_every_run_page_and_an_index_newest_first(tmp_path: Path, capsys) -> None:
    import os

    from sim.commands.main import main
    from sim.report import Verdict, write_summary

    runs = tmp_path / "runs"
    for k, (name, finished) in enumerate((("old", 0), ("new", 23), ("mid", 20))):
        out = runs / name
        out.mkdir(parents=True)
        verdict = Verdict("race learn", finished, 23, 25, why_infeasible="turning radius")
        verdict.write(out)
        write_summary(out, f"steer race learn {name}", [verdict.headline()])
        for f in ("verdict.json", "summary.md"):
            os.utime(out / f, (1_000_000 + k * 100, 1_000_000 + k * 100))
    os.utime(runs / "mid" / "verdict.json", (1_000_050, 1_000_050))
    os.utime(runs / "mid" / "summary.md", (1_000_050, 1_000_050))
    (runs / "not-a-run").mkdir()
    assert main(["pages", str(runs)]) == 0
    assert "page: " in capsys.readouterr().out
    index = (runs / "index.html").read_text(encoding="utf-8")
    assert [m for m in ("new/", "mid/", "old/") if m in index] == ["new/", "mid/", "old/"]
    assert index.index("new/index.html") < index.index("mid/index.html") < index.index("old/index.html")
    assert "not-a-run" not in index
    assert 'class="none">nothing finished (0 of 23 feasible starts' in index
    assert "every feasible start finished (23 of 23; 2 starts are infeasible: turning radius)" in index
    for name in ("old", "new", "mid"):
        page = (runs / name / "index.html").read_text(encoding="utf-8")
        assert '<h1 id="verdict"' in page and 'href="../index.html"' in page  # back to the index of runs
    assert main(["pages", str(runs / "new")]) == 0  # one run folder: its own page
    assert (runs / "new" / "index.html").is_file()
