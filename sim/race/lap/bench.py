"""``steer bench`` row of the lap task: one seed's learning and validation on ``circuit`` (target < 60 s)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

from sim.registry import BenchRow


def bench_rows(quick: bool) -> list[BenchRow]:
    """Wall time of one seed of ``steer race learn circuit --task lap`` (quick: 50 episodes, no target)."""
    from sim.race.lap.experiment import setup
    from sim.race.lap.pipeline import seed_task

    spec, track, car = setup("lap_circuit")
    if quick:
        spec = replace(spec, episodes=50, rounds=1)
    start = time.perf_counter()
    result = seed_task((spec, track, car), 2026)
    seconds = time.perf_counter() - start
    name = "steer race learn circuit --task lap, one seed (model car, μ 0.9)"
    if quick:
        return [BenchRow(name + " [quick: 50 episodes]", seconds, "s", "", math.nan, "", None)]
    steps = int(result["learning_steps"])
    return [BenchRow(f"{name}: {steps} decisions learnt", seconds, "s", "", math.nan, "< 60 s on 2 cores",
                     seconds < 60.0)]
