"""``steer race``: the kerb-avoiding racing car of thesis chapter 5 (5.5 hand-crafted, 5.6–5.8 learning)."""

from __future__ import annotations

import argparse
from pathlib import Path

from learners.episodes import FIRST_ACTIONS
from learners.errors import InputError
from learners.protocols import PROTOCOLS
from learners.selection import RULE_NAMES
from sim.commands.common import (
    MEDIA,
    add_film_options,
    add_run_options,
    group,
    input_file,
    int_in,
    page,
    positive_int,
    rule_names,
    say,
    spec_number,
    subcommand,
    wrote,
)
from sim.commands.render import add_watch_options
from sim.commands.runs import add_executor_options
from sim.commands.vehicle import add_vehicle_options, grip_list, speed_list, vehicle_choice
from sim.race.spec import RaceExperimentSpec
from sim.registry import Benchmark, DemoStep, Reproduction


def load_inputs(track_name: str | None, experiment_name: str, args: argparse.Namespace | None = None,
                **overrides):  # noqa: ANN003, ANN201 - (spec, track)
    """The experiment spec (with overrides that are not None, and ``args``' vehicle options) and the track."""
    from sim.race.experiment import setup

    if args is not None:
        choice = vehicle_choice(args)
        overrides.update(model=choice.model, mu=choice.mu, speed=choice.speed,
                         substeps=getattr(args, "substeps", None))
    return setup(experiment_name, track_name, **overrides)


def _progress(total: int, desc: str):  # noqa: ANN202
    from sim.tasks.progress import bar

    progress = bar(total, desc)
    return progress, (lambda ep, result: progress.update(1))


def cmd_handcrafted(args: argparse.Namespace) -> int:
    """Figures 5.5.1–5.5.3 and Tables 5.5.1–5.5.2 on the physics."""
    from sim.race.pipeline import handcrafted, model_words, validation_verdict
    from sim.race.reference import write_handcrafted
    from sim.tasks.run_lock import one_run

    spec, track = load_inputs(args.track, args.experiment, args)
    lines, result = handcrafted((spec, track))
    track_arg = _track_arg(args, spec)
    verdict = validation_verdict("race handcrafted", result.validation,
                                 [("policy", "Table 5.5.2's reference policy (hand-crafted, not learnt)"),
                                  ("validated on", model_words(spec))],
                                 [(f"steer race learn {track_arg}", "learn a policy for this track and car"),
                                  (f"steer scenario check {track_arg}", "the track's tight pieces")])
    lines.insert(0, verdict.headline())
    with one_run(args.out, "race handcrafted"):  # one run per folder (a second is refused)
        for line in lines:
            say(line)
        paths = [*write_handcrafted(Path(args.out), result), verdict.write(Path(args.out))]
        summary = _summary(args.out, "steer race handcrafted", lines)
        wrote([*paths, summary])
        page(args.out, f"steer race handcrafted {args.track or ''}".strip(), lines)
    return 0


def cmd_learn(args: argparse.Namespace) -> int:
    """SARSA(0) on a track, then validation from every midpoint (``--task lap``: :mod:`sim.commands.lap`)."""
    if getattr(args, "task", "race") == "lap":
        from sim.commands.lap import cmd_lap

        return cmd_lap(args)
    from sim.commands.runs import command_runner
    from sim.race.pipeline import learn_and_validate, watched_env

    if args.watch:
        from sim.render.live import check_watch
        check_watch(args.executor)
    from sim.race.rounds import BUDGET, resolve_protocol

    spec, track = load_inputs(args.track, args.experiment, args, rule=args.rule, episodes=args.episodes,
                              stop_p21=args.stop_p21, first_action=args.first_action)
    protocol = resolve_protocol(args.protocol, spec, args.budget)
    if protocol == "thesis" and args.seeds != 1:
        raise InputError("--seeds: only with --protocol validated (the thesis protocol learns one policy)")
    budget = args.budget or BUDGET
    warn_tight(spec, track)
    with command_runner(args, "race learn") as runner:
        total = spec.episode_count if protocol == "thesis" else budget
        progress, tick = _progress(total, f"learning ({spec.rule})")
        env, live = watched_env(spec, track, args.watch_fps) if args.watch else (None, None)
        on_episode = tick if live is None else (lambda ep, result: (tick(ep, result), live.finished(ep)))
        def learning_done() -> None:
            progress.close()
            if live is not None and env is not None:
                env.watch = None
                live.close()
        try:
            if protocol == "validated":
                from sim.race.pipeline import learn_rounds_and_validate

                lines, paths = learn_rounds_and_validate(spec, track, args.seed, runner, Path(args.out),
                                                         video=_video(args), budget=budget, seeds=args.seeds,
                                                         on_episode=on_episode, env=env,
                                                         after_learning=learning_done,
                                                         track_arg=_track_arg(args, spec))
            else:
                lines, paths = learn_and_validate(spec, track, args.seed, runner, Path(args.out),
                                                  video=_video(args), on_episode=on_episode, env=env,
                                                  after_learning=learning_done,
                                                  track_arg=_track_arg(args, spec))
        finally:
            learning_done()
        for line in lines:
            say(line)
        title = f"steer race learn {args.track or spec.track} (seed {args.seed})"
        paths.append(_summary(args.out, title, lines))
        wrote([*paths, Path(args.out) / "run.json"])
        page(args.out, f"steer race learn {args.track or track.name} (seed {args.seed})", lines)
    return 0


