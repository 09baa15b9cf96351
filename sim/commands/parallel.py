"""Benchmarks of the executors (:mod:`sim.tasks.executors`): local processes against in-process.

No command of its own: ``--executor``, ``--workers``, ``--ray-address`` and ``--resume`` are
options of the commands that run epochs, seeds or sweep points as tasks.
"""

from __future__ import annotations

import math
import os
import time
from typing import Any

from sim.registry import Benchmark, BenchRow

EPOCHS, EPISODES = 15, 100  # the thesis's caravan experiment (4.3)


def spin(n: int, _seed: Any) -> dict[str, Any]:
    """Task: a pure-Python busy loop of ``n`` additions (how much parallelism the machine gives now)."""
    total = 0
    for i in range(n):
        total += i
    return {"total": total}


def _free_cores(n: int) -> tuple[float, float]:
    """Wall time of 2 busy loops on 2 processes and of the same 2 in-process."""
    from sim.tasks.executors import InProcess, Processes
    from sim.tasks.store import Runner

    times = []
    for executor in (InProcess(), Processes(2)):
        start = time.perf_counter()
        Runner(executor, progress=False).map(spin, [n, n])
        times.append(time.perf_counter() - start)
    return times[1], times[0]


def _timed(executor: Any, epochs: int, episodes: int) -> tuple[float, list]:
    """Wall time of ``steer caravan learn``'s epochs (learning + validation) on ``executor``."""
    from sim.caravan import pipeline
    from sim.caravan.tasks import learn_epochs
    from sim.tasks.store import Runner

    rig, exp = pipeline.setup("caravan_thesis")
    start = time.perf_counter()
    runner = Runner(executor, progress=False)
    learned, runs = learn_epochs(rig, exp, seed=2026, model=exp.model, rule=exp.rule, epochs=epochs,
                                 episodes=episodes, models=["physics"], runner=runner)
    took = time.perf_counter() - start
    lengths = [e.record.lengths.tolist() for e in learned.epochs]
    return took, lengths + [[r.length for r in v] for v in runs["physics"]]


def _bench(quick: bool) -> list[BenchRow]:
    from sim.tasks.executors import InProcess, Processes

    epochs, episodes = (4, 20) if quick else (EPOCHS, EPISODES)
    load = os.getloadavg()[0]
    one, two = [], []
    for _ in range(1 if quick else 3):  # interleaved, best of each: the machine's speed drifts
        t, a = _timed(InProcess(), epochs, episodes)
        one.append(t)
        t, b = _timed(Processes(2), epochs, episodes)
        two.append(t)
        if a != b:
            raise RuntimeError("caravan epochs differ between executors")
    t_one, t_two = min(one), min(two)
    speedup = t_one / t_two
    bound = epochs / math.ceil(epochs / 2)  # equal epochs, no start-up: 15 on 2 workers is 8 rounds
    t_par, t_seq = _free_cores(5_000_000 if quick else 20_000_000)
    return [BenchRow("machine check: 2 pure-Python busy loops on 2 local processes (a ratio near 0.5 means 2 "
                     "free cores; near 1, the machine is shared and no speed-up can show)", t_par, "s",
                     "the same 2 loops in-process", t_seq, "informational", None),
            BenchRow(f"{epochs} caravan epochs × {episodes} episodes (learning + validation) on 2 local "
                     f"processes (identical results; speed-up {speedup:.2f}×; {epochs} equal tasks on 2 "
                     f"workers would give {bound:.2f}×; 1-min load {load:.1f} on {os.cpu_count()} cores)",
                     t_two, "s", "the same epochs in-process (best of each)", t_one,
                     "≥ 1.6× faster (ratio ≤ 0.625)", speedup >= 1.6)]


BENCHMARKS = [Benchmark("executors: caravan epochs on local processes", _bench)]
