"""Per-episode draws of the envs: where an episode starts and what physics it runs on.

Both are data, drawn from the env's own ``np_random`` (Gymnasium's per-env generator, seeded by
``reset(seed=…)``), so one seed gives one sequence of episodes:

- :class:`StartGrid`: one of a list of starts, uniformly (the race's Nd·Nv validation midpoints
  of thesis 5.7, the caravan's 36 starts of Table 4.3.3); ``options={"start": k}`` picks start k.
- :class:`StartRanges`: a start drawn uniformly from intervals of its values (the race's s, d, v).
- :class:`PhysicsRanges`: the race's grip μ, speed V, car mass m and cornering-stiffness factor,
  each uniform over its interval, drawn once per episode (domain randomisation).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sim.gym.checks import shown


def interval(value: Any, key: str, low: float, high: float) -> tuple[float, float]:
    """``value`` as (lo, hi) with ``low ≤ lo ≤ hi ≤ high`` (a number is a point interval); ValueError else."""
    pair = (value, value) if isinstance(value, int | float) and not isinstance(value, bool) else value
    try:
        lo, hi = (float(v) for v in pair)
    except (TypeError, ValueError):
        raise ValueError(f"{key} must be a number or a pair (low, high), got {shown(value)}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and low <= lo <= hi <= high):
        raise ValueError(f"{key} must be a range (low, high) with {low:g} ≤ low ≤ high ≤ {high:g}, "
                         f"got {shown(value)}")
    return lo, hi


@dataclass(frozen=True)
class StartGrid:
    """Uniform over a fixed list of starts; ``pick(k)`` is start k (0-based, the thesis's s = k + 1)."""

    starts: tuple[Mapping[str, float], ...]

    def draw(self, rng: np.random.Generator) -> Mapping[str, float]:
        """One start, uniformly."""
        return self.starts[int(rng.integers(len(self.starts)))]

    def pick(self, k: Any) -> Mapping[str, float]:
        """Start ``k``; ValueError (one line) unless an integer in range."""
        if type(k) is int or isinstance(k, np.integer):
            if 0 <= k < len(self.starts):
                return self.starts[int(k)]
        raise ValueError(f"reset options: start index must be an integer in [0, {len(self.starts) - 1}], "
                         f"got {shown(k)}")


@dataclass(frozen=True)
class StartRanges:
    """Uniform over ``ranges`` {key: (lo, hi)} (race keys: s [m], d [m], v [m/s]); fixed keys as given."""

    ranges: Mapping[str, tuple[float, float]]

    def draw(self, rng: np.random.Generator) -> Mapping[str, float]:
        """One start: each key uniform over its interval, in sorted key order (one draw per key)."""
        return {k: float(rng.uniform(*self.ranges[k])) for k in sorted(self.ranges)}


# [unit, lowest, highest] of each randomisable quantity (the experiment file's bounds)
PHYSICS_KEYS: dict[str, tuple[str, float, float]] = {
    "mu": ("", 1e-3, 1e6), "speed": ("m/s", 0.01, 100.0), "mass": ("kg", 1e-3, 1e4),
    "stiffness": ("× the [tyre] table's", 1e-3, 1e3)}


@dataclass(frozen=True)
class PhysicsRanges:
    """Per-episode physics: each key's value uniform over its (lo, hi).

    Keys: ``mu`` (tyre-road friction μ, the ``[tyre]`` table's ``mu``), ``speed`` (V [m/s]),
    ``mass`` (the car's mass m [kg]; its moment of inertia scales with it, the radius of
    gyration kept), ``stiffness`` (a factor on both axles' cornering stiffness C_f, C_r).
    ``mu``, ``mass`` and ``stiffness`` act on the ``tyre`` model only.
    """

    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)

    @classmethod
    def of(cls, given: Mapping[str, Any] | None) -> PhysicsRanges | None:
        """Checked ranges from a mapping of key → number or (lo, hi); None when nothing is given."""
        if not given:
            return None
        unknown = sorted(set(map(str, given)) - set(PHYSICS_KEYS))
        if unknown:
            raise ValueError(f"randomise: unknown key{'s' * (len(unknown) > 1)} {', '.join(unknown)}; "
                             f"allowed: {', '.join(PHYSICS_KEYS)}")
        return cls({k: interval(v, f"randomise.{k}", *PHYSICS_KEYS[k][1:]) for k, v in given.items()})

    def draw(self, rng: np.random.Generator) -> dict[str, float]:
        """One episode's values, in the fixed key order of :data:`PHYSICS_KEYS` (one draw per key)."""
        return {k: float(rng.uniform(*self.ranges[k])) for k in PHYSICS_KEYS if k in self.ranges}

    def highest(self, key: str, default: float) -> float:
        """The top of ``key``'s range, else ``default`` (for observation bounds)."""
        return self.ranges[key][1] if key in self.ranges else default