def _track_arg(args: argparse.Namespace, spec) -> str:  # noqa: ANN001 - a RaceExperimentSpec
    """The track (and a non-default experiment) as a later command names them (``t.toml --experiment e``)."""
    experiment = "" if args.experiment == "race_thesis" else f" --experiment {args.experiment}"
    return f"{args.track or spec.track}{experiment}"


def warn_tight(spec, track) -> None:  # noqa: ANN001 - a RaceExperimentSpec and its Track
    """Before learning: a warning line for every piece tighter than the car's turning radius (5.7.1)."""
    from sim.commands.common import warn
    from sim.race.feasibility import tight_pieces

    tight = tight_pieces(track, speed=spec.speed, dt=spec.dt, turn_deg=spec.max_nudge,
                         car_radius=spec.car_radius)
    for piece in tight:
        warn(f"warning: track {track.name}: {piece.key}: {piece.message}")
    if any(piece.impossible for piece in tight):
        warn(f"warning: no policy can finish on {track.name} with this car (learning goes ahead; "
             "steer scenario check TRACK --experiment FILE lists the same)")


def cmd_validate(args: argparse.Namespace) -> int:
    """A saved policy from every (D_i, V_j) midpoint of its grid."""
    from sim.race.pipeline import validate_policy
    from sim.tasks.run_lock import one_run

    choice = vehicle_choice(args)
    with one_run(args.out, "race validate"):  # one run per folder; a refused run leaves no folder
        lines, paths = validate_policy(args.policy, args.track, args.experiment, Path(args.out),
                                       video=_video(args), model=choice.model, mu=choice.mu,
                                       speed=choice.speed, substeps=args.substeps, jitter=args.jitter,
                                       seed=args.seed)
        for line in lines:
            say(line)
        wrote([*paths, _summary(args.out, f"steer race validate {args.policy}", lines)])
        page(args.out, f"steer race validate {args.policy} {args.track or ''}".strip(), lines)
    return 0


def cmd_transfer(args: argparse.Namespace) -> int:
    """Learn on each model, validate on each: the 3 × 3 matrix."""
    from sim.commands.runs import command_runner
    from sim.race import transfer

    spec, track = load_inputs(args.track, args.experiment, args, rule=args.rule, episodes=args.episodes)
    with command_runner(args, "race transfer") as runner:
        text = transfer.run(spec, track, seed=args.seed, seeds=args.seeds, out_dir=Path(args.out),
                            runner=runner)
        say(text)
        wrote([Path(args.out) / "transfer.md", Path(args.out) / "run.json"])
        page(args.out, f"steer race transfer (seed {args.seed})")
    return 0


ROBUSTNESS_OUT = MEDIA / "race-robustness"  # race robustness's --out default (--task race)
LAP_OUT = MEDIA / "race-lap-robustness"  # its default with --task lap


