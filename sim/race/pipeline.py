"""What ``steer race handcrafted|learn|validate`` do, step by step, and the files they write.

The command module parses options and calls these; each returns the report lines to print and
the files written (as :mod:`sim.caravan.pipeline` does for the caravan).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from learners.aggregation import Grid
from learners.errors import InputError
from learners.policy import Policy
from sim.atomic import write_text
from sim.race.env import RaceEnv
from sim.race.env import scene as race_scene
from sim.race.experiment import Learnt, Validation, learn, make_env, setup
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import experiment_grid
from sim.tasks.store import Runner
from sim.track.track import Track

if TYPE_CHECKING:
    from sim.race.reference import Handcrafted
    from sim.render.live import LiveLearning

def handcrafted(track_name: str | None, experiment: str) -> tuple[list[str], Handcrafted]:
    """Figures 5.5.1–5.5.3 and Tables 5.5.1–5.5.2 on the physics: report lines and the result."""
    from sim.race.reference import run_handcrafted

    spec, track = setup(experiment, track_name)
    result = run_handcrafted(spec, track)
    v = result.validation
    lines = [f"reference policy (Table 5.5.2) on {track.name}: finished {v.share} (thesis 21/25 (84 %)), "
             f"mean finishing length {v.mean_text}",
             f"infeasible by the turning-radius test (5.7.1–5.7.2): s = {v.infeasible}; "
             f"did not finish: s = {v.failed} (thesis: s = 1, 2, 24, 25)"]
    lines += [f"linear policy (5.5.1) Δα* = {nudge:g}°: {run.outcome} after {run.length} steps"
              for nudge, run in result.linear]
    return lines, result


def learn_and_validate(spec: RaceExperimentSpec, track: Track, seed: int, runner: Runner, out: Path, *,
                       video: str, on_episode: Callable | None = None,
                       env: RaceEnv | None = None,
                       after_learning: Callable[[], None] | None = None) -> tuple[list[str], list[Path]]:
    """SARSA(0) on ``track``, then validation from every midpoint: report lines and files written.

    ``after_learning`` runs between the two (a command closes its progress bar and live window).
    """
    from sim.race.outputs import write_learning
    from sim.race.tasks import run_validation_tasks

    learnt = learn(spec, track, seed, keep=lambda ep: True, on_episode=on_episode, env=env)
    if after_learning is not None:
        after_learning()
    validation = run_validation_tasks(spec, track, learnt.policy, runner)
    lines = learning_report(learnt, validation)
    return lines, write_learning(out, learnt, validation, video=video)


def watched_env(spec: RaceExperimentSpec, track: Track, fps: float) -> tuple[RaceEnv, LiveLearning]:
    """``--watch``: the env :func:`sim.race.experiment.learn` would build, feeding a live window."""
    from sim.render.live import LiveLearning

    env = make_env(spec, track, experiment_grid(spec, track))
    live = LiveLearning(env.scene(), episodes=spec.episode_count, max_steps=env.max_steps, fps=fps,
                        title=f"{track.name}: learning ({spec.rule})")
    env.watch = live.snapshot
    return env, live


def learning_report(learnt: Learnt, validation: Validation) -> list[str]:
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
    return [f"{rule} on {learnt.track.name}: {rec.episodes} episodes{stopped}, {int(rec.lengths.sum())} "
            f"learning steps{thesis(THESIS_STEPS)}, {plateau_text}",
            f"P21 > 0.95 in {s.converged}/{s.n_states} states{thesis(THESIS_CONVERGED, '/25')}, "
            f"P̄21 = {s.p21_bar:.3f}, Σ P21 / S = {s.mean_p21:.3f}",
            f"validation: finished {validation.share}, mean length {validation.mean_text}; "
            f"infeasible starts (turning radius): s = {validation.infeasible}; "
            f"did not finish: s = {validation.failed}"]


def validate_policy(policy_path: Path, track_name: str | None, experiment: str, out: Path, *,
                    video: str) -> tuple[list[str], list[Path]]:
    """A saved policy from every (D_i, V_j) midpoint of its grid: report lines and files written."""
    from sim.race.outputs import lengths_heatmap, trajectories, validation_markdown, validation_runs
    from sim.race.tasks import run_validation_tasks

    policy = Policy.load(policy_path)
    names = tuple(a.name for a in policy.grid.axes)
    if names != ("d", "v"):
        raise InputError(f"{policy_path}: not a race policy: its grid is over {', '.join(names)}, not (d, v)")
    spec, track = setup(experiment, track_name)
    if tuple(policy.actions.values) != tuple(spec.actions):  # as caravan validate checks
        raise InputError(f"{policy_path}: its actions {list(policy.actions.values)} are not the experiment "
                         f"{experiment}'s {list(spec.actions)}; validate with the experiment it was learnt "
                         "with (--experiment)")
    check_span(policy_path, policy.grid, track.width, spec.speed)
    validation = run_validation_tasks(spec, track, policy, Runner(progress=False))
    lines = [f"{policy_path} on {track.name}: finished {validation.share}, mean length "
             f"{validation.mean_text}; infeasible starts: s = {validation.infeasible}; "
             f"did not finish: s = {validation.failed}"]
    out.mkdir(parents=True, exist_ok=True)
    scene, runs = race_scene(track, spec.car_settings()), validation_runs(validation)
    paths = [trajectories(scene, runs, out / "fig_5_7_3.png", f"Fig. 5.7.3 — validation: {validation.share}"),
             lengths_heatmap(policy.grid, validation.runs, out / "fig_5_7_4.png",
                             "Fig. 5.7.4 — finishing length per start"),
             write_text(out / "validation.md", validation_markdown(validation))]
    if video != "none":
        from sim.render import animate_validation

        paths.append(animate_validation(scene, runs, out / f"validation.{video}",
                                        title=f"validation: {validation.share}"))
    return lines, paths


def check_span(policy_path: Any, grid: Grid, width: float, speed: float) -> None:
    """InputError unless the policy's cells span [0, W] × [−V, V] of this track and experiment (5.3).

    Validation starts from the midpoints of the policy's cells: cells of another width or speed
    would start the car off its track or faster sideways than it drives.
    """
    for axis, (lo, hi), what in zip(grid.axes, ((0.0, width), (-speed, speed)),
                                    ("the track width W", "the experiment's speed V"), strict=True):
        first, last = axis.edges[0], axis.edges[-1]
        if not (math.isclose(first, lo, abs_tol=1e-12) and math.isclose(last, hi, abs_tol=1e-12)):
            raise InputError(f"{policy_path}: its {axis.name} cells span [{first:g}, {last:g}] {axis.unit}, "
                             f"not [{lo:g}, {hi:g}] ({what} here); validate on the track and --experiment "
                             f"it was learnt for")
