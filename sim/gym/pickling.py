"""What the envs pickle: their settings, with each aggregation grid as its axes (a Grid holds a closure).

:func:`packed` is the env's ``__getstate__`` body without its live parts (pymunk world, window,
``watch``); :func:`unpacked` restores the grids. The env rebuilds its world itself.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from learners.aggregation import Axis, Grid


@dataclass(frozen=True)
class GridState:
    """A :class:`~learners.aggregation.Grid` as its constructor's arguments."""

    axes: tuple[Axis, ...]
    outside: str

    def grid(self) -> Grid:
        """The grid again."""
        return Grid(self.axes, self.outside)  # type: ignore[arg-type]  # outside came from a Grid


def packed(state: dict[str, Any], live: Iterable[str]) -> dict[str, Any]:
    """``state`` without the ``live`` keys, grids as :class:`GridState`."""
    drop = set(live)
    return {k: GridState(v.axes, v.outside) if isinstance(v, Grid) else v
            for k, v in state.items() if k not in drop}


def unpacked(state: dict[str, Any]) -> dict[str, Any]:
    """``state`` with every :class:`GridState` a grid again."""
    return {k: v.grid() if isinstance(v, GridState) else v for k, v in state.items()}
