"""Thesis tables of the racing car as plain data: 5.5.1, 5.5.2, 5.7.1, 5.7.2, 5.8.3 (ours and theirs)."""

from __future__ import annotations

import numpy as np

from learners.aggregation import Grid
from learners.policy import Policy
from learners.state_convergence import ConvergenceSummary
from sim.race.handcrafted import reference_actions
from sim.report import markdown_grid, md_text, table_lines

# Table 5.5.1 (rows D = 0.15 … 2.85 of d ∈ [0, 3], columns V = −5 … 5 of v ∈ [−6, 6], Δα* = 9)
THESIS_5_5_1 = (
    (-7.8, -6.2, -4.8, -3.3, -1.8, -0.2), (-6.8, -5.2, -3.8, -2.2, -0.8, 0.8),
    (-5.8, -4.2, -2.8, -1.3, 0.2, 1.7), (-4.8, -3.3, -1.8, -0.3, 1.2, 2.7),
    (-3.8, -2.2, -0.8, 0.7, 2.2, 3.8), (-2.8, -1.3, 0.2, 1.7, 3.2, 4.7),
    (-1.8, -0.3, 1.2, 2.7, 4.2, 5.8), (-0.8, 0.8, 2.2, 3.8, 5.2, 6.8), (0.2, 1.7, 3.2, 4.7, 6.2, 7.7))

# Table 5.7.1: P21 per state, rows V = 0.8 (top) … −0.8, columns D = 0.05 … 0.45
THESIS_5_7_1 = {
    "egreedy": ((0.000, 0.000, 1.000, 0.963, 0.996), (0.836, 1.000, 1.000, 0.999, 0.867),
                (0.997, 0.596, 0.999, 1.000, 1.000), (0.933, 1.000, 1.000, 1.000, 1.000),
                (0.793, 0.986, 0.992, 1.000, 0.000)),
    "ucb": ((0.593, 0.813, 1.000, 0.999, 0.996), (0.792, 0.683, 0.927, 1.000, 0.999),
            (0.723, 0.806, 0.999, 0.969, 0.999), (0.955, 1.000, 1.000, 0.640, 1.000),
            (0.908, 0.894, 0.999, 1.000, 0.995)),
}
THESIS_CONVERGED = {"egreedy": 17, "ucb": 15}
THESIS_DIFFERING = {"egreedy": 4, "ucb": 6}  # Table 5.7.2 cells marked R
THESIS_5_8_3 = {"egreedy": {"share_above": 0.68, "p21_bar": 0.82416, "episodes": 200, "mean_p21": 0.83864},
                "ucb": {"share_above": 0.60, "p21_bar": 0.93, "episodes": 300, "mean_p21": 0.90792}}
THESIS_STEPS = {"egreedy": 9035, "ucb": 6309}  # learning steps over the episodes (5.7)
THESIS_RARE_PAIRS = {"egreedy": 0.15, "ucb": 0.04}  # share of (s, a) pairs with fewer than 6 visits (5.7)
THESIS_MEAN_LENGTH = {"egreedy": "over 70", "ucb": "59.4 (also: over 70)"}  # validation, Figs 5.7.3–5.7.4
THESIS_PLATEAU = {"egreedy": 55, "ucb": 150}  # episode where trajectory length plateaus (Fig. 5.7.2)


def labels(values: list[float], unit: str = "") -> list[str]:
    """Axis labels ``0.05``, ``-0.8``."""
    return [f"{v:.2f}".rstrip("0").rstrip(".") if abs(v) < 1e9 else str(v) for v in values]


def by_v_rows(grid: Grid, per_state: np.ndarray, descending: bool) -> np.ndarray:
    """A per-state array as (V rows, D columns), V descending (Table 5.7.1) or ascending (5.7.2)."""
    table = np.asarray(per_state).reshape(grid.shape).T  # (nv, nd)
    return table[::-1] if descending else table


GRID_KEY = ("Rows: V, the speed away from the left kerb v [m/s] at the cell's midpoint, the largest on top "
            "(as every table and figure); columns: D, the distance to the left kerb d [m] at the cell's "
            "midpoint.")


