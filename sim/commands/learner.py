"""``steer learner``: the SARSA(0) learner at run time, in Python and exported to a game's language.

- ``steer learner export EXPERIMENT-or-POLICY --lang c|cs|gd|js -o OUT``: the learner, an example,
  the starting policy (an experiment's empty table, or a learnt policy) and ``run``, in a folder.
- ``steer learner run POLICY [--save FILE]``: the Python learner on the same protocol (the reference).
- ``steer learner trace EXPERIMENT --steps N -o TRACE``: drive the experiment's env with the Python
  learner and record its (state, reward, done) lines, the input of the golden learning traces.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from learners.live import LearnerSettings, StreamLearner, with_settings
from learners.policy import Policy
from learners.runners.learner_export import LANGUAGES
from sim.commands import common
from sim.runtime.experiment import with_changes


def _changes(args: argparse.Namespace) -> dict[str, Any]:
    return {k: getattr(args, k, None) for k in ("rule", "epsilon", "eta", "gamma", "seed", "stream")}


def experiment_policy(name: str, args: argparse.Namespace) -> tuple[Policy, Any]:
    """An experiment's empty table with ``meta.learner``, and a function making its env."""
    from sim.runtime.experiment import experiment

    found = experiment(name, _changes(args))
    return found.policy, found.make_env


def starting_policy(source: str, args: argparse.Namespace) -> Policy:
    """The exported learner's start: a policy file (its table kept) or an experiment's empty table."""
    if source.endswith(".json"):
        policy = Policy.load(source)
        old = policy.meta.get("learner")
        if isinstance(old, dict):
            base = LearnerSettings.from_dict(old, f"{source}.meta.learner")
        else:
            base = LearnerSettings(rule=str(policy.meta.get("rule", "egreedy")),
                                   first_action=str(policy.meta.get("first_action", "rule")))
        return with_settings(policy, with_changes(base, _changes(args)))
    return experiment_policy(source, args)[0]


def cmd_export(args: argparse.Namespace) -> int:
    """Write the learner in C, C#, GDScript or JavaScript with its starting policy and ``run``."""
    from learners.runners.learner_export import export

    policy = starting_policy(args.source, args)
    out = args.out if args.out is not None else common.MEDIA / f"learner-export-{args.lang}"
    common.wrote(export(policy, args.lang, out))
    experiment = args.source if not args.source.endswith(".json") else policy.meta.get("experiment")
    trace = shlex.quote(experiment) if isinstance(experiment, str) else "EXPERIMENT"
    common.say(f"try: steer learner trace {trace} -o steps.txt && {shlex.quote(str(out / 'run'))} --save "
               "learnt.json < steps.txt   (one 'state… reward done' line in, one action out)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    """The Python learner on standard input; ``--save`` writes the learnt policy at the end."""
    from learners.live import run

    learner = StreamLearner.load(args.policy)
    try:
        run(learner, sys.stdin, sys.stdout)
    finally:
        if args.save is not None:
            learner.learnt().save(args.save)
    return 0


def trace_lines(learner: StreamLearner, make_env: Any, steps: int) -> Iterator[tuple[str, str]]:
    """(input line, output line) of ``steps`` env steps learnt by ``learner``, episode after episode."""
    env, options = make_env()
    values = learner.policy.actions.values
    done_steps = 0
    while done_steps < steps:
        obs, _ = env.reset(options=options)
        line = " ".join(repr(x) for x in obs.tolist()) + " 0.0 0"
        a = learner.step(obs.tolist(), 0.0, 0)
        yield line, repr(values[a])  # type: ignore[index]
        while a is not None and done_steps < steps:
            obs, r, terminated, truncated, _ = env.step(a)
            done = 1 if terminated else 2 if truncated else 0
            done_steps += 1
            a = learner.step(obs.tolist(), float(r), done)
            yield (" ".join(repr(x) for x in obs.tolist()) + f" {float(r)!r} {done}",
                   "end" if a is None else repr(values[a]))


def cmd_trace(args: argparse.Namespace) -> int:
    """Record ``--steps`` learning steps of an experiment as (state, reward, done) lines."""
    from learners.atomic import write_text

    policy, make_env = experiment_policy(args.experiment, args)
    learner = StreamLearner(policy, LearnerSettings.from_dict(policy.meta["learner"], "meta.learner"))
    lines = [line for line, _ in trace_lines(learner, make_env, args.steps)]
    common.wrote([write_text(args.out, "\n".join(lines) + "\n")])
    if args.save is not None:
        common.wrote([learner.learnt().save(args.save)])
    return 0


def _options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--rule", choices=("egreedy", "ucb", "eta-ucb"), default=None,
                   help="selection rule (default: the experiment's or the policy's)")
    p.add_argument("--epsilon", type=common.number_in(ge=0, le=1),
                   default=None, help="ε of ε-greedy, in [0, 1]")
    p.add_argument("--eta", type=common.int_in(1, 10**6), default=None, help="η of η-UCB, an integer ≥ 1")
    p.add_argument("--gamma", type=common.number_in(ge=0, le=1), default=None, help="discount γ, in [0, 1]")
    p.add_argument("--seed", type=common.int_in(0, 2**53 - 1),
                   default=None, help="PCG32 seed, in [0, 2^53) (default 2026)")
    p.add_argument("--stream", type=common.int_in(0, 2**53 - 1),
                   default=None, help="PCG32 stream number, in [0, 2^53) (default 0)")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer learner export|run|trace``."""
    g = common.group(sub, "learner", "the SARSA(0) learner at run time, in Python and in a game's language")
    p = common.subcommand(g, "export", "write the learner in a game's language, with its starting policy and "
                          "an executable run script, into a folder", cmd_export)
    p.add_argument("source", type=common.input_file("experiments"),
                   help="an experiment (race or caravan TOML, or a shipped name) for an empty "
                                  "table, or a policy JSON to go on learning from")
    p.add_argument("--lang", required=True, choices=sorted(LANGUAGES),
                   help="C (C99), C# (Unity, Godot 4 .NET), GDScript (Godot 3) or JavaScript (ES module)")
    p.add_argument("-o", "--out", type=common.out_folder, default=None,
                   help="a new or empty folder to write (default: media/learner-export-LANG)")
    _options(p)
    p = common.subcommand(g, "run", "the Python learner: 'state… reward done' lines in, actions out", cmd_run)
    p.add_argument("policy", type=common.input_file("policy"),
                   help="a learner's policy JSON (from steer learner export)")
    p.add_argument("--save", type=Path, default=None, help="write the learnt policy here at the end")
    p = common.subcommand(g, "trace", "record an experiment's learning steps as 'state… reward done' lines",
                          cmd_trace)
    p.add_argument("experiment", type=common.input_file("experiments"),
                   help="a race or caravan experiment (TOML, or a shipped name)")
    p.add_argument("--steps", type=common.int_in(1, 10**7), default=10_000, help="env steps to record")
    p.add_argument("-o", "--out", type=Path, required=True, help="the trace file to write")
    p.add_argument("--save", type=Path, default=None, help="write the learnt policy here too")
    _options(p)
