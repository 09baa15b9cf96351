"""The episode loop over the Gymnasium ``reset``/``step`` protocol: learning and validation (4.2, 5.6).

Learners never import the simulator: the env is anything with Gymnasium's ``reset`` and ``step``;
observations are raw state variables mapped to a state index by a :class:`~learners.aggregation.Grid`.
Progress is reported through the ``on_episode`` callback (the ``steer`` command drives a bar).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from learners.aggregation import Grid
from learners.errors import InputError
from learners.sarsa import SarsaAgent
from learners.selection import round_robin_first
from learners.state_convergence import THRESHOLD, aggregate_p21, p21_per_state, visit_distribution

ResetOptions = Mapping[str, Any] | Callable[[int], Mapping[str, Any]] | None
FirstAction = Literal["rule", "round-robin"]
FIRST_ACTIONS: tuple[str, ...] = ("rule", "round-robin")


@dataclass(frozen=True)
class EpisodeResult:
    """What one learning episode did (passed to ``on_episode``)."""

    index: int
    length: int
    ret: float
    outcome: str
    p21_bar: float
    q_zero_share: float


@dataclass
class LearningRecord:
    """Per-episode and per-state results of :func:`train` (Figure 4.3.3's series among them).

    Attributes:
        lengths: steps per episode (E,).
        returns: undiscounted return per episode (E,).
        outcomes: ``info["outcome"]`` at termination, or ``"truncated"``.
        visits: decisions taken in each state (S,), the estimate of d (3.2.1).
        q_zero_share: share of Q entries still exactly 0 after each episode (E,).
        p21_bar: Σ d(s)·P21(s) after each episode (E,) (5.8.3).
        trajectories: episode → snapshots (reset's first) for the kept episodes.
        stopped_at: episode after which P̄21 reached ``stop_p21`` (None if it never did).
        p21_states: P21(s) per state at the end of learning (S,) (5.6 listing).
        converged_at: episode after which P21(s) first exceeded 0.95, per state (S,); -1 never.
            Like the listing's conv(s), it stays marked even if P21(s) later falls back.
    """

    lengths: np.ndarray
    returns: np.ndarray
    outcomes: list[str]
    visits: np.ndarray
    q_zero_share: np.ndarray
    p21_bar: np.ndarray
    trajectories: dict[int, list] = field(default_factory=dict)
    stopped_at: int | None = None
    p21_states: np.ndarray = field(default_factory=lambda: np.zeros(0))
    converged_at: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def episodes(self) -> int:
        """Number of episodes run."""
        return int(self.lengths.size)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (snapshots via their ``to_dict`` when they have one)."""
        def snap(x: Any) -> Any:
            if hasattr(x, "to_dict"):
                return x.to_dict()
            return x.tolist() if isinstance(x, np.ndarray) else x
        return {
            "lengths": self.lengths.tolist(), "returns": self.returns.tolist(),
            "outcomes": list(self.outcomes), "visits": self.visits.tolist(),
            "q_zero_share": self.q_zero_share.tolist(), "p21_bar": self.p21_bar.tolist(),
            "stopped_at": self.stopped_at, "p21_states": self.p21_states.tolist(),
            "converged_at": self.converged_at.tolist(),
            "trajectories": {str(k): [snap(s) for s in v] for k, v in sorted(self.trajectories.items())},
        }


def _state(grid: Grid, obs: Any) -> int:
    return grid.index(obs)


def _frame(info: Mapping[str, Any], obs: Any) -> Any:
    snap = info.get("snapshot")
    return snap if snap is not None else np.array(obs, dtype=np.float64)


def _options(reset_options: ResetOptions, episode: int) -> dict[str, Any] | None:
    if reset_options is None:
        return None
    return dict(reset_options(episode) if callable(reset_options) else reset_options)


def run_episode(env: Any, agent: SarsaAgent, grid: Grid, rng: np.random.Generator, *, max_steps: int,
                visits: np.ndarray, options: dict[str, Any] | None, seed: int | None,
                frames: list | None, first_action: FirstAction = "rule") -> tuple[int, float, str]:
    """One SARSA(0) episode (4.2); returns (length, return, outcome).

    ``first_action``: the start state's action by the agent's rule (4.2: "initialise s₀, a₀") or
    by round robin on its counts (the 5.6 listing, :func:`~learners.selection.round_robin_first`).
    """
    obs, info = env.reset(seed=seed, options=options)
    if frames is not None:
        frames.append(_frame(info, obs))
    s = _state(grid, obs)
    if s < 0:
        raise InputError(f"train: the start state {list(np.asarray(obs))} lies outside the grid")
    if first_action == "round-robin":
        a = round_robin_first(agent, s)
        agent.pending = (s, a)
    else:
        a = agent.select_action(s, rng)
    total, outcome, t = 0.0, "truncated", 0
    while t < max_steps:
        obs, r, terminated, truncated, info = env.step(a)
        visits[s] += 1
        t += 1
        total += r
        if frames is not None:
            frames.append(_frame(info, obs))
        s2 = _state(grid, obs)
        if terminated:
            agent.update(s, a, r, s2 if s2 >= 0 else 0, 0, True)
            return t, total, str(info.get("outcome", "terminated"))
        if s2 < 0:
            raise ValueError(f"train: non-terminal observation {list(np.asarray(obs))} outside the grid")
        a2 = agent.select_action(s2, rng)
        agent.update(s, a, r, s2, a2, False)
        if truncated:
            break
        s, a = s2, a2
    agent.end_episode()
    return t, total, outcome


def train(env: Any, agent: SarsaAgent, grid: Grid, *, episodes: int, max_steps: int,
          rng: np.random.Generator, reset_options: ResetOptions = None,
          keep: Callable[[int], bool] | None = None,
          on_episode: Callable[[int, EpisodeResult], None] | None = None,
          stop_p21: float | None = None, env_seed: int | None = None,
          first_action: FirstAction = "rule", visits: np.ndarray | None = None) -> LearningRecord:
    """Learn with SARSA(0) for ``episodes`` episodes (the 5.6 listing's loop).

    Args:
        env: Gymnasium-style env; observations are raw state variables.
        agent: the learner (its rule explores with ``rng``).
        grid: maps observations to state indices (its ``n_states`` must match the agent's).
        episodes: number of episodes E.
        max_steps: step limit per episode (counted as truncation).
        rng: exploration generator.
        reset_options: options for every ``env.reset``, or a function episode → options.
        keep: episodes whose snapshots are recorded.
        on_episode: called after each episode with (episode, result).
        stop_p21: stop once P̄21 ≥ this (the thesis's aggregate stopping rule, 5.8).
        env_seed: seed for the env's first reset; None draws one from ``rng``.
        first_action: each episode's first action by the rule or by round robin (see :func:`run_episode`).
        visits: decisions per state so far (S,), counted on in place: learning that continues in
            rounds weights P̄21 by every round's visits (None: count from zero).
    """
    if grid.n_states != agent.n_states:
        raise InputError(f"train: grid has {grid.n_states} states, agent {agent.n_states}")
    if episodes < 1 or max_steps < 1:
        raise InputError(f"train: episodes and max_steps must be ≥ 1, got {episodes}, {max_steps}")
    if first_action not in FIRST_ACTIONS:
        raise InputError(f"train: first_action must be one of {', '.join(FIRST_ACTIONS)}, "
                         f"got {first_action!r}")
    if visits is None:
        visits = np.zeros(agent.n_states, dtype=np.int64)
    elif visits.shape != (agent.n_states,) or visits.dtype != np.int64:
        raise InputError(f"train: visits must be int64 of shape ({agent.n_states},), got {visits.dtype} "
                         f"{visits.shape}")
    lengths, returns, zero, bar = (np.zeros(episodes, dtype=t) for t in (np.int64, float, float, float))
    outcomes: list[str] = []
    trajectories: dict[int, list] = {}
    seed = int(rng.integers(0, 2**31 - 1)) if env_seed is None else int(env_seed)
    stopped = None
    converged_at = np.full(agent.n_states, -1, dtype=np.int64)
    for ep in range(episodes):
        frames: list | None = [] if keep is not None and keep(ep) else None
        length, ret, outcome = run_episode(env, agent, grid, rng, max_steps=max_steps, visits=visits,
                                           options=_options(reset_options, ep),
                                           seed=seed if ep == 0 else None, frames=frames,
                                           first_action=first_action)
        if frames is not None:
            trajectories[ep] = frames
        lengths[ep], returns[ep] = length, ret
        outcomes.append(outcome)
        zero[ep] = np.count_nonzero(agent.q == 0.0) / agent.q.size
        p21_s = p21_per_state(agent)
        converged_at[(converged_at < 0) & (p21_s > THRESHOLD)] = ep
        bar[ep] = aggregate_p21(p21_s, visit_distribution(visits))
        if on_episode is not None:
            on_episode(ep, EpisodeResult(ep, length, ret, outcome, float(bar[ep]), float(zero[ep])))
        if stop_p21 is not None and bar[ep] >= stop_p21:
            stopped = ep
            break
    n = len(outcomes)
    return LearningRecord(lengths[:n], returns[:n], outcomes, visits, zero[:n], bar[:n],
                          trajectories, stopped, p21_s, converged_at)


@dataclass
class ValidationRun:
    """One greedy run from a start state (learning and exploration off)."""

    start: dict
    length: int
    reward: float
    outcome: str
    final_obs: np.ndarray
    trajectory: list = field(default_factory=list)


def validate(env: Any, policy_fn: Callable[[np.ndarray], int], *, starts: list[dict], max_steps: int,
             keep: bool = True) -> list[ValidationRun]:
    """Run ``policy_fn`` (raw observation → action index) once from each start.

    Each start is passed as ``env.reset(options={"start": start})``.
    """
    runs = []
    for start in starts:
        obs, info = env.reset(options={"start": start})
        frames = [_frame(info, obs)] if keep else []
        total, outcome, t = 0.0, "truncated", 0
        while t < max_steps:
            obs, r, terminated, truncated, info = env.step(policy_fn(obs))
            t += 1
            total += r
            if keep:
                frames.append(_frame(info, obs))
            if terminated:
                outcome = str(info.get("outcome", "terminated"))
                break
            if truncated:
                break
        runs.append(ValidationRun(dict(start), t, total, outcome, np.array(obs, dtype=np.float64), frames))
    return runs


def merge_records(parts: list[LearningRecord], visits: np.ndarray) -> LearningRecord:
    """One record from consecutive records of one agent (validation-aware rounds), episode numbers run on.

    ``visits``: the cumulative visit counts after the last part; a state's convergence episode is
    the first part's that reached it.
    """
    trajectories: dict[int, list] = {}
    offset = 0
    converged = np.full(visits.size, -1, dtype=np.int64)
    for part in parts:
        trajectories.update({ep + offset: frames for ep, frames in part.trajectories.items()})
        fresh = (converged < 0) & (part.converged_at >= 0)
        converged[fresh] = part.converged_at[fresh] + offset
        offset += part.episodes
    return LearningRecord(np.concatenate([p.lengths for p in parts]),
                          np.concatenate([p.returns for p in parts]),
                          [o for p in parts for o in p.outcomes], visits.copy(),
                          np.concatenate([p.q_zero_share for p in parts]),
                          np.concatenate([p.p21_bar for p in parts]), trajectories, None,
                          parts[-1].p21_states, converged)
