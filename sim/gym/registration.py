"""Registers ``steer/Race-v0`` and ``steer/Caravan-v0`` with Gymnasium (idempotent).

Gymnasium 1.x loads no plugin entry points (0.26–0.29's ``load_plugin_envs`` is gone): the envs
register when :mod:`sim.gym` is imported, or, with no import in the user's code, through
Gymnasium's ``"module:env_id"`` form: ``gym.make("sim.gym:steer/Race-v0")`` imports it first.
"""

from __future__ import annotations

import gymnasium as gym

ENV_IDS: dict[str, str] = {
    "steer/Race-v0": "sim.gym.factories:make_race",
    "steer/Caravan-v0": "sim.gym.factories:make_caravan",
}


def register_envs() -> None:
    """Register every Steer env id not yet in Gymnasium's registry."""
    for env_id, entry_point in ENV_IDS.items():
        if env_id not in gym.registry:
            # No max_episode_steps: each env truncates at its own step limit; no TimeLimit on top.
            gym.register(id=env_id, entry_point=entry_point)
