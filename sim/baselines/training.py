"""One learner, one seed, one budget of env steps: learn, validating every ``eval_every`` steps.

Each learner sees the same env (``gym.make``, raw observations; SARSA(0) aggregates them with the
experiment's grid, the deep learners take them raw), resets to the same learning start and stops
when its greedy policy validates from every feasible start, or when the budget is spent. Wall
time counts learning only (validation time is left out); the machine may be shared, so read
times as what one run took, not as a benchmark.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from learners.errors import InputError
from sim.baselines import hyperparams as H
from sim.baselines.problems import Act, Problem, Validator

DECISIONS = (200, 2000, 0.5)  # decision-cost timing: at least, at most so many calls; stop after [s]


@dataclass(frozen=True)
class Job:
    """What a task runs: the problem, the learner, the budget and the validation spacing [env steps]."""

    problem: Problem
    algo: str
    budget: int
    eval_every: int


@dataclass
class Curve:
    """Validated feasible starts against env steps; knows when every feasible start validates."""

    validator: Validator
    eval_every: int
    steps: list[int] = field(default_factory=list)
    validated: list[int] = field(default_factory=list)
    seconds: list[float] = field(default_factory=list)
    next_at: int = 0
    spent_validating: float = 0.0
    started: float = field(default_factory=time.perf_counter)

    @property
    def solved(self) -> bool:
        """Whether the last validation passed every feasible start."""
        return bool(self.validated) and self.validated[-1] == self.validator.n_feasible

    def start(self) -> None:
        """Start the learning clock (after imports and set-up, which no learner repeats in a game)."""
        self.started, self.spent_validating = time.perf_counter(), 0.0

    def learning_seconds(self) -> float:
        """Wall time so far, validation left out [s]."""
        return time.perf_counter() - self.started - self.spent_validating

    def due(self, steps: int) -> bool:
        """Whether a validation is due at ``steps``."""
        return steps >= self.next_at

    def check(self, steps: int, act: Act) -> bool:
        """Validate ``act`` at ``steps``; True once every feasible start validates."""
        learnt = self.learning_seconds()
        t0 = time.perf_counter()
        self.validated.append(self.validator.validated(act))
        self.spent_validating += time.perf_counter() - t0
        self.steps.append(int(steps))
        self.seconds.append(learnt)
        while self.next_at <= steps:
            self.next_at += self.eval_every
        return self.solved


def decision_cost(act: Act, observations: list[np.ndarray]) -> float:
    """Mean wall time of one decision (one observation in, one action out) [µs]."""
    for obs in observations:
        act(obs)  # warm up
    least, most, seconds = DECISIONS
    n, calls = len(observations), 0
    t0 = time.perf_counter_ns()
    while calls < most and (calls < least or time.perf_counter_ns() - t0 < seconds * 1e9):
        act(observations[calls % n])
        calls += 1
    return (time.perf_counter_ns() - t0) / calls / 1e3


def seed_int(seed: Any) -> int:
    """A 31-bit integer from the task's seed sequence (SB3 and torch take integers)."""
    from learners.seeding import seed_sequence

    return int(seed_sequence(seed).generate_state(1)[0] >> 1)


def run(job: Job, seed: Any) -> dict[str, Any]:
    """Learn ``job.algo`` on ``job.problem`` with ``seed``; the curve and the summary numbers."""
    validator = Validator(job.problem)
    curve = Curve(validator, job.eval_every)
    learn = {"sarsa": _sarsa, "dqn": _dqn, "ppo": _ppo}.get(job.algo)
    if learn is None:
        raise InputError(f"unknown learner {job.algo!r}; choose from {', '.join(H.ALGOS)}")
    act, size, spent = learn(job, seed, curve)
    solved_at = next((i for i, v in enumerate(curve.validated) if v == validator.n_feasible), -1)
    return {"steps": curve.steps, "validated": curve.validated, "seconds": curve.seconds,
            "feasible": validator.n_feasible, "starts": len(validator.starts), "spent_steps": spent,
            "solved_steps": curve.steps[solved_at] if solved_at >= 0 else -1,
            "solved_seconds": curve.seconds[solved_at] if solved_at >= 0 else math.nan,
            "decision_us": decision_cost(act, validator.first_observations()), "policy_bytes": size}


