"""Validation-aware learning (sim.race.rounds, issue 16): rounds on one stream, best kept, honest stop."""

import json
from dataclasses import replace

import numpy as np
import pytest
from command_helpers import one_line_error_with, run

from learners.errors import InputError
from sim.race.experiment import learn
from sim.race.rounds import Round, headline, learn_validated, resolve_protocol, rounds_report
from sim.race.spec import load_experiment
from sim.track.spec import load_track


@pytest.fixture(scope="module")
def thesis():
    return (load_experiment("scenarios/experiments/race_thesis.toml"),
            load_track("scenarios/tracks/thesis.toml").build())


def test_rounds_continue_one_stream_and_keep_the_best_round(thesis):
    spec, track = thesis
    run_ = learn_validated(spec, track, 5, budget=30, round_episodes=10)
    assert [r.episodes for r in run_.rounds] == [10, 20, 30][:len(run_.rounds)]
    fixed = learn(replace(spec, episodes=run_.rounds[-1].episodes), track, 5)
    assert np.array_equal(run_.learnt.agent.q, fixed.agent.q)  # validation touches neither table nor stream
    assert np.array_equal(run_.learnt.record.lengths, fixed.record.lengths)
    assert np.array_equal(run_.learnt.record.visits, fixed.record.visits)
    best = max(r.finished for r in run_.rounds)
    assert run_.kept.finished == best
    assert all(r.finished < best for r in run_.rounds[run_.best + 1:])  # ties go to the later round
    last = run_.rounds[-1]
    assert (last.finished == last.feasible) == run_.stop.startswith("every feasible start finished")
    assert last.feasible == 21


def test_learning_stops_once_every_feasible_start_finishes(thesis):
    spec, track = thesis
    run_ = learn_validated(spec, track, 2026, budget=400)
    assert run_.stop == f"every feasible start finished after {run_.rounds[-1].episodes} episodes"
    assert run_.kept is run_.rounds[-1] and run_.kept.finished == 21
    assert run_.learnt.policy.meta["protocol"] == "validated"


def test_protocol_follows_a_fixed_episode_count_and_refuses_mixtures(thesis):
    spec, _ = thesis
    assert resolve_protocol(None, spec, None) == "validated"
    assert resolve_protocol(None, replace(spec, episodes=60), None) == "thesis"
    assert resolve_protocol(None, replace(spec, stop_p21=0.9), None) == "thesis"
    with pytest.raises(InputError, match="drop --episodes"):
        resolve_protocol("validated", replace(spec, episodes=60), None)
    with pytest.raises(InputError, match="--budget: only with --protocol validated"):
        resolve_protocol("thesis", spec, 100)


def test_report_names_p21_that_reads_converged_while_validation_fails(thesis):
    spec, track = thesis
    run_ = learn_validated(spec, track, 5, budget=10, round_episodes=10)
    run_.rounds = [Round(10, 0, 21, 0.96), Round(20, 21, 21, 0.97)]
    from sim.race.tasks import run_validation_tasks
    from sim.tasks.store import Runner

    validation = run_validation_tasks(spec, track, run_.learnt.policy, Runner(progress=False))
    lines = rounds_report(run_, validation)
    expected = headline(validation.feasible_finished, 21, validation.finished, 25)
    assert lines[1].startswith(f"validation: {expected}")
    assert any(line.startswith("note: P̄21 read converged (≥ 0.95) after 10 episodes while the greedy policy "
                               "finished 0 of 21 feasible starts") for line in lines)
    assert "infeasible starts (turning radius, not counted against the learner): s = [1, 2, 24, 25]" in lines


def test_headline_counts_what_a_policy_could_save():
    assert headline(21, 21, 21, 25) == "finished 21 of 21 feasible starts (21/25 of all starts)"


@pytest.mark.parametrize(("argv", "words"), [
    (["--budget", "0"], ["--budget", "0"]),
    (["--seeds", "-1"], ["--seeds", "-1"]),
    (["--protocol", "validated", "--episodes", "5"], ["--protocol validated", "--episodes"]),
    (["--protocol", "thesis", "--budget", "50"], ["--budget", "--protocol validated"]),
    (["--episodes", "5", "--seeds", "2"], ["--seeds", "--protocol validated"]),
])
def test_bad_budget_seeds_and_protocol_are_one_line_errors(capsys, tmp_path, argv, words):
    assert run(["race", "learn", "thesis", *argv, "--films", "none", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, *words)


def test_seeds_as_tasks_keep_the_best_and_print_the_spread(capsys, tmp_path):
    argv = ["race", "learn", "thesis", "--budget", "20", "--seeds", "2", "--films", "none", "--seed", "3"]
    assert run([*argv, "--out", str(tmp_path / "a")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == json.loads((tmp_path / "a" / "verdict.json").read_text())["headline"]
    assert lines[2].startswith("kept seed: 3 child ") and lines[2].endswith("of root seed 3")
    spread = next(line for line in lines if line.startswith("seeds: 2 policies"))
    assert "of 21; kept the best" in spread


def test_seed_tasks_give_the_same_runs_in_any_executor_and_when_learnt_again(thesis):
    from learners.seeding import child_seeds
    from sim.race.rounds import seed_task
    from sim.tasks.executors import Processes
    from sim.tasks.store import Runner

    spec, track = thesis
    args = [(spec, track, 20, False)] * 2
    seeds = child_seeds(3, 2)
    here = Runner(progress=False).map(seed_task, args, seeds=seeds)
    there = Runner(Processes(1), progress=False).map(seed_task, args, seeds=child_seeds(3, 2))
    for a, b in zip(here, there, strict=True):
        assert all(np.array_equal(a[k], b[k]) for k in a)
    again = learn_validated(spec, track, seeds[0], budget=20)  # the seed a task has already used
    assert [r.finished for r in again.rounds] == here[0]["finished"].tolist()


def test_a_round_that_leaves_the_greedy_table_unchanged_is_not_validated_again(thesis, monkeypatch):
    """Validation depends on the greedy table alone; an unchanged table reuses the last round's result."""
    import sim.race.rounds as rounds
    from learners.policy import Policy
    from sim.race.experiment import TIES, make_env, run_validation

    spec, track = thesis
    calls = []
    monkeypatch.setattr(rounds, "run_validation", lambda *a, **k: calls.append(1) or run_validation(*a, **k))
    run_ = learn_validated(spec, track, 5, budget=12, round_episodes=1)
    assert 0 < len(calls) < len(run_.rounds)  # one-episode rounds often leave every greedy action as it was
    for r in run_.rounds:  # each round's figure is that of validating its table afresh
        fixed = learn(replace(spec, episodes=r.episodes), track, 5)
        policy = Policy(fixed.grid, fixed.policy.actions, fixed.agent.q, fixed.agent.n, {})
        val = run_validation(spec, make_env(spec, track, fixed.grid), fixed.grid, policy.controller(TIES))
        assert val.feasible_finished == r.finished
