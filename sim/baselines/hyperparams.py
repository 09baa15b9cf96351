"""The learners' settings, each from a cited source; none tuned on Steer's envs.

DQN and PPO take rl-baselines3-zoo's settings for CartPole-v1 (``hyperparams/dqn.yml``, "Almost
Tuned", and ``hyperparams/ppo.yml``, "Tuned"): of the zoo's tuned tasks, the nearest to ours (a
few raw state variables, a handful of discrete actions, episodes that end in failure). The zoo's
``n_timesteps`` is replaced by the budget shared by every learner (``exploration_fraction`` and
the linear schedules run over that budget, as they run over ``n_timesteps`` in the zoo). SARSA(0)
takes the thesis's settings from the experiment file (ε = 0.2 greedy, γ = 0.9, α = 1/n(s, a);
thesis 4.3 and 5.6).
"""

from __future__ import annotations

from typing import Any

ZOO = "rl-baselines3-zoo hyperparams/{algo}.yml, CartPole-v1"

DQN: dict[str, Any] = {  # rl-baselines3-zoo hyperparams/dqn.yml, CartPole-v1
    "learning_rate": 2.3e-3,
    "batch_size": 64,
    "buffer_size": 100_000,
    "learning_starts": 1000,
    "gamma": 0.99,
    "target_update_interval": 10,
    "train_freq": 256,
    "gradient_steps": 128,
    "exploration_fraction": 0.16,
    "exploration_final_eps": 0.04,
    "net_arch": [256, 256],
}

PPO: dict[str, Any] = {  # rl-baselines3-zoo hyperparams/ppo.yml, CartPole-v1
    "n_envs": 8,
    "n_steps": 32,
    "batch_size": 256,
    "gae_lambda": 0.8,
    "gamma": 0.98,
    "n_epochs": 20,
    "ent_coef": 0.0,
    "learning_rate": "lin_0.001",
    "clip_range": "lin_0.2",
}

ALGOS: tuple[str, ...] = ("sarsa", "dqn", "ppo")


def linear(start: float):  # noqa: ANN201 - an SB3 schedule
    """The zoo's ``lin_<start>``: ``start`` times the share of the budget still to run."""
    def schedule(progress_remaining: float) -> float:
        return progress_remaining * start
    return schedule


def dqn_kwargs() -> dict[str, Any]:
    """Keyword arguments of ``stable_baselines3.DQN`` (policy ``MlpPolicy``)."""
    kw = {k: v for k, v in DQN.items() if k != "net_arch"}
    return {**kw, "policy_kwargs": {"net_arch": list(DQN["net_arch"])}}


def ppo_kwargs() -> dict[str, Any]:
    """Keyword arguments of ``stable_baselines3.PPO`` (policy ``MlpPolicy``; ``n_envs`` is the vec env's)."""
    kw = {k: v for k, v in PPO.items() if k not in ("n_envs", "learning_rate", "clip_range")}
    return {**kw, "learning_rate": linear(1e-3), "clip_range": linear(0.2)}


def table_rows(sarsa: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(learner, settings, source) rows for the report."""
    def text(d: dict[str, Any]) -> str:
        return ", ".join(f"{k} = {v}" for k, v in d.items())
    return [("SARSA(0)", text(sarsa), "the thesis (experiment file; 4.3, 5.6)"),
            ("DQN (MlpPolicy)", text(DQN), ZOO.format(algo="dqn")),
            ("PPO (MlpPolicy)", text(PPO), ZOO.format(algo="ppo"))]