def cmd_robustness(args: argparse.Namespace) -> int:
    """The policy from every midpoint at each speed × grip on the tyre model (``--task lap``: grips)."""
    if args.task == "lap":
        from sim.commands.lap import cmd_lap_robustness

        if args.out is ROBUSTNESS_OUT:  # not given: the lap envelope's own folder
            args.out = LAP_OUT
        return cmd_lap_robustness(args)
    if args.policy is None:
        raise InputError("race robustness: POLICY is required (a policy JSON of steer race learn), "
                         "unless --task lap")
    for name, value in (("car", args.car), ("episodes", args.episodes)):
        if value is not None:
            raise InputError(f"--{name}: only with --task lap")
    from sim.race.robustness import GRIPS, SPEEDS

    args.speeds, args.grips = args.speeds or SPEEDS, args.grips or GRIPS  # the defaults, as run.json had them
    from sim.commands.runs import command_runner
    from sim.race.pipeline import check_actions, load_race_policy
    from sim.race.robustness import robustness
    from sim.robustness.envelope import next_steps, write_verdict

    policy = load_race_policy(args.policy)
    spec, track = load_inputs(args.track, args.experiment)
    check_actions(args.policy, policy, spec, args.experiment)  # as race validate does
    with command_runner(args, "race robustness") as runner:
        env, paths = robustness(spec, track, policy, speeds=args.speeds, grips=args.grips, runner=runner,
                                out_dir=Path(args.out), films=args.films, jitter=args.jitter, seed=args.seed)
        track_arg, pol = _track_arg(args, spec), Path(args.policy).as_posix()
        steps = next_steps(env, learn=f"steer race learn {track_arg}", tail="",
                           validate=f"steer race validate {pol} {track_arg}", policy=pol,
                           out=Path(args.out).as_posix())
        title = f"steer race robustness {args.policy} {track.name}"
        verdict, more = write_verdict(env, Path(args.out), "race robustness", title, steps)
        say(verdict.headline())
        say((Path(args.out) / "envelope.md").read_text())
        page(args.out, title)
        wrote([*paths, *more, Path(args.out) / "run.json"])
    return 0


