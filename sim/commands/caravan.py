"""``steer caravan learn|validate|transfer``: the reversing caravan of thesis 4.3 on three models.

- ``learn``: TD SARSA(0), 15 epochs of ≤ 150-step episodes, by default in validated rounds
  (:mod:`sim.caravan.rounds`), with ``--protocol thesis`` 100 episodes each (thesis defaults from
  ``scenarios/experiments/caravan_thesis.toml``), every epoch's policy validated; the chosen
  epoch's policy JSON, Tables 4.3.1–4.3.3, Figures 4.3.2–4.3.4, P21, films and records.
- ``validate POLICY``: Table 4.3.3's protocol (36 starts, 100 steps) on physics, kinematics or
  tyres, with the LQR baseline beside it.
- ``transfer``: learn on each model, validate on each; the 3 × 3 shares.

Every command takes ``--model``/``--grip``/``--surface``/``--speed`` (:mod:`sim.commands.vehicle`).

Reproductions: Tables 4.3.1–4.3.3, Figures 4.3.2–4.3.4. Benchmarks: physics decision steps
against raw ``space.step``, and the kinematic model. Demo: a short learn + validate with films.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import cast

from learners.protocols import PROTOCOLS
from learners.selection import RULE_NAMES
from sim.caravan.spec import ExperimentSpec, Model
from sim.commands import common
from sim.commands.render import add_watch_options
from sim.commands.runs import add_executor_options
from sim.commands.vehicle import add_vehicle_options, grip_list, speed_list, vehicle_choice
from sim.registry import Benchmark, DemoStep, Reproduction

EXPERIMENT = "caravan_thesis"
RULES = RULE_NAMES


def _films(args: argparse.Namespace) -> tuple[str, ...]:
    return args.films  # common.add_film_options


def cmd_learn(args: argparse.Namespace) -> int:
    """Learn, validate each epoch, write the chosen epoch's outputs."""
    from sim.caravan import pipeline

    if args.watch:
        from sim.render.live import check_watch
        check_watch(args.executor)
    choice = vehicle_choice(args)
    rig, exp = pipeline.setup(args.experiment, args.rig, model=cast(Model | None, choice.model), mu=choice.mu,
                              speed=choice.speed)
    from learners.errors import InputError
    from sim.caravan import rounds

    protocol = rounds.resolve_protocol(args.protocol, args.episodes, args.budget)
    exploring = args.exploring_starts
    if exploring is None and protocol == "validated":
        exploring = rounds.EXPLORING_STARTS
    if exploring is not None and exploring != exp.exploring_starts:
        import dataclasses
        exp = dataclasses.replace(exp, exploring_starts=exploring)
    if protocol == "thesis" and args.seeds != 1:
        raise InputError("--seeds: only with --protocol validated (the thesis protocol learns one run of "
                         "epochs)")
    epochs, episodes = args.epochs or exp.epochs, args.episodes or exp.episodes
    budget = args.budget or rounds.BUDGET
    if args.epoch is not None and args.epoch >= epochs:
        raise InputError(f"--epoch: must be below the number of epochs ({epochs}), got {args.epoch}")
    from sim.commands.runs import command_runner

    with command_runner(args, "caravan learn") as runner:
        live = _live_window(rig, exp, episodes if protocol == "thesis" else budget,
                            args.watch_fps) if args.watch else None
        try:
            vfilms = ("mp4",) if "mp4" in _films(args) else _films(args)
            if protocol == "thesis":
                out = pipeline.learn(rig, exp, seed=args.seed, out_dir=args.out, rule=args.rule,
                                     epochs=epochs, episodes=episodes, epoch=args.epoch, films=_films(args),
                                     validation_films=vfilms, runner=runner, live=live)
            else:
                out = rounds.learn(rig, exp, seed=args.seed, out_dir=args.out, rule=args.rule, epochs=epochs,
                                   budget=budget, seeds=args.seeds, epoch=args.epoch, films=_films(args),
                                   validation_films=vfilms, runner=runner, live=live)
        finally:
            if live is not None:
                live.close()
        pipeline.finish(out, args.out, f"steer caravan learn (seed {args.seed})", options=_options(args))
        for line in out.lines:
            common.say(line)
        common.wrote([*out.paths, args.out / "run.json"])
        common.page(args.out, f"steer caravan learn (seed {args.seed})")
    return 0


