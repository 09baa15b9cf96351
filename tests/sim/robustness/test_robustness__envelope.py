"""``steer caravan|race robustness`` (issue 15 item 1): envelopes shaped by physics."""

import re

import numpy as np
import page_browser
import pytest

from sim.commands.main import main
from sim.robustness.envelope import Envelope


@pytest.fixture(scope="module")
def caravan_policy(tmp_path_factory):
    out = tmp_path_factory.mktemp("learn")
    assert main(["caravan", "learn", "--model", "kinematic", "--epochs", "2", "--no-films",
                 "--out", str(out)]) == 0
    return out / "policy.json"


def counts(text: str) -> list[list[int]]:
    """The envelope's counts by speed ascending (the table prints the fastest on top, as the heatmap).

    Each cell reads "x of F feasible" (and "; k infeasible"): x ≤ F, and F + k is every start.
    """
    rows = [line for line in text.splitlines() if re.match(r"^\| [\d.]+ m/s \|", line)]
    speeds = [float(re.match(r"^\| ([\d.]+) m/s", row).group(1)) for row in rows]
    assert speeds == sorted(speeds, reverse=True)  # one orientation: the largest speed on top
    cells = [re.findall(r"(\d+) of (\d+) feasible(?:; (\d+) infeasible)?", row) for row in rows]
    totals = {int(f) + int(k or 0) for row in cells for _, f, k in row}
    assert len(totals) == 1 and all(int(x) <= int(f) for row in cells for x, f, _ in row)
    return [[int(x) for x, _, _ in row] for row in cells][::-1]


def test_caravan_envelope__fast_on_ice_fails_where_slow_on_asphalt_holds(caravan_policy, tmp_path, capsys):
    out = tmp_path / "rob"
    assert main(["caravan", "robustness", str(caravan_policy), "--speeds", "1,4", "--grips", "0.1,0.9",
                 "--no-films", "--out", str(out)]) == 0
    grid = counts((out / "envelope.md").read_text())
    assert grid[0][1] >= 30  # the thesis's setting (1 m/s, dry asphalt): acceptance ≥ 30/36
    assert grid[1][0] <= 10  # 4 m/s on ice: acceptance ≤ 10/36
    assert grid[1][0] <= grid[1][1] and grid[1][0] <= grid[0][0]  # less grip or more speed never helps here
    assert (out / "envelope.png").stat().st_size > 10_000
    assert "Worst start of each cell under 80 %" in capsys.readouterr().out


def test_caravan_envelope__processes_give_the_same_bytes(caravan_policy, tmp_path):
    texts = []
    for name, extra in (("a", []), ("b", ["--executor", "process", "--workers", "2"])):
        assert main(["caravan", "robustness", str(caravan_policy), "--speeds", "2", "--grips", "0.1,0.5",
                     "--no-films", "--out", str(tmp_path / name), *extra]) == 0
        texts.append((tmp_path / name / "envelope.md").read_bytes())
    assert texts[0] == texts[1]


def test_race_envelope__ice_finishes_nothing_and_dry_asphalt_some(tmp_path):
    learn = tmp_path / "learn"
    assert main(["race", "learn", "--films", "none", "--out", str(learn)]) == 0
    out = tmp_path / "rob"
    assert main(["race", "robustness", str(learn / "policy.json"), "--speeds", "1", "--grips", "0.1,0.9",
                 "--out", str(out)]) == 0
    (ice, dry), = counts((out / "envelope.md").read_text())
    assert ice < 10 and dry >= 10  # acceptance: < 10 of 25 on ice (the game car: 1; the nudge interface: 0)
    films = sorted(p.name for p in (out / "cells").iterdir())
    assert "1_0.9.mp4" in films  # the thesis's cell is always filmed
    visit = page_browser.visit(out / "index.html")  # the run's page, in headless Chromium
    assert visit.problems == []
    assert "cells/1_0.9.mp4" in (out / "index.html").read_text()  # its heatmap cell links the film


@pytest.mark.parametrize("value, words", [("", "expected comma-separated numbers > 0"),
                                          ("1,,2", "expected comma-separated numbers > 0"),
                                          ("1,-2", "must be a number in"),
                                          ("1,x", "expected a number, got 'x'"),
                                          ("1,1", "must be distinct")])
def test_robustness__bad_lists_are_one_line_errors(value, words, tmp_path, capsys):
    for command in (["caravan", "robustness", "p.json"], ["race", "robustness", "p.json"]):
        with pytest.raises(SystemExit) as stop:
            main([*command, "--speeds", value, "--out", str(tmp_path)])
        assert stop.value.code == 2
        err = capsys.readouterr().err
        assert words in err and len(err.strip().splitlines()) == 1


def test_envelope__boundary_cells_and_the_thesis_cell():
    kept = np.array([[36, 36, 36], [36, 20, 10], [5, 5, 5]])
    env = Envelope((1.0, 2.0, 3.0), (0.1, 0.5, 0.9), 36, kept, {}, "kept", (1.0, 0.9))
    inside = kept >= 0.8 * 36
    for i, j in env.boundary():
        near = [inside[a, b] for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
                if 0 <= a < 3 and 0 <= b < 3]
        assert any(n != inside[i, j] for n in near) or (i, j) == env.home_cell()
    assert env.home_cell() == (0, 2) and (0, 2) in env.boundary()
    assert (2, 2) not in env.boundary()  # outside, with only outside neighbours
    assert env.cell_name(1, 0) == "2_0.1"
