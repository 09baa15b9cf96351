"""``evaluate(policy, env_id)``: a policy from every start of the validation grid, with honest intervals.

The grid is the thesis's: the race's Nd·Nv cell midpoints (5.7), the caravan's 36 starts of
Table 4.3.3. Each start runs once (the envs are deterministic given the start); a start succeeds
when the race car crosses the finish, when the caravan neither jack-knifes nor diverges in the
experiment's ``validate_steps``, when the caravan parks on the pitch, or when the game car finishes
its lap (``steer/RaceLap-v0``; the pitch's and the lap's starts all count as feasible: no
feasibility test runs there). Shares come with Wilson score intervals (95 %), over every
start and over the feasible ones (race: the model's feasibility test, the turning-radius test or
the tyre model's action search; caravan: not hopeless). ``steps`` counts every env step taken.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.errors import InputError

Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial share k/n: (p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)."""
    if n <= 0:
        return (math.nan, math.nan)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass(frozen=True)
class StartResult:
    """One start of the grid: where, what happened, in how many steps, with what return."""

    index: int  # k of reset(options={"start": k}); the thesis's s = k + 1 on the race
    start: Mapping[str, float]
    outcome: str  # "finish", "off track", "jack-knife", "physics diverged", "truncated", …
    steps: int
    episode_return: float
    success: bool
    feasible: bool


@dataclass(frozen=True)
class Evaluation:
    """Per-start results, shares with 95 % Wilson intervals, and the env steps used."""

    env_id: str
    results: tuple[StartResult, ...]

    @property
    def steps(self) -> int:
        """Env steps taken over every start."""
        return sum(r.steps for r in self.results)

    @property
    def successes(self) -> int:
        """Starts that succeeded."""
        return sum(r.success for r in self.results)

    @property
    def n_feasible(self) -> int:
        """Starts the feasibility test calls feasible."""
        return sum(r.feasible for r in self.results)

    @property
    def feasible_successes(self) -> int:
        """Feasible starts that succeeded."""
        return sum(r.success and r.feasible for r in self.results)

    def share(self, feasible_only: bool = False) -> tuple[float, float, float]:
        """(share, low, high): the success share and its 95 % Wilson interval."""
        k, n = ((self.feasible_successes, self.n_feasible) if feasible_only
                else (self.successes, len(self.results)))
        return (k / n if n else math.nan, *wilson(k, n))

    def lines(self) -> list[str]:
        """The summary as text lines (the command prints them)."""
        out = []
        for label, only in (("every start", False), ("feasible starts", True)):
            k, n = (self.feasible_successes, self.n_feasible) if only else (self.successes, len(self.results))
            p, lo, hi = self.share(only)
            out.append(f"{label}: {k}/{n} succeeded ({100 * p:.0f} %, 95 % Wilson interval "
                       f"{100 * lo:.0f}–{100 * hi:.0f} %)")
        out.append(f"env steps used: {self.steps:,}")
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data."""
        return {"env_id": self.env_id, "steps": self.steps,
                "share": self.share(), "feasible_share": self.share(True),
                "results": [{"index": r.index, "start": dict(r.start), "outcome": r.outcome, "steps": r.steps,
                             "return": r.episode_return, "success": r.success, "feasible": r.feasible}
                            for r in self.results]}


def evaluate(policy: Callable[[np.ndarray], Any], env_id: str = "steer/Race-v0", *, env: Any = None,
             **make_kwargs: Any) -> Evaluation:
    """Run ``policy`` (observation → action) once from every validation start of ``env_id``.

    ``make_kwargs`` go to ``gym.make`` (track or rig, model, observation, …; the starts must be the
    grid, the default). ``env``: an env already made with ``gym.make`` (then no kwargs).
    """
    import gymnasium as gym

    import sim.gym  # noqa: F401 - registers the envs

    made: Any = env if env is not None else gym.make(env_id, **make_kwargs)
    base: Any = made.unwrapped
    grid = getattr(base, "starts", None)
    if grid is None or not hasattr(grid, "pick"):
        raise InputError(f"evaluate {env_id}: the env must draw its starts from the validation grid "
                         "(starts='grid', the default)")
    from sim.gym.lap import RaceLapEnv

    pitch, lap = hasattr(base, "yard"), isinstance(base, RaceLapEnv)
    caravan = hasattr(base, "rig_spec") and not pitch
    limit = base.experiment.validate_steps if caravan else base.max_steps
    wrapped = made.spec.max_episode_steps if made.spec is not None else None
    if env is None and wrapped is not None and wrapped < limit:  # the task's limit, not the registered one
        made = gym.make(env_id, max_episode_steps=limit, **make_kwargs)
        base, grid = made.unwrapped, made.unwrapped.starts
    feasible = [True] * len(grid.starts) if pitch or lap else _feasible(base, list(grid.starts))
    results = []
    for k, start in enumerate(grid.starts):
        obs, _ = made.reset(options={"start": k})
        total, steps, outcome = 0.0, 0, ""
        while True:
            obs, reward, terminated, truncated, info = made.step(policy(obs))
            total, steps = total + float(reward), steps + 1
            if terminated or truncated or steps >= limit:
                outcome = info.get("outcome", "") or "survived" if caravan or pitch else base.outcome
                break
        success = (outcome not in ("jack-knife", "physics diverged") if caravan
                   else outcome == "parked" if pitch else outcome == "finish")
        results.append(StartResult(k, dict(start), outcome or "truncated", steps, total, success,
                                   feasible[k]))
    return Evaluation(env_id, tuple(results))


def _feasible(base: Any, starts: list[Any]) -> list[bool]:
    """Each start's feasibility by the env's own model."""
    if hasattr(base, "rig_spec"):
        from sim.caravan.experiment import hopeless, starts_of

        exp = base.experiment
        return [not hopeless(base.rig_spec, exp, s, base.model) for s in starts_of(exp)]
    from sim.race.starts import start_feasibility

    checks = start_feasibility(base.experiment, starts, base.track.width, base.actions, base.track)
    return [f.feasible for f in checks]
