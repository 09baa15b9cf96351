"""What Steer's envs check of their callers: the action, the order of calls, reset's options.

- :func:`action_index`: an action of ``Discrete(n)`` is an integer in ``[0, n)`` (a Python
  ``int``, a numpy integer scalar or a 0-d integer array, what ``action_space.sample()``
  gives); a bool, a float, a string or an out-of-range integer is a one-line ``ValueError``.
- :class:`EpisodeOrder`: ``step()`` before the first ``reset()`` or after the episode
  ended (terminated or truncated) raises Gymnasium's :class:`gymnasium.error.ResetNeeded`,
  the error its ``OrderEnforcing`` wrapper raises for a step before reset.
- :func:`start_value`: a number of ``reset(options=...)`` is a finite real within its key's
  range; otherwise a one-line ``ValueError`` naming the key.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium.error import ResetNeeded


def shown(value: Any) -> str:
    """A short, control-character-free rendering of a caller's value for a message."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a value whose repr fails is still named by its type
        text = f"a {type(value).__name__}"
    text = text.encode("unicode_escape").decode("ascii") if not text.isprintable() else text
    return text if len(text) <= 40 else text[:39] + "…"


def action_index(action: Any, n: int) -> int:
    """``action`` as an index of ``Discrete(n)``; ValueError (one line) for anything else."""
    if type(action) is int or isinstance(action, np.integer):  # bool is not: type(True) is bool
        if 0 <= action < n:
            return int(action)
    elif isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iu":
        return action_index(action[()], n)
    raise ValueError(f"action must be an integer in [0, {n - 1}] (the action space Discrete({n})), "
                     f"got {shown(action)} ({type(action).__name__})")


class EpisodeOrder:
    """Whether ``step()`` may be called: only after ``reset()`` and before the episode ends."""

    def __init__(self) -> None:
        self.open = False  # no reset yet

    def started(self) -> None:
        """``reset()`` was called: steps may follow."""
        self.open = True

    def check(self) -> None:
        """Before a step: ResetNeeded unless an episode is under way."""
        if not self.open:
            raise ResetNeeded("step() called before reset() or after the episode ended (terminated or "
                              "truncated); call reset() first")

    def stepped(self, terminated: bool, truncated: bool) -> None:
        """After a step: an ended episode takes no more steps."""
        if terminated or truncated:
            self.open = False


def start_value(value: Any, key: str, low: float, high: float) -> float:
    """``reset(options=...)``'s ``key`` as a float in ``[low, high]``; ValueError (one line) otherwise."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"reset options: {key} must be a number, got {shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an int too big for a float is out of range
        number = math.inf
    if not math.isfinite(number) or not low <= number <= high:
        raise ValueError(f"reset options: {key} must be a finite number in [{low:g}, {high:g}], "
                         f"got {shown(value)}")
    return number
