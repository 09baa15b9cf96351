"""What command modules contribute to ``steer reproduce``, ``steer bench`` and ``steer demo``.

Each module in :mod:`sim.commands` may define, beside ``register(subparsers)``:

- ``REPRODUCTIONS: list[Reproduction]`` — thesis tables/figures it reproduces;
- ``BENCHMARKS: list[Benchmark]`` — rows for ``steer bench``;
- ``DEMO: list[DemoStep]`` — steps of ``steer demo``.

Nothing here imports the modules; :mod:`sim.commands` discovers them.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from sim.report import ComparisonTable


@dataclass(frozen=True)
class RunContext:
    """Settings shared by reproductions and demo steps.

    Attributes:
        seed: root seed.
        out: folder to write into (the step makes its own subfolder).
        quick: smaller runs (fewer epochs) where the step supports it.
        written: files the earlier steps of this ``steer demo`` run wrote, in order.
    """

    seed: int
    out: Path
    quick: bool = False
    written: tuple[Path, ...] = ()


@dataclass(frozen=True)
class Reproduction:
    """A thesis table or figure and the function that reproduces it.

    ``run`` writes its own pictures under ``ctx.out`` and returns the comparison tables.
    ``order`` sorts the report (use the thesis section, e.g. 2.7 → 207).
    """

    key: str
    run: Callable[[RunContext], list[ComparisonTable]]
    order: int = 0


@dataclass(frozen=True)
class BenchRow:
    """One benchmark line: a measurement, its in-process baseline, the ratio and the target.

    Attributes:
        name: what was measured.
        value: measured value in ``unit``.
        unit: e.g. ``"s"`` or ``"µs/step"``.
        baseline: what the ratio is taken against (``""`` if none).
        baseline_value: the baseline in the same unit (``nan`` if none).
        target: the acceptance target in words, e.g. ``"ratio ≤ 3"``.
        ok: whether the target is met (``None``: informational row).
    """

    name: str
    value: float
    unit: str
    baseline: str = ""
    baseline_value: float = float("nan")
    target: str = ""
    ok: bool | None = None

    @property
    def ratio(self) -> float:
        """Value / baseline_value (nan without a baseline)."""
        if not self.baseline_value or self.baseline_value != self.baseline_value:
            return float("nan")
        return self.value / self.baseline_value


def best_time(func: Callable[[], object], repeats: int,
              clock: Callable[[], float] = time.perf_counter) -> float:
    """The shortest of ``repeats`` timed calls of ``func`` on ``clock`` [s].

    The minimum is the signal on a shared machine; pass ``time.process_time`` for this
    process's CPU time.
    """
    best = math.inf
    for _ in range(repeats):
        start = clock()
        func()
        best = min(best, clock() - start)
    return best


@dataclass(frozen=True)
class Benchmark:
    """A named group of benchmark rows; ``run(quick)`` measures and returns them."""

    name: str
    run: Callable[[bool], list[BenchRow]]


@dataclass(frozen=True)
class DemoStep:
    """One step of ``steer demo``; ``run`` returns the files it wrote."""

    order: int
    title: str
    run: Callable[[RunContext], list[Path]]
