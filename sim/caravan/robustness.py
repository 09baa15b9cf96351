"""``steer caravan robustness POLICY``: the policy from every Table 4.3.3 start at each speed × grip.

Each cell validates the policy on the ``tyre`` model with the rig's speed magnitude |q| and the
tyres' μ replaced (the rig's direction kept: a reversing rig reverses faster); see
:mod:`sim.robustness.envelope`. Physics sets the expectations: the caravan needs little grip
at the thesis's 1 m/s (full lock asks q²·sin φ_max/L ≈ 0.1 m/s²) but more than ice gives above
about 3.2 m/s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from learners.policy import Policy
from sim.caravan import experiment as X
from sim.caravan.env import scene
from sim.caravan.outputs import GRID_SIZE, VALIDATION_LEGEND, run_label
from sim.caravan.spec import ExperimentSpec, RigSpec
from sim.robustness.envelope import Envelope, assemble, measure, text_bytes, write
from sim.tasks.store import Runner

SPEEDS = (0.5, 1.0, 2.0, 3.0, 4.0)  # |q| [m/s]
GRIPS = (0.1, 0.2, 0.35, 0.5, 0.9)  # μ [-]: ice, snow, …, dry asphalt
HOME = (1.0, 0.9)  # the thesis's speed on dry asphalt
FILM_FRAMES = 150  # per boundary cell's film, at most


def cell_rig(rig: RigSpec, speed: float, mu: float) -> RigSpec:
    """The rig at |q| = ``speed`` [m/s] (its direction kept) on tyres of grip ``mu``."""
    return replace(rig, speed=math.copysign(speed, rig.speed), tyre=replace(rig.tyre, mu=mu))


def cell_task(arg: tuple[RigSpec, ExperimentSpec, dict, float, float, int, int],
              _seed: Any) -> dict[str, Any]:
    """Task: the policy from every start on ``tyre`` at one (speed, grip); kept starts and the worst one.

    ``jitter`` > 1: from that many perturbed copies of each start (:mod:`sim.caravan.jitter`, ``seed``).
    """
    rig, exp, policy_doc, speed, mu, jitter, seed = arg
    policy = Policy.from_dict(policy_doc)
    starts = X.starts_of(exp)
    if jitter > 1:
        from sim.caravan.jitter import jittered_starts

        starts = jittered_starts(exp, starts, jitter, seed)
    at = cell_rig(rig, speed, mu)
    runs = X.validate(at, exp, policy.controller(), model="tyre", starts=starts)
    failed = [k for k, r in enumerate(runs) if r.outcome in X.FAILURES]
    hopeless = {k for k in failed if X.hopeless(at, exp, starts[k], "tyre")}  # no steering saves these
    saveable = [k for k in failed if k not in hopeless]
    worst = min(saveable or failed, key=lambda k: (runs[k].length, starts[k].thesis)) if failed else None
    per = max(1, jitter)  # copies per start: the worst copy is labelled by its start
    text = run_label(worst // per, starts[worst], runs[worst], rig.dt) if worst is not None else ""
    return {"kept": X.survivors(runs), "feasible": len(starts) - len(hopeless), "worst": text_bytes(text)}


def robustness(rig: RigSpec, exp: ExperimentSpec, policy: Policy, *, speeds: tuple[float, ...],
               grips: tuple[float, ...], runner: Runner, out_dir: Path,
               films: Sequence[str] = ("mp4",), jitter: int = 0,
               seed: int = 0) -> tuple[Envelope, list[Path]]:
    """The envelope, ``envelope.md``/``.png`` and the boundary cells' films in the formats ``films``.

    ``jitter`` > 1: each cell validates that many perturbed copies of each start (from ``seed``),
    and each cell's share gets its 95 % Wilson interval.
    """
    doc = policy.to_dict()
    parts = measure(runner, cell_task, lambda v, mu: (rig, exp, doc, v, mu, jitter, seed), speeds, grips)
    from sim.caravan.pipeline import INFEASIBLE_WHY

    copies = max(1, jitter)
    env = assemble(parts, speeds, grips, len(X.starts_of(exp)) * copies, "kept from jack-knifing", HOME,
                   why_infeasible=INFEASIBLE_WHY + " at that speed and grip", copies=copies)
    meta = policy.meta
    title = (f"Robustness of the {meta.get('rule', '')} policy (epoch {meta.get('epoch', '?')}): "
             "feasible starts "
             f"kept, {exp.validate_steps} steps, on tyres")
    way = "reversing" if rig.speed < 0 else "forwards"
    note = f"Speeds are |q|, {way} as the rig {rig.name!r}."
    if copies > 1:
        from sim.caravan.jitter import sizes_text

        note += (f" Each start is validated as {copies} jittered copies ({sizes_text(exp)}, seed {seed}); "
                 "each cell's interval is the 95 % Wilson interval of its share.")
    paths = write(env, out_dir, title, note=note)
    if films:
        paths += cell_films(rig, exp, policy, env, out_dir, films)
    return env, paths


def cell_films(rig: RigSpec, exp: ExperimentSpec, policy: Policy, env: Envelope, out_dir: Path,
               formats: Sequence[str] = ("mp4",)) -> list[Path]:
    """``cells/<speed>_<grip>.<format>``: the film of each boundary cell and the thesis cell."""
    from sim.render import animate_validation

    starts, paths = X.starts_of(exp), []
    for i, j in env.boundary():
        at = cell_rig(rig, env.speeds[i], env.grips[j])
        runs = X.validate(at, exp, policy.controller(), model="tyre", starts=starts, keep=True)
        labelled = [(run_label(k, s, r, rig.dt), r.trajectory) for k, (s, r) in enumerate(zip(starts, runs,
                                                                                            strict=True))]
        title = f"{env.speeds[i]:g} m/s, μ = {env.grips[j]:g}: {env.cell_text(i, j)} kept"
        (out_dir / "cells").mkdir(parents=True, exist_ok=True)
        paths += [animate_validation(scene(at, exp.validate_steps), labelled,
                                     out_dir / "cells" / f"{env.cell_name(i, j)}.{fmt}", title=title,
                                     size=GRID_SIZE, max_frames=FILM_FRAMES, legend=VALIDATION_LEGEND)
                  for fmt in formats]
    return paths


def bench_envelope(policy: Policy, speeds: tuple[float, ...], grips: tuple[float, ...], runner: Runner,
                   out_dir: Path) -> Envelope:
    """The thesis rig and experiment's envelope without films (for ``steer bench``)."""
    from sim.caravan.pipeline import setup

    rig, exp = setup("caravan_thesis")
    return robustness(rig, exp, policy, speeds=speeds, grips=grips, runner=runner, out_dir=out_dir,
                      films=())[0]
