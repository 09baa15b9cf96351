"""Hand-crafted kerb-avoiding policies (thesis 5.5): the linear policy (5.5.1) and Table 5.5.2."""

from __future__ import annotations

import numpy as np

from learners.aggregation import Axis, Grid

REFERENCE_SIGNS = (  # Table 5.5.2: rows D = 0.05 … 0.45, columns V = −0.8 … 0.8; sign of the nudge
    (-1, -1, -1, 1, 1),
    (-1, -1, 0, 1, 1),
    (-1, -1, 0, 1, 1),
    (-1, -1, 0, 1, 1),
    (-1, -1, 1, 1, 1),
)


def race_grid(width: float, speed: float, nd: int = 5, nv: int = 5) -> Grid:
    """The thesis's equispaced aggregation of d ∈ [0, W] and v ∈ [−V, V] (5.3); outside clips."""
    return Grid([Axis("d", "m", tuple(np.linspace(0.0, width, nd + 1).tolist())),
                 Axis("v", "m/s", tuple(np.linspace(-speed, speed, nv + 1).tolist()))])


def linear_nudge(d_mid: float, v_mid: float, *, width: float, speed: float, max_nudge: float) -> float:
    """Δα^π(D_i, V_i) = Δα*·(−0.5 + V_i/(2V) + D_i/W) [°], thesis (5.5.1)."""
    return max_nudge * (-0.5 + v_mid / (2 * speed) + d_mid / width)


def linear_table(grid: Grid, *, max_nudge: float) -> np.ndarray:
    """(5.5.1) at every cell midpoint of ``grid`` (rows d, columns v) [°] (Table 5.5.1's layout)."""
    d_axis, v_axis = grid.axes
    width, speed = d_axis.edges[-1] - d_axis.edges[0], v_axis.edges[-1]
    return np.array([[linear_nudge(d, v, width=width, speed=speed, max_nudge=max_nudge)
                      for v in grid.axis_midpoints(1)] for d in grid.axis_midpoints(0)])


def reference_actions(actions: tuple[float, ...]) -> np.ndarray:
    """Table 5.5.2 as action indices (Nd × Nv) into ``actions`` (the most negative, 0, the most positive)."""
    lo, hi = int(np.argmin(actions)), int(np.argmax(actions))
    zero = int(np.argmin(np.abs(np.asarray(actions))))
    pick = {-1: lo, 0: zero, 1: hi}
    return np.array([[pick[s] for s in row] for row in REFERENCE_SIGNS], dtype=np.int64)


class TablePolicy:
    """A deterministic policy over a grid: observation → action index from an (Nd, Nv) table."""

    def __init__(self, grid: Grid, table: np.ndarray) -> None:
        self.grid = grid
        self.flat = np.asarray(table, dtype=np.int64).reshape(-1).tolist()

    def __call__(self, obs: np.ndarray) -> int:
        """Action index for a raw (d, v) observation."""
        return self.flat[self.grid.index(obs)]


def linear_policy(grid: Grid, *, max_nudge: float) -> tuple[TablePolicy, tuple[float, ...]]:
    """(5.5.1) on ``grid`` as a table policy and the nudge values [°] it uses (its action set)."""
    table = np.round(linear_table(grid, max_nudge=max_nudge), 9)
    values = tuple(sorted(set(table.reshape(-1).tolist())))
    index = np.vectorize(values.index)(table)
    return TablePolicy(grid, index), values