def cmd_reliability(args: argparse.Namespace) -> int:
    """Rules × seeds on each track: feasible starts finished, min / median, the acceptance per row."""
    from sim.atomic import write_text
    from sim.commands.runs import command_runner
    from sim.race.reliability import BUDGET, SHIPPED, markdown, reliability_task, rows

    rules = rule_names(args.rules)
    if args.protocol == "thesis" and args.budget is not None:
        raise InputError("--budget: only with --protocol validated (the thesis protocol learns 200 / 300 "
                         "episodes)")
    if not args.tracks:  # the shipped tracks, as if named: their files are inputs the resume identity hashes
        args.tracks = [input_file("tracks")(name) for name in SHIPPED]
    names = args.tracks
    loaded = [load_inputs(name, args.experiment) for name in names]
    seeds = list(range(args.seed, args.seed + args.seeds))
    protocol = "thesis" if args.protocol == "thesis" else "validated"
    budget = args.budget or BUDGET
    grid = [(spec, track, rule, s) for spec, track in loaded for rule in rules for s in seeds]
    keys = [(track.name, rule, s) for _, track, rule, s in grid]
    tasks = [(spec, track, rule, s, protocol, budget) for spec, track, rule, s in grid]
    with command_runner(args, "race reliability") as runner:
        results = runner.map(reliability_task, tasks, seeds=[None] * len(tasks), key="reliability",
                             desc="track × rule × seed")
        table = rows(results, keys)
        for r in table:
            say(f"{r['track']:>16} {r['rule']:>8}: finished {r['min']}–{max(r['finished'])} (median "
                f"{r['median']:g}) of {r['feasible']} feasible starts; every feasible start on {r['full']}/"
                f"{r['seeds']} seeds; {'meets' if r['ok'] else 'FAILS'} the acceptance")
        out = Path(args.out)
        text = markdown(table, protocol=protocol, seeds=seeds, budget=budget)
        path = write_text(out / "RELIABILITY.md", text)
        wrote([path, out / "run.json"])
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """``steer race handcrafted | learn | validate | transfer | robustness``."""
    race = group(sub, "race", "the kerb-avoiding racing car (thesis chapter 5)")
    p = subcommand(race, "handcrafted", "Figs 5.5.1–5.5.3: the linear policy (5.5.1) and Table 5.5.2's "
                   "reference policy, validated from every midpoint",
                   cmd_handcrafted)
    p.add_argument("track", nargs="?", default=None, type=input_file("tracks"),
                   help="track file or shipped track name (default: the experiment's track, thesis)")
    _experiment_option(p)
    _vehicle_options(p)
    add_run_options(p, "race-handcrafted")
    p = subcommand(race, "learn", "learn kerb avoidance with SARSA(0) (5.6–5.8), then validate", cmd_learn)
    p.add_argument("track", nargs="?", default=None, type=input_file("tracks"),
                   help="track file or shipped track name (thesis, s_bend, "
                   "oval, ...; default: the experiment's track, thesis)")
    _experiment_option(p)
    _vehicle_options(p)
    p.add_argument("--rule", choices=RULE_NAMES, default=None,
                   help="selection rule (default: the experiment file's, egreedy)")
    p.add_argument("--episodes", type=spec_number(RaceExperimentSpec, "episodes"), default=None,
                   help="a fixed number of learning episodes: the thesis protocol (with --protocol thesis "
                        "and no --episodes: the file's, else 200 ε-greedy / 300 UCB)")
    p.add_argument("--protocol", choices=PROTOCOLS, default=None,
                   help="validated: learn in rounds of 50 episodes, validate the greedy policy from every "
                        "start after each, keep the best, stop when every feasible start finishes or "
                        "--budget runs out; thesis: the thesis's fixed episode count (default: validated, "
                        "thesis when --episodes, --stop-p21 or the file's episodes fix the count)")
    p.add_argument("--budget", type=int_in(1, 10_000_000), default=None,
                   help="--protocol validated: most learning episodes (default 1000) [episodes]")
    p.add_argument("--seeds", type=int_in(1, 1000), default=1,
                   help="--protocol validated: independent policies from child seeds of --seed, run as "
                        "executor tasks; the best by validation is kept and the spread printed")
    p.add_argument("--stop-p21", type=spec_number(RaceExperimentSpec, "stop_p21"), default=None,
                   help="stop once the aggregate P̄21 (5.8.3, a probability) reaches this")
    p.add_argument("--first-action", choices=FIRST_ACTIONS, default=None,
                   help="each episode's first action: round-robin on the start state's counts (the 5.6 "
                        "listing) or by the selection rule (default: the experiment file's, rule)")
    p.add_argument("--task", choices=("race", "lap"), default="race",
                   help="race: the thesis's kerb avoidance; lap: the game car round a circuit against "
                        "the clock, learning the pace of each stretch (the aids steer the racing line "
                        "and throttle/brake to the pace; interface = \"direct\" in the experiment for "
                        "raw commands; experiment lap_TRACK if shipped, else lap_circuit)")
    p.add_argument("--car", default=None, type=input_file("cars"),
                   help="--task lap: car file or shipped name (model_car, hatchback; "
                        "default: the lap experiment's)")
    _video_option(p)
    add_watch_options(p)
    add_run_options(p, "race-learn")
    add_executor_options(p)
    p = subcommand(race, "reliability", "rules × seeds on each track: feasible starts the kept policy "
                   "finishes (min / median per track and rule; a row passes when every feasible start "
                   "finishes on 9 of 10 seeds and no seed is under 80 %%)", cmd_reliability)
    p.add_argument("tracks", nargs="*", default=None, metavar="TRACK", type=input_file("tracks"),
                   help="track files or shipped names (default: every shipped track)")
    _experiment_option(p)
    p.add_argument("--rules", default="egreedy,ucb,eta-ucb", help="comma-separated selection rules")
    p.add_argument("--seeds", type=positive_int, default=10,
                   help="consecutive root seeds from --seed, each as race learn --seed S would use it")
    p.add_argument("--protocol", choices=PROTOCOLS, default="validated",
                   help="learning protocol of every run (as race learn --protocol)")
    p.add_argument("--budget", type=positive_int, default=None,
                   help="--protocol validated: most learning episodes per run (default 1000) [episodes]")
    add_run_options(p, "race-reliability")
    p.set_defaults(seed=1000)  # the seeds 1000–1009
    add_executor_options(p)
    p = subcommand(race, "validate", "run a saved policy from every (D_i, V_j) midpoint (5.7)", cmd_validate)
    p.add_argument("policy", type=input_file("policy"), help="policy JSON written by `steer race learn`")
    p.add_argument("track", nargs="?", default=None, type=input_file("tracks"),
                   help="track file or shipped track name (default: the experiment's track, thesis)")
    _experiment_option(p)
    _vehicle_options(p)
    p.add_argument("--jitter", type=int_in(0, 1000), default=0, metavar="N",
                   help="also validate N perturbed copies of each start (d and v each within a quarter of "
                        "the start's cell, drawn from --seed) and report the share finished with its 95 %% "
                        "Wilson interval")
    _video_option(p)
    add_run_options(p, "race-validate")
    p = subcommand(race, "transfer", "learn on each model, validate on each (kinematics, rigid bodies "
                   "without slip, tyres of finite grip): a 3 × 3 matrix of finishes", cmd_transfer)
    p.add_argument("track", nargs="?", default=None, type=input_file("tracks"),
                   help="track file or shipped track name (default: the experiment's track, thesis)")
    _experiment_option(p)
    add_vehicle_options(p, model_default="", signed_speed=False, with_model=False)
    p.add_argument("--rule", choices=RULE_NAMES, default=None,
                   help="selection rule (default: the experiment file's, egreedy)")
    p.add_argument("--episodes", type=spec_number(RaceExperimentSpec, "episodes"), default=None,
                   help="learning episodes (default: the file's, else 200 ε-greedy / 300 UCB)")
    p.add_argument("--seeds", type=int_in(1, 1000), default=3, help="independent learning runs per model")
    add_run_options(p, "race-transfer")
    add_executor_options(p)
    from sim.race.lap.robustness import GRIPS as LAP_GRIPS
    from sim.race.lap.spec import LapExperimentSpec
    from sim.race.robustness import GRIPS, SPEEDS

    p = subcommand(race, "robustness", "validate a policy from every midpoint at each speed × grip on the "
                   "tyre model: its heatmap, the 80 %% boundary and the boundary cells' films",
                   cmd_robustness)
    p.add_argument("policy", nargs="?", default=None, type=input_file("policy"),
                   help="policy JSON written by `steer race learn` (required but with --task lap, which "
                        "learns its own: its one positional is TRACK)")
    p.add_argument("track", nargs="?", default=None, type=input_file("tracks"),
                   help="track file or shipped track name (default: the experiment's track, thesis; "
                        "--task lap: circuit)")
    _experiment_option(p)
    p.add_argument("--task", choices=("race", "lap"), default="race",
                   help="race: the policy's kerb avoidance at each speed × grip; lap: learn the lap task "
                        "once at the experiment's μ (experiment lap_TRACK if shipped, else lap_circuit), "
                        "then validate it at each --grips μ: laps, crashes, lap time against μ's limits "
                        f"(default --out {LAP_OUT.as_posix()})")
    p.add_argument("--speeds", type=speed_list("race"), default=None, metavar="V,V,...",
                   help=f"--task race: car speeds V [m/s] (default: {','.join(f'{v:g}' for v in SPEEDS)})")
    p.add_argument("--grips", type=grip_list("race"), default=None, metavar="MU,MU,...",
                   help=f"tyre grips μ (default: {','.join(f'{g:g}' for g in GRIPS)}; --task lap: "
                        f"{','.join(f'{g:g}' for g in LAP_GRIPS)} and the experiment's μ, each ≤ 10)")
    p.add_argument("--car", default=None, type=input_file("cars"),
                   help="--task lap: car file or shipped name (model_car, hatchback; default: the lap "
                        "experiment's)")
    p.add_argument("--episodes", type=spec_number(LapExperimentSpec, "episodes"), default=None,
                   help="--task lap: learning episodes of a round (default: the lap experiment's)")
    add_film_options(p, default=("mp4",), what="--task race: the boundary cells' validation films")
    p.add_argument("--jitter", type=int_in(0, 1000), default=0, metavar="N",
                   help="validate N perturbed copies of each start in every cell (as race validate --jitter) "
                        "and give each cell's share its 95 %% Wilson interval")
    add_run_options(p, "race-robustness")
    p.set_defaults(out=ROBUSTNESS_OUT)  # the same folder, an object --task lap tells from a given --out
    add_executor_options(p)