def p21_markdown(grid: Grid, p21: np.ndarray, title: str) -> str:
    """Table 5.7.1 layout: P21 per state, rows V (top 0.8), columns D, and a key."""
    rows = by_v_rows(grid, p21, descending=True)
    v = labels(grid.axis_midpoints(1))[::-1]
    return markdown_grid(title, [f"V = {x}" for x in v], [f"D = {x}" for x in labels(grid.axis_midpoints(0))],
                         [[f"{x:.3f}" for x in row] for row in rows]) + (
        "\nEach cell: P21, how sure the learner is that its best action in that state is the best (0.5 a "
        f"coin toss, 1 certain; see the glossary). {GRID_KEY}\n")


def learnt_cells(policy: Policy) -> tuple[list[list[str]], int]:
    """Table 5.7.2 cells (rows V ascending, columns D): expected nudge, ``R`` where it is not Table 5.5.2's.

    Returns the label grid and the number of cells that differ from the reference policy.
    """
    grid, values = policy.grid, policy.actions.values
    ref = reference_actions(values)  # (nd, nv)
    cells = [["" for _ in range(grid.shape[0])] for _ in range(grid.shape[1])]
    differ = 0
    for state in range(grid.n_states):
        di, vj = grid.cell(state)
        nudge = policy.expected_action(state)
        mark = "R" if abs(nudge - values[ref[di, vj]]) > 1e-9 else ""
        differ += bool(mark)
        cells[vj][di] = f"{nudge:+.0f}{mark}" if abs(nudge) > 0.5 else f"0{mark}"
    return cells, differ


def policy_markdown(policy: Policy, title: str) -> tuple[str, int]:
    """Table 5.7.2 as Markdown (rows V descending, as Table 5.7.1) and the number of R cells."""
    cells, differ = learnt_cells(policy)
    grid = policy.grid
    text = markdown_grid(title, [f"V = {x}" for x in labels(grid.axis_midpoints(1))][::-1],
                         [f"D = {x}" for x in labels(grid.axis_midpoints(0))], cells[::-1])
    return text + (f"\nEach cell: the heading nudge [°] the policy takes in that state (expected over tied "
                   f"actions). {differ} cells differ from the reference policy of Table 5.5.2 (marked R). "
                   f"{GRID_KEY}\n"), differ


def summary_markdown(rows: list[tuple[str, ConvergenceSummary, int]], title: str) -> str:
    """Table 5.8.3: proportion over 0.95, P̄21, episodes, Σ P21 / S per run, thesis rows beside."""
    head = ["selection rule", "source", "share of states with P21 > 0.95", "P̄21 (5.8.3)", "episodes",
            "mean P21 (Σ P21 / S)"]
    cells = []
    for rule, summary, episodes in rows:
        th = THESIS_5_8_3.get(rule)
        if th:
            cells.append([rule, "thesis", f"{th['share_above']:.2f}", f"{th['p21_bar']:.5f}",
                          f"{th['episodes']}", f"{th['mean_p21']:.5f}"])
        cells.append([rule, "ours", f"{summary.share_above:.2f}", f"{summary.p21_bar:.5f}", f"{episodes}",
                      f"{summary.mean_p21:.5f}"])
    key = ("Columns — source: the thesis's run or ours; share of states with P21 > 0.95: the states "
           "counted as converged; P̄21: the chance the next action taken is the right one (P21 weighted "
           "by how often each state is visited, 5.8.3); episodes: learning episodes; mean P21: the "
           "unweighted mean over the S states. See the glossary.")
    return "\n".join([f"### {md_text(title)}", "", *table_lines(head, cells), "", key]) + "\n"


def plateau_episode(lengths: np.ndarray, window: int = 10, level: float = 0.9) -> int | None:
    """Where trajectory length plateaus (Fig. 5.7.2); None if it never does.

    The first episode (1-based) where the moving mean of ``window`` lengths reaches ``level`` ×
    the mean of the last quarter of episodes.
    """
    y = np.asarray(lengths, dtype=float)
    if y.size < 2 * window:
        return None
    final = y[-max(window, y.size // 4):].mean()
    moving = np.convolve(y, np.ones(window) / window, mode="valid")
    hits = np.nonzero(moving >= level * final)[0]
    return int(hits[0]) + window if hits.size else None
