"""``steer race``: the kerb-avoiding racing car of thesis chapter 5 (5.5 hand-crafted, 5.6–5.8 learning)."""

from __future__ import annotations

import argparse
from pathlib import Path

from learners.episodes import FIRST_ACTIONS
from learners.errors import InputError
from sim.commands.common import (
    add_run_options,
    group,
    half_open_unit,
    positive_int,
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
    from sim.race.reference import run_handcrafted, write_handcrafted

    spec, track = load_inputs(args.track, args.experiment)
    result = run_handcrafted(spec, track)
    v = result.validation
    say(f"reference policy (Table 5.5.2) on {track.name}: finished {v.share} (thesis 21/25 (84 %)), "
        f"mean finishing length {v.mean_text}")
    say(f"infeasible by the turning-radius test (5.7.1–5.7.2): s = {v.infeasible}; "
        f"did not finish: s = {v.failed} (thesis: s = 1, 2, 24, 25)")
    for nudge, run in result.linear:
        say(f"linear policy (5.5.1) Δα* = {nudge:g}°: {run.outcome} after {run.length} steps")
    wrote(write_handcrafted(Path(args.out), result))
    return 0


def cmd_learn(args: argparse.Namespace) -> int:
    """SARSA(0) on a track, then validation from every midpoint."""
    from sim.commands.runs import command_runner
    from sim.race.experiment import learn
    from sim.race.outputs import write_learning
    from sim.race.tasks import run_validation_tasks

    if args.watch:
        from sim.render.live import check_watch
        check_watch(args.executor)
    spec, track = load_inputs(args.track, args.experiment, rule=args.rule, episodes=args.episodes,
                              stop_p21=args.stop_p21, first_action=args.first_action)
    with command_runner(args, "race learn") as runner:
        progress, tick = _progress(spec.episode_count, f"learning ({spec.rule})")
        env, live = _watched_env(spec, track, args.watch_fps) if args.watch else (None, None)
        on_episode = tick if live is None else (lambda ep, result: (tick(ep, result), live.finished(ep)))
        try:
            learnt = learn(spec, track, args.seed, keep=lambda ep: True, on_episode=on_episode, env=env)
        finally:
            progress.close()
            if live is not None and env is not None:
                env.watch = None
                live.close()
        validation = run_validation_tasks(spec, track, learnt.policy, runner)
        report_learning(learnt, validation)
        paths = write_learning(Path(args.out), learnt, validation, video=args.video)
    wrote([*paths, Path(args.out) / "run.json"])
    return 0


def _watched_env(spec, track, fps: float):  # noqa: ANN001, ANN202
    """``--watch``: the env :func:`sim.race.experiment.learn` would build, feeding a live window."""
    from sim.race.experiment import experiment_grid, make_env
    from sim.render.live import LiveLearning

    env = make_env(spec, track, experiment_grid(spec, track))
    live = LiveLearning(env.scene(), episodes=spec.episode_count, max_steps=env.max_steps, fps=fps,
                        title=f"{track.name}: learning ({spec.rule})")
    env.watch = live.snapshot
    return env, live


def report_learning(learnt, validation) -> None:  # noqa: ANN001
    """The one-screen summary of a learning run (thesis numbers beside ours on the thesis track)."""
    from sim.race.tables import THESIS_CONVERGED, THESIS_STEPS, plateau_episode

    rec, s = learnt.record, learnt.summary
    rule = learnt.spec.rule
    on_thesis = learnt.track.name == "thesis" and learnt.grid.n_states == 25 and rule in THESIS_STEPS

    def thesis(table: dict, suffix: str = "") -> str:
        return f" (thesis {table[rule]}{suffix})" if on_thesis else ""
    stopped = f", stopped at P̄21 ≥ {learnt.spec.stop_p21}" if rec.stopped_at is not None else ""
    plateau = plateau_episode(rec.lengths)
    plateau_text = "no length plateau yet" if plateau is None else f"length plateau at episode {plateau}"
    say(f"{rule} on {learnt.track.name}: {rec.episodes} episodes{stopped}, {int(rec.lengths.sum())} learning "
        f"steps{thesis(THESIS_STEPS)}, {plateau_text}")
    say(f"P21 > 0.95 in {s.converged}/{s.n_states} states{thesis(THESIS_CONVERGED, '/25')}, "
        f"P̄21 = {s.p21_bar:.3f}, Σ P21 / S = {s.mean_p21:.3f}")
    say(f"validation: finished {validation.share}, mean length {validation.mean_text}; "
        f"infeasible starts (turning radius): s = {validation.infeasible}; "
        f"did not finish: s = {validation.failed}")


def cmd_validate(args: argparse.Namespace) -> int:
    """A saved policy from every (D_i, V_j) midpoint of its grid."""
    from learners.policy import Policy
    from sim.atomic import write_text
    from sim.race.experiment import make_env, run_validation
    from sim.race.outputs import lengths_heatmap, trajectories, validation_markdown, validation_runs

    policy = Policy.load(args.policy)
    names = tuple(a.name for a in policy.grid.axes)
    if names != ("d", "v"):
        raise InputError(f"{args.policy}: not a race policy: its grid is over {', '.join(names)}, not (d, v)")
    spec, track = load_inputs(args.track, args.experiment, actions=policy.actions.values)
    _check_span(args, policy.grid, track.width, spec.speed)
    env = make_env(spec, track, policy.grid)
    validation = run_validation(spec, env, policy.grid, policy.controller("smallest-nudge"))
    say(f"{args.policy} on {track.name}: finished {validation.share}, mean length "
        f"{validation.mean_text}; infeasible starts: s = {validation.infeasible}; "
        f"did not finish: s = {validation.failed}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scene, runs = env.scene(), validation_runs(validation)
    paths = [trajectories(scene, runs, out / "fig_5_7_3.png", f"Fig. 5.7.3 — validation: {validation.share}"),
             lengths_heatmap(policy.grid, validation.runs, out / "fig_5_7_4.png",
                             "Fig. 5.7.4 — finishing length per start"),
             write_text(out / "validation.md", validation_markdown(validation))]
    if args.video != "none":
        from sim.render import animate_validation

        paths.append(animate_validation(scene, runs, out / f"validation.{args.video}",
                                        title=f"validation: {validation.share}"))
    wrote(paths)
    return 0


def _check_span(args: argparse.Namespace, grid, width: float, speed: float) -> None:  # noqa: ANN001
    """InputError unless the policy's cells span [0, W] × [−V, V] of this track and experiment (5.3).

    Validation starts from the midpoints of the policy's cells: cells of another width or speed
    would start the car off its track or faster sideways than it drives.
    """
    import math

    for axis, (lo, hi), what in zip(grid.axes, ((0.0, width), (-speed, speed)),
                                    ("the track width W", "the experiment's speed V"), strict=True):
        first, last = axis.edges[0], axis.edges[-1]
        if not (math.isclose(first, lo, abs_tol=1e-12) and math.isclose(last, hi, abs_tol=1e-12)):
            raise InputError(f"{args.policy}: its {axis.name} cells span [{first:g}, {last:g}] {axis.unit}, "
                             f"not [{lo:g}, {hi:g}] ({what} here); validate on the track and --experiment "
                             f"it was learnt for")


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
    p.add_argument("--rule", choices=("egreedy", "ucb", "eta-ucb"), default=None,
                   help="selection rule (default: the experiment file's, egreedy)")
    p.add_argument("--episodes", type=positive_int, default=None,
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
