"""Validation-aware caravan learning (sim.caravan.rounds, issue 16): rounds, best kept, honest stop, seeds."""

import json
from dataclasses import replace

import numpy as np
import pytest
from command_helpers import TINY_CARAVAN, one_line_error_with, run
from executors_helpers import interrupt_second_task, same_outputs

from learners.errors import InputError
from learners.seeding import child_seeds
from sim.caravan import experiment as X
from sim.caravan import pipeline, rounds
from sim.caravan.spec import ExperimentSpec, load_rig
from sim.scenario.files import resolve

TINY = TINY_CARAVAN


@pytest.fixture(scope="module")
def rig():
    return load_rig(resolve("thesis_caravan", "rigs"))


@pytest.fixture(scope="module")
def tiny():
    return ExperimentSpec(epochs=2, episodes=6, max_steps=20, validate_steps=8)


@pytest.fixture
def tiny_file(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY, encoding="utf-8")
    return str(path)


def _rounds(rig, exp, seed, *, budget, round_episodes, savable=None):
    sav = rounds.savable_starts(rig, exp, "physics") if savable is None else savable
    return rounds.learn_epoch_rounds(rig, exp, X.make_env(rig, exp), "egreedy",
                                     np.random.default_rng(child_seeds(seed, 1)[0]), judge="physics",
                                     savable=sav, budget=budget, round_episodes=round_episodes)


@pytest.mark.parametrize("exploring", [False, True])
def test_rounds_continue_one_stream_and_keep_the_best_round(rig, tiny, exploring):
    exp = replace(tiny, validate_steps=40, exploring_starts=exploring)
    run_ = _rounds(rig, exp, 4, budget=40, round_episodes=8)
    assert [r.episodes for r in run_.rounds] == [8, 16, 24, 32, 40][:len(run_.rounds)]
    best = max(r.saved for r in run_.rounds)
    assert run_.kept.saved == best
    assert all(r.saved < best for r in run_.rounds[run_.best + 1:])  # ties go to the later round
    # the kept epoch is the one learn_epoch gives for the kept round's episodes (validation touches
    # neither the table nor the stream)
    fixed = X.learn_epoch(X.make_env(rig, exp), exp, "egreedy", np.random.default_rng(child_seeds(4, 1)[0]),
                          run_.kept.episodes, None, None)
    kept = run_.epoch
    assert np.array_equal(kept.policy.q, fixed.policy.q) and np.array_equal(kept.policy.counts,
                                                                            fixed.policy.counts)
    for name in ("lengths", "visits", "p21_bar", "q_zero_share", "converged_at"):
        assert np.array_equal(getattr(kept.record, name), getattr(fixed.record, name)), name
    assert np.array_equal(kept.arrivals, fixed.arrivals) and np.allclose(kept.p21, fixed.p21)
    assert kept.policy.grid.shape == (6, 8) and run_.learnt == run_.rounds[-1].episodes


def test_learning_stops_once_every_savable_start_survives(rig, tiny):
    savable = np.zeros(36, dtype=bool)
    savable[[s.thesis == 35 for s in X.starts_of(tiny)].index(True)] = True  # (4°, 2°): the learning start's
    run_ = _rounds(rig, tiny, 2026, budget=60, round_episodes=6, savable=savable)
    assert run_.stop == f"every savable start survives after {run_.rounds[-1].episodes} episodes"
    assert run_.kept is run_.rounds[-1] and run_.kept.saved == run_.kept.savable == 1
    assert run_.learnt < 60
    spent = _rounds(rig, replace(tiny, validate_steps=100), 2026, budget=12, round_episodes=6)
    if spent.rounds[-1].saved < spent.rounds[-1].savable:
        assert spent.stop == "budget of 12 episodes spent" and spent.learnt == 12


def test_protocol_follows_episodes_and_refuses_mixtures():
    assert rounds.resolve_protocol(None, None, None) == "validated"
    assert rounds.resolve_protocol(None, 60, None) == "thesis"
    with pytest.raises(InputError, match="drop --episodes"):
        rounds.resolve_protocol("validated", 60, None)
    with pytest.raises(InputError, match="--budget: only with --protocol validated"):
        rounds.resolve_protocol("thesis", None, 100)
    with pytest.raises(InputError, match="--protocol: must be one of validated, thesis"):
        rounds.resolve_protocol("fixed", None, None)


def test_headline_counts_what_a_policy_could_save():
    assert rounds.headline(33, 34, 33, 36) == "kept the caravan from 33 of 34 savable starts (33/36 of all)"


def test_report_names_p21_that_reads_converged_while_validation_fails(rig, tiny):
    run_ = rounds.learn_runs(rig, tiny, seed=5, model="physics", rule="egreedy", epochs=2, budget=6,
                             models=["physics"], round_episodes=6)[0]
    run_.rounds[1].rounds = [rounds.Round(6, 30, 36, 30, 0.96), rounds.Round(12, 36, 36, 36, 0.97)]
    run_.rounds[1].best = 1
    out = pipeline.CommandReport()
    rounds.rounds_report(run_, 1, out, "physics")
    assert any(line.startswith("note: P̄21 read converged (≥ 0.95) while validation failed in 1 rounds of 1 "
                               "epochs (first: epoch 1 after 6 episodes, P̄21 0.960, saved 30 of 36")
               for line in out.lines)
    headline = "chosen epoch 1's policy: kept the caravan from 36 of 36 savable starts (36/36 of all)"
    assert headline in out.lines
    never = [k for k in range(36) if all(e[k].outcome in X.FAILURES for e in run_.runs["physics"])]
    assert never  # 8 validation steps: some starts fail under both epochs' policies
    why = next(line for line in out.lines if line.startswith("savable starts no epoch's policy saves: "))
    starts = X.starts_of(tiny)
    assert why.count("s0 ") == len(never) and all(f"s0 {starts[k].thesis} (" in why for k in never)
    assert "recoverable: the strongest correcting steering turns Ψ back, so the policy is at fault" in why


