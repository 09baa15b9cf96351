"""Benchmarks of the executors (:mod:`sim.executors`): local processes against in-process.

No command of its own: ``--executor``, ``--workers``, ``--ray-address`` and ``--resume`` are
options of the commands that run epochs, seeds or sweep points as tasks.
"""

from __future__ import annotations

import os
import time
from typing import Any

from sim.registry import Benchmark, BenchRow

EPOCHS, EPISODES = 15, 100  # the thesis's caravan experiment (4.3)


def caravan_epoch(arg: tuple[str, int], seed: Any) -> dict[str, Any]:
    """Task: one caravan learning epoch (thesis 4.3) from its child seed; its episode lengths."""
    import numpy as np

    from sim.caravan import pipeline
    from sim.caravan.experiment import _epoch, make_env

    experiment, episodes = arg
    rig, exp = pipeline.setup(experiment)
    epoch = _epoch(make_env(rig, exp), exp, exp.rule, np.random.default_rng(seed), episodes, None, None)
    return {"lengths": epoch.record.lengths}


def _timed(runner_executor: Any, epochs: int, episodes: int) -> tuple[float, list]:
    from sim.task_store import Runner

    start = time.perf_counter()
    args = [("caravan_thesis", episodes)] * epochs
    results = Runner(runner_executor, progress=False).map(caravan_epoch, args, seed=2026)
    return time.perf_counter() - start, [r["lengths"].tolist() for r in results]


def _bench(quick: bool) -> list[BenchRow]:
    from sim.executors import InProcess, Processes

    epochs, episodes = (4, 20) if quick else (EPOCHS, EPISODES)
    load = os.getloadavg()[0]
    t_one, a = _timed(InProcess(), epochs, episodes)
    t_two, b = _timed(Processes(2), epochs, episodes)
    if a != b:
        raise RuntimeError("caravan epochs differ between executors")
    speedup = t_one / t_two
    return [BenchRow(f"{epochs} caravan epochs × {episodes} episodes on 2 local processes (identical "
                     f"lengths; speed-up {speedup:.2f}×; 1-min load {load:.1f} on {os.cpu_count()} cores)",
                     t_two, "s", "the same epochs in-process", t_one, "≥ 1.6× faster (ratio ≤ 0.625)",
                     speedup >= 1.6)]


BENCHMARKS = [Benchmark("executors: caravan epochs on local processes", _bench)]
