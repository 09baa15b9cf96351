"""Jittered race validation starts (``steer race validate|robustness --jitter N``).

Drawn by :mod:`sim.robustness.jitter`.

Each validation start (a cell's midpoint (D_i, V_j), 5.7) gets N copies drawn uniformly within a
quarter of its cell on either side, in d (the distance to the left kerb [m]) and in v (the
velocity away from it [m/s], i.e. the heading, v = V·sin θ), so every copy stays in its start's
cell and the policy sees the same state; the share of feasible copies finished is reported with
its 95 % Wilson interval (:func:`sim.report.wilson`).
"""

from __future__ import annotations

from learners.aggregation import Grid
from sim.robustness.jitter import SPREAD, jittered_points
from sim.robustness.jitter import sizes_text as _sizes

__all__ = ["SPREAD", "jittered_starts", "sizes_text"]


def jittered_starts(grid: Grid, starts: list[dict], copies: int, seed: int) -> list[dict]:
    """``copies`` perturbed copies of each of ``starts`` (start by start), from one seeded generator."""
    points = jittered_points(grid, [(st["d"], st["v"]) for st in starts], copies, seed)
    return [{"s": starts[k // copies]["s"], "d": d, "v": v} for k, (d, v) in enumerate(points)]


def sizes_text(grid: Grid) -> str:
    """``d ± 0.025 m, v ± 0.1 m/s (heading)``: the largest offsets of a copy (a quarter of a cell)."""
    middles = [(a, b) for a in grid.axis_midpoints(0) for b in grid.axis_midpoints(1)]
    return _sizes(grid, middles, [("d", " m"), ("v", " m/s (heading)")])