def _options(args: argparse.Namespace) -> str:
    """`` --experiment FILE --rig FILE`` where the run used other files than the shipped defaults."""
    experiment = "" if args.experiment == EXPERIMENT else f" --experiment {args.experiment}"
    return experiment + (f" --rig {args.rig}" if getattr(args, "rig", None) else "")


def _live_window(rig, exp, episodes: int, fps: float):  # noqa: ANN001, ANN202
    """``--watch``: the live window every learning episode is shown in."""
    from sim.caravan.env import scene
    from sim.render.live import LiveLearning

    return LiveLearning(scene(rig, exp.max_steps), episodes=episodes, max_steps=exp.max_steps, fps=fps,
                        title=f"{rig.name}: learning")


def cmd_validate(args: argparse.Namespace) -> int:
    """Validate a policy file from every start state."""
    from learners.policy import Policy
    from sim.caravan import pipeline

    choice = vehicle_choice(args)
    model = cast(Model, choice.model or "physics")  # one of vehicle.MODELS
    rig, exp = pipeline.setup(args.experiment, args.rig, mu=choice.mu, speed=choice.speed)
    if args.steps is not None:
        import dataclasses
        exp = dataclasses.replace(exp, validate_steps=args.steps)
    policy = Policy.load(args.policy)
    _check_matches(policy, exp, args)
    out = pipeline.CommandReport()
    phase = None
    if args.phase_phi is not None or args.phase_psi is not None:  # either alone moves the start
        phase = (exp.start_phi if args.phase_phi is None else args.phase_phi,
                 exp.start_psi if args.phase_psi is None else args.phase_psi)
    from sim.tasks.run_lock import one_run

    with one_run(args.out, "caravan validate"):  # one run per folder (a second is refused)
        pipeline.validation_outputs(rig, exp, policy, model, args.out, out, _films(args), args.layout, phase,
                                    jitter=args.jitter, seed=args.seed)
        pipeline.finish(out, args.out, f"steer caravan validate {args.policy}", kind="caravan validate",
                        policy=args.policy, options=_options(args))
        for line in out.lines:
            common.say(line)
        common.say((args.out / "table_4_3_3_validation.md").read_text())
        common.wrote(out.paths)
        common.page(args.out, f"steer caravan validate {args.policy}")
    return 0


def _check_matches(policy, exp, args: argparse.Namespace) -> None:  # noqa: ANN001
    """InputError unless the policy's grid and actions are the experiment's (validation uses those)."""
    from learners.errors import InputError
    from sim.caravan.experiment import grid_of

    expected = grid_of(exp)
    names = tuple(a.name for a in policy.grid.axes)
    if names != tuple(a.name for a in expected.axes):
        raise InputError(f"{args.policy}: not a caravan policy: its grid is over {', '.join(names)}, "
                         f"not (φ, Ψ)")
    if policy.grid.shape != expected.shape:
        raise InputError(f"{args.policy}: grid {policy.grid.shape} does not match the experiment "
                         f"{args.experiment}")
    hint = "validate with the experiment it was learnt with (--experiment)"
    for ours, theirs in zip(policy.grid.axes, expected.axes, strict=True):
        if ours.edges != theirs.edges:
            raise InputError(f"{args.policy}: its {ours.name} boundaries {list(ours.edges)} are not the "
                             f"experiment {args.experiment}'s {list(theirs.edges)}; {hint}")
    if policy.actions.values != tuple(float(a) for a in exp.actions):
        raise InputError(f"{args.policy}: its actions {list(policy.actions.values)} are not the experiment "
                         f"{args.experiment}'s {list(exp.actions)}; {hint}")


def cmd_transfer(args: argparse.Namespace) -> int:
    """Learn on each model and validate every epoch's policy on both."""
    from sim.caravan import transfer
    from sim.commands.runs import command_runner

    with command_runner(args, "caravan transfer") as runner:
        choice = vehicle_choice(args)
        text = transfer.run(args.experiment, args.rig, seed=args.seed, rule=args.rule, epochs=args.epochs,
                            out_dir=args.out, runner=runner, mu=choice.mu, speed=choice.speed)
        common.say(text)
        common.wrote([args.out / "transfer.md", args.out / "run.json"])
        common.page(args.out, f"steer caravan transfer (seed {args.seed})")
    return 0