def _sarsa(job: Job, seed: Any, curve: Curve) -> tuple[Act, int, int]:
    """SARSA(0) through the Gymnasium API (the project's episode loop), budgeted in env steps."""
    from learners.aggregation import ActionSet
    from learners.episodes import FirstAction, run_episode
    from learners.policy import Policy, Ties
    from learners.sarsa import SarsaAgent
    from learners.seeding import generators
    from learners.selection import rule_for

    env = job.problem.make().unwrapped
    exp, grid = env.experiment, env.grid
    (rng,) = generators(seed, 1)
    agent = SarsaAgent(grid.n_states, int(env.action_space.n), rule=rule_for(exp.rule, epsilon=exp.epsilon,
                                                                           eta=exp.eta), gamma=exp.gamma)
    first: FirstAction = getattr(exp, "first_action", "rule")
    ties: Ties = "smallest-nudge" if job.problem.kind == "race" else "lowest-index"  # as `validate` does
    visits = np.zeros(grid.n_states, dtype=np.int64)
    values = tuple(getattr(env, "actions", None) or env.nudges)

    def act() -> Act:
        return Policy(grid, ActionSet("a", "°", values), agent.q, agent.n, {}).controller(ties)
    steps, episode = 0, 0
    curve.start()
    curve.check(0, act())
    while steps < job.budget and not curve.solved:
        length, _, _ = run_episode(env, agent, grid, rng, max_steps=env.max_steps, visits=visits,
                                   options={"record": False}, seed=0 if episode == 0 else None, frames=None,
                                   first_action=first)
        steps, episode = steps + length, episode + 1
        if curve.due(steps) or steps >= job.budget:
            curve.check(steps, act())
    return act(), int(agent.q.nbytes), steps


def _sb3() -> Any:
    try:
        import stable_baselines3
        import torch
    except ImportError:
        raise InputError("steer baselines: DQN and PPO need stable-baselines3 and torch: "
                         "pip install torch==2.13.0 && pip install -e '.[baselines]'") from None
    torch.set_num_threads(1)  # one core per run, as the tabular learner
    return stable_baselines3


def _learn(model: Any, curve: Curve, budget: int) -> None:
    """``model.learn`` for ``budget`` steps, validating when due and at the end; stops once solved."""
    from stable_baselines3.common.callbacks import BaseCallback

    act = _predictor(model)

    class Checkpoints(BaseCallback):
        def _on_step(self) -> bool:
            if curve.due(self.num_timesteps):
                return not curve.check(self.num_timesteps, act)
            return True
    curve.start()
    curve.check(0, act)
    model.learn(total_timesteps=budget, callback=Checkpoints())
    if not curve.solved and curve.steps[-1] < model.num_timesteps:
        curve.check(model.num_timesteps, act)


def _predictor(model: Any) -> Act:
    def act(obs: np.ndarray) -> int:
        return int(model.predict(obs, deterministic=True)[0])
    return act


def _param_bytes(params: Any) -> int:
    return int(sum(p.numel() * p.element_size() for p in params))


def _dqn(job: Job, seed: Any, curve: Curve) -> tuple[Act, int, int]:
    sb3 = _sb3()
    model = sb3.DQN("MlpPolicy", job.problem.make(), seed=seed_int(seed), device="cpu", verbose=0,
                    **H.dqn_kwargs())
    _learn(model, curve, job.budget)
    return _predictor(model), _param_bytes(model.q_net.parameters()), int(model.num_timesteps)


def _ppo(job: Job, seed: Any, curve: Curve) -> tuple[Act, int, int]:
    sb3 = _sb3()
    from stable_baselines3.common.env_util import make_vec_env

    root = seed_int(seed)
    vec = make_vec_env(lambda: job.problem.make(), n_envs=H.PPO["n_envs"], seed=root)
    model = sb3.PPO("MlpPolicy", vec, seed=root, device="cpu", verbose=0, **H.ppo_kwargs())
    _learn(model, curve, job.budget)
    acting = [p for name, p in model.policy.named_parameters() if "value_net" not in name]
    return _predictor(model), _param_bytes(acting), int(model.num_timesteps)
