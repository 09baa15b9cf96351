"""``steer race validate --jitter N``: perturbed copies of each start and a share with its Wilson interval."""

import math
import re

import numpy as np
from command_helpers import run

from learners.aggregation import Axis, Grid
from sim.race.jitter import SPREAD, jittered_starts
from sim.report import interval_text, wilson


def test_wilson__closed_forms_and_limits() -> None:
    lo, hi = wilson(5, 10)
    assert math.isclose(lo, 0.2366, abs_tol=5e-5) and math.isclose(hi, 0.7634, abs_tol=5e-5)  # symmetric
    assert wilson(0, 10) == (0.0, wilson(0, 10)[1]) and math.isclose(wilson(0, 10)[1], 0.2775, abs_tol=5e-5)
    lo, hi = wilson(10, 10)
    assert hi == 1.0 and math.isclose(lo, 1 - 0.2775, abs_tol=5e-5)  # the mirror of 0 of 10
    assert wilson(0, 0) == (0.0, 1.0)
    a, b = wilson(146, 205)
    assert a < 146 / 205 < b and b - a < 0.13  # narrows as n grows
    assert interval_text(146, 205) == "146 of 205 (71 %; 95 % interval 65–77 %)"


def test_jitter__copies_stay_in_their_cell_and_follow_the_seed() -> None:
    grid = Grid([Axis("d", "m", (0.0, 0.1, 0.2)), Axis("v", "m/s", (-1.0, 0.0, 1.0))])
    starts = [{"s": 0.1, "d": 0.05, "v": -0.5}, {"s": 0.1, "d": 0.15, "v": 0.5}]
    copies = jittered_starts(grid, starts, 50, seed=3)
    assert len(copies) == 100 and copies == jittered_starts(grid, starts, 50, seed=3)
    assert copies != jittered_starts(grid, starts, 50, seed=4)
    for k, st in enumerate(starts):
        mine = copies[50 * k: 50 * (k + 1)]
        d = np.array([c["d"] for c in mine])
        v = np.array([c["v"] for c in mine])
        assert np.all(np.abs(d - st["d"]) <= SPREAD * 0.1 + 1e-12)
        assert np.all(np.abs(v - st["v"]) <= SPREAD * 1.0 + 1e-12)
        assert d.std() > 0.01 and v.std() > 0.1  # spread out, not all at the midpoint


def test_jitter__validate_reports_a_share_with_its_interval(tmp_path, capsys) -> None:
    learnt = tmp_path / "learnt"
    assert run(["race", "learn", "thesis", "--budget", "50", "--films", "none", "--seed", "3",
                "--out", str(learnt)]) == 0
    capsys.readouterr()
    assert run(["race", "validate", str(learnt / "policy.json"), "thesis", "--model", "tyre", "--jitter", "4",
                "--films", "none", "--out", str(tmp_path / "v")]) == 0
    out = capsys.readouterr().out
    m = re.search(r"jittered starts \(4 copies of each, d ± 0\.025 m, v ± 0\.1 m/s \(heading\), seed \d+\): "
                  r"finished (\d+) of (\d+) \((\d+) %; 95 % interval (\d+)–(\d+) %\) of the feasible copies; "
                  r"(\d+) of 100 copies in all", out)
    assert m, out
    k, n, _, lo, hi, _ = (int(g) for g in m.groups())
    assert n <= 100 and lo <= round(100 * k / n) <= hi
    assert "95 % Wilson interval" in (tmp_path / "v" / "index.html").read_text(encoding="utf-8")


def test_jitter__robustness_cells_carry_their_interval(tmp_path, capsys) -> None:
    learnt = tmp_path / "learnt"
    assert run(["race", "learn", "thesis", "--budget", "50", "--films", "none", "--seed", "3",
                "--out", str(learnt)]) == 0
    out = tmp_path / "rob"
    assert run(["race", "robustness", str(learnt / "policy.json"), "--speeds", "1", "--grips", "0.2,0.9",
                "--jitter", "3", "--films", "none", "--out", str(out)]) == 0
    text = (out / "envelope.md").read_text(encoding="utf-8")
    cells = re.findall(r"(\d+) of (\d+) feasible; (\d+) infeasible \(95 % (\d+)–(\d+) %\)", text)
    assert len(cells) == 2, text
    for x, f, k, lo, hi in cells:
        assert int(f) + int(k) == 75  # 25 starts × 3 copies
        a, b = wilson(int(x), int(f))
        assert (int(lo), int(hi)) == (round(100 * a), round(100 * b))
    assert "3 jittered copies" in text
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "(95 % " in html and "**" not in html
