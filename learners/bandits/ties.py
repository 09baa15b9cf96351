"""Column-wise argmax with random tie-breaks and categorical sampling, over epochs in lockstep.

Arrays are laid out (A, X): one row per arm, one column per epoch. Reductions over arms are
then row operations, and the two column scans the rules need (a cumulative sum and the index of
the first hit) are small exact float matrix products, which numpy does far faster than
``cumsum(axis=0)`` or ``argmax(axis=0)`` on this layout.
"""

from __future__ import annotations

from functools import cache

import numpy as np

MANY_ARMS = 64  # above this, column scans use cumsum (O(A·X)) instead of the O(A²·X) product


@cache
def _weights(arms: int) -> tuple[np.ndarray | None, np.ndarray, np.ndarray]:
    """(lower-triangular ones, arm indices, ones) for ``arms`` arms, float32 (exact below 2^24)."""
    tril = np.tril(np.ones((arms, arms), dtype=np.float32)) if arms <= MANY_ARMS else None
    return tril, np.arange(arms, dtype=np.float32), np.ones(arms, dtype=np.float32)


@cache
def _tril64(arms: int) -> np.ndarray:
    """Lower-triangular ones in float64, for cumulative sums of probabilities."""
    return np.tril(np.ones((arms, arms)))


def argmax_random_ties(values: np.ndarray, u: np.ndarray, top: np.ndarray | None = None) -> np.ndarray:
    """Integer form of :func:`argmax_float`: (X,) arm indices (``np.intp``)."""
    return argmax_float(values, u, top).astype(np.intp)


def argmax_float(values: np.ndarray, u: np.ndarray, top: np.ndarray | None = None) -> np.ndarray:
    """Arg max with random tie-breaks (thesis 2.1, maxWithRandomTieBreaks), column by column.

    Args:
        values: (A, X) values; ties are exact equality (``+inf`` ties with ``+inf``).
        u: (X,) uniform deviates in [0, 1), one per column, used only where a column ties.
        top: the column maxima of ``values`` if the caller has them already.

    Returns:
        (X,) arm indices as float32 (exact): in each column one of the maximal entries,
        uniformly at random.
    """
    arms, epochs = values.shape
    tril, index, ones = _weights(arms)
    if top is None:
        top = np.maximum.reduce(values, axis=0)
    mask = values == top
    if np.count_nonzero(mask) == epochs:  # no column ties: the index of its single maximum
        return index @ mask.astype(np.float32)
    m = mask.astype(np.float32)
    hits = tril @ m if arms <= MANY_ARMS else np.cumsum(m, axis=0)  # running count of maxima
    n = hits[-1]
    k = np.minimum(np.floor(u * n), n - 1)  # pick the (k+1)-th maximum, k ~ U{0..n-1}
    return ones @ (hits <= k).astype(np.float32)


def sample_columns(weights: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Draw one arm per column with probability proportional to ``weights`` (thesis (2.3.4)).

    Args:
        weights: (A, X) non-negative weights, each column with a positive sum.
        u: (X,) uniform deviates in [0, 1).

    Returns:
        (X,) arm indices, ``P[a == j] = weights[j] / weights.sum(0)``.
    """
    arms = weights.shape[0]
    _, _, ones = _weights(arms)
    cum = _tril64(arms) @ weights if arms <= MANY_ARMS else np.cumsum(weights, axis=0)
    below = cum <= u * cum[-1]
    return np.minimum((ones @ below.astype(np.float32)).astype(np.intp), arms - 1)
