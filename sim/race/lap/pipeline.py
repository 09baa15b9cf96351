"""``steer race learn TRACK --task lap``: seeds as executor tasks, each learning and validating a lap policy.

A seed's task (:func:`seed_task`) builds its own world, learns (:func:`sim.race.lap.experiment.learn`)
and validates from the grid of starts; it returns plain arrays, so it runs the same in
process, on worker processes or on Ray, byte for byte (the learner's and the starts'
generators come from the task's seed only).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.seeding import child_seeds
from sim.race.lap.car import CarSpec
from sim.race.lap.env import FINISH
from sim.race.lap.experiment import Limits, learn, limits, make_env, split_starts, validation_starts
from sim.race.lap.spec import LapExperimentSpec
from sim.tasks.store import Runner
from sim.track.track import Track

OUTCOMES = ("finish", "off track", "stalled", "physics diverged", "truncated")
TRACE = (
    "t",
    "x",
    "y",
    "v",
    "s",
    "a_x",
    "a_y",
)  # the kept lap's columns: [s], [m], [m], [m/s], [m], [m/s²] ×2

SeedArg = tuple[LapExperimentSpec, Track, CarSpec]


def seed_task(arg: SeedArg, seed: Any) -> dict[str, np.ndarray]:
    """Task: learn one seed and validate it; its lap times, outcomes, and the trace of its fastest lap."""
    spec, track, car = arg
    lim = limits(car, track, spec.mu)
    env = make_env(spec, track, car, lim)
    learnt = learn(spec, track, env, seed, keep=True, lim=lim)
    times = np.array([r.lap_time for r in learnt.runs])
    codes = np.array(
        [OUTCOMES.index(r.outcome) if r.outcome in OUTCOMES else len(OUTCOMES) for r in learnt.runs]
    )
    done = [i for i, r in enumerate(learnt.runs) if r.outcome == FINISH]
    # the fastest lap; with none, the run that got furthest (its figures show where it failed)
    best = (
        min(done, key=lambda i: times[i])
        if done
        else max(range(len(learnt.runs)), key=lambda i: learnt.runs[i].steps)
    )
    trace = np.array(learnt.runs[best].trace)
    steps = sum(int(rec.lengths.sum()) for rec in learnt.records)
    return {
        "lap_times": times,
        "outcomes": codes,
        "trace": trace,
        "episodes": np.array(learnt.episodes),
        "rounds": np.array(learnt.rounds),
        "learning_steps": np.array(steps),
        "table": learnt.table,
    }


@dataclass(frozen=True)
class SeedResult:
    """One seed's outcome (from :func:`seed_task`'s arrays)."""

    seed: int
    lap_times: np.ndarray  # [s] per validation start (nan: no lap)
    outcomes: list[str]
    trace: np.ndarray  # the fastest lap (none: the longest run), columns TRACE
    episodes: int
    rounds: int
    learning_steps: int
    table: np.ndarray | None = None  # the greedy action of each state

    @property
    def crashes(self) -> int:
        """Validation starts that did not lap."""
        return sum(o != FINISH for o in self.outcomes)

    @property
    def lap_time(self) -> float:
        """The slowest flying lap over the starts [s] (nan if any start crashed)."""
        return float(np.max(self.lap_times)) if self.crashes == 0 else math.nan

    @property
    def median_lap(self) -> float:
        """The median flying lap of the starts that lapped [s] (nan if none)."""
        done = self.lap_times[~np.isnan(self.lap_times)]
        return float(np.median(done)) if done.size else math.nan


def from_arrays(seed: int, arrays: dict[str, np.ndarray]) -> SeedResult:
    """A task's arrays as a :class:`SeedResult`."""
    names = [*OUTCOMES, "other"]
    return SeedResult(
        seed,
        np.asarray(arrays["lap_times"], dtype=float),
        [names[int(c)] for c in arrays["outcomes"]],
        np.asarray(arrays["trace"], dtype=float),
        int(arrays["episodes"]),
        int(arrays["rounds"]),
        int(arrays["learning_steps"]),
        np.asarray(arrays["table"], dtype=np.int64) if "table" in arrays else None,
    )


@dataclass(frozen=True)
class LapStudy:
    """Seeds of one experiment, with the limits they are held against."""

    spec: LapExperimentSpec
    track: Track
    car: CarSpec
    limits: Limits
    seeds: list[SeedResult]

    @functools.cached_property
    def infeasible(self) -> list[dict[str, float]]:
        """The validation starts no policy is held to (:func:`~sim.race.lap.experiment.split_starts`)."""
        return split_starts(validation_starts(self.spec, self.track), self.limits)[1]

    @property
    def clean(self) -> list[SeedResult]:
        """Seeds with no crash in validation."""
        return [r for r in self.seeds if r.crashes == 0]

    def ratio(self, result: SeedResult) -> float:
        """A seed's lap time over the centre-line limit [-]."""
        return result.lap_time / self.limits.centre.time

    @property
    def median_ratio(self) -> float:
        """The median ratio over the clean seeds (nan if none)."""
        ratios = [self.ratio(r) for r in self.clean]
        return float(np.median(ratios)) if ratios else math.nan


def run(
    spec: LapExperimentSpec,
    track: Track,
    car: CarSpec,
    seed: int,
    n_seeds: int = 1,
    runner: Runner | None = None,
) -> LapStudy:
    """``n_seeds`` seeds (the first is ``seed`` itself, the others its children) as executor tasks."""
    seeds = (
        [seed] + [int(s.generate_state(1)[0]) for s in child_seeds(seed, n_seeds - 1)]
        if n_seeds > 1
        else [seed]
    )
    args = [(spec, track, car)] * len(seeds)
    arrays = (runner or Runner(progress=False)).map(seed_task, args, seeds=seeds, desc="lap seeds")
    return LapStudy(
        spec,
        track,
        car,
        limits(car, track, spec.mu),
        [from_arrays(s, a) for s, a in zip(seeds, arrays, strict=True)],
    )
