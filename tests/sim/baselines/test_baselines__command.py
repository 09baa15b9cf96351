"""steer baselines: a tiny end-to-end run of every learner, the protocol (seeds, budgets, steps), errors."""

import json

import numpy as np
import pytest
from command_helpers import one_line_error_with, run

from sim.baselines.problems import Problem, Validator
from sim.baselines.stats import iqm, iqm_interval
from sim.baselines.training import Job
from sim.baselines.training import run as run_job


def test_baselines__race_tiny_budget_every_learner(tmp_path, capsys):
    # CI runs the whole integration (SB3 DQN and PPO through the Gymnasium API) on a tiny budget
    status = run(["baselines", "race", "hairpin", "--budget", "300", "--eval-every", "300", "--seeds", "1",
                  "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert status == 0, out
    text = (tmp_path / "baselines.md").read_text(encoding="utf-8")
    for name in ("SARSA(0), tabular", "DQN (SB3)", "PPO (SB3)", "rl-baselines3-zoo hyperparams/dqn.yml",
                 "of which 21 are feasible"):
        assert name in text, name
    assert (tmp_path / "baselines.png").stat().st_size > 5000
    assert out.count("µs a decision") == 3
    runs = json.loads((tmp_path / "baselines.json").read_text(encoding="utf-8"))["runs"]
    for r in runs:  # the numpy forward pass decides as SB3's predict does, at every start
        assert r["forward_agrees"] == r["starts"] == 25, r["learner"]
        assert r["total_steps"] == [a + b for a, b in zip(r["steps"], r["validation_steps"], strict=True)]
        assert r["validation_steps"][-1] > 0


def test_baselines__sarsa_same_seed_same_curve_over_the_whole_budget():
    job = Job(Problem("caravan", "thesis_caravan", "kinematic"), "sarsa", 1500, 500)
    first, second = run_job(job, 4), run_job(job, 4)
    assert first["steps"] == second["steps"] and first["validated"] == second["validated"]
    assert first["steps"][0] == 0 and first["steps"][-1] == 1500  # a fixed budget: no early stop
    assert first["steps"] == [0, 500, 1000, 1500] or len(first["steps"]) >= 4
    assert np.all(np.diff(first["validation_steps"]) > 0)  # every validation costs env steps, counted
    assert first["best"] == max(first["validated"]) and first["final"] == first["validated"][-1]
    assert first["policy_bytes"] == 48 * 4 * 8  # Table 4.3.1's 48 cells × 4 nudges, float64


def test_baselines__seed_index_fixes_the_run_whatever_seeds_and_learners_say(tmp_path):
    curves = {}
    for name, learners, seeds in (("one", "sarsa", 1), ("three", "sarsa", 3), ("dqn first", "dqn,sarsa", 1)):
        out = tmp_path / name.replace(" ", "_")
        assert run(["baselines", "caravan", "--model", "kinematic", "--learners", learners, "--seeds",
                    str(seeds), "--budget", "800", "--eval-every", "400", "--out", str(out)]) == 0
        runs = json.loads((out / "baselines.json").read_text(encoding="utf-8"))["runs"]
        curves[name] = [r for r in runs if r["learner"] == "sarsa"]
    assert len(curves["three"]) == 3 and [r["seed_index"] for r in curves["three"]] == [0, 1, 2]
    for key in ("steps", "validation_steps", "validated"):
        # seed index 0 of SARSA is the same run with --seeds 1 or 3, and with DQN listed before it
        assert curves["one"][0][key] == curves["three"][0][key] == curves["dqn first"][0][key]
    assert curves["three"][1]["validation_steps"] != curves["three"][0]["validation_steps"]  # another seed


def test_baselines__iqm_and_its_bootstrap_interval():
    assert iqm([0, 1, 2, 3, 4, 5, 6, 7]) == 3.5  # the middle four
    assert iqm([0.0, 1.0, 1.0, 1.0, 100.0]) == 1.0  # ⌊5/4⌋ = 1 cut from each end
    values = [0.2, 0.4, 0.6, 0.8, 1.0, 1.0, 1.0, 0.0, 0.5, 0.9]
    lo, hi = iqm_interval(values, seed=3)
    assert 0.0 <= lo < iqm(values) < hi <= 1.0 and iqm_interval(values, seed=3) == (lo, hi)
    assert iqm_interval([0.5] * 10) == (pytest.approx(0.5), pytest.approx(0.5))


def test_baselines__feasible_starts_are_the_models_own():
    assert Validator(Problem("race", "thesis", "tyre")).n_feasible == 23  # the game car's action search
    assert Validator(Problem("race", "thesis", "physics")).n_feasible == 21  # the turning-radius test


def test_baselines__validator_counts_the_thesis_starts():
    race = Validator(Problem("race", "thesis"))
    assert len(race.starts) == 25 and race.n_feasible < 25  # the turning-radius test rules some out
    assert race.validated(lambda obs: 1) <= race.n_feasible  # 0° nudge: straight on
    van = Validator(Problem("caravan", "thesis_caravan", "kinematic"))
    assert len(van.starts) == 36
    survivors = van.outcomes(lambda obs: 0)  # always -4°: the steering runs to the lock
    assert not all(survivors)
    assert np.all([isinstance(x, bool) for x in survivors])


def test_baselines__bad_input_is_one_line(tmp_path, capsys):
    assert run(["baselines", "race", "nowhere", "--budget", "100", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "nowhere", "hairpin")
    assert run(["baselines", "caravan", "--model", "hover", "--budget", "100", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "model", "kinematic")
    assert run(["baselines", "race", "--learners", "sarsa,a2c"]) == 2
    one_line_error_with(capsys, "sarsa, dqn, ppo")
