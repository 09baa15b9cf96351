"""Thesis Tables 4.3.1–4.3.3 as Markdown, the thesis's own numbers, and why starts fail.

Numbering: our state index is row-major over (φ, Ψ); the thesis's s0 is Octave's column-major
``sub2ind([6, 8], i, j)`` (1-based), s0 = (j − 1)·6 + i. Both are printed in Table 4.3.3.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from learners.episodes import ValidationRun
from learners.policy import Policy
from sim.caravan.env import DIVERGED
from sim.caravan.experiment import Start
from sim.caravan.spec import ExperimentSpec
from sim.report import markdown_grid, table_lines

# Table 4.3.1: visit counts, φ rows (6) × Ψ columns (8); rows 3 and 4 are near copies in the thesis.
THESIS_VISITS = np.array([
    [0, 28, 10, 176, 87, 136, 108, 10],
    [0, 48, 64, 1472, 591, 366, 118, 2],
    [2, 24, 60, 3228, 227, 303, 108, 4],
    [0, 44, 81, 3223, 227, 303, 108, 4],
    [4, 10, 59, 1684, 193, 914, 245, 0],
    [1, 11, 14, 247, 308, 485, 156, 0]])
# Table 4.3.2: deterministic policy Δφ [°].
THESIS_POLICY = np.array([
    [-4, -1, -1, 4, 4, 4, 4, -4],
    [-4, -4, -4, 1, 4, 4, 4, -4],
    [-4, -4, -4, 1, 1, 4, 4, -4],
    [-4, -4, -4, -1, -1, 4, 4, -4],
    [-4, -4, -4, -4, -1, 1, 4, -4],
    [-4, -4, -4, -4, -4, -1, 4, -4]])
# Table 4.3.3: the thesis's failing starts, s0 → steps to jack-knife; 29 of 36 reach 100 steps.
THESIS_FAILS = {12: 3, 31: 18, 25: 15, 19: 15, 37: 3, 13: 15, 7: 21}
THESIS_SHARE = 29


def _labels(policy: Policy) -> tuple[list[str], list[str]]:
    rows = [policy.grid.axes[0].describe(i) for i in range(policy.grid.shape[0])]
    cols = [policy.grid.axes[1].describe(j).replace("Ψ ∈ ", "") for j in range(policy.grid.shape[1])]
    return rows, cols


def visits_markdown(table: np.ndarray, policy: Policy, title: str) -> str:
    """Table 4.3.1: visits per state (φ rows × Ψ columns)."""
    rows, cols = _labels(policy)
    cells = [[str(int(v)) for v in row] for row in table]
    note = ("\nDecisions taken in each state, plus the episodes that ended there by jack-knife (the open "
            f"Ψ columns); total {int(table.sum())}.\n")
    return markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ") + note


def thesis_beside(table: np.ndarray, policy: Policy, title: str, signed: bool = False) -> str:
    """The thesis's table in the same layout (its Ψ sign is the mirror of ours, see README)."""
    rows, cols = _labels(policy)
    if table.shape != policy.grid.shape:
        return ""
    cells = [[f"{v:+g}" if signed else str(int(v)) for v in row] for row in table]
    return "\n" + markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ")


def policy_grid(policy: Policy) -> np.ndarray:
    """Greedy Δφ per cell (lowest index on ties), φ rows × Ψ columns."""
    n_phi, n_psi = policy.grid.shape
    values = policy.actions.values
    return np.array([[values[policy.greedy(i * n_psi + j)] for j in range(n_psi)] for i in range(n_phi)])


def policy_markdown(policy: Policy, title: str) -> str:
    """Table 4.3.2: the deterministic policy; cells never visited are marked ``·``."""
    rows, cols = _labels(policy)
    grid = policy_grid(policy)
    seen = policy.counts.sum(axis=1).reshape(grid.shape) > 0
    cells = [[f"{v:+g}" + ("" if seen[i, j] else " ·") for j, v in enumerate(row)]
             for i, row in enumerate(grid)]
    note = "\n· never visited (tie: lowest index)\n"
    return markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ") + note


def distance(start: Start, exp: ExperimentSpec) -> float:
    """Unweighted Euclidean distance of the start from the learning start [°] (Table 4.3.3)."""
    return math.hypot(start.phi - exp.start_phi, start.psi - exp.start_psi)


def thesis_number(policy: Policy, obs: Sequence[float]) -> int:
    """The thesis's state number of an observation (column-major, 1-based)."""
    i, j = policy.grid.cell(policy.grid.index(obs))
    return j * policy.grid.shape[0] + i + 1


def validation_markdown(starts: Sequence[Start], runs: Sequence[ValidationRun], policy: Policy,
                        exp: ExperimentSpec, reasons: dict[int, str], title: str) -> str:
    """Table 4.3.3: one row per start, sorted by distance from the learning start."""
    head = ["s0", "ours", "t", "r", "i", "j", "φi [°]", "Ψj [°]", "s1", "final φ, Ψ [°]", "distance",
            "outcome"]
    order = sorted(range(len(starts)), key=lambda k: (distance(starts[k], exp), starts[k].thesis))
    rows = []
    for k in order:
        s, r = starts[k], runs[k]
        fin = r.final_obs
        fine = f"no jack-knife in {r.length} steps"
        outcome = reasons.get(k, r.outcome if r.outcome in ("jack-knife", DIVERGED) else fine)
        cells = [str(s.thesis), str(s.index), str(r.length), f"{r.reward:.1f}", str(s.i + 1), str(s.j + 1),
                 f"{s.phi:g}", f"{s.psi:g}", str(thesis_number(policy, fin.tolist())),
                 f"{fin[0]:+.1f}, {fin[1]:+.1f}", f"{distance(s, exp):.2f}", outcome]
        rows.append(cells)
    return "\n".join([f"### {title}", "", *table_lines(head, rows)]) + "\n"


def failure_reason(run: ValidationRun, hopeless: bool) -> str:
    """Why a start failed: the jack-knife (or divergence) step and state; whether any steering saves it."""
    phi, psi = run.final_obs
    if run.outcome == DIVERGED:
        return f"physics diverged at step {run.length} (φ {phi:+.1f}°, Ψ {psi:+.1f}°)"
    why = ("hopeless: the strongest correcting steering jack-knifes too" if hopeless
           else "recoverable: the strongest correcting steering turns Ψ back, so the policy is at fault")
    return f"jack-knife at step {run.length} (φ {phi:+.1f}°, Ψ {psi:+.1f}°); {why}"


def agreement(ours: np.ndarray, thesis: np.ndarray = THESIS_POLICY) -> tuple[int, int]:
    """Cells where our Δφ equals the thesis's, as printed and with Ψ mirrored (Ψ → −Ψ)."""
    return int(np.sum(ours == thesis)), int(np.sum(ours[:, ::-1] == thesis))


def thesis_symmetry_breaks(thesis: np.ndarray = THESIS_POLICY) -> int:
    """Pairs of Table 4.3.2 that break π(i, j) = −π(5 − i, 7 − j)."""
    flipped = -thesis[::-1, ::-1]
    return int(np.sum(thesis != flipped) // 2)