def _summary(out: Path, title: str, lines: list[str]) -> Path:
    """The report lines as ``summary.md``, as the caravan commands write it."""
    from sim.report import write_summary

    return write_summary(Path(out), title, lines)


def _experiment_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--experiment", default="race_thesis", type=input_file("experiments"),
                   help="experiment file or shipped name: car (V [m/s], Δt [s], substeps), grid, nudges [°]")


def _vehicle_options(p: argparse.ArgumentParser) -> None:
    add_vehicle_options(p, model_default="the experiment file's, physics", signed_speed=False)
    p.add_argument("--substeps", type=int_in(1, 1000), default=None, metavar="N",
                   help="physics substeps per decision step (default: the experiment file's); a faster car "
                        "needs more, or it could pass through a kerb between two (the error names how many)")


def _video_option(p: argparse.ArgumentParser) -> None:
    add_film_options(p, what="the learning and validation films")


def _video(args: argparse.Namespace) -> str:
    """``--films`` as the race outputs' ``video``: ``mp4``, ``gif``, ``mp4+gif`` or ``none``."""
    return "+".join(args.films) or "none"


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
def _bench_robustness(quick: bool):  # noqa: ANN202
    from sim.robustness.bench import bench_rows

    return bench_rows(quick)


def _bench_lap(quick: bool):  # noqa: ANN202
    from sim.race.lap.bench import bench_rows

    return bench_rows(quick)


BENCHMARKS = [Benchmark("race", _bench), Benchmark("robustness envelopes (caravan, race)", _bench_robustness),
              Benchmark("race lap task", _bench_lap)]
DEMO = [DemoStep(50, "racing car: learn and validate on the thesis track", _demo)]
