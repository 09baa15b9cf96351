"""steer baselines: a tiny end-to-end run of every learner, determinism, one-line errors."""

import numpy as np
from command_helpers import one_line_error_with, run

from sim.baselines.problems import Problem, Validator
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


def test_baselines__sarsa_same_seed_same_curve():
    job = Job(Problem("caravan", "thesis_caravan", "kinematic"), "sarsa", 1500, 500)
    first, second = run_job(job, 4), run_job(job, 4)
    assert first["steps"] == second["steps"] and first["validated"] == second["validated"]
    assert first["steps"][0] == 0 and first["steps"][-1] >= 1500 or first["solved_steps"] >= 0
    assert first["policy_bytes"] == 48 * 4 * 8  # Table 4.3.1's 48 cells × 4 nudges, float64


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
