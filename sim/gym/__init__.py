"""Steer's envs for Gymnasium users: ``gym.make("steer/Race-v0")``, ``gym.make("steer/Caravan-v0")``.

Importing this package registers them (:mod:`sim.gym.registration`); the factories
(:mod:`sim.gym.factories`) take scenario names or paths and plain keyword arguments, and
:class:`~sim.gym.wrappers.AggregatedObservation` gives the thesis's aggregated state.
"""

from sim.gym.registration import ENV_IDS, register_envs
from sim.gym.wrappers import AggregatedObservation

register_envs()

__all__ = ["ENV_IDS", "AggregatedObservation", "register_envs"]
