"""steer baselines race --task lap: every learner on steer/RaceLap-v0, the validation's steps, errors."""

import json
import math

import numpy as np
from command_helpers import one_line_error_with, run

from sim.baselines.lap import LapProblem, LapValidator
from sim.baselines.lap_training import LapJob, run_lap
from sim.race.lap.experiment import limits, setup, validate

ONE_START = """kind = "lap-experiment"
name = "lap_one_start"
track = "circuit"
car = "model_car"
validate_offsets = [0.0]
validate_headings = [0.0]
validate_speeds = [2.0]
"""


def _one_start(tmp_path):
    path = tmp_path / "lap_one_start.toml"
    path.write_text(ONE_START, encoding="utf-8")
    return path


def test_baselines_lap__every_learner_reports_a_row(tmp_path, capsys):
    # the whole integration (SB3 DQN and PPO on the lap env) on a tiny budget, one validation start
    out = tmp_path / "out"
    status = run(["baselines", "race", "--task", "lap", "--experiment", str(_one_start(tmp_path)),
                  "--budget", "2000", "--eval-every", "1000", "--seeds", "1", "--out", str(out)])
    printed = capsys.readouterr().out
    assert status == 0, printed
    assert printed.count("final lap-time ratio IQM") == 3
    text = (out / "baselines.md").read_text(encoding="utf-8")
    rows = [line for line in text.splitlines() if line.startswith("| ") and "| 1 |" in line]
    assert [r.split(" | ")[0] for r in rows] == ["| SARSA(0), tabular", "| DQN (SB3)", "| PPO (SB3)"]
    spec, track, car = setup("lap_circuit")
    centre = limits(car, track, spec.mu).centre.time
    assert "Baselines, lap: circuit (lap_one_start), 1 seed" in text and f"{centre:.4g} s" in text
    assert (out / "baselines.png").stat().st_size > 5000
    runs = json.loads((out / "baselines.json").read_text(encoding="utf-8"))["runs"]
    assert [r["learner"] for r in runs] == ["sarsa", "dqn", "ppo"]
    for r in runs:
        assert r["steps"][0] == 0 and r["steps"][-1] >= 2000 and r["spent_steps"] == r["steps"][-1]
        assert r["total_steps"] == [a + b for a, b in zip(r["steps"], r["validation_steps"], strict=True)]
        assert np.all(np.diff(r["validation_steps"]) > 0) and r["validation_steps"][0] > 0  # all counted
        assert len(r["ratio"]) == len(r["crashes"]) == len(r["steps"]) >= 3  # steps 0, 1000, 2000 (+ the end)
        assert all(c in (0, 1) for c in r["crashes"]) and r["starts"] == 1 == r["forward_agrees"]
        assert (r["final_ratio"] is None) == (r["final_crashes"] == 1)  # a ratio iff the lap finished


def test_baselines_lap__the_policy_loop_validates_as_the_lap_task_does():
    # SB3's path (obs → action, same starts, flying) gives the lap task's validate() outcomes, laps and steps
    problem = LapProblem()
    validator = LapValidator(problem)
    spec, track, car = setup("lap_circuit")
    assert validator.centre == limits(car, track, spec.mu).centre.time
    n_actions = int(validator.env.action_space.n)
    table = np.random.default_rng(3).integers(0, n_actions, validator.grid.n_states)  # any table
    by_policy = validator.policy(lambda obs: int(table[validator.grid.index(obs)]))
    by_table = validator.table(table)
    runs = validate(validator.env.unwrapped, validator.grid, table, validator.starts)
    assert by_policy == by_table
    assert by_table.steps == sum(r.steps for r in runs) > len(runs)  # the env steps of every start, summed
    assert by_table.crashes == sum(r.outcome != "finish" for r in runs)
    finished = [r.lap_time for r in runs if r.outcome == "finish"]
    assert math.isnan(validator.ratio(by_table)) == (not finished)
    if finished:
        assert validator.ratio(by_table) == np.median(finished) / validator.centre


def test_baselines_lap__learning_starts_are_the_tasks_own_and_seeded():
    env = LapProblem().make()
    spec, track = env.unwrapped.experiment, env.unwrapped.track
    first = [env.reset(seed=7)[1]["start"]] + [env.reset()[1]["start"] for _ in range(20)]
    again = [env.reset(seed=7)[1]["start"]] + [env.reset()[1]["start"] for _ in range(20)]
    assert first == again and len({s["s"] for s in first}) == 21
    for s in first:
        assert 0 <= s["s"] < track.length and 0 <= s["speed"] <= spec.learn_speed
        assert abs(s["offset"]) <= spec.learn_offset * track.width and abs(s["heading"]) <= spec.learn_heading
    assert env.reset(options={"start": 0})[1]["start"] == env.unwrapped.starts.starts[0]  # a start named


def test_baselines_lap__sarsa_same_seed_same_curve(tmp_path):
    job = LapJob(LapProblem(str(_one_start(tmp_path))), "sarsa", 1500, 500)
    first, second = run_lap(job, 4), run_lap(job, 4)
    for key in ("steps", "validation_steps", "crashes"):
        assert first[key] == second[key]
    assert first["steps"][-1] == 1500 and len(first["steps"]) == 4  # a fixed budget: no early stop
    validator = LapValidator(job.problem)
    actions = validator.spec.n_actions()  # the assisted interface's paces × trims
    assert first["policy_bytes"] == validator.grid.n_states * actions * 8  # states × actions, f64


def test_baselines_lap__bad_input_is_one_line(tmp_path, capsys):
    assert run(["baselines", "race", "--task", "lap", "nowhere", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "nowhere")
    assert run(["baselines", "race", "--task", "lap", "--model", "tyre", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--model", "tyre")
    assert run(["baselines", "race", "--car", "hatchback", "--budget", "100", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--car", "--task lap")
    assert run(["baselines", "race", "--task", "lap", "--budget", "100", "--eval-every", "200",
                "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--eval-every", "--budget")
    assert run(["baselines", "race", "--task", "laps"]) == 2
    one_line_error_with(capsys, "--task", "lap")
