"""``steer bench`` rows of the bandit workbench (thesis 2.1) and the convergence statistics (2.9.5, 2.10)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from learners.bandits.catalog import TABLE_271_RULES
from learners.bandits.runner import run
from sim.bandit_reports.compare import Settings, compare
from sim.registry import BenchRow, best_time
from sim.tasks.executors import DEFAULT_WORKERS, Processes
from sim.tasks.store import Runner


def bandit_rows(quick: bool) -> list[BenchRow]:
    """Vectorised ε-greedy against its random-number floor and a per-epoch loop; the full compare run."""
    from learners.bandits.egreedy import EpsilonGreedy
    from learners.bandits.plays import epsilon_greedy_loop
    from learners.bandits.runner import random_floor

    x, t, sub = (2000, 200, 10) if quick else (2000, 1000, 100)
    floor = best_time(lambda: random_floor(EpsilonGreedy(0.1), epochs=x, plays=t, seed=1), 3)
    vec = best_time(lambda: run(EpsilonGreedy(0.1), epochs=x, plays=t, seed=1), 3)
    loop = best_time(lambda: epsilon_greedy_loop(0.1, epochs=sub, plays=t, seed=1), 1) * x / sub
    rows = [BenchRow(f"bandit ε-greedy {x}×{t}, vectorised over epochs", vec, "s",
                     "drawing the same random numbers alone (floor)", floor, "ratio ≤ 3", vec <= 3 * floor),
            BenchRow(f"bandit ε-greedy {x}×{t}, per-epoch Python loop (timed on {sub} of {x} epochs, "
                     f"×{x // sub})", loop, "s", "vectorised", vec, "ratio ≥ 20", loop >= 20 * vec)]
    if not quick:
        floor_long = best_time(lambda: random_floor(EpsilonGreedy(0.1), epochs=1000, plays=10000, seed=1), 1)
        vec_long = best_time(lambda: run(EpsilonGreedy(0.1), epochs=1000, plays=10000, seed=1), 1)
        rows.append(BenchRow("bandit ε-greedy 1000×10000 (Table 2.7.1 size), vectorised", vec_long, "s",
                             "random-number floor", floor_long))
        with tempfile.TemporaryDirectory() as tmp:
            before = os.times()
            defaults, runner = Settings(rules=list(TABLE_271_RULES)), Runner(Processes(DEFAULT_WORKERS))
            took = best_time(lambda: compare(defaults, Path(tmp), runner), 1)
            after = os.times()
            cpu = sum(after[:4]) - sum(before[:4])  # this process and its workers
        rows.append(BenchRow(f"steer bandit compare, defaults (6 rules, 1000×10000, table + PNGs; "
                             f"CPU {cpu:.1f} s, {DEFAULT_WORKERS} workers)", took, "s",
                             target="≤ 20 s wall", ok=took <= 20.0))
    return rows



def convergence_rows(quick: bool) -> list[BenchRow]:
    """P21 (2.10.2) over many states and PMSMMPM (2.9.5) per call against their baselines."""
    from scipy.special import ndtr

    from learners.convergence.p21 import p21
    from learners.convergence.pmsmmpm import pmsmmpm

    rng = np.random.default_rng(0)
    m1, m2 = rng.normal(1, 1, 100_000), rng.normal(0, 1, 100_000)
    v1, v2 = rng.uniform(0.01, 1, 100_000), rng.uniform(0.01, 1, 100_000)
    repeats = 3 if quick else 10
    t_p21 = best_time(lambda: p21(m1, v1, m2, v2), repeats)
    t_ndtr = best_time(lambda: ndtr(m1), repeats)
    calls = 100 if quick else 1000
    t_pm = best_time(lambda: [pmsmmpm([4.0, 3.5, 2.0], [0.3, 0.4, 0.5]) for _ in range(calls)], 3) / calls
    t_one = best_time(lambda: [p21(4.0, 0.09, 3.5, 0.16) for _ in range(calls)], 3) / calls
    return [
        BenchRow("P21 (2.10.2) for 10^5 states at once", t_p21 * 1e3, "ms", "one ndtr call on 10^5 values",
                 t_ndtr * 1e3, "< 50 ms", t_p21 < 0.050),
        BenchRow("PMSMMPM (2.9.5), 3 actions, quad over the whole line", t_pm * 1e3, "ms/call",
                 "one scalar P21 call", t_one * 1e3, "< 1 ms per call", t_pm < 0.001),
    ]

