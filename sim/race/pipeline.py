"""What ``steer race handcrafted|learn|validate`` do, step by step, and the files they write.

The command module parses options and calls these; each returns the report lines to print and
the files written (as :mod:`sim.caravan.pipeline` does for the caravan).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from learners.aggregation import Axis, Grid
from learners.errors import InputError
from learners.policy import Policy
from sim.atomic import write_text
from sim.race.env import RaceEnv
from sim.race.env import scene as race_scene
from sim.race.experiment import LearningRun, Validation, learn, make_env, setup
from sim.race.feasibility import SEARCH, TESTS
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import experiment_grid
from sim.report import Verdict
from sim.tasks.store import Runner
from sim.track.track import Track

if TYPE_CHECKING:
    from sim.race.reference import Handcrafted
    from sim.render.live import LiveLearning

THESIS_SPEED = 1.0  # [m/s] V of the thesis's experiments (5.6)


def model_text(spec: RaceExperimentSpec) -> str:
    """`` (tyre, μ = 0.1, V = 1 m/s)`` for a report line; "" on the thesis's physics model and speed."""
    if spec.model == "physics" and spec.speed == THESIS_SPEED:
        return ""
    grip = f", μ = {spec.tyre.mu:g}" if spec.model == "tyre" else ""
    return f" ({spec.model}{grip}, V = {spec.speed:g} m/s)"


def model_words(spec: RaceExperimentSpec) -> str:
    """``tyre, μ = 0.1, V = 1 m/s`` (the model and, off the thesis's setting, grip and speed)."""
    return model_text(spec).strip(" ()") or spec.model


def handcrafted(inputs: tuple[RaceExperimentSpec, Track]) -> tuple[list[str], Handcrafted]:
    """Figures 5.5.1–5.5.3 and Tables 5.5.1–5.5.2 on the experiment's model: report lines and the result."""
    from sim.race.reference import run_handcrafted

    spec, track = inputs
    result = run_handcrafted(spec, track)
    v = result.validation
    from sim.race.outputs import mean_text

    lines = [f"reference policy (Table 5.5.2) on {track.name}{model_text(spec)}: finished {v.share} "
             f"(thesis 21/25 (84 %)), "
             f"mean finishing length {mean_text(v, spec.dt)}",
             f"infeasible by the {v.test}: s = {v.infeasible}; "
             f"did not finish: s = {v.failed} (thesis: s = 1, 2, 24, 25)"]
    lines += _game_lines(spec, v)
    lines += [f"linear policy (5.5.1) Δα* = {nudge:g}°: {run.outcome} after {run.length} steps "
              f"({run.length * spec.dt:.1f} s)" for nudge, run in result.linear]
    return lines, result


def learn_and_validate(spec: RaceExperimentSpec, track: Track, seed: int, runner: Runner, out: Path, *,
                       video: str, on_episode: Callable | None = None,
                       env: RaceEnv | None = None,
                       after_learning: Callable[[], None] | None = None,
                       track_arg: str | None = None) -> tuple[list[str], list[Path]]:
    """SARSA(0) on ``track``, then validation from every midpoint: report lines and files written.

    ``after_learning`` runs between the two (a command closes its progress bar and live window).
    The first line is the run's verdict (``verdict.json``, :func:`learn_verdict`); ``track_arg``
    is the track as the command named it, for the verdict's next commands.
    """
    from sim.race.outputs import write_learning
    from sim.race.tasks import run_validation_tasks

    learnt = learn(spec, track, seed, keep=lambda ep: True, on_episode=on_episode, env=env)
    if after_learning is not None:
        after_learning()
    validation = run_validation_tasks(spec, track, learnt.policy, runner)
    lines = learning_report(learnt, validation)
    verdict = learn_verdict(learnt, validation, out, track_arg)
    return [verdict.headline(), *lines], [*write_learning(out, learnt, validation, video=video),
                                          verdict.write(out)]


