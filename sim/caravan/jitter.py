"""Jittered caravan validation starts (``steer caravan validate|robustness --jitter N``).

Each of Table 4.3.3's starts (a closed cell's midpoint (φ_i, Ψ_j)) gets N copies drawn uniformly
within a quarter of its cell on either side, in φ (the steering angle [°]) and in Ψ (the hitch
angle, caravan heading − car heading [°]), so every copy stays in its start's cell; a copy keeps
its start's cell and numbers (``i``, ``j``, ``index``, ``thesis``). The share of feasible copies
kept from jack-knifing is reported with its 95 % Wilson interval (:func:`sim.report.wilson`). The
copies are drawn by :mod:`sim.robustness.jitter`, as the race's.
"""

from __future__ import annotations

from dataclasses import replace

from sim.caravan import experiment as X
from sim.caravan.spec import ExperimentSpec
from sim.robustness.jitter import jittered_points
from sim.robustness.jitter import sizes_text as _sizes


def jittered_starts(exp: ExperimentSpec, starts: list[X.Start], copies: int, seed: int) -> list[X.Start]:
    """``copies`` perturbed copies of each of ``starts`` (start by start), from one seeded generator."""
    points = jittered_points(X.grid_of(exp), [(s.phi, s.psi) for s in starts], copies, seed)
    return [replace(starts[k // copies], phi=phi, psi=psi) for k, (phi, psi) in enumerate(points)]


def sizes_text(exp: ExperimentSpec) -> str:
    """``φ ± 0.5–2.25°, Ψ ± 0.25–1°``: the largest offsets of a copy (a quarter of its start's cell)."""
    return _sizes(X.grid_of(exp), [(s.phi, s.psi) for s in X.starts_of(exp)], [("φ", "°"), ("Ψ", "°")])
