"""``steer race robustness POLICY [TRACK]``: the policy from every (D_i, V_j) midpoint at each speed × grip.

Each cell validates the policy on the ``tyre`` model at the car speed V and tyre grip μ of the
cell (:mod:`sim.robustness.envelope`); the policy's cells scale to the cell's V (the same d/W
and v/V, :func:`sim.race.pipeline.normalised`), and the substeps rise with V so that the car
never travels more than its diameter plus the kerb's thickness in one (no tunnelling). Physics
sets the expectations: a ±20° nudge per 0.1 s asks V·Δα/Δt of lateral acceleration (0.36 g at
1 m/s, growing with V), a reversal of the nudge twice that.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from learners.policy import Policy
from sim.race.experiment import TIES, Validation, make_env, run_validation
from sim.race.pipeline import normalised
from sim.race.spec import RaceExperimentSpec
from sim.robustness.envelope import Envelope, assemble, measure, text_bytes, write
from sim.tasks.store import Runner
from sim.track.track import Track

SPEEDS = (0.5, 0.75, 1.0, 1.25, 1.5)  # V [m/s]
GRIPS = (0.1, 0.2, 0.5, 0.9, 1.5)  # μ [-]: ice, snow, wet, dry asphalt, racing slicks
HOME = (1.0, 0.9)  # the thesis's speed on dry asphalt
FILM_FRAMES = 150


def cell_spec(spec: RaceExperimentSpec, speed: float, mu: float) -> RaceExperimentSpec:
    """The experiment on ``tyre`` at V = ``speed`` [m/s], grip ``mu``, with enough substeps not to tunnel.

    Substeps: at least the file's, as :meth:`RaceExperimentSpec.least_substeps` asks at V.
    """
    at = replace(spec, model="tyre", speed=speed, tyre=replace(spec.tyre, mu=mu))
    return replace(at, substeps=at.least_substeps(at_least=spec.substeps))


def _validation(spec: RaceExperimentSpec, track: Track, policy: Policy, keep: bool, jitter: int = 0,
                seed: int = 0) -> Validation:
    """The race's validation (:func:`sim.race.experiment.run_validation`) of ``policy`` scaled to this car.

    ``jitter`` > 1: from that many perturbed copies of each start (:mod:`sim.race.jitter`).
    """
    scaled = normalised("policy", policy, track.width, spec.speed)
    env = make_env(spec, track, scaled.grid)
    starts = None
    if jitter > 1:
        from sim.race.jitter import jittered_starts
        from sim.race.starts import validation_starts

        starts = jittered_starts(scaled.grid, validation_starts(scaled.grid, spec.validate_s), jitter, seed)
    return run_validation(spec, env, scaled.grid, scaled.controller(TIES), keep=keep, starts=starts)


def cell_task(arg: tuple[RaceExperimentSpec, Track, dict, float, float, int, int],
              _seed: Any) -> dict[str, Any]:
    """Task: the policy from every midpoint (or jittered copies) at one (speed, grip): finishes, the worst."""
    spec, track, policy_doc, speed, mu, jitter, seed = arg
    at = cell_spec(spec, speed, mu)
    validation = _validation(at, track, Policy.from_dict(policy_doc), keep=False, jitter=jitter, seed=seed)
    runs, feasible = validation.runs, [f.feasible for f in validation.feasible]
    failed = [k for k, r in enumerate(runs) if r.outcome != "finish"]
    # the worst start: a feasible one (turning-radius test, 5.7; the game car: its search) that failed soonest
    worst = min(failed, key=lambda k: (not feasible[k], runs[k].length, k)) if failed else None
    from sim.race.outputs import start_label

    per = max(1, jitter)  # copies per start: the worst copy is labelled by its start
    text = "" if worst is None else start_label(worst // per, runs[worst], feasible[worst], at.dt)
    kept = sum(r.outcome == "finish" and ok for r, ok in zip(runs, feasible, strict=True))
    return {"kept": kept, "feasible": sum(feasible), "worst": text_bytes(text)}


def robustness(spec: RaceExperimentSpec, track: Track, policy: Policy, *, speeds: tuple[float, ...],
               grips: tuple[float, ...], runner: Runner, out_dir: Path,
               films: Sequence[str] = ("mp4",), jitter: int = 0,
               seed: int = 0) -> tuple[Envelope, list[Path]]:
    """The envelope, ``envelope.md``/``.png`` and the boundary cells' films in the formats ``films``.

    ``jitter`` > 1: each cell validates that many perturbed copies of each start (from ``seed``),
    and each cell's share gets its 95 % Wilson interval.
    """
    normalised("policy", policy, track.width, spec.speed)  # refuses a grid that is not a race policy's
    doc = policy.to_dict()
    parts = measure(runner, cell_task, lambda v, mu: (spec, track, doc, v, mu, jitter, seed), speeds,
                    grips)
    copies = max(1, jitter)
    total = policy.grid.n_states * copies
    from sim.race.pipeline import INFEASIBLE_WHY, SEARCH_WHY

    game = replace(spec, model="tyre").game
    env = assemble(parts, speeds, grips, total, "finished", HOME,
                   why_infeasible=(SEARCH_WHY if game else INFEASIBLE_WHY) + " at that speed", copies=copies)
    title = (f"Robustness of the {policy.meta.get('rule', '')} policy on {track.name}: feasible starts "
             "finished, on tyres")
    how = ("in that cell by the tyre model's action search (no sequence of the actions avoids the first kerb)"
           if game else "at that speed by the turning-radius test (5.7.1)")
    note = f"The policy's cells scale with V (the same d/W and v/V). Start N*: infeasible {how}."
    if copies > 1:
        from sim.race.jitter import sizes_text

        note += (f" Each start is validated as {copies} jittered copies ({sizes_text(policy.grid)} at the "
                 f"learnt V, seed {seed}); each cell's interval is the 95 % Wilson interval of its share.")
    paths = write(env, out_dir, title, note=note)
    if films:
        paths += cell_films(spec, track, policy, env, out_dir, films)
    return env, paths


CELL_LEGEND = "at a run's end, green frame: finish, red frame: off track"


def cell_films(spec: RaceExperimentSpec, track: Track, policy: Policy, env: Envelope,
               out_dir: Path, formats: Sequence[str] = ("mp4",)) -> list[Path]:
    """``cells/<speed>_<grip>.<format>``: the film of each boundary cell and the thesis cell."""
    from sim.race.env import scene
    from sim.race.outputs import start_label
    from sim.render import animate_validation

    paths = []
    for i, j in env.boundary():
        at = cell_spec(spec, env.speeds[i], env.grips[j])
        runs = _validation(at, track, policy, keep=True).runs
        labelled = [(start_label(k, r, dt=at.dt), list(r.trajectory)) for k, r in enumerate(runs)]
        title = f"V = {env.speeds[i]:g} m/s, μ = {env.grips[j]:g}: {env.cell_text(i, j)} finished"
        (out_dir / "cells").mkdir(parents=True, exist_ok=True)
        box = (at.tyre.length, at.tyre.width) if at.game else None
        paths += [animate_validation(scene(track, at.car_settings(), box), labelled,
                                     out_dir / "cells" / f"{env.cell_name(i, j)}.{fmt}", title=title,
                                     size=(480, 360), max_frames=FILM_FRAMES, legend=CELL_LEGEND)
                  for fmt in formats]
    return paths


def bench_envelope(policy: Policy, speeds: tuple[float, ...], grips: tuple[float, ...], runner: Runner,
                   out_dir: Path) -> Envelope:
    """The thesis experiment's envelope without films (for ``steer bench``)."""
    from sim.race.experiment import setup

    spec, track = setup("race_thesis", actions=policy.actions.values)
    return robustness(spec, track, policy, speeds=speeds, grips=grips, runner=runner, out_dir=out_dir,
                      films=())[0]
