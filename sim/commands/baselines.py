"""``steer baselines race|caravan``: SB3's DQN and PPO beside tabular SARSA(0), same env, same budget.

``steer baselines race --task lap [TRACK]``: the same on the lap task (``steer/RaceLap-v0``),
reporting the lap-time ratio and the crashes against env steps (:mod:`sim.baselines.lap`).

The deep learners need the ``[baselines]`` extra (stable-baselines3 and torch; install
``torch==2.13.0`` first for the CPU build). See :mod:`sim.baselines`.
"""

from __future__ import annotations

import argparse
import shlex
import time
from typing import Any

from sim.commands.common import add_run_options, group, input_file, positive_int, say, subcommand, wrote
from sim.commands.runs import add_executor_options

DEFAULT_BUDGET = 100_000  # [env steps] per run
DEFAULT_EVAL = 5_000  # [env steps] between validations
DEFAULT_SEEDS = 10  # runs per learner


def learners(text: str) -> tuple[str, ...]:
    """Parse ``--learners sarsa,dqn,ppo`` (each once, at least one)."""
    from sim.baselines.hyperparams import ALGOS

    names = tuple(dict.fromkeys(t.strip() for t in text.split(",") if t.strip()))
    bad = [n for n in names if n not in ALGOS]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"choose from {', '.join(ALGOS)} (comma-separated), got {text!r}")
    return names


def cmd_baselines(args: argparse.Namespace) -> int:
    """Learn every learner × seed, then write the report and the figure."""
    if getattr(args, "race_task", "race") == "lap":
        from sim.commands.baselines_lap import cmd_baselines_lap

        return cmd_baselines_lap(args)
    for option in ("experiment", "car"):
        if getattr(args, option, None) is not None:
            from learners.errors import InputError

            raise InputError(f"--{option} is an option of --task lap")
    if args.scenario is None:  # the race's default, typed as argparse types a default (so resume hashes it)
        args.scenario = input_file("tracks")("thesis")
    from sim.baselines.problems import Problem, Validator
    from sim.baselines.report import write
    from sim.baselines.training import Job, learner_seed, run
    from sim.commands.runs import command_runner

    started = time.perf_counter()
    problem = Problem(args.task, args.scenario, args.model)
    probe = Validator(problem)  # bad scenario or model: one-line error before any learning
    if args.eval_every > args.budget:
        from learners.errors import InputError

        raise InputError(f"--eval-every ({args.eval_every}) must not exceed --budget ({args.budget})")
    jobs = [Job(problem, algo, args.budget, args.eval_every, index)
            for algo in args.learners for index in range(args.seeds)]
    seeds = [learner_seed(args.seed, j.algo, j.index) for j in jobs]  # fixed per (learner, index)
    with command_runner(args, f"baselines {args.task}") as runner:
        results = runner.map(run, jobs, seeds=seeds, desc="learner × seed")
    u = probe.env.unwrapped
    model_name = getattr(u, "model", None) or "physics"
    title = (f"Baselines, {args.task}: {args.scenario} ({model_name}), "
             f"{args.seeds} seed{'s' * (args.seeds > 1)}")
    model = f" --model {shlex.quote(args.model)}" if args.model else ""
    command = (f"steer baselines {args.task} {shlex.quote(args.scenario)}{model} --budget {args.budget} "
               f"--eval-every {args.eval_every} --seeds {args.seeds} --learners {','.join(args.learners)} "
               f"--seed {args.seed}")
    files = write(args.out, jobs, results, command=command, title=title, sarsa_settings=_sarsa(probe.spec),
                  seconds=time.perf_counter() - started, model=model_name)
    _print_summary(jobs, results)
    wrote(files)
    return 0


def _sarsa(exp: Any) -> dict[str, Any]:
    keys = ("rule", "epsilon", "gamma", "first_action")
    out = {k: getattr(exp, k) for k in keys if hasattr(exp, k)}
    return {**out, "alpha": "1/n(s, a)", "grid": "the experiment's (Nd x Nv; Table 4.3.1)"}


def _print_summary(jobs: list, results: list) -> None:
    from sim.baselines.report import summary_rows

    for row in summary_rows(jobs, results):
        say(f"{row[0]}: {row[1]} seeds; final share IQM {row[2]}, best so far {row[3]}; every feasible "
            f"start validated at the end in {row[4]} runs (ever: {row[5]}, after {row[6]} env steps); "
            f"{row[7]} µs a decision (forward pass; SB3 predict {row[8]} µs); {row[9]} bytes")


def _common(p: argparse.ArgumentParser, task: str) -> None:
    p.add_argument("--model", default=None, help="vehicle model (default: the env's, physics)")
    p.add_argument("--budget", type=positive_int, default=DEFAULT_BUDGET,
                   help="env steps each learner may learn for, the same for all [steps]")
    p.add_argument("--eval-every", type=positive_int, default=DEFAULT_EVAL,
                   help="env steps between validations of the greedy policy [steps]")
    p.add_argument("--seeds", type=positive_int, default=DEFAULT_SEEDS,
                   help="runs per learner; run i's seed depends on --seed, the learner and i only")
    p.add_argument("--learners", type=learners, default=("sarsa", "dqn", "ppo"),
                   help="comma-separated: sarsa, dqn, ppo")
    add_run_options(p, f"baselines/{task}")
    add_executor_options(p)
    p.set_defaults(task=task)


def register(sub: argparse._SubParsersAction) -> None:
    """``steer baselines race | caravan``."""
    g = group(sub, "baselines", "deep-RL baselines (Stable-Baselines3 DQN, PPO) beside tabular SARSA(0)")
    for task, where, default in (("race", "track", "thesis"), ("caravan", "rig", "thesis_caravan")):
        p = subcommand(g, task, f"DQN, PPO and SARSA(0) on the {task} env, validated from the tabular "
                       "validation's starts at fixed budgets; writes baselines.md and baselines.png",
                       cmd_baselines)
        p.add_argument("scenario", type=input_file(f"{where}s"),
                       nargs="?", default=None if task == "race" else default, metavar=where.upper(),
                       help=f"{where} file or shipped {where} name (default: {default}"
                            + ("; --task lap: the lap experiment's circuit)" if task == "race" else ")"))
        _common(p, task)
        if task == "race":
            from sim.commands.baselines_lap import add_lap_options

            add_lap_options(p)

