"""``steer race``: the kerb-avoiding racing car of thesis chapter 5 (5.5 hand-crafted, 5.6–5.8 learning)."""

from __future__ import annotations

import argparse
from pathlib import Path

from learners.episodes import FIRST_ACTIONS
from learners.selection import RULE_NAMES
from sim.commands.common import (
    add_run_options,
    group,
    half_open_unit,
    int_in,
    say,
    subcommand,
    wrote,
)
from sim.commands.render import add_watch_options
from sim.commands.runs import add_executor_options
from sim.registry import Benchmark, DemoStep, Reproduction

VIDEO = ("mp4", "gif", "none")


def load_inputs(track_name: str | None, experiment_name: str, **overrides):  # noqa: ANN201 - (spec, track)
    """The experiment spec (with overrides that are not None) and the built track."""
    from sim.race.experiment import setup

    return setup(experiment_name, track_name, **overrides)


def _progress(total: int, desc: str):  # noqa: ANN202
    from sim.tasks.progress import bar

    progress = bar(total, desc)
    return progress, (lambda ep, result: progress.update(1))


def cmd_handcrafted(args: argparse.Namespace) -> int:
    """Figures 5.5.1–5.5.3 and Tables 5.5.1–5.5.2 on the physics."""
    from sim.race.pipeline import handcrafted
    from sim.race.reference import write_handcrafted

    lines, result = handcrafted(args.track, args.experiment)
    for line in lines:
        say(line)
    wrote(write_handcrafted(Path(args.out), result))
    return 0


def cmd_learn(args: argparse.Namespace) -> int:
    """SARSA(0) on a track, then validation from every midpoint."""
    from sim.commands.runs import command_runner
    from sim.race.pipeline import learn_and_validate, watched_env

    if args.watch:
        from sim.render.live import check_watch
        check_watch(args.executor)
    spec, track = load_inputs(args.track, args.experiment, rule=args.rule, episodes=args.episodes,
                              stop_p21=args.stop_p21, first_action=args.first_action)
    with command_runner(args, "race learn") as runner:
        progress, tick = _progress(spec.episode_count, f"learning ({spec.rule})")
        env, live = watched_env(spec, track, args.watch_fps) if args.watch else (None, None)
        on_episode = tick if live is None else (lambda ep, result: (tick(ep, result), live.finished(ep)))
        def learning_done() -> None:
            progress.close()
            if live is not None and env is not None:
                env.watch = None
                live.close()
        try:
            lines, paths = learn_and_validate(spec, track, args.seed, runner, Path(args.out),
                                              video=args.video, on_episode=on_episode, env=env,
                                              after_learning=learning_done)
        finally:
            learning_done()
        for line in lines:
            say(line)
    wrote([*paths, Path(args.out) / "run.json"])
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    """A saved policy from every (D_i, V_j) midpoint of its grid."""
    from sim.race.pipeline import validate_policy

    lines, paths = validate_policy(args.policy, args.track, args.experiment, Path(args.out), video=args.video)
    for line in lines:
        say(line)
    wrote(paths)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """``steer race handcrafted | learn | validate``."""
    race = group(sub, "race", "the kerb-avoiding racing car (thesis chapter 5)")
    p = subcommand(race, "handcrafted", "Figs 5.5.1–5.5.3: the linear policy (5.5.1) and Table 5.5.2's "
                   "reference policy, validated from every midpoint",
                   cmd_handcrafted)
    p.add_argument("track", nargs="?", default=None,
                   help="track file or shipped track name (default: the experiment's track, thesis)")
    _experiment_option(p)
    add_run_options(p, "race-handcrafted")
    p = subcommand(race, "learn", "learn kerb avoidance with SARSA(0) (5.6–5.8), then validate", cmd_learn)
    p.add_argument("track", nargs="?", default=None, help="track file or shipped track name (thesis, s_bend, "
                   "oval, ...; default: the experiment's track, thesis)")
    _experiment_option(p)
    p.add_argument("--rule", choices=RULE_NAMES, default=None,
                   help="selection rule (default: the experiment file's, egreedy)")
    p.add_argument("--episodes", type=int_in(1, 10_000_000), default=None,
                   help="learning episodes (default: the file's, else 200 ε-greedy / 300 UCB)")
    p.add_argument("--stop-p21", type=half_open_unit, default=None,
                   help="stop once the aggregate P̄21 (5.8.3, a probability) reaches this")
    p.add_argument("--first-action", choices=FIRST_ACTIONS, default=None,
                   help="each episode's first action: round-robin on the start state's counts (the 5.6 "
                        "listing) or by the selection rule (default: the experiment file's, rule)")
    _video_option(p)
    add_watch_options(p)
    add_run_options(p, "race-learn")
    add_executor_options(p)
    p = subcommand(race, "validate", "run a saved policy from every (D_i, V_j) midpoint (5.7)", cmd_validate)
    p.add_argument("policy", type=Path, help="policy JSON written by `steer race learn`")
    p.add_argument("track", nargs="?", default=None,
                   help="track file or shipped track name (default: the experiment's track, thesis)")
    _experiment_option(p)
    _video_option(p)
    add_run_options(p, "race-validate")


def _experiment_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--experiment", default="race_thesis",
                   help="experiment file or shipped name: car (V [m/s], Δt [s], substeps), grid, nudges [°]")


def _video_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--video", choices=VIDEO, default="mp4", help="animation format (none: no animation)")


def _reproduce_5_5(ctx):  # noqa: ANN001, ANN202
    from sim.race.reproduce import reproduce_handcrafted

    return reproduce_handcrafted(ctx)


def _reproduce_5_7(ctx):  # noqa: ANN001, ANN202
    from sim.race.reproduce import reproduce_learning

    return reproduce_learning(ctx)


def _bench(quick: bool):  # noqa: ANN202
    from sim.race.bench import bench_rows

    return bench_rows(quick)


def _demo(ctx):  # noqa: ANN001, ANN202
    from sim.race.reproduce import demo

    return demo(ctx)


REPRODUCTIONS = [Reproduction("race hand-crafted policies (Tables 5.5.1–5.5.2, Figs 5.5.1–5.5.3)",
                              _reproduce_5_5, order=505),
                 Reproduction("race learning (Tables 5.7.1–5.7.2, 5.8.3, Figs 5.7.1–5.7.4)",
                              _reproduce_5_7, order=507)]
BENCHMARKS = [Benchmark("race", _bench)]
DEMO = [DemoStep(50, "racing car: learn and validate on the thesis track", _demo)]
