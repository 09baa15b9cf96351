"""The two tasks as the baselines see them: a ``gym.make`` env, its validation starts and their feasibility.

The starts are the tabular validation's: the race's Nd·Nv cell midpoints with the feasibility test
of the model the env runs on (5.7, :mod:`sim.race.starts`: the turning-radius test, or the tyre
model's action search on the game car), the caravan's 36 starts of Table 4.3.3 with the hopeless
test (:func:`sim.caravan.experiment.hopeless`). A start counts as validated when the greedy policy
finishes the track from it (race) or survives ``validate_steps`` steps (caravan). Every learner
learns from the experiment's learning start (``starts="learning"``), as the thesis's SARSA does.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

KINDS: tuple[str, ...] = ("race", "caravan")
ENV_IDS = {"race": "steer/Race-v0", "caravan": "steer/Caravan-v0"}
Act = Callable[[np.ndarray], int]


@dataclass(frozen=True)
class Problem:
    """Which env: ``kind`` (race or caravan), the track or rig, and the vehicle model (None: default)."""

    kind: str
    scenario: str
    model: str | None = None

    def make(self, **kwargs: Any) -> Any:
        """The env from ``gym.make`` (raw observations), snapshots off (learning needs none)."""
        import gymnasium as gym

        import sim.gym  # noqa: F401 - registers the envs

        settings: dict[str, Any] = {"track" if self.kind == "race" else "rig": self.scenario,
                                    "starts": "learning", "record": False, **kwargs}
        if self.model is not None:
            settings["model"] = self.model
        env = gym.make(ENV_IDS[self.kind], **settings)
        limit = getattr(env.unwrapped, "max_steps")  # noqa: B009 - a Steer env's attribute  # the task's own step limit (a track's length sets it), not the id's
        if env.spec is not None and env.spec.max_episode_steps != limit:
            env = gym.make(ENV_IDS[self.kind], max_episode_steps=limit, **settings)
        return env


class Validator:
    """Counts the feasible starts a policy (raw observation → action) validates from."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.env = problem.make()
        u = self.env.unwrapped
        self.spec, self.grid = u.experiment, u.grid
        if problem.kind == "race":
            from sim.race.starts import start_feasibility, validation_starts

            self.starts: list[Any] = validation_starts(self.grid, self.spec.validate_s)
            checks = start_feasibility(self.spec, self.starts, u.track.width, u.actions, u.track)
            self.feasible = [f.feasible for f in checks]
        else:
            from sim.caravan.experiment import hopeless, starts_of

            self.starts = starts_of(self.spec)
            self.feasible = [not hopeless(u.rig_spec, self.spec, s, u.model) for s in self.starts]

    @property
    def n_feasible(self) -> int:
        """How many starts any policy could validate from."""
        return sum(self.feasible)

    def runs(self, act: Act) -> tuple[list[bool], int]:
        """Whether each start validated (finish, or survival for ``validate_steps``); env steps used."""
        u = self.env.unwrapped
        if self.problem.kind == "race":
            from sim.race.experiment import run_validation

            runs = run_validation(self.spec, u, self.grid, act, keep=False).runs
            return [r.outcome == "finish" for r in runs], sum(r.length for r in runs)
        from sim.caravan.experiment import FAILURES, validate

        runs = validate(u.rig_spec, self.spec, act, model=u.model, starts=self.starts)
        return [r.outcome not in FAILURES for r in runs], sum(r.length for r in runs)

    def outcomes(self, act: Act) -> list[bool]:
        """Whether each start validated."""
        return self.runs(act)[0]

    def validated(self, act: Act) -> int:
        """Feasible starts the policy validates from."""
        return self.validated_and_steps(act)[0]

    def validated_and_steps(self, act: Act) -> tuple[int, int]:
        """Feasible starts the policy validates from, and the env steps the validation took."""
        ok, steps = self.runs(act)
        return sum(o and f for o, f in zip(ok, self.feasible, strict=True)), steps

    def first_observations(self) -> list[np.ndarray]:
        """The observation at every start (for timing decisions on states the policies meet)."""
        env = self.env.unwrapped
        out = []
        for start in self.starts:
            option = start if self.problem.kind == "race" else {"phi": start.phi, "psi": start.psi}
            obs, _ = env.reset(options={"start": option, "record": False})
            out.append(np.asarray(obs, dtype=np.float64))
        return out