def learn_rounds_and_validate(spec: RaceExperimentSpec, track: Track, seed: int, runner: Runner, out: Path, *,
                              video: str, budget: int, seeds: int = 1, on_episode: Callable | None = None,
                              env: RaceEnv | None = None, after_learning: Callable[[], None] | None = None,
                              track_arg: str | None = None) -> tuple[list[str], list[Path]]:
    """Validation-aware learning (:mod:`sim.race.rounds`), then validation of the kept policy: lines, files.

    ``seeds`` > 1: that many runs from child seeds of ``seed`` as executor tasks, the best by
    validation learnt again here (deterministic) for its record and films, the spread reported.
    """
    from learners.seeding import child_seeds
    from sim.race import rounds
    from sim.race.feasibility import tight_pieces
    from sim.race.outputs import write_learning
    from sim.race.tasks import run_validation_tasks

    tight = tight_pieces(track, speed=spec.speed, dt=spec.dt, turn_deg=spec.max_nudge,
                         car_radius=spec.car_radius)
    impossible = any(t.impossible for t in tight)
    chosen: Any = seed
    label, spread = None, None
    if seeds > 1:
        children = child_seeds(seed, seeds)
        results = runner.map(rounds.seed_task, [(spec, track, budget, impossible)] * seeds, seeds=children,
                             key="seeds", desc="seeds (validation-aware learning)")
        best = rounds.best_of_seeds(results)
        chosen, label, spread = children[best], f"{seed} child {best}", rounds.kept_scores(results)
    run = rounds.learn_validated(spec, track, chosen, budget=budget, keep=rounds.keep_episode,
                                 on_episode=on_episode, env=env, impossible=impossible, label=label)
    if after_learning is not None:
        after_learning()
    validation = run_validation_tasks(spec, track, run.learnt.policy, runner)
    lines = rounds.rounds_report(run, validation, spread, [t.message for t in tight if t.impossible])
    if label is not None:
        lines.insert(1, f"kept seed: {label} of root seed {seed}")
    rounds_text = (f"{run.learnt.record.episodes} episodes in {len(run.rounds)} round"
                   f"{'s' * (len(run.rounds) != 1)} (budget {budget}: {run.stop})")
    verdict = learn_verdict(run.learnt, validation, out, track_arg, learning=rounds_text,
                            budget_spent=run.stop.startswith("budget"))
    return [verdict.headline(), *lines], [*write_learning(out, run.learnt, validation, video=video),
                                          verdict.write(out)]


INFEASIBLE_WHY = "too near the kerb to turn away (turning-radius test, 5.7.1)"
SEARCH_WHY = "no sequence of the actions avoids the first kerb (the tyre model's action search)"


def infeasible_why(validation: Validation) -> str:
    """Why a start of this validation is infeasible, in the words of the test that decided."""
    return SEARCH_WHY if validation.test_short == TESTS[SEARCH][1] else INFEASIBLE_WHY


def validation_verdict(kind: str, validation: Validation, facts: list[tuple[str, str]],
                       next_steps: list[tuple[str, str]]) -> Verdict:
    """The verdict of a race validation: feasible starts finished, of those the turning-radius test allows."""
    return Verdict(kind, validation.feasible_finished, validation.n_feasible, len(validation.runs),
                   "finished", infeasible_why(validation), tuple(facts), tuple(next_steps))


def learn_verdict(learnt: LearningRun, validation: Validation, out: Path, track_arg: str | None, *,
                  learning: str | None = None, budget_spent: bool = False) -> Verdict:
    """A learning run's verdict: its validation, the learning time, P̄21 and what to run next."""
    spec, rec = learnt.spec, learnt.record
    steps = int(rec.lengths.sum())
    spent = learning or f"{rec.episodes} episodes"
    facts = [("learning", f"{spent}; {steps} learning steps ({steps * spec.dt:.1f} s of driving)"),
             ("validated on", model_words(spec)),
             ("confidence in the learnt actions, P̄21 (5.8.3)", f"{learnt.summary.p21_bar:.3f}")]
    track = track_arg or learnt.track.name
    policy = (out / "policy.json").as_posix()
    probe = validation_verdict("race learn", validation, facts, [])
    return validation_verdict("race learn", validation, facts,
                              race_next(probe.status, policy, track, spec, learn_again=True,
                                        budget_spent=budget_spent))


