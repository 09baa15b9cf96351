"""The lap task as the baselines see it: ``steer/RaceLap-v0``, its flying-lap validation, the lap-time ratio.

Every learner learns on the same env, ``gym.make("steer/RaceLap-v0", experiment=..., track=...,
car=...)`` wrapped in :class:`LearningStarts`: each episode is one lap (not flying) from a start
drawn as the lap task's own SARSA(0) draws them (:func:`sim.race.lap.experiment.learn`): a station
uniform round the lap, a lateral offset within ±``learn_offset``·W, a heading offset within
±``learn_heading``, a speed in [0, ``learn_speed``]; the draws come from a generator seeded by
the env's first ``reset(seed=...)``. The spaces are the env's (observation Box, ``Discrete``
actions), whatever the experiment makes them.

Validation is the lap task's: from every start of :func:`~sim.race.lap.experiment.validation_starts`
with ``options={"start": start, "flying": True}``, one flying lap with the greedy policy (SARSA:
:func:`~sim.race.lap.experiment.validate` on its greedy table; DQN and PPO: ``predict(obs,
deterministic=True)`` in the same loop); ``info["lap_time"]`` is the lap, ``env.outcome`` the end.
A checkpoint's **ratio** is the median flying lap of the starts that finished over the centre
line's QSS limit lap time (:func:`~sim.race.lap.experiment.limits`; NaN when none finished), its
**crashes** the starts that did not finish (kerb, stall, diverged physics or the step limit).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from sim.baselines.checkpoints import Checkpoints
from sim.baselines.problems import Act

if TYPE_CHECKING:
    from sim.race.lap.experiment import Limits

ENV_ID = "steer/RaceLap-v0"


@dataclass(frozen=True)
class LapProblem:
    """Which lap env: the lap experiment (stem or file); the circuit and car (None: the experiment's)."""

    experiment: str = "lap_circuit"
    track: str | None = None
    car: str | None = None
    kind: str = "lap"

    def make(self) -> Any:
        """The env from ``gym.make`` with the task's learning starts (:class:`LearningStarts`)."""
        import sim.gym  # noqa: F401 - registers the envs

        settings: dict[str, Any] = {"experiment": str(self.experiment)}
        if self.track is not None:
            settings["track"] = str(self.track)
        if self.car is not None:
            settings["car"] = str(self.car)
        env = gym.make(ENV_ID, **settings)
        limit = getattr(env.unwrapped, "max_steps")  # noqa: B009 - the task's own step limit (max_laps)
        if env.spec is not None and env.spec.max_episode_steps != limit:
            env = gym.make(ENV_ID, max_episode_steps=limit, **settings)
        return LearningStarts(env)


class LearningStarts(gym.Wrapper):
    """Resets without ``options["start"]`` start where the lap task's SARSA(0) learns from (module docstring).

    ``reset(seed=k)`` seeds the draws (``np.random.default_rng(k)``); before any seed, seed 0.
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self._draw = np.random.default_rng(0)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
        """A learning start unless ``options`` names one."""
        if seed is not None:
            self._draw = np.random.default_rng(seed)
        options = dict(options or {})
        if options.get("start") is None:
            options["start"] = self.learning_start()
        return self.env.reset(seed=seed, options=options)

    def learning_start(self) -> dict[str, float]:
        """One start {s, offset, heading, speed} as :func:`sim.race.lap.experiment.learn` draws them."""
        from sim.race.lap.experiment import learning_start

        u: Any = self.env.unwrapped
        return learning_start(u.experiment, u.track, self._draw.random(4))


@functools.lru_cache(maxsize=8)
def _limits(problem: LapProblem) -> Limits:
    """The QSS limits (centre line, racing line) of the problem's car on its circuit at its μ."""
    from sim.race.lap.experiment import limits, setup

    spec, track, car = setup(str(problem.experiment), problem.track and str(problem.track),
                             problem.car and str(problem.car))
    return limits(car, track, spec.mu)


@dataclass(frozen=True)
class LapCheck:
    """One validation: each start's outcome and flying lap [s] (NaN unless it finished), env steps used."""

    outcomes: tuple[str, ...]
    laps: tuple[float, ...]
    steps: int

    @property
    def crashes(self) -> int:
        """Starts that did not finish their flying lap."""
        from sim.race.lap.env import FINISH

        return sum(o != FINISH for o in self.outcomes)

    def median_lap(self) -> float:
        """Median flying lap of the starts that finished [s] (NaN if none did)."""
        done = [t for t in self.laps if not math.isnan(t)]
        return float(np.median(done)) if done else math.nan


class LapValidator:
    """The flying-lap validation of a lap problem, and the limit its lap times are held against."""

    def __init__(self, problem: LapProblem) -> None:
        from sim.race.lap.experiment import make_grid, split_starts, validation_starts

        self.problem = problem
        self.env = problem.make()
        u = self.env.unwrapped
        self.spec, self.track = u.experiment, u.track
        self.grid = make_grid(self.spec, self.track)
        lim = _limits(problem)
        # the feasible starts, as race learn --task lap validates from
        self.starts = split_starts(validation_starts(self.spec, self.track), lim)[0]
        self.centre, self.racing = float(lim.centre.time), float(lim.racing.time)

    def table(self, table: np.ndarray) -> LapCheck:
        """Validate a greedy table (state → action) with the lap task's own :func:`validate`."""
        from sim.race.lap.experiment import validate

        runs = validate(self.env.unwrapped, self.grid, table, self.starts)
        return LapCheck(tuple(r.outcome for r in runs),
                        tuple(r.lap_time if r.outcome == "finish" else math.nan for r in runs),
                        sum(r.steps for r in runs))

    def policy(self, act: Act) -> LapCheck:
        """Validate a policy (raw observation → action) the same way: a flying lap from every start."""
        from sim.race.lap.env import FINISH

        env = self.env.unwrapped
        outcomes, laps, steps = [], [], 0
        for start in self.starts:
            obs, _ = env.reset(options={"start": dict(start), "flying": True})
            info: dict[str, Any] = {}
            while True:
                obs, _, terminated, truncated, info = env.step(int(act(obs)))
                if terminated or truncated:
                    break
            outcomes.append(str(info.get("outcome") or env.outcome))
            laps.append(float(info.get("lap_time", math.nan)) if env.outcome == FINISH else math.nan)
            steps += int(env.steps)
        return LapCheck(tuple(outcomes), tuple(laps), steps)

    def ratio(self, check: LapCheck) -> float:
        """Median flying lap over the centre line's limit lap time (NaN if no start finished)."""
        return check.median_lap() / self.centre

    def first_observations(self) -> list[np.ndarray]:
        """The observation at every validation start (for timing decisions)."""
        env = self.env.unwrapped
        return [np.asarray(env.reset(options={"start": dict(s), "flying": True})[0], dtype=np.float64)
                for s in self.starts]


@dataclass
class LapCurve(Checkpoints):
    """Ratio and crashes at each checkpoint, with the learning and validation steps so far.

    The interface of :class:`sim.baselines.training.Curve` (``start``, ``due``, ``check``), so the
    SB3 loop of :func:`sim.baselines.training._learn` drives it; ``table`` checks SARSA's table.
    """

    validator: LapValidator = field(kw_only=True)
    ratio: list[float] = field(default_factory=list)
    crashes: list[int] = field(default_factory=list)

    def check(self, steps: int, act: Act) -> None:
        """Validate the policy ``act`` at ``steps`` learning steps."""
        self._record(steps, lambda: self.validator.policy(act))

    def check_table(self, steps: int, table: np.ndarray) -> None:
        """Validate a greedy table at ``steps`` learning steps."""
        self._record(steps, lambda: self.validator.table(table))

    def _record(self, steps: int, validate: Callable[[], LapCheck]) -> None:
        def checked() -> tuple[LapCheck, int]:
            found = validate()
            return found, found.steps

        found = self.record(steps, checked)
        self.ratio.append(self.validator.ratio(found))
        self.crashes.append(found.crashes)