def cmd_robustness(args: argparse.Namespace) -> int:
    """The policy from every start at each speed × grip on the tyre model."""
    from learners.policy import Policy
    from sim.caravan import pipeline
    from sim.caravan.robustness import robustness
    from sim.commands.runs import command_runner
    from sim.robustness.envelope import next_steps, write_verdict

    if args.task == "park":
        return _robustness_park(args)
    rig, exp = pipeline.setup(args.experiment, args.rig)
    policy = Policy.load(args.policy)
    _check_matches(policy, exp, args)
    with command_runner(args, "caravan robustness") as runner:
        env, paths = robustness(rig, exp, policy, speeds=args.speeds, grips=args.grips, runner=runner,
                                out_dir=args.out, films=args.films, jitter=args.jitter, seed=args.seed)
        pol, options = Path(args.policy).as_posix(), _options(args)
        steps = next_steps(env, learn="steer caravan learn", tail=options,
                           validate=f"steer caravan validate {pol}{options}", policy=pol,
                           out=Path(args.out).as_posix())
        title = f"steer caravan robustness {args.policy}"
        verdict, more = write_verdict(env, args.out, "caravan robustness", title, steps)
        common.say(verdict.headline())
        common.say((args.out / "envelope.md").read_text())
        common.page(args.out, title)
        common.wrote([*paths, *more, args.out / "run.json"])
    return 0


def _robustness_park(args: argparse.Namespace) -> int:
    """``--task park``: a park table (``steer caravan park``'s policy.json) at each speed × grip."""
    from learners.errors import InputError
    from learners.policy import Policy
    from sim.caravan.park import pipeline as park
    from sim.caravan.park.robustness import robustness
    from sim.commands.runs import command_runner

    policy = Policy.load(args.policy)
    pitch_name = args.pitch or policy.meta.get("pitch")
    if not isinstance(pitch_name, str) or not pitch_name:
        raise InputError(f"{args.policy}: names no pitch; give --pitch")
    experiment = None if args.experiment == EXPERIMENT else args.experiment
    pitch, rig, spec = park.setup(pitch_name, experiment)
    if policy.actions.values != spec.setpoints or len(policy.grid.axes) != 2:
        raise InputError(f"{args.policy}: not a park table of this experiment (set points "
                         f"{list(policy.actions.values)}, expected {list(spec.setpoints)})")
    with command_runner(args, "caravan robustness") as runner:  # writes and the page inside the run
        _, paths = robustness(pitch, rig, spec, policy, speeds=args.speeds, grips=args.grips, runner=runner,
                              out_dir=args.out)
        common.say((args.out / "envelope.md").read_text())
        common.page(args.out, f"steer caravan robustness {args.policy} --task park")
        common.wrote([*paths, args.out / "run.json"])
    return 0


