"""``steer baselines race --task lap [TRACK]``: DQN, PPO and the lap task's SARSA(0) on ``steer/RaceLap-v0``.

Same protocol as ``steer baselines race`` (a fixed budget of env steps per run, validation every
``--eval-every`` steps with its steps counted, seeds by (learner, index)); the numbers are the
lap task's: the lap-time ratio (median flying lap / the centre line's QSS limit) and the crashed
validation starts. See :mod:`sim.baselines.lap`.
"""

from __future__ import annotations

import argparse
import shlex
import time
from pathlib import Path

from learners.errors import InputError
from sim.commands.common import MEDIA, input_file, page, say, wrote

RACE_OUT = MEDIA / "baselines/race"  # the race subcommand's --out default
LAP_OUT = MEDIA / "baselines/lap"  # --task lap's, when --out is left at that default


def add_lap_options(p: argparse.ArgumentParser) -> None:
    """``--task race|lap``, ``--experiment`` and ``--car`` on ``steer baselines race``."""
    p.add_argument("--task", dest="race_task", choices=("race", "lap"), default="race",
                   help="race: the thesis's kerb avoidance (steer/Race-v0); lap: steering and throttle/brake "
                        "of the game car against the clock (steer/RaceLap-v0; lap-time ratio and crashes "
                        f"against env steps; --out default {LAP_OUT})")
    p.add_argument("--experiment", default=None, type=input_file("experiments"),
                   help="--task lap: lap experiment file or shipped name (default: lap_TRACK if shipped, "
                        "else lap_circuit)")
    p.add_argument("--car", default=None, type=input_file("cars"),
                   help="--task lap: car file or shipped name (default: the lap experiment's)")


def cmd_baselines_lap(args: argparse.Namespace) -> int:
    """Learn every learner × seed on the lap env, then write the report and the figure."""
    from sim.baselines.lap import LapProblem, LapValidator
    from sim.baselines.lap_report import write
    from sim.baselines.lap_training import LapJob, run_lap
    from sim.baselines.training import learner_seed
    from sim.commands.lap import lap_experiment
    from sim.commands.runs import command_runner

    started = time.perf_counter()
    if args.model is not None:
        raise InputError("--task lap drives the game car of the tyre model: --model does not apply")
    if args.eval_every > args.budget:
        raise InputError(f"--eval-every ({args.eval_every}) must not exceed --budget ({args.budget})")
    if Path(args.out) == RACE_OUT:
        args.out = LAP_OUT
    given = {"experiment": args.experiment, "car": args.car}  # as typed, for the command line reported
    experiment = lap_experiment(args.scenario, args.experiment)
    args.experiment = input_file("experiments")(str(experiment))  # the file read, hashed for --resume
    problem = LapProblem(str(experiment), args.scenario and str(args.scenario), args.car and str(args.car))
    probe = LapValidator(problem)  # a bad experiment, track or car: one line before any learning
    jobs = [LapJob(problem, algo, args.budget, args.eval_every, index)
            for algo in args.learners for index in range(args.seeds)]
    seeds = [learner_seed(args.seed, j.algo, j.index) for j in jobs]
    with command_runner(args, "baselines race --task lap") as runner:
        results = runner.map(run_lap, jobs, seeds=seeds, desc="learner × seed")
        title = (f"Baselines, lap: {probe.track.name} ({probe.spec.name}), "
                 f"{args.seeds} seed{'s' * (args.seeds > 1)}")
        where = f" {shlex.quote(str(args.scenario))}" if args.scenario else ""
        extra = "".join(f" --{k} {shlex.quote(str(v))}" for k, v in given.items() if v is not None)
        command = (f"steer baselines race --task lap{where}{extra} --budget {args.budget} "
                   f"--eval-every {args.eval_every} --seeds {args.seeds} "
                   f"--learners {','.join(args.learners)} --seed {args.seed}")
        spec = probe.spec
        settings = {"rule": spec.rule, "epsilon": spec.epsilon, "eta": spec.eta, "gamma": spec.gamma,
                    "alpha": spec.alpha or "1/n(s, a)",
                    "grid": f"the lap experiment's ({probe.grid.n_states} cells)"}
        files = write(Path(args.out), jobs, results, command=command, title=title, sarsa_settings=settings,
                      seconds=time.perf_counter() - started)
        lines = _summary(jobs, results)
        for line in lines:
            say(line)
        wrote(files)
        page(args.out, title, lines)
    return 0


def _summary(jobs: list, results: list) -> list[str]:
    from sim.baselines.lap_report import summary_rows

    return [f"{row[0]}: {row[1]} seeds; final lap-time ratio IQM {row[2]} ({row[3]} runs with a lap), "
            f"crashes {row[4]}, {row[5]} runs with no crash; best checkpoint {row[6]}; "
            f"{row[9]} env steps (learning + validation); {row[10]} µs a decision; {row[11]} bytes"
            for row in summary_rows(jobs, results)]
