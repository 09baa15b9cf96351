"""Steer's envs for Gymnasium users: ``gym.make("steer/Race-v0")`` and the other registered ids.

Importing this package registers them (:mod:`sim.gym.registration`: the thesis race and caravan on
each model, the game car's continuous kerb task); the factories (:mod:`sim.gym.factories`) take
scenario names or paths and plain keyword arguments; :mod:`sim.gym.distributions` draws starts and
per-episode physics, :mod:`sim.gym.observations` scales the observation options;
:func:`~sim.gym.evaluate.evaluate` runs a policy from every validation start; and
:class:`~sim.gym.wrappers.AggregatedObservation` gives the thesis's aggregated state.
"""

from sim.gym.registration import ENV_IDS, register_envs, register_variant
from sim.gym.wrappers import AggregatedObservation

register_envs()

__all__ = ["ENV_IDS", "AggregatedObservation", "register_envs", "register_variant"]
