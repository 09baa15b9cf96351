"""Race tables speak game first (issue 15 item 4): rows V on top everywhere, keyed columns, seconds."""

import numpy as np
from command_helpers import race_policy

from learners.episodes import ValidationRun
from learners.policy import Policy
from sim.race.experiment import Validation
from sim.race.feasibility import Feasibility
from sim.race.outputs import start_label, validation_markdown
from sim.race.tables import p21_markdown, policy_markdown, summary_markdown


def _rows(text: str) -> list[str]:
    return [line.split(" | ")[0] for line in text.splitlines() if line.startswith("| V =")]


def test_race_tables__policy_and_p21_tables_put_the_largest_v_on_top(tmp_path):
    policy = Policy.load(race_policy(tmp_path / "p.json", 0.5, 1.0))
    text, _ = policy_markdown(policy, "Table 5.7.2")
    assert _rows(text) == ["| V = 0.8", "| V = 0.4", "| V = 0", "| V = -0.4", "| V = -0.8"]
    assert _rows(p21_markdown(policy.grid, np.zeros(25), "Table 5.7.1")) == _rows(text)
    assert "the largest on top" in text and "Each cell: the heading nudge" in text


def test_race_tables__validation_and_convergence_tables_name_their_columns():
    run = ValidationRun({"d": 0.05, "v": -0.8}, 12, -1.0, "off track", np.array([0.0, 0.0]))
    fine = ValidationRun({"d": 0.15, "v": -0.8}, 69, 1.0, "finish", np.array([0.2, 0.0]))
    feasibility = [Feasibility(False, "left", -0.1), Feasibility(True, "", 0.1)]
    text = validation_markdown(Validation([run, fine], feasibility), dt=0.1)
    assert "| start | start d [m] | start v [m/s] | outcome | steps | time [s] | feasible |" in text
    assert "| 1 | 0.05 | -0.8 | off track | 12 | 1.2 | no |" in text and "Columns — start:" in text
    assert "mean finishing length 69.0 steps (6.9 s)" in text
    assert start_label(0, run, False, 0.1) == "start 1*: off track (step 12, 1.2 s)"
    assert start_label(1, fine, True, 0.1) == "start 2: finish (69 steps, 6.9 s)"


def test_race_tables__table_5_8_3_explains_its_columns():
    class Summary:
        share_above, p21_bar, mean_p21 = 0.5, 0.9, 0.8
    text = summary_markdown([("ucb", Summary(), 30)], "Table 5.8.3")
    assert "share of states with P21 > 0.95" in text and "mean P21 (Σ P21 / S)" in text
    assert "Columns — source:" in text