def race_next(status: str, policy: str, track: str, spec: RaceExperimentSpec, *, learn_again: bool = False,
              budget_spent: bool = False) -> list[tuple[str, str]]:
    """Commands that follow from a race result (``status`` of its :class:`Verdict`).

    Learn and validate commands keep the run's car speed (and the substeps it needs) off the thesis's.
    """
    car = "" if spec.speed == THESIS_SPEED else f" --speed {spec.speed:g} --substeps {spec.substeps}"
    if status == "all":
        out = [(f"steer race robustness {policy} {track}", "where it still works: every start at other "
                "speeds and grips, on tyres"),
               (f"steer race validate {policy} {track}{car} --surface ice", "the same policy on ice"),
               (f"steer policy export {policy} --lang js -o {Path(policy).parent.as_posix()}/export",
                "a folder a game drops in (C, C#, GDScript or JavaScript)")]
        if spec.model != "tyre":
            out.insert(1, (f"steer race learn {track}{car} --model tyre", "learn on tyres: a policy that "
                           "knows the slide holds on low grip"))
        return out
    if status == "impossible":
        return [(f"steer scenario check {track}", "which pieces are tighter than the car can turn"),
                (f"steer race learn {track} --speed {spec.speed / 2:g} --substeps {spec.substeps}",
                 "a slower car turns tighter")]
    out = []
    if learn_again:
        if budget_spent:
            out.append((f"steer race learn {track}{car} --budget 4000", "more learning episodes"))
        out.append((f"steer race learn {track}{car} --seeds 4", "keep the best of four independent runs"))
    if spec.model == "tyre":
        out.append((f"steer race learn {track}{car} --model tyre --grip {spec.tyre.mu:g}",
                    "learn on the tyres it is validated on"))
    out.append((f"steer scenario check {track}", "the track's tight pieces and feasible starts"))
    return out


def watched_env(spec: RaceExperimentSpec, track: Track, fps: float) -> tuple[RaceEnv, LiveLearning]:
    """``--watch``: the env :func:`sim.race.experiment.learn` would build, feeding a live window."""
    from sim.render.live import LiveLearning

    env = make_env(spec, track, experiment_grid(spec, track))
    live = LiveLearning(env.scene(), episodes=spec.episode_count, max_steps=env.max_steps, fps=fps,
                        title=f"{track.name}: learning ({spec.rule})")
    env.watch = live.snapshot
    return env, live


def learning_report(learnt: LearningRun, validation: Validation) -> list[str]:
    """The one-screen summary of a learning run (thesis numbers beside ours on the thesis track)."""
    from sim.race.outputs import mean_text
    from sim.race.tables import THESIS_CONVERGED, THESIS_STEPS, plateau_episode

    rec, s = learnt.record, learnt.summary
    rule = learnt.spec.rule
    on_thesis = learnt.track.name == "thesis" and learnt.grid.n_states == 25 and rule in THESIS_STEPS

    def thesis(table: dict, suffix: str = "") -> str:
        return f" (thesis {table[rule]}{suffix})" if on_thesis else ""
    stopped = f", stopped at P̄21 ≥ {learnt.spec.stop_p21}" if rec.stopped_at is not None else ""
    plateau = plateau_episode(rec.lengths)
    plateau_text = "no length plateau yet" if plateau is None else f"length plateau at episode {plateau}"
    dt = learnt.spec.dt
    steps = int(rec.lengths.sum())
    return [f"{rule} on {learnt.track.name}{model_text(learnt.spec)}: {rec.episodes} episodes{stopped}, "
            f"{steps} learning steps{thesis(THESIS_STEPS)} ({steps * dt:.1f} s of driving at Δt {dt:g} s), "
            f"{plateau_text}",
            f"P21 > 0.95 in {s.converged}/{s.n_states} states{thesis(THESIS_CONVERGED, '/25')}, "
            f"P̄21 = {s.p21_bar:.3f}, Σ P21 / S = {s.mean_p21:.3f}",
            f"validation: finished {validation.share}, mean length {mean_text(validation, dt)}; "
            f"infeasible starts ({validation.test_short}): s = {validation.infeasible}; "
            f"did not finish: s = {validation.failed}"] + _game_lines(learnt.spec, validation)


