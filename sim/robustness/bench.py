"""``steer bench`` rows of the robustness envelopes: the default 5 × 5 grid per vehicle on 2 processes."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from learners.policy import Policy
from sim.registry import BenchRow
from sim.tasks.executors import Processes
from sim.tasks.store import Runner


def bench_rows(quick: bool) -> list[BenchRow]:
    """Wall time of the default envelope per vehicle on 2 local processes (films off), target < 60 s.

    The policies: the caravan's learnt on ``kinematic`` (2 epochs), the race's learnt with the
    thesis defaults. ``quick``: a 2 × 2 grid, scaled ×25/4 (an estimate, marked in the name).
    """
    from sim.caravan import robustness as caravan
    from sim.race import robustness as race

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, module, policy in (("caravan", caravan, _caravan_policy()), ("race", race, _race_policy())):
            speeds = module.SPEEDS[:2] if quick else module.SPEEDS
            grips = module.GRIPS[:2] if quick else module.GRIPS
            runner = Runner(Processes(2), progress=False)
            start = time.perf_counter()
            try:
                module.bench_envelope(policy, speeds, grips, runner, Path(tmp) / name)
            finally:
                runner.close()
            took = (time.perf_counter() - start) * (25 / 4 if quick else 1)
            scaled = ", 2 × 2 scaled" if quick else ""
            rows.append(BenchRow(f"{name} robustness 5 × 5 on 2 processes (no films{scaled})", took, "s",
                                 target="< 60 s", ok=took < 60))
    return rows


def _caravan_policy() -> Policy:
    from sim.caravan import experiment as X
    from sim.caravan.pipeline import setup

    rig, exp = setup("caravan_thesis")
    return X.learn(rig, exp, seed=2026, model="kinematic", epochs=2).epochs[0].policy


def _race_policy() -> Policy:
    from sim.race.experiment import learn, setup

    spec, track = setup("race_thesis")
    return learn(spec, track, 2026).policy
