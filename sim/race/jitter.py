"""Jittered validation starts (``steer race validate --jitter N``): N perturbed copies of each start.

One number per setting overstates what it knows: a finish count moves by a few starts with a
substep or a millimetre of kerb margin. Each validation start (a cell's midpoint (D_i, V_j), 5.7)
gets N copies drawn uniformly within a quarter of its cell on either side, in d (the distance to
the left kerb [m]) and in v (the velocity away from it [m/s], i.e. the heading, v = V·sin θ), so
every copy stays in its start's cell and the policy sees the same state; the share of feasible
copies finished is reported with its 95 % Wilson interval (:func:`sim.report.wilson`).
"""

from __future__ import annotations

import numpy as np

from learners.aggregation import Grid
from learners.seeding import generator

SPREAD = 0.25  # [cells] the largest offset of a copy from its start, in d and in v


def jittered_starts(grid: Grid, starts: list[dict], copies: int, seed: int) -> list[dict]:
    """``copies`` perturbed copies of each of ``starts`` (start by start), from one seeded generator."""
    rng = generator(np.random.SeedSequence([seed, 27]))  # its own stream: the midpoints' runs unchanged
    d_width = np.diff(np.asarray(grid.axes[0].edges, dtype=float))
    v_width = np.diff(np.asarray(grid.axes[1].edges, dtype=float))
    out = []
    for st in starts:
        i = int(np.searchsorted(grid.axes[0].edges, st["d"], side="right")) - 1
        j = int(np.searchsorted(grid.axes[1].edges, st["v"], side="right")) - 1
        du, dv = rng.uniform(-SPREAD, SPREAD, size=(2, copies))
        out += [{"s": st["s"], "d": float(st["d"] + a * d_width[i]), "v": float(st["v"] + b * v_width[j])}
                for a, b in zip(du, dv, strict=True)]
    return out


def sizes_text(grid: Grid) -> str:
    """``d ± 0.025 m, v ± 0.1 m/s``: the largest offsets of a copy (a quarter of a cell)."""
    d = SPREAD * float(np.diff(grid.axes[0].edges)[0])
    v = SPREAD * float(np.diff(grid.axes[1].edges)[0])
    return f"d ± {d:.3g} m, v ± {v:.3g} m/s (heading)"