def cmd_reliability(args: argparse.Namespace) -> int:
    """Rules × seeds: every epoch's kept share of the savable starts, min / mean, the acceptance per row."""
    from learners.errors import InputError
    from sim.atomic import write_text
    from sim.caravan import pipeline
    from sim.caravan.experiment import starts_of
    from sim.caravan.reliability import BUDGET, markdown, rows, tasks
    from sim.caravan.rounds import savable_starts
    from sim.caravan.tasks import PACKING
    from sim.commands.runs import command_runner

    rules = common.rule_names(args.rules)
    seeds = [s for s in args.seeds.split(",") if s]
    if not seeds or not all(s.strip().isdigit() for s in seeds):
        raise InputError(f"--seeds: a comma-separated list of integer root seeds ≥ 0, got {args.seeds!r}")
    if args.protocol == "thesis" and args.budget is not None:
        raise InputError("--budget: only with --protocol validated (the thesis protocol learns 100 episodes "
                         "per epoch)")
    rig, exp = pipeline.setup(args.experiment, args.rig)
    budget = args.budget or BUDGET
    roots = [int(s) for s in seeds]
    task_args, task_seeds, keys, func = tasks(rig, exp, rules, roots, protocol=args.protocol, budget=budget,
                                              exploring=args.exploring_starts)
    exploring = task_args[0][1].exploring_starts
    with command_runner(args, "caravan reliability") as runner:
        results = runner.map(func, task_args, seeds=task_seeds, key="reliability", desc="rule × seed × epoch",
                             packing=PACKING)
        table = rows(results, keys, savable_starts(rig, exp, "physics"))
        for r in table:
            common.say(f"{r['rule']:>8} seed {r['seed']:>5}: each epoch's policy saved {r['min']}–"
                       f"{max(r['saved'])} (mean {r['mean']:.1f}) of {r['savable']} savable starts; every "
                       f"savable start in {r['full']}/{len(r['saved'])} epochs; "
                       f"{'meets' if r['ok'] else 'FAILS'} the acceptance")
        text = markdown(table, protocol=args.protocol, budget=budget, total=len(starts_of(exp)),
                        exploring=exploring)
        path = write_text(args.out / "RELIABILITY.md", text)
        common.wrote([path, args.out / "run.json"])
    return 0


def cmd_park(args: argparse.Namespace) -> int:
    """Back the caravan into a pitch: feasibility, the geometric baseline, the learnt table per seed."""
    from dataclasses import replace

    from sim.caravan.park import pipeline as park
    from sim.report import write_summary

    choice = vehicle_choice(args)
    pitch, rig, spec = park.setup(args.pitch, args.experiment, model=cast(Model | None, choice.model),
                                  mu=choice.mu)
    if choice.speed is not None:
        rig = replace(rig, speed=choice.speed)
    from sim.commands.runs import command_runner

    seeds = [args.seed + k for k in range(args.seeds)]
    with command_runner(args, "caravan park") as runner:  # writes and the page inside the run (its lock)
        result = park.run(pitch, rig, spec, seeds, runner)
        verdict = park.verdict(pitch, spec, result, seeds, args.out)
        lines = [verdict.headline(), *park.report(pitch, rig, spec, result, seeds)]
        for line in lines:
            common.say(line)
        title = f"steer caravan park {pitch.name} (seed {args.seed})"
        written = [verdict.write(args.out),
                   *park.write(args.out, pitch, rig, result, lines, films=args.films),
                   write_summary(args.out, title, lines)]
        common.wrote([*written, args.out / "run.json"])
        common.page(args.out, title, report=lines)
    return 0