def _game_lines(spec: RaceExperimentSpec, validation: Validation) -> list[str]:
    """On the game car: the headline over the starts feasible on tyre, and why the others are not."""
    if not spec.game:
        return []
    from sim.race.rounds import validation_headline

    return [f"game car (μ = {spec.tyre.mu:g}): {validation_headline(validation)}",
            *(f"  infeasible {r}" for r in validation.infeasible_reasons())]


def validate_policy(policy_path: Path, track_name: str | None, experiment: str, out: Path, *,
                    video: str, model: str | None = None, mu: float | None = None,
                    speed: float | None = None, substeps: int | None = None, jitter: int = 0,
                    seed: int = 0) -> tuple[list[str], list[Path]]:
    """A saved policy from every (D_i, V_j) midpoint of its grid: report lines and files written.

    ``jitter`` > 1: also ``jitter`` perturbed copies of each start (:mod:`sim.race.jitter`, from
    ``seed``), their share of the feasible copies finished with its 95 % Wilson interval.
    """
    from sim.race.outputs import (
        FALLBACK_GIF,
        FIG_5_7_3,
        FIG_5_7_4,
        VALIDATION,
        VALIDATION_SIZE,
        film_title,
        infeasible_legend,
        lengths_heatmap,
        mean_text,
        trajectories,
        validation_markdown,
        validation_runs,
    )
    from sim.race.tasks import run_validation_tasks

    policy = load_race_policy(policy_path)
    spec, track = setup(experiment, track_name, model=model, mu=mu, speed=speed, substeps=substeps)
    check_actions(policy_path, policy, spec, experiment)
    policy = normalised(policy_path, policy, track.width, spec.speed)
    validation = run_validation_tasks(spec, track, policy, Runner(progress=False))
    was = policy.meta.get("rescaled_from")
    scaled = (f" (cells scaled from W = {was['width']:g} m, V = {was['speed']:g} m/s: the same d/W and v/V)"
              if was else "")
    lines = [f"{policy_path} on {track.name}{model_text(spec)}{scaled}: finished {validation.share}, "
             f"mean length {mean_text(validation, spec.dt)}; infeasible starts: s = {validation.infeasible}; "
             f"did not finish: s = {validation.failed}"] + _game_lines(spec, validation)
    out.mkdir(parents=True, exist_ok=True)
    facts = [("policy", f"{Path(policy_path).as_posix()}{scaled}"), ("validated on", model_words(spec))]
    if jitter > 1:
        from sim.race.jitter import jittered_starts, sizes_text
        from sim.race.starts import validation_starts
        from sim.report import interval_text

        copies = jittered_starts(policy.grid, validation_starts(policy.grid, spec.validate_s), jitter, seed)
        jittered = run_validation_tasks(spec, track, policy, Runner(progress=False), starts=copies)
        share = interval_text(jittered.feasible_finished, jittered.n_feasible)
        lines.append(f"jittered starts ({jitter} copies of each, {sizes_text(policy.grid)}, seed {seed}): "
                     f"finished {share} of the feasible copies; {jittered.finished} of {len(copies)} copies "
                     "in all")
        facts.append((f"jittered starts (×{jitter}, 95 % Wilson interval)", f"{share} feasible copies "
                      "finished"))
    other = "" if experiment == "race_thesis" else f" --experiment {experiment}"
    track_arg = (track_name or track.name) + other
    status = validation_verdict("", validation, [], []).status
    verdict = validation_verdict("race validate", validation, facts,
                                 race_next(status, Path(policy_path).as_posix(), track_arg, spec))
    lines.insert(0, verdict.headline())
    box = (spec.tyre.length, spec.tyre.width) if spec.game else None
    scene, runs = race_scene(track, spec.car_settings(), box), validation_runs(validation)
    paths = [trajectories(scene, runs, out / FIG_5_7_3, f"Fig. 5.7.3 — validation: {validation.share}"),
             lengths_heatmap(policy.grid, validation.runs, out / FIG_5_7_4,
                             "Fig. 5.7.4 — finishing length per start"),
             write_text(out / VALIDATION, validation_markdown(validation, spec.dt)), verdict.write(out)]
    formats = () if video == "none" else tuple(video.split("+"))
    for fmt in formats:  # a GIF beside an MP4 is its small fallback, as in write_learning
        from sim.render import animate_validation

        look = FALLBACK_GIF if fmt == "gif" and len(formats) > 1 else {"size": VALIDATION_SIZE}
        paths.append(animate_validation(scene, runs, out / f"validation.{fmt}",
                                        legend=infeasible_legend(validation),
                                        title=film_title(validation), **look))
    return lines, paths


