"""The thesis's state aggregation as a Gymnasium observation wrapper (thesis 5.3, Table 4.3.1).

``gym.make`` gives the raw continuous state (d, v) or (φ, Ψ), what a deep learner sees; wrapped,
the env gives the index of the grid cell the state is in, ``Discrete(grid.n_states)``, what the
tabular learners see.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from learners.aggregation import Grid
from learners.errors import InputError


class AggregatedObservation(gym.ObservationWrapper):
    """Observation → cell index of ``grid`` (row-major, as :class:`learners.aggregation.Grid` numbers).

    Args:
        env: a Steer env (or any env with a 2-variable Box observation).
        grid: the aggregation; default the experiment's, which ``gym.make`` attaches as
            ``env.unwrapped.grid`` (race: Nd × Nv equispaced cells of [0, W] × [−V, V];
            caravan: the 6 × 8 cells of Table 4.3.1). Values outside the grid clip to its end cells.
    """

    def __init__(self, env: gym.Env, grid: Grid | None = None) -> None:
        super().__init__(env)
        grid = grid if grid is not None else getattr(env.unwrapped, "grid", None)
        if grid is None:
            raise InputError("AggregatedObservation: no grid given and the env has none "
                             "(make it with gym.make)")
        kind = getattr(env.unwrapped, "observation_kind", "raw")
        if kind != "raw":
            raise InputError(f"AggregatedObservation: the grid is over the raw state; the env gives "
                             f"observation={kind!r} (make it with observation='raw', the default)")
        self.grid = grid
        self.observation_space = gym.spaces.Discrete(grid.n_states)

    def observation(self, observation: Any) -> int:
        """The cell index of the raw observation."""
        return int(self.grid.index(np.asarray(observation, dtype=np.float64)))

    def describe(self, index: int) -> str:
        """The cell's ranges, e.g. ``"φ ∈ [-2°, 0°), Ψ ∈ [1°, 3°)"``."""
        return self.grid.describe(index)
