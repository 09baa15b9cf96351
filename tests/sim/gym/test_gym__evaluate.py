"""evaluate(policy, env_id) and steer evaluate: every validation start, Wilson intervals, steps used."""

import json
import math

import gymnasium as gym
import pytest
from command_helpers import one_line_error_with, race_policy, run

import sim.gym  # noqa: F401 - registers the envs
from sim.gym.evaluate import Z95, evaluate, wilson
from sim.race.handcrafted import TablePolicy, reference_actions


def test_evaluate__wilson_matches_its_closed_form_at_the_ends():
    z2 = Z95 * Z95
    assert wilson(0, 25) == pytest.approx((0.0, z2 / (25 + z2)), abs=1e-12)  # k = 0: upper z²/(n + z²)
    assert wilson(25, 25) == pytest.approx((25 / (25 + z2), 1.0), abs=1e-12)
    lo, hi = wilson(21, 25)
    assert lo < 21 / 25 < hi and hi - lo == pytest.approx(2 * Z95 * math.sqrt(0.84 * 0.16 / 25 + z2 / 2500)
                                                           / (1 + z2 / 25))
    assert all(math.isnan(x) for x in wilson(0, 0))


def test_evaluate__reference_policy_finishes_every_feasible_start():
    env = gym.make("steer/Race-v0")
    base = env.unwrapped
    result = evaluate(TablePolicy(base.grid, reference_actions(base.actions)), env=env)
    assert len(result.results) == 25 and result.n_feasible == 21
    assert result.successes == 21 and result.feasible_successes == 21  # Table 5.5.2: 21 of 25 (thesis 5.5)
    assert result.steps == sum(r.steps for r in result.results) > 25
    share, lo, hi = result.share()
    assert share == pytest.approx(0.84) and (lo, hi) == pytest.approx(wilson(21, 25))
    assert [r.index for r in result.results] == list(range(25))
    assert all(r.outcome == "finish" and r.episode_return == 1.0 for r in result.results if r.success)


def test_evaluate__caravan_counts_survival_for_validate_steps():
    result = evaluate(lambda obs: 0, "steer/CaravanKinematic-v0")  # always −4°: the caravan folds
    assert len(result.results) == 36 and result.successes == 0
    assert all(r.outcome == "jack-knife" and r.episode_return == -1.0 for r in result.results)


def test_evaluate__command_writes_the_report(tmp_path, capsys):
    assert run(["evaluate", "steer/RaceKinematic-v0", "--out", str(tmp_path)]) == 0
    assert "feasible starts: 21/21 succeeded" in capsys.readouterr().out
    data = json.loads((tmp_path / "evaluation.json").read_text(encoding="utf-8"))
    assert len(data["results"]) == 25 and data["steps"] == sum(r["steps"] for r in data["results"])
    assert "| start | where | outcome |" in (tmp_path / "evaluation.md").read_text(encoding="utf-8")
    assert run(["evaluate", "steer/Nowhere-v0", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "Nowhere", "steer/Race-v0")
    assert run(["evaluate", "steer/GameCarKerb-v0", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "reference", "raw")


def test_evaluate__command_takes_a_policy_file(tmp_path, capsys):
    # a zero Q table: every state ties, the race's tie rule keeps the heading (the 0° nudge)
    path = race_policy(tmp_path / "policy.json", 0.5, 1.0)
    assert run(["evaluate", "steer/RaceKinematic-v0", "--policy", str(path), "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "evaluation.json").read_text(encoding="utf-8"))
    straight = evaluate(lambda obs: 1, "steer/RaceKinematic-v0")
    assert [r["outcome"] for r in data["results"]] == [r.outcome for r in straight.results]
    assert run(["evaluate", "steer/Caravan-v0", "--policy", str(path), "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "policy of 3 actions")
