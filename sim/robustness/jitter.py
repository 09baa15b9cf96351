"""Jittered validation starts (``--jitter N``): N perturbed copies of each start, within its cell.

One number per setting overstates what it knows: a share of starts kept moves by a few starts with
a substep or a millimetre of margin. Each validation start (a point of a policy's grid, one value
per axis) gets N copies drawn uniformly within a quarter of its cell on either side, axis by axis
(x_k + u·w_k, u ~ U(−1/4, 1/4), w_k the width of the start's cell on axis k), so every copy stays
in its start's cell and the policy sees the start's state. The shares of copies are reported with
their 95 % Wilson interval (:func:`sim.report.wilson`). The race (:mod:`sim.race.jitter`) and the
caravan (:mod:`sim.caravan.jitter`) jitter their starts through :func:`jittered_points`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from learners.aggregation import Grid
from learners.seeding import generator

SPREAD = 0.25  # [cells] the largest offset of a copy from its start, on every axis


def cell_widths(grid: Grid, point: Sequence[float]) -> list[float]:
    """The width of ``point``'s cell on each axis (cells are [edge, next edge)); ValueError if open."""
    widths = []
    for axis, x in zip(grid.axes, point, strict=True):
        edges = np.asarray(axis.edges, dtype=float)
        i = min(max(int(np.searchsorted(edges, x, side="right")) - 1, 0), len(edges) - 2)
        w = float(edges[i + 1] - edges[i])
        if not math.isfinite(w):
            raise ValueError(f"{axis.name} = {x:g} is in an open cell: a start to jitter must be in a "
                             "closed one")
        widths.append(w)
    return widths


def jittered_points(grid: Grid, points: Sequence[Sequence[float]], copies: int,
                    seed: int) -> list[tuple[float, ...]]:
    """``copies`` perturbed copies of each of ``points`` (point by point), from one seeded generator.

    The generator is its own stream (``SeedSequence([seed, 27])``), so the midpoints' runs keep
    their draws.
    """
    rng = generator(np.random.SeedSequence([seed, 27]))
    out: list[tuple[float, ...]] = []
    for point in points:
        widths = cell_widths(grid, point)
        u = rng.uniform(-SPREAD, SPREAD, size=(len(widths), copies))
        out += [tuple(float(x + a * w) for x, a, w in zip(point, col, widths, strict=True)) for col in u.T]
    return out


def sizes_text(grid: Grid, points: Sequence[Sequence[float]], words: Sequence[tuple[str, str]]) -> str:
    """``d ± 0.025 m, v ± 0.1 m/s``: the largest offset of a copy on each axis (a quarter of its cell).

    A range where the starts' cells differ in width; ``words``: each axis's (name, unit text).
    """
    parts = []
    for k, (name, unit) in enumerate(words):
        half = [SPREAD * cell_widths(grid, p)[k] for p in points]
        lo, hi = f"{min(half):.3g}", f"{max(half):.3g}"
        size = lo if lo == hi else f"{lo}–{hi}"
        parts.append(f"{name} ± {size}{unit}")
    return ", ".join(parts)
