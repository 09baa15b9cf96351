"""Seeding: one root seed, independent child streams via ``SeedSequence.spawn``.

No global RNG anywhere in Steer; every random draw comes from a ``Generator`` built here.
"""

from __future__ import annotations

import numpy as np

SeedLike = int | np.random.SeedSequence
DEFAULT_SEED = 2026  # the root seed when none is given (``steer``'s ``--seed`` default)


def seed_sequence(seed: SeedLike) -> np.random.SeedSequence:
    """Return ``seed`` as a ``SeedSequence`` (ints are wrapped, sequences passed through)."""
    if isinstance(seed, np.random.SeedSequence):
        return seed
    return np.random.SeedSequence(int(seed))


def child_seeds(seed: SeedLike, n: int) -> list[np.random.SeedSequence]:
    """Spawn ``n`` independent child seed sequences from ``seed``."""
    return seed_sequence(seed).spawn(n)


def generators(seed: SeedLike, n: int) -> list[np.random.Generator]:
    """Spawn ``n`` independent generators (e.g. world, exploration, one per epoch)."""
    return [np.random.default_rng(s) for s in child_seeds(seed, n)]


def generator(seed: SeedLike) -> np.random.Generator:
    """A single generator for ``seed``."""
    return np.random.default_rng(seed_sequence(seed))