@pytest.mark.parametrize(("argv", "words"), [
    (["--budget", "0"], ["--budget", "0"]),
    (["--seeds", "0"], ["--seeds", "0"]),
    (["--protocol", "fixed"], ["--protocol", "fixed"]),
    (["--protocol", "validated", "--episodes", "5"], ["--protocol validated", "--episodes"]),
    (["--protocol", "thesis", "--budget", "50"], ["--budget", "--protocol validated"]),
    (["--episodes", "5", "--seeds", "2"], ["--seeds", "--protocol validated"]),
])
def test_bad_budget_seeds_and_protocol_are_one_line_errors(capsys, tmp_path, tiny_file, argv, words):
    """Refused before any learning: nothing but the one line."""
    argv = ["caravan", "learn", "--experiment", tiny_file, *argv, "--no-films", "--out", str(tmp_path / "o")]
    assert run(argv) == 2
    one_line_error_with(capsys, *words)


SEEDS = ["caravan", "learn", "--seeds", "2", "--epochs", "1", "--budget", "12", "--no-films", "--seed", "3"]


@pytest.fixture(scope="module")
def seeds_baseline(tmp_path_factory):
    """One in-process ``--seeds 2`` run: its folder and printed lines."""
    import contextlib
    import io

    root = tmp_path_factory.mktemp("seeds")
    (root / "tiny.toml").write_text(TINY, encoding="utf-8")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert run([*SEEDS, "--experiment", str(root / "tiny.toml"), "--out", str(root / "a")]) == 0
    return root, printed.getvalue().splitlines()


def test_seeds_keep_the_best_run_and_print_the_spread(seeds_baseline):
    root, lines = seeds_baseline
    assert lines[0] == json.loads((root / "a" / "verdict.json").read_text())["headline"]  # the verdict first
    assert lines[1].startswith("kept seed: 3 child ") and lines[1].endswith("of root seed 3")
    assert lines[3].startswith("egreedy on physics, exploring starts:")  # the validated protocol's default
    spread = next(line for line in lines if line.startswith("seeds: 2 runs; best epoch's policy saved min "))
    assert spread.endswith("kept the best")


def test_seeds_are_tasks_identical_on_processes_after_an_interrupted_resumed_run(seeds_baseline, monkeypatch,
                                                                                 capsys):
    root, _ = seeds_baseline
    argv = [*SEEDS, "--experiment", str(root / "tiny.toml"), "--out", str(root / "b")]
    undo = interrupt_second_task(monkeypatch)
    assert run(argv) == 130
    assert len(list((root / "b").glob(".tasks/*/*.npz"))) == 1
    undo()
    assert run([*argv, "--executor", "process", "--workers", "2", "--resume"]) == 0
    same_outputs(root / "a", root / "b")


def test_chosen_epoch_outputs_and_film_are_the_kept_rounds(rig, tmp_path, monkeypatch):
    from learners.policy import Policy
    from sim.caravan import outputs, tables
    from sim.record import load_record

    monkeypatch.setattr(outputs, "learning_figures", lambda *a: [])  # PNGs: not what is checked here
    exp = ExperimentSpec(epochs=1, episodes=6, max_steps=8, validate_steps=40, exploring_starts=True)
    out = rounds.learn(rig, exp, seed=8, out_dir=tmp_path, budget=12, films=("gif",), validation_films=())
    assert out.chosen is not None and out.learned is not None
    kept = out.learned.epochs[out.chosen.index]
    n = kept.record.lengths.size
    assert kept.policy.meta["protocol"] == "validated" and kept.policy.meta["episodes"] == n
    assert kept.policy.meta["learnt_episodes"] >= n
    assert np.array_equal(Policy.load(tmp_path / "policy.json").q, kept.policy.q)
    tag = f"egreedy, physics, epoch {kept.index}"
    assert (tmp_path / "table_4_3_1_visits.md").read_text().startswith(tables.visits_markdown(
        kept.table(), kept.policy, f"Table 4.3.1: visits to states ({tag})"))
    record = load_record(tmp_path / "learning.record.json.gz")
    assert record.meta["lengths"] == kept.record.lengths.tolist()
    episodes = dict(record.episodes())
    assert max(episodes) == n - 1  # the film ends at the kept round's last episode
    assert len(episodes[n - 1]) == kept.record.lengths[n - 1] + 1  # its frames: the reset and every step


def test_a_round_that_leaves_the_greedy_table_unchanged_is_not_validated_again(rig, tiny, monkeypatch):
    """Validation depends on the greedy table alone; an unchanged table reuses the last round's result."""
    exp = replace(tiny, validate_steps=40)
    calls = []
    validate = X.validate
    monkeypatch.setattr(X, "validate", lambda *a, **k: calls.append(1) or validate(*a, **k))
    run_ = _rounds(rig, exp, 4, budget=30, round_episodes=1)
    assert 0 < len(calls) < len(run_.rounds)  # one-episode rounds often leave every greedy action as it was
    for r in run_.rounds:  # each round's figures are those of validating its table afresh
        rng = np.random.default_rng(child_seeds(4, 1)[0])
        fixed = X.learn_epoch(X.make_env(rig, exp), exp, "egreedy", rng, r.episodes, None, None)
        assert X.survivors(validate(rig, exp, fixed.policy.controller())) == r.survivors
