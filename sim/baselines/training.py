"""One learner, one seed, one fixed budget of env steps: learn, validating every ``eval_every`` steps.

Each learner sees the same env (``gym.make``, raw observations; SARSA(0) aggregates them with the
experiment's grid, the deep learners take them raw), resets to the same learning start and learns
for the whole budget: no run stops early on a validation that passed (that would choose the
reported policy on the starts it is scored on). Every checkpoint records the learning steps, the
validation steps spent so far (they are env steps too: the curve's x-axis is their sum) and the
feasible starts validated; the result gives the final and the best-so-far share.

A run's seed is fixed by (learner, seed index) alone (:func:`learner_seed`), whatever ``--seeds``
and ``--learners`` say. Wall time counts learning only; the machine may be shared, so read times
as what one run took, not as a benchmark.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from learners.errors import InputError
from sim.baselines import hyperparams as H
from sim.baselines.checkpoints import Checkpoints
from sim.baselines.forward import numpy_policy
from sim.baselines.problems import Act, Problem, Validator

DECISIONS = (200, 2000, 0.5)  # decision-cost timing: at least, at most so many calls; stop after [s]
ALGO_KEYS = {"sarsa": 0, "dqn": 1, "ppo": 2}  # a learner's branch of the root seed


def learner_seed(root: int, algo: str, index: int) -> np.random.SeedSequence:
    """Seed of run ``index`` of ``algo``: ``SeedSequence(root, spawn_key=(learner, index))``.

    The same (root, learner, index) gives the same seed in any command: ``--seeds 3`` runs the
    seeds of ``--seeds 1`` and two more; ``--learners`` order changes nothing.
    """
    return np.random.SeedSequence(int(root), spawn_key=(ALGO_KEYS[algo], int(index)))


@dataclass(frozen=True)
class Job:
    """What a task runs: problem, learner, budget, validation spacing [env steps], seed index."""

    problem: Problem
    algo: str
    budget: int
    eval_every: int
    index: int = 0


@dataclass
class Curve(Checkpoints):
    """Validated feasible starts at each checkpoint, with the learning and validation steps so far."""

    validator: Validator = field(kw_only=True)
    validated: list[int] = field(default_factory=list)

    def check(self, steps: int, act: Act) -> None:
        """Validate ``act`` at ``steps`` learning steps; count the validation's env steps."""
        self.validated.append(self.record(steps, lambda: self.validator.validated_and_steps(act)))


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
    """Learn ``job.algo`` on ``job.problem`` with ``seed`` for the whole budget; the curve and the numbers."""
    validator = Validator(job.problem)
    curve = Curve(job.eval_every, validator=validator)
    learn = {"sarsa": _sarsa, "dqn": _dqn, "ppo": _ppo}.get(job.algo)
    if learn is None:
        raise InputError(f"unknown learner {job.algo!r}; choose from {', '.join(H.ALGOS)}")
    act, fast, size, spent = learn(job, seed, curve)
    feasible = validator.n_feasible
    total = np.asarray(curve.steps) + np.asarray(curve.validation_steps)
    solved_at = next((i for i, v in enumerate(curve.validated) if v == feasible), -1)
    observations = validator.first_observations()
    agree = sum(int(act(o)) == int(fast(o)) for o in observations)
    return {"steps": curve.steps, "validation_steps": curve.validation_steps, "total_steps": total.tolist(),
            "validated": curve.validated, "seconds": curve.seconds, "feasible": feasible,
            "starts": len(validator.starts), "spent_steps": spent, "final": curve.validated[-1],
            "best": max(curve.validated),
            "first_solved_total": int(total[solved_at]) if solved_at >= 0 else -1,
            "first_solved_seconds": curve.seconds[solved_at] if solved_at >= 0 else math.nan,
            "decision_us": decision_cost(fast, observations),
            "predict_us": decision_cost(act, observations) if act is not fast else math.nan,
            "forward_agrees": agree, "policy_bytes": size}


def _sarsa(job: Job, seed: Any, curve: Curve) -> tuple[Act, Act, int, int]:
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
    while steps < job.budget:
        length, _, _ = run_episode(env, agent, grid, rng, max_steps=min(env.max_steps, job.budget - steps),
                                   visits=visits, options={"record": False}, seed=0 if episode == 0 else None,
                                   frames=None, first_action=first)
        steps, episode = steps + length, episode + 1
        if curve.due(steps) or steps >= job.budget:
            curve.check(steps, act())
    final = act()
    return final, final, int(agent.q.nbytes), steps  # a table lookup is already the plain decision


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
    """``model.learn`` for the whole ``budget``, validating when due and at the end."""
    from stable_baselines3.common.callbacks import BaseCallback

    act = _predictor(model)

    class Checkpoints(BaseCallback):
        def _on_step(self) -> bool:
            if curve.due(self.num_timesteps):
                curve.check(self.num_timesteps, act)
            return True
    curve.start()
    curve.check(0, act)
    model.learn(total_timesteps=budget, callback=Checkpoints())
    if curve.steps[-1] < model.num_timesteps:
        curve.check(model.num_timesteps, act)


def _predictor(model: Any) -> Act:
    def act(obs: np.ndarray) -> int:
        return int(model.predict(obs, deterministic=True)[0])
    return act


def _param_bytes(params: Any) -> int:
    return int(sum(p.numel() * p.element_size() for p in params))


def _dqn(job: Job, seed: Any, curve: Curve) -> tuple[Act, Act, int, int]:
    sb3 = _sb3()
    model = sb3.DQN("MlpPolicy", job.problem.make(), seed=seed_int(seed), device="cpu", verbose=0,
                    **H.dqn_kwargs())
    _learn(model, curve, job.budget)
    return (_predictor(model), numpy_policy(model, "dqn"), _param_bytes(model.q_net.parameters()),
            int(model.num_timesteps))


def _ppo(job: Job, seed: Any, curve: Curve) -> tuple[Act, Act, int, int]:
    sb3 = _sb3()
    from stable_baselines3.common.env_util import make_vec_env

    root = seed_int(seed)
    vec = make_vec_env(lambda: job.problem.make(), n_envs=H.PPO["n_envs"], seed=root)
    model = sb3.PPO("MlpPolicy", vec, seed=root, device="cpu", verbose=0, **H.ppo_kwargs())
    _learn(model, curve, job.budget)
    acting = [p for name, p in model.policy.named_parameters() if "value_net" not in name]
    return _predictor(model), numpy_policy(model, "ppo"), _param_bytes(acting), int(model.num_timesteps)
