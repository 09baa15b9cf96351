"""The Python run-time learner (learners/live.py) and ``steer learner``: the episode loop's learning."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from learner_harness import options

from learners.episodes import train
from learners.live import LearnerSettings, StreamLearner
from learners.policy import Policy
from learners.rng import Pcg32, log_int
from learners.sarsa import SarsaAgent
from learners.selection import make_rule
from sim.commands.learner import experiment_policy, trace_lines
from sim.commands.main import main


@pytest.mark.parametrize(("rule", "first"),
                         [("egreedy", "rule"), ("ucb", "round-robin"), ("eta-ucb", "rule")])
def test_live__equals_the_episode_loop(rule: str, first: str) -> None:
    """Fed the env's steps one line at a time, the learner ends with train()'s table, bit for bit.

    train() on the race with the agent on PCG32 and log_int (what ``--rng pcg32`` means), 20 episodes;
    the run-time learner on the same env for the same number of steps.
    """
    policy, make_env = experiment_policy("race_thesis", options(rule))
    learner_meta: dict = policy.meta["learner"]
    settings = LearnerSettings.from_dict({**learner_meta, "first_action": first}, "meta.learner")
    by_rule: dict[str, dict[str, Any]] = {"egreedy": {"epsilon": settings.epsilon}, "ucb": {},
                                          "eta-ucb": {"eta": settings.eta}}
    params = by_rule[rule]
    selection = make_rule(rule, **params)
    if hasattr(selection, "log"):
        selection.log = log_int
    agent = SarsaAgent(*policy.q.shape, rule=selection, gamma=settings.gamma)
    env, reset = make_env()
    record = train(env, agent, policy.grid, episodes=20, max_steps=env.max_steps,
                   rng=Pcg32(settings.seed, settings.stream), reset_options=reset, env_seed=0,  # type: ignore[arg-type]
                   first_action=first)  # type: ignore[arg-type]
    learner = StreamLearner(policy, settings)
    lines = list(trace_lines(learner, make_env, int(record.lengths.sum())))
    assert sum(out == "end" for _, out in lines) == 20
    assert learner.agent.q.tobytes() == agent.q.tobytes()
    assert np.array_equal(learner.agent.n, agent.n)
    assert learner.agent.targets.ssd.tobytes() == agent.targets.ssd.tobytes()


def test_live__from_a_learnt_table() -> None:
    """A learnt table goes on learning: Q, n and the UCB clock Σ n from the file, ssd from meta.learner."""
    policy, _ = experiment_policy("caravan_thesis", options("ucb"))
    q = np.random.default_rng(3).normal(size=policy.q.shape)
    counts = np.random.default_rng(4).integers(1, 9, size=policy.q.shape)
    learnt = Policy(policy.grid, policy.actions, q, counts, policy.meta)
    learner = StreamLearner(learnt, LearnerSettings.from_dict(policy.meta["learner"], "meta.learner"))
    assert learner.agent.updates == counts.sum() and np.array_equal(learner.agent.q, q)
    assert learner.step([3.0, 2.0], 0.0, 0) is not None
    saved = learner.learnt()
    assert saved.meta["learner"]["rng"] == f"{learner.rng_state():016x}"
    assert np.array_equal(saved.counts, counts)  # nothing updated yet: one choice, no step


def test_learner_command__export_run_show(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """export from an experiment and from a policy, run the Python learner; policy show reads the result."""
    assert main(["learner", "export", "caravan_thesis", "--lang", "js", "-o", str(tmp_path / "js"),
                 "--rule", "eta-ucb", "--seed", "7"]) == 0
    hint = capsys.readouterr().out.splitlines()[-1]  # the try line names how to record the steps it reads
    js_run = tmp_path / "js" / "run"
    assert hint.startswith(f"try: steer learner trace caravan_thesis -o steps.txt && {js_run} "
                           "--save learnt.json < steps.txt"), hint
    start = json.loads((tmp_path / "js" / "policy.json").read_text(encoding="utf-8"))
    assert start["meta"]["learner"]["rule"] == "eta-ucb" and start["meta"]["learner"]["seed"] == 7
    assert (tmp_path / "js" / "run").stat().st_mode & 0o100
    trace = tmp_path / "trace.txt"
    assert main(["learner", "trace", "caravan_thesis", "--rule", "eta-ucb", "--seed", "7", "--steps", "300",
                 "-o", str(trace)]) == 0
    learnt = tmp_path / "learnt.json"
    import sys
    with trace.open(encoding="utf-8") as stdin:
        old, sys.stdin = sys.stdin, stdin
        try:
            assert main(["learner", "run", str(tmp_path / "js" / "policy.json"), "--save", str(learnt)]) == 0
        finally:
            sys.stdin = old
    capsys.readouterr()
    assert main(["policy", "show", str(learnt)]) == 0
    assert "visits" in capsys.readouterr().out
    assert Policy.load(learnt).counts.sum() == 300
    assert main(["learner", "export", str(learnt), "--lang", "c", "-o", str(tmp_path / "c")]) == 0
    again = Policy.load(tmp_path / "c" / "policy.json")
    assert np.array_equal(again.q, Policy.load(learnt).q)  # the learnt table kept; ssd and rng start afresh
    assert "ssd" not in again.meta["learner"]


def test_learner_command__bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A bad experiment or policy file, or a bad setting: one line, exit 2."""
    bad = tmp_path / "bad.toml"
    bad.write_text('kind = "rig"\n', encoding="utf-8")
    assert main(["learner", "export", str(bad), "--lang", "js", "-o", str(tmp_path / "a")]) == 2
    missing = str(tmp_path / "none.json")
    assert main(["learner", "export", missing, "--lang", "js", "-o", str(tmp_path / "b")]) == 2
    with pytest.raises(SystemExit) as stop:  # a setting out of range: refused while parsing, as every option
        main(["learner", "export", "race_thesis", "--lang", "js", "-o", str(tmp_path / "c"),
              "--epsilon", "2"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and all(line.startswith("steer: error: ") for line in err[:2]), err
    assert "kind is 'rig'" in err[0] and "no such policy file" in err[1]
    assert err[2] == "steer learner export: error: argument --epsilon: must be a number in [0, 1], got 2"
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()
