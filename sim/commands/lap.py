"""``steer race learn TRACK --task lap``: the lap task (issue 26), its report, figures, lap.json and page."""

from __future__ import annotations

import argparse
from pathlib import Path

from learners.errors import InputError
from sim.commands.common import page, say, wrote

DEFAULT_EXPERIMENT = "lap_circuit"


def lap_experiment(track: str | None, experiment: str | None) -> str:
    """The experiment a lap run reads: the one named, else ``lap_TRACK`` if shipped, else ``lap_circuit``."""
    from sim.scenario.files import shipped_dir

    if experiment and experiment != "race_thesis":  # race learn's default names the thesis task
        return experiment
    stem = Path(track).stem if track else ""
    return (
        f"lap_{stem}"
        if stem and (shipped_dir("experiments") / f"lap_{stem}.toml").is_file()
        else DEFAULT_EXPERIMENT
    )


def cmd_lap(args: argparse.Namespace) -> int:
    """Learn lap policies on ``--seeds`` seeds, validate each from the grid of starts, write the report."""
    from sim.commands.runs import command_runner
    from sim.commands.vehicle import vehicle_choice
    from sim.race.lap.experiment import setup
    from sim.race.lap.outputs import report_lines, verdict, write_figures, write_film, write_results
    from sim.race.lap.pipeline import run
    from sim.report import write_summary

    choice = vehicle_choice(args)
    if choice.model not in (None, "tyre") or choice.speed is not None:
        raise InputError("--task lap drives the game car of the tyre model: --model and --speed do not apply")
    spec, track, car = setup(
        lap_experiment(args.track, args.experiment),
        args.track,
        getattr(args, "car", None),
        choice.mu,
        episodes=args.episodes,
        rule=args.rule,
    )
    with command_runner(args, "race learn --task lap") as runner:  # writes and the page inside the run
        study = run(spec, track, car, args.seed, args.seeds, runner)
        out = Path(args.out)
        found = verdict(study, out)
        lines = [found.headline(), *report_lines(study)]
        video = "+".join(getattr(args, "films", ())) or "none"
        paths = [found.write(out), *write_figures(study, out), *write_film(study, out, video),
                 write_results(study, out)]
        for line in lines:
            say(line)
        title = f"steer race learn {track.name} --task lap (seed {args.seed})"
        paths.append(write_summary(out, title, lines))
        wrote([*paths, out / "run.json"])
        page(args.out, title, lines)
    return 0


def cmd_lap_robustness(args: argparse.Namespace) -> int:
    """Learn once at the experiment's μ, validate the greedy table at each ``--grips`` μ: the envelope."""
    from sim.commands.common import input_file, spec_number
    from sim.commands.runs import command_runner
    from sim.race.lap.experiment import setup
    from sim.race.lap.robustness import GRIPS, report_lines, run, table, verdict, write
    from sim.race.lap.spec import LapExperimentSpec
    from sim.report import write_summary

    if args.policy is not None and args.track is not None:
        raise InputError("--task lap learns its own policy: give TRACK only (steer race robustness "
                         "--task lap TRACK)")
    if args.policy is not None:  # the one positional given is the track
        args.track, args.policy = input_file("tracks")(str(args.policy)), None
    for flag, given in (("--speeds", args.speeds is not None), ("--jitter", args.jitter != 0)):
        if given:
            raise InputError(f"{flag}: only with --task race (the lap task's cells are grips)")
    given = "" if args.experiment in (None, "race_thesis") else f" --experiment {args.experiment}"
    given += "".join(f" --{k} {v}" for k, v in (("car", args.car), ("episodes", args.episodes))
                     if v is not None)  # the next commands keep the options given
    # the experiment read, as an input file: run.json and --resume hash it and the files it names
    args.experiment = input_file("experiments")(lap_experiment(args.track, args.experiment))
    spec, track, car = setup(args.experiment, args.track, args.car, episodes=args.episodes)
    mu_type = spec_number(LapExperimentSpec, "mu")
    for mu in args.grips or ():
        try:
            mu_type(f"{mu:g}")
        except argparse.ArgumentTypeError as error:
            raise InputError(f"--grips: {error} (the lap experiment's mu)") from None
    args.grips = args.grips or tuple(sorted({*GRIPS, spec.mu}))
    with command_runner(args, "race robustness --task lap") as runner:
        envelope = run(spec, track, car, args.seed, args.grips, runner)
        out = Path(args.out)
        steps = [(f"steer race learn {track.name} --task lap{given} --seed {args.seed}",
                  "the learnt lap at the experiment's μ: figures and film"),
                 (f"steer race learn {track.name} --task lap{given} --grip {min(args.grips):g}",
                  "learn at the lowest grip of the envelope")]
        found = verdict(envelope, steps)
        paths = write(envelope, found, out)
        say(found.headline())
        say(table(envelope))
        title = f"steer race robustness --task lap {track.name} (seed {args.seed})"
        paths.append(write_summary(out, title, report_lines(envelope, found)))
        wrote([*paths, out / "run.json"])
        page(args.out, title, report_lines(envelope, found))
    return 0
