"""One learner, one seed, one budget of env steps on the lap task: learn, validate every ``eval_every``.

The protocol of :mod:`sim.baselines.training` on :mod:`sim.baselines.lap`'s env: every learner
learns for the whole budget of env steps from the task's learning starts (no early stop), the
greedy policy is validated from the flying-lap starts at step 0, every ``eval_every`` learning
steps and at the end, and the validation's env steps are counted (the curve's x-axis is learning +
validation steps). SARSA(0) is the lap task's own: its grid (:func:`~sim.race.lap.experiment.make_grid`),
selection rule, γ and step size α from the experiment file, its greedy table
(:func:`~sim.race.lap.experiment.greedy_table`), run through the Gymnasium episode loop
(:func:`learners.episodes.run_episode`) with each episode cut at the budget's end. DQN and PPO are
the zoo settings of :mod:`sim.baselines.hyperparams`, on the env's raw observations and its
``Discrete`` actions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.errors import InputError
from sim.baselines import hyperparams as H
from sim.baselines.forward import numpy_policy
from sim.baselines.lap import LapCurve, LapProblem, LapValidator
from sim.baselines.problems import Act
from sim.baselines.training import _learn, _param_bytes, _predictor, _sb3, decision_cost, seed_int


@dataclass(frozen=True)
class LapJob:
    """What a task runs: the lap problem, learner, budget, validation spacing [env steps], seed index."""

    problem: LapProblem
    algo: str
    budget: int
    eval_every: int
    index: int = 0


def run_lap(job: LapJob, seed: Any) -> dict[str, Any]:
    """Learn ``job.algo`` on the lap env with ``seed`` for the whole budget; the curve and the numbers."""
    validator = LapValidator(job.problem)
    curve = LapCurve(job.eval_every, validator=validator)
    learn = {"sarsa": _sarsa, "dqn": _dqn, "ppo": _ppo}.get(job.algo)
    if learn is None:
        raise InputError(f"unknown learner {job.algo!r}; choose from {', '.join(H.ALGOS)}")
    act, fast, size, spent = learn(job, seed, curve)
    total = np.asarray(curve.steps) + np.asarray(curve.validation_steps)
    clean = next((i for i, c in enumerate(curve.crashes) if c == 0), -1)
    best = min(range(len(curve.steps)), key=lambda i: (curve.crashes[i], _key(curve.ratio[i])))
    observations = validator.first_observations()
    return {"steps": curve.steps, "validation_steps": curve.validation_steps, "total_steps": total.tolist(),
            "ratio": curve.ratio, "crashes": curve.crashes, "seconds": curve.seconds,
            "starts": len(validator.starts), "centre_limit": validator.centre,
            "racing_limit": validator.racing, "spent_steps": spent,
            "final_ratio": curve.ratio[-1], "final_crashes": curve.crashes[-1],
            "best_ratio": curve.ratio[best], "best_crashes": curve.crashes[best],
            "first_clean_total": int(total[clean]) if clean >= 0 else -1,
            "decision_us": decision_cost(fast, observations),
            "predict_us": decision_cost(act, observations) if act is not fast else math.nan,
            "forward_agrees": sum(int(act(o)) == int(fast(o)) for o in observations),
            "policy_bytes": size}


def _key(ratio: float) -> float:
    """A ratio for ordering: no lap (NaN) after every lap."""
    return math.inf if math.isnan(ratio) else ratio


def _sarsa(job: LapJob, seed: Any, curve: LapCurve) -> tuple[Act, Act, int, int]:
    """The lap task's SARSA(0) through the Gymnasium episode loop, budgeted in env steps."""
    from learners.episodes import run_episode
    from learners.sarsa import SarsaAgent
    from learners.seeding import generators
    from learners.selection import rule_for
    from sim.race.lap.experiment import greedy_table

    env = job.problem.make()
    spec, grid = curve.validator.spec, curve.validator.grid
    explore, draw = generators(seed, 2)
    agent = SarsaAgent(grid.n_states, int(env.action_space.n),
                       rule=rule_for(spec.rule, epsilon=spec.epsilon, eta=spec.eta), gamma=spec.gamma,
                       alpha=spec.alpha or None)
    visits = np.zeros(grid.n_states, dtype=np.int64)
    limit = int(env.unwrapped.max_steps)
    steps, episode = 0, 0
    curve.start()
    curve.check_table(0, greedy_table(agent, spec))
    while steps < job.budget:
        length, _, _ = run_episode(env, agent, grid, explore, max_steps=min(limit, job.budget - steps),
                                   visits=visits, options=None,
                                   seed=int(draw.integers(2**31 - 1)) if episode == 0 else None, frames=None)
        steps, episode = steps + length, episode + 1
        if curve.due(steps) or steps >= job.budget:
            curve.check_table(steps, greedy_table(agent, spec))
    table = greedy_table(agent, spec)
    index = grid.index

    def act(obs: np.ndarray) -> int:
        return int(table[index(obs)])
    return act, act, int(agent.q.nbytes), steps  # a table lookup is already the plain decision


def _dqn(job: LapJob, seed: Any, curve: LapCurve) -> tuple[Act, Act, int, int]:
    sb3 = _sb3()
    model = sb3.DQN("MlpPolicy", job.problem.make(), seed=seed_int(seed), device="cpu", verbose=0,
                    **H.dqn_kwargs())
    _learn(model, curve, job.budget)  # type: ignore[arg-type] # LapCurve has Curve's start, due, check
    return (_predictor(model), numpy_policy(model, "dqn"), _param_bytes(model.q_net.parameters()),
            int(model.num_timesteps))


def _ppo(job: LapJob, seed: Any, curve: LapCurve) -> tuple[Act, Act, int, int]:
    sb3 = _sb3()
    from stable_baselines3.common.env_util import make_vec_env

    root = seed_int(seed)
    vec = make_vec_env(job.problem.make, n_envs=H.PPO["n_envs"], seed=root)
    model = sb3.PPO("MlpPolicy", vec, seed=root, device="cpu", verbose=0, **H.ppo_kwargs())
    _learn(model, curve, job.budget)  # type: ignore[arg-type] # LapCurve has Curve's start, due, check
    acting = [p for name, p in model.policy.named_parameters() if "value_net" not in name]
    return _predictor(model), numpy_policy(model, "ppo"), _param_bytes(acting), int(model.num_timesteps)
