"""One source for the headline: console, summary.md and page say the same verdict (issue 27 items 1–3).

Each learn / validate / robustness command runs small; its ``verdict.json`` headline must be the
console's first line, ``summary.md``'s first item and the page's first heading, and its counts
(finished, feasible, total) must be the ones the report's own validation line prints.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from command_helpers import TINY_CARAVAN, run
from verdict_helpers import _check

from sim.report import Verdict


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("tiny") / "tiny.toml"
    path.write_text(TINY_CARAVAN, encoding="utf-8")
    return path


def test_pages__verdict_race_learn_validated_and_thesis_protocols(tmp_path: Path, capsys) -> None:
    out = tmp_path / "rounds"
    assert run(["race", "learn", "thesis", "--budget", "50", "--films", "none", "--seed", "3",
                "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    report = (out / "summary.md").read_text(encoding="utf-8")
    assert f"finished {v.finished} of {v.feasible} feasible starts" in report
    assert v.total == 25 and v.infeasible == 4  # the thesis track's s = 1, 2, 24, 25 (5.7.1)
    learning = dict(v.facts)["learning"]
    assert learning.startswith("50 episodes in 1 round (budget 50")
    steps = re.search(r"(\d+) learning steps", learning).group(1)
    assert f"50 episodes, {steps} learning steps" in report  # the report's own line: the same counts
    assert learning in (out / "index.html").read_text(encoding="utf-8")
    out = tmp_path / "thesis"
    assert run(["race", "learn", "hairpin", "--episodes", "20", "--films", "none", "--seed", "3",
                "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    assert dict(v.facts)["learning"].startswith("20 episodes;")
    commands = " | ".join(c for c, _ in v.next)
    assert ("robustness" in commands and "policy.json" in commands) if v.status == "all" else \
        "steer race learn hairpin --seeds 4" in commands


def test_pages__verdict_race_learn_nothing_finished_is_red_and_suggests_more(tmp_path: Path, capsys) -> None:
    out = tmp_path / "fast"
    assert run(["race", "learn", "thesis", "--speed", "3", "--substeps", "26", "--budget", "20",
                "--films", "none", "--seed", "1", "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    assert v.status == "none" and v.headline().startswith("nothing finished (0 of ")
    commands = [c for c, _ in v.next]
    assert "steer race learn thesis --speed 3 --substeps 26 --budget 4000" in commands


def test_pages__verdict_race_validate_and_robustness(tmp_path: Path, capsys) -> None:
    learnt = tmp_path / "learnt"
    assert run(["race", "learn", "thesis", "--budget", "50", "--films", "none", "--seed", "3",
                "--out", str(learnt)]) == 0
    capsys.readouterr()
    out = tmp_path / "validate"
    assert run(["race", "validate", str(learnt / "policy.json"), "--grip", "0.5", "--films", "none",
                "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    assert dict(v.facts)["validated on"].startswith("tyre, μ = 0.5")
    out = tmp_path / "robustness"
    assert run(["race", "robustness", str(learnt / "policy.json"), "--speeds", "1,1.5", "--grips", "0.1,0.9",
                "--films", "none", "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    assert v.unit == "setting" and v.total == 4
    envelope = (out / "envelope.md").read_text(encoding="utf-8")
    cells = re.findall(r"(\d+) of (\d+) feasible(?:; (\d+) infeasible)?", envelope)
    assert len(cells) == 4
    assert all(int(x) <= int(f) and int(f) + int(k or 0) == 25 for x, f, k in cells)
    assert "1.5 m/s | 0 of 19 feasible; 6 infeasible" in envelope or "6 infeasible" in envelope
    held = sum(int(x) >= 0.8 * int(f) and int(f) > 0 for x, f, _ in cells)
    assert v.finished == held


def test_pages__verdict_caravan_learn_validate_robustness(tmp_path: Path, tiny: Path, capsys) -> None:
    out = tmp_path / "learn"
    assert run(["caravan", "learn", "--experiment", str(tiny), "--no-films", "--seed", "5",
                "--out", str(out)]) == 0
    v = _check(out, capsys.readouterr().out)
    assert v.total == 36 and v.done == "kept from jack-knifing"
    assert any(f" --experiment {tiny}" in c for c, _ in v.next)
    report = (out / "summary.md").read_text(encoding="utf-8")
    assert f"validation of the policy on physics: {v.finished}/36" in report
    out2 = tmp_path / "validate"
    assert run(["caravan", "validate", str(out / "policy.json"), "--experiment", str(tiny), "--model",
                "kinematic", "--no-films", "--out", str(out2)]) == 0
    _check(out2, capsys.readouterr().out)
    out3 = tmp_path / "robustness"
    assert run(["caravan", "robustness", str(out / "policy.json"), "--experiment", str(tiny), "--speeds",
                "1,4", "--grips", "0.1", "--films", "none", "--out", str(out3)]) == 0
    v = _check(out3, capsys.readouterr().out)
    assert v.total == 2


def test_pages__verdict_headline_words() -> None:
    assert Verdict("x", 23, 23, 25, why_infeasible="why").headline() == \
        "every feasible start finished (23 of 23; 2 starts are infeasible: why)"
    assert Verdict("x", 36, 36, 36).headline() == "every start finished (36 of 36)"
    assert Verdict("x", 0, 15, 25).headline() == \
        "nothing finished (0 of 15 feasible starts; 10 starts are infeasible)"
    assert Verdict("x", 21, 23, 25).headline() == \
        "21 of 23 feasible starts finished — 2 starts are infeasible"
    assert Verdict("x", 0, 0, 25).status == "impossible"
    v = Verdict("k", 3, 4, 5, "held", "w", (("a", "b"),), (("steer x", "y"),), "setting", "rule")
    assert Verdict.from_dict(json.loads(json.dumps(v.to_dict()))) == v
    with pytest.raises(ValueError, match="finished"):
        Verdict.from_dict({"finished": -1, "feasible": 1, "total": 1})