def load_race_policy(path: Any) -> Policy:
    """A policy file whose grid is over (d, v); InputError for any other (a caravan's, say)."""
    policy = Policy.load(path)
    names = tuple(a.name for a in policy.grid.axes)
    if names != ("d", "v"):
        raise InputError(f"{path}: not a race policy: its grid is over {', '.join(names)}, not (d, v)")
    return policy


def check_actions(policy_path: Any, policy: Policy, spec: RaceExperimentSpec, experiment: str) -> None:
    """InputError unless the policy's nudges are the experiment's (as caravan validate checks)."""
    if tuple(policy.actions.values) != tuple(spec.actions):
        raise InputError(f"{policy_path}: its actions {list(policy.actions.values)} are not the experiment "
                         f"{experiment}'s {list(spec.actions)}; validate with the experiment it was learnt "
                         "with (--experiment)")


def normalised(policy_path: Any, policy: Policy, width: float, speed: float) -> Policy:
    """The policy with its cells scaled to [0, W] × [−V, V] of this track and car (5.3, normalised).

    The thesis's cells are equispaced in d/W and v/V, so a policy learnt at another width W′ or
    speed V′ carries over by scaling its edges by W/W′ and V/V′: the car at (d, v) here is
    in the cell the learnt car was in at (d·W′/W, v·V′/V). At the learnt W and V the factor is
    exactly 1 and nothing changes. InputError unless the policy's d cells start at 0 and its v
    cells are symmetric about 0 (the form the race learns).
    """
    d_axis, v_axis = policy.grid.axes
    d0, d1, v0, v1 = d_axis.edges[0], d_axis.edges[-1], v_axis.edges[0], v_axis.edges[-1]
    if not (d0 == 0.0 and d1 > 0 and math.isclose(v0, -v1, rel_tol=1e-12) and v1 > 0):
        raise InputError(f"{policy_path}: its cells span d ∈ [{d0:g}, {d1:g}] {d_axis.unit}, v ∈ [{v0:g}, "
                         f"{v1:g}] {v_axis.unit}; a race policy's span [0, W] × [−V, V]")
    if math.isclose(d1, width, abs_tol=1e-12) and math.isclose(v1, speed, abs_tol=1e-12):
        return policy
    kd, kv = width / d1, speed / v1
    grid = Grid([Axis(d_axis.name, d_axis.unit, tuple(e * kd for e in d_axis.edges)),
                 Axis(v_axis.name, v_axis.unit, tuple(e * kv for e in v_axis.edges))])
    meta = {**policy.meta, "rescaled_from": {"width": d1, "speed": v1}}
    return Policy(grid, policy.actions, policy.q, policy.counts, meta)
