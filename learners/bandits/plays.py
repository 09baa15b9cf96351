"""A straightforward per-epoch Python loop of ε-greedy: the benchmark baseline and a cross-check.

One epoch at a time, one play at a time, scalars and small numpy calls, as the thesis's
pseudo code in 2.1 reads. Same problem and rule as the vectorised runner, its own random stream.
"""

from __future__ import annotations

import numpy as np

from learners.bandits.testbed import check_count
from learners.seeding import SeedLike, generator


def epsilon_greedy_loop(epsilon: float, *, epochs: int, plays: int, arms: int = 10,
                        seed: SeedLike = 0) -> np.ndarray:
    """% optimal action per play (T,) of ε-greedy (2.1.4)–(2.1.5), looping over epochs and plays."""
    check_count("epochs", epochs)
    check_count("plays", plays)
    rng = generator(seed)
    optimal = np.zeros(plays)
    for _ in range(epochs):
        qstar = rng.standard_normal(arms)
        tops = np.flatnonzero(qstar == qstar.max())
        best = tops[rng.integers(len(tops))]
        q = np.zeros(arms)
        k = np.zeros(arms)
        for t in range(plays):
            if rng.random() < epsilon:
                a = int(rng.integers(arms))
            else:
                ties = np.flatnonzero(q == q.max())
                a = int(ties[rng.integers(len(ties))]) if len(ties) > 1 else int(ties[0])
            r = qstar[a] + rng.standard_normal()
            k[a] += 1
            q[a] += (r - q[a]) / k[a]
            optimal[t] += a == best
    return 100.0 * optimal / epochs