def _common_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--experiment", default=EXPERIMENT, type=common.input_file("experiments"),
                   help="experiment TOML (path or shipped stem under scenarios/experiments)")
    p.add_argument("--rig", default=None, type=common.input_file("rigs"),
                   help="rig TOML overriding the experiment's (path or shipped stem)")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer caravan learn|validate|transfer``."""
    g = common.group(sub, "caravan", "reversing a car and caravan without jack-knifing (thesis 4.3)")
    p = common.subcommand(g, "learn", "learn a steering policy with TD SARSA(0) (Tables 4.3.1-4.3.3, "
                          "Figs 4.3.2-4.3.4)", cmd_learn)
    _common_options(p)
    add_vehicle_options(p, model_default="the experiment's, physics", signed_speed=True,
                        what="backend to learn on")
    p.add_argument("--rule", choices=RULES, default=None, help="action selection rule (default: the "
                   "experiment's, egreedy)")
    p.add_argument("--epochs", type=common.spec_number(ExperimentSpec, "epochs"), default=None,
                   help="independent epochs "
                   "(default: the experiment's, 15)")
    p.add_argument("--episodes", type=common.spec_number(ExperimentSpec, "episodes"), default=None,
                   help="a fixed number of "
                   "episodes per epoch: the thesis protocol (with --protocol thesis and no --episodes: the "
                   "experiment's, 100)")
    p.add_argument("--protocol", choices=PROTOCOLS, default=None,
                   help="validated: each epoch learns in rounds of 25 episodes, validates the greedy policy "
                        "from the 36 starts after each, keeps the best round and stops when every savable "
                        "start survives or --budget runs out; thesis: the experiment's fixed episodes per "
                        "epoch (default: validated, thesis with --episodes)")
    p.add_argument("--budget", type=common.int_in(1, 1_000_000), default=None,
                   help="--protocol validated: most learning episodes per epoch (default 200) [episodes]")
    p.add_argument("--seeds", type=common.int_in(1, 1000), default=1,
                   help="--protocol validated: independent runs of the epochs from child seeds of --seed, "
                        "as executor tasks; the best by validation is kept and the spread printed")
    p.add_argument("--epoch", type=common.nonnegative_int, default=None, help="epoch whose policy to keep "
                   "(default: the one with most validation survivors on physics, or on tyre when "
                   "learning on tyre)")
    p.add_argument("--exploring-starts", action=argparse.BooleanOptionalAction, default=None,
                   help="start every other episode from the next Table 4.3.3 start in turn (the thesis's "
                   "suggested improvement) instead of always from (3°, 2°) (default: on with --protocol "
                   "validated, which judges every start; the experiment's, off, with --protocol thesis)")
    common.add_film_options(p, what="the learning and validation films (none: no records either)")
    add_watch_options(p)
    common.add_run_options(p, "caravan-learn")
    add_executor_options(p)
    p = common.subcommand(g, "reliability", "rules × seeds: every epoch's kept policy validated from the 36 "
                          "starts (a row passes when every epoch saves at least 32 and the mean at least 34 "
                          "of 36 savable starts)", cmd_reliability)
    _common_options(p)
    p.add_argument("--rules", default="egreedy,ucb,eta-ucb", help="comma-separated selection rules")
    p.add_argument("--seeds", default="2026,11,7", metavar="S,S,...",
                   help="comma-separated root seeds, each as caravan learn --seed S would use it")
    p.add_argument("--protocol", choices=PROTOCOLS, default="validated",
                   help="learning protocol of every run (as caravan learn --protocol)")
    p.add_argument("--budget", type=common.int_in(1, 1_000_000), default=None,
                   help="--protocol validated: most learning episodes per epoch (default 200) [episodes]")
    p.add_argument("--exploring-starts", action=argparse.BooleanOptionalAction, default=None,
                   help="as caravan learn --exploring-starts (default: on with --protocol validated)")
    common.add_run_options(p, "caravan-reliability", seed=False)  # --seeds lists the root seeds
    add_executor_options(p)
    p = common.subcommand(g, "validate", "validate a policy from every start state (Table 4.3.3)",
                          cmd_validate)
    p.add_argument("policy", type=common.input_file("policy"),
                   help="policy JSON written by `steer caravan learn`")
    _common_options(p)
    add_vehicle_options(p, model_default="physics", signed_speed=True, what="backend to validate on")
    p.add_argument("--steps", type=common.spec_number(ExperimentSpec, "validate_steps"), default=None,
                   help="steps per start [decision steps of Δt] (default: the experiment's, 100)")
    p.add_argument("--layout", choices=("grid", "sequence"), default="grid",
                   help="film layout: all runs at once in small views, or one after another")
    p.add_argument("--phase-phi", type=common.spec_number(ExperimentSpec, "start_phi"), default=None,
                   help="Figure 4.3.4's start: φ [°] (the start midpoint nearest (φ, Ψ); default: the "
                   "learning start's φ)")
    p.add_argument("--phase-psi", type=common.spec_number(ExperimentSpec, "start_psi"), default=None,
                   help="Figure 4.3.4's start: Ψ [°] (default: the learning start's Ψ)")
    p.add_argument("--jitter", type=common.int_in(0, 1000), default=0, metavar="N",
                   help="also validate N perturbed copies of each start (φ and Ψ each within a quarter of "
                        "the start's cell, drawn from --seed) and report the share kept with its 95 %% "
                        "Wilson interval")
    common.add_film_options(p, what="the validation film (none: no record either)")
    common.add_run_options(p, "caravan-validate")
    p = common.subcommand(g, "transfer", "learn on each model, validate on each (kinematics, rigid bodies "
                          "without slip, tyres of finite grip): a 3 × 3 matrix", cmd_transfer)
    _common_options(p)
    add_vehicle_options(p, model_default="", signed_speed=True, with_model=False)
    p.add_argument("--rule", choices=RULES, default=None, help="action selection rule (default: the "
                   "experiment's, egreedy)")
    p.add_argument("--epochs", type=common.spec_number(ExperimentSpec, "epochs"), default=None,
                   help="epochs per model (default: the experiment's, 15)")
    common.add_run_options(p, "caravan-transfer")
    add_executor_options(p)
    from sim.caravan.robustness import GRIPS, SPEEDS

    p = common.subcommand(g, "robustness", "validate a policy from every start at each speed × grip on the "
                          "tyre model: its heatmap, the 80 %% boundary and the boundary cells' films",
                          cmd_robustness)
    p.add_argument("policy", type=common.input_file("policy"),
                   help="policy JSON written by `steer caravan learn` (or `park`)")
    _common_options(p)
    p.add_argument("--task", choices=("jackknife", "park"), default="jackknife",
                   help="the thesis's jack-knife task (Table 4.3.3's starts) or backing into a pitch "
                        "(a policy of `steer caravan park`; --experiment then names a park experiment)")
    p.add_argument("--pitch", default=None, type=common.input_file("pitches"),
                   help="--task park: the pitch (default: the policy's)")
    p.add_argument("--speeds", type=speed_list("caravan"), default=SPEEDS, metavar="V,V,...",
                   help="speeds |q| [m/s], the rig's direction kept (default: "
                        f"{','.join(f'{v:g}' for v in SPEEDS)})")
    p.add_argument("--grips", type=grip_list("caravan"), default=GRIPS, metavar="MU,MU,...",
                   help=f"tyre grips μ (default: {','.join(f'{g:g}' for g in GRIPS)})")
    common.add_film_options(p, default=("mp4",), what="the boundary cells' validation films")
    p.add_argument("--jitter", type=common.int_in(0, 1000), default=0, metavar="N",
                   help="validate N perturbed copies of each start in every cell (as caravan validate "
                        "--jitter) and give each cell's share its 95 %% Wilson interval (--task jackknife)")
    common.add_run_options(p, "caravan-robustness")
    add_executor_options(p)

    p = common.subcommand(g, "park", "back the caravan into a pitch (a target among obstacles): the learnt "
                          "hitch-angle table beside the geometric baseline, from the pitch's grid of starts",
                          cmd_park)
    p.add_argument("pitch", type=common.input_file("pitches"),
                   help="pitch TOML (path or shipped stem under scenarios/pitches: dock, campsite)")
    p.add_argument("--experiment", default=None, type=common.input_file("experiments"),
                   help="park experiment TOML (kind park-experiment; default: the built-in settings)")
    add_vehicle_options(p, model_default="the experiment's, physics", signed_speed=True)
    p.add_argument("--seeds", type=common.int_in(1, 1000), default=1,
                   help="root seeds seed, seed + 1, ... each learning its own table (default 1)")
    common.add_film_options(p, default=("mp4",), what="the validation film of the learnt table")
    common.add_run_options(p, "caravan-park")
    add_executor_options(p)


def _reproduce(ctx):
    from sim.caravan import reproduce

    return reproduce.run(ctx)


def _appendix_2(ctx):
    from sim.caravan import reproduce

    return reproduce.appendix_2(ctx)


def _bench(quick: bool):
    from sim.caravan import reproduce

    return reproduce.bench(quick)


def _demo(ctx):
    from sim.caravan import reproduce

    return reproduce.demo(ctx)


REPRODUCTIONS = [Reproduction("Tables 4.3.1-4.3.3, Figures 4.3.2-4.3.4: reversing caravan", _reproduce, 403),
                 Reproduction("Appendix 2 (A2.5.1, A2.7.1): caravan models vs the ODE", _appendix_2, 404)]
def _bench_park(quick: bool):
    from sim.caravan.park import pipeline

    return pipeline.bench(quick)


BENCHMARKS = [Benchmark("caravan physics", _bench), Benchmark("caravan park", _bench_park)]
DEMO = [DemoStep(40, "caravan: learn and validate reversing on rigid-body physics", _demo)]
