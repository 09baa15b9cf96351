"""The checkpoint clock of a baselines run: when to validate, and the learning time kept apart from it."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypeVar

T = TypeVar("T")


@dataclass
class Checkpoints:
    """Learning steps, cumulative validation env steps and learning wall time at each checkpoint.

    A validation is due every ``eval_every`` learning steps; :meth:`record` times it apart from the
    learning clock. The curves of :mod:`sim.baselines.training` and :mod:`sim.baselines.lap` add
    what they score at each checkpoint.
    """

    eval_every: int
    steps: list[int] = field(default_factory=list)  # learning steps at each checkpoint
    validation_steps: list[int] = field(default_factory=list)  # validation env steps so far (cumulative)
    seconds: list[float] = field(default_factory=list)
    next_at: int = 0
    spent_validating: float = 0.0
    started: float = field(default_factory=time.perf_counter)

    def start(self) -> None:
        """Start the learning clock (after imports and set-up, which no learner repeats in a game)."""
        self.started, self.spent_validating = time.perf_counter(), 0.0

    def learning_seconds(self) -> float:
        """Wall time so far, validation left out [s]."""
        return time.perf_counter() - self.started - self.spent_validating

    def due(self, steps: int) -> bool:
        """Whether a validation is due at ``steps``."""
        return steps >= self.next_at

    def record(self, steps: int, validate: Callable[[], tuple[T, int]]) -> T:
        """Run ``validate`` (its result and the env steps it used) as the checkpoint at ``steps``."""
        learnt = self.learning_seconds()
        t0 = time.perf_counter()
        found, used = validate()
        self.spent_validating += time.perf_counter() - t0
        self.validation_steps.append((self.validation_steps[-1] if self.validation_steps else 0) + used)
        self.steps.append(int(steps))
        self.seconds.append(learnt)
        while self.next_at <= steps:
            self.next_at += self.eval_every
        return found
