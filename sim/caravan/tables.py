"""Thesis Tables 4.3.1–4.3.3 as Markdown, the thesis's own numbers, and why starts fail.

Numbering: a start is "start N", N = 1 … 36 in the order of :func:`sim.caravan.experiment.starts_of`
(Ψ outer, φ inner: the thesis's order), the one number the tables, reports, films and pages use;
the thesis's s0 is Octave's column-major ``sub2ind([6, 8], i, j)`` (1-based), s0 = (j − 1)·6 + i
(= N + 6 on the thesis grid), printed beside it in Table 4.3.3.

Orientation: every grid is printed with the larger φ on top (rows φ descending), as the figures
and the run page show it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from learners.episodes import ValidationRun
from learners.policy import Policy
from sim.caravan.env import DIVERGED
from sim.caravan.experiment import FAILURES, Start
from sim.caravan.spec import ExperimentSpec
from sim.report import markdown_grid, md_text, run_dt, steps_text, table_lines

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


START = "start"  # a start's name in every table, report and film: "start 29"
ROWS_NOTE = ("Rows: steering angle φ, the largest on top; columns: hitch angle Ψ (the outer two: beyond "
             "the jack-knife limit).")


def start_name(k: int) -> str:
    """``"start 29"``: the name of the ``k``-th start (from 0) of :func:`sim.caravan.experiment.starts_of`."""
    return f"{START} {k + 1}"


def top_down(table: np.ndarray) -> np.ndarray:
    """A (φ, Ψ) grid with the largest φ in the first row (rows as printed)."""
    return np.asarray(table)[::-1]


def grid_labels(policy: Policy) -> tuple[list[str], list[str]]:
    """(row labels, φ from the largest down; column labels, Ψ ascending) of every caravan grid."""
    rows = [policy.grid.axes[0].describe(i) for i in range(policy.grid.shape[0])][::-1]
    cols = [policy.grid.axes[1].describe(j).replace("Ψ ∈ ", "") for j in range(policy.grid.shape[1])]
    return rows, cols


def visits_markdown(table: np.ndarray, policy: Policy, title: str) -> str:
    """Table 4.3.1: visits per state (φ rows, largest on top × Ψ columns)."""
    rows, cols = grid_labels(policy)
    cells = [[str(int(v)) for v in row] for row in top_down(table)]
    note = ("\nDecisions taken in each state, plus the episodes that ended there by jack-knife (the open "
            f"Ψ columns); total {int(table.sum())}. {ROWS_NOTE}\n")
    return markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ") + note


def thesis_beside(table: np.ndarray, policy: Policy, title: str, signed: bool = False) -> str:
    """The thesis's table in the same layout (its Ψ sign is the mirror of ours, see README)."""
    rows, cols = grid_labels(policy)
    if table.shape != policy.grid.shape:
        return ""
    cells = [[f"{v:+g}" if signed else str(int(v)) for v in row] for row in top_down(table)]
    return "\n" + markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ")


def policy_grid(policy: Policy) -> np.ndarray:
    """Greedy Δφ per cell (lowest index on ties), φ rows × Ψ columns."""
    n_phi, n_psi = policy.grid.shape
    values = policy.actions.values
    return np.array([[values[policy.greedy(i * n_psi + j)] for j in range(n_psi)] for i in range(n_phi)])


def policy_markdown(policy: Policy, title: str) -> str:
    """Table 4.3.2: the deterministic policy; cells never visited are marked ``·``."""
    rows, cols = grid_labels(policy)
    grid = top_down(policy_grid(policy))
    seen = top_down(policy.counts.sum(axis=1).reshape(policy.grid.shape) > 0)
    cells = [[f"{v:+g}" + ("" if seen[i, j] else " ·") for j, v in enumerate(row)]
             for i, row in enumerate(grid)]
    note = ("\nEach cell: the steering nudge Δφ [°] the policy takes in that state (its best-scored action). "
            f"· never visited (tie: lowest index). {ROWS_NOTE}\n")
    return markdown_grid(title, rows, cols, cells, corner="φ \\ Ψ") + note


def distance(start: Start, exp: ExperimentSpec) -> float:
    """Unweighted Euclidean distance of the start from the learning start [°] (Table 4.3.3)."""
    return math.hypot(start.phi - exp.start_phi, start.psi - exp.start_psi)


