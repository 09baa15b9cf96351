"""``steer caravan robustness POLICY --task park``: a learnt park table at each speed × grip on ``tyre``.

Each cell reverses the rig at |q| (its direction kept) on tyres of grip μ from the pitch's starts
that are feasible at the rig's own speed on the experiment's model (the home cell's feasibility;
:func:`sim.caravan.park.experiment.feasible`), the outer table choosing Ψ* and the holder
steering; a cell keeps the starts it parks. One executor task per cell
(:mod:`sim.robustness.envelope`), so processes and the in-process runner give the same bytes.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from learners.policy import Policy
from sim.caravan.park import experiment as X
from sim.caravan.park.control import HitchHolder
from sim.caravan.park.env import ParkEnv
from sim.caravan.park.spec import ParkExperimentSpec, PitchSpec
from sim.caravan.spec import RigSpec
from sim.robustness.envelope import Envelope, assemble, measure, text_bytes, write
from sim.tasks.store import Runner

_Cell = tuple[PitchSpec, RigSpec, ParkExperimentSpec, dict, list, float, float]


def cell_task(arg: _Cell, _seed: Any) -> dict[str, Any]:
    """Task: the table from the feasible starts on ``tyre`` at one (speed, grip); parked, first failure."""
    pitch, rig, spec, doc, starts, speed, mu = arg
    at = replace(rig, speed=math.copysign(speed, rig.speed), tyre=replace(rig.tyre, mu=mu))
    env = ParkEnv(pitch, at, model="tyre", nudges=spec.nudges)
    holder = HitchHolder(at, spec.nudges)
    chooser = X.table_chooser(Policy.from_dict(doc), spec.lookahead)
    runs = [X.episode(env, holder, chooser, tuple(s), spec.hold) for s in starts]
    failed = [r for r in runs if not r.parked]
    worst = f"start {tuple(failed[0].start)}: {failed[0].outcome}" if failed else ""
    return {"kept": sum(r.parked for r in runs), "worst": text_bytes(worst)}


def robustness(pitch: PitchSpec, rig: RigSpec, spec: ParkExperimentSpec, policy: Policy, *,
               speeds: tuple[float, ...], grips: tuple[float, ...], runner: Runner,
               out_dir: Path) -> tuple[Envelope, list[Path]]:
    """The envelope of parked feasible starts, ``envelope.md`` and ``envelope.png``."""
    env = ParkEnv(pitch, rig, model=spec.model, nudges=spec.nudges)
    holder = HitchHolder(rig, spec.nudges)
    starts = [list(s) for s in pitch.start.grid() if X.feasible(env, holder, s, spec.hold)]
    doc = policy.to_dict()
    parts = measure(runner, cell_task, lambda v, mu: (pitch, rig, spec, doc, starts, v, mu), speeds, grips)
    home = (abs(rig.speed), rig.tyre.mu)
    envelope = assemble(parts, speeds, grips, len(starts), "parked", home)
    title = (f'Robustness of the park table on "{pitch.name}": feasible starts parked of {len(starts)} '
             f"(feasible at {abs(rig.speed):g} m/s on {spec.model}), on tyres")
    return envelope, write(envelope, out_dir, title, note="Speeds are |q|, reversing.")