def thesis_number(policy: Policy, obs: Sequence[float]) -> int:
    """The thesis's state number of an observation (column-major, 1-based)."""
    i, j = policy.grid.cell(policy.grid.index(obs))
    return j * policy.grid.shape[0] + i + 1


COLUMNS_4_3_3 = (
    "start: the start's number, as in the films, the summary and the page; thesis s0: the thesis's number "
    "for it (column-major over the 6 × 8 cells); start φ, Ψ: the steering and hitch angles it starts from; "
    "steps (t): decision steps driven before a jack-knife or the end (Δt each, time in brackets); "
    "return (r): the sum of rewards (−1 at a jack-knife, else 0); φ cell (i), Ψ cell (j): the start's cell, "
    "counted from 1; end state (s1): the thesis's number of the state it ended in; final φ, Ψ: the angles "
    "at the end; distance: √(Δφ² + ΔΨ²) [°] from the learning start; outcome: how the run ended.")


def validation_markdown(starts: Sequence[Start], runs: Sequence[ValidationRun], policy: Policy,
                        exp: ExperimentSpec, reasons: dict[int, str], title: str) -> str:
    """Table 4.3.3: one row per start, sorted by distance from the learning start, a key to the columns."""
    head = ["start", "thesis s0", "start φ [°]", "start Ψ [°]", "steps (t)", "return (r)", "φ cell (i)",
            "Ψ cell (j)", "end state (s1)", "final φ, Ψ [°]", "distance [°]", "outcome"]
    order = sorted(range(len(starts)), key=lambda k: (distance(starts[k], exp), starts[k].thesis))
    rows = []
    for k in order:
        s, r = starts[k], runs[k]
        fin, dt = r.final_obs, run_dt(r)
        fine = f"no jack-knife in {steps_text(r.length, dt)}"
        outcome = reasons.get(k, r.outcome if r.outcome in FAILURES else fine)
        cells = [str(k + 1), str(s.thesis), f"{s.phi:g}", f"{s.psi:g}", steps_text(r.length, dt),
                 f"{r.reward:.1f}", str(s.i + 1), str(s.j + 1), str(thesis_number(policy, fin.tolist())),
                 f"{fin[0]:+.1f}, {fin[1]:+.1f}", f"{distance(s, exp):.2f}", outcome]
        rows.append(cells)
    origin = f"the learning start ({exp.start_phi:g}°, {exp.start_psi:g}°)"
    key = "Columns — " + COLUMNS_4_3_3.replace("the learning start", origin)
    return "\n".join([f"### {md_text(title)}", "", *table_lines(head, rows), "", key]) + "\n"


def failure_reason(run: ValidationRun, hopeless: bool, dt: float | None = None) -> str:
    """Why a start failed: the jack-knife (or divergence) step, time, state; whether steering saves it.

    The time [s] is ``dt`` per step, else read from the run's snapshots.
    """
    phi, psi = run.final_obs
    dt = dt or run_dt(run)
    when = f"step {run.length}" + (f" ({run.length * dt:.1f} s)" if dt else "")
    if run.outcome == DIVERGED:
        return f"physics diverged at {when}, φ {phi:+.1f}°, Ψ {psi:+.1f}°"
    why = ("hopeless: the strongest correcting steering jack-knifes too" if hopeless
           else "recoverable: the strongest correcting steering turns Ψ back, so the policy is at fault")
    return f"jack-knife at {when}, φ {phi:+.1f}°, Ψ {psi:+.1f}°; {why}"


def agreement(ours: np.ndarray, thesis: np.ndarray = THESIS_POLICY) -> tuple[int, int]:
    """Cells where our Δφ equals the thesis's, as printed and with Ψ mirrored (Ψ → −Ψ)."""
    return int(np.sum(ours == thesis)), int(np.sum(ours[:, ::-1] == thesis))


def thesis_symmetry_breaks(thesis: np.ndarray = THESIS_POLICY) -> int:
    """Pairs of Table 4.3.2 that break π(i, j) = −π(5 − i, 7 − j)."""
    flipped = -thesis[::-1, ::-1]
    return int(np.sum(thesis != flipped) // 2)
