"""Caravan tables speak game first (issue 15 item 4): one numbering of starts, keyed columns, φ on top."""

import numpy as np

from learners.aggregation import ActionSet
from learners.episodes import ValidationRun
from learners.policy import Policy
from sim.caravan import tables
from sim.caravan.experiment import grid_of, starts_of
from sim.caravan.outputs import run_label
from sim.caravan.pipeline import setup
from sim.snapshot import Pose, Snapshot


def _policy(exp) -> Policy:
    grid = grid_of(exp)
    q = np.zeros((grid.n_states, len(exp.actions)))
    q[:, 0] = np.arange(grid.n_states)  # a different best-action score per state
    return Policy(grid, ActionSet("Δφ", "°", tuple(float(a) for a in exp.actions)), q,
                  np.ones_like(q, dtype=np.int64), {"task": "caravan"})


def test_caravan_tables__starts_are_numbered_1_to_36_with_the_thesis_s0_beside():
    _, exp = setup("caravan_thesis")
    starts = starts_of(exp)
    assert len(starts) == 36 and [tables.start_name(k) for k in (0, 35)] == ["start 1", "start 36"]
    assert [s.thesis for s in starts] == list(range(7, 43))  # start N is s0 N + 6 on the thesis grid


def test_caravan_tables__table_4_3_3_has_plain_headers_a_key_and_seconds():
    rig, exp = setup("caravan_thesis")
    starts, policy = starts_of(exp), _policy(exp)
    snaps = [Snapshot(step=k, time=k * rig.dt, poses=(Pose(0, 0, 0),)) for k in range(19)]
    runs = [ValidationRun({}, 100, 0.0, "truncated", np.array([0.0, 0.0])) for _ in starts]
    runs[2] = ValidationRun({}, 18, -1.0, "jack-knife", np.array([1.0, 7.3]), snaps)
    text = tables.validation_markdown(starts, runs, policy, exp, {}, "Table 4.3.3")
    head = text.splitlines()[2]
    assert head.startswith("| start | thesis s0 | start φ [°] | start Ψ [°] | steps (t) | return (r) |")
    assert " ours " not in head and "| t |" not in head and "| s1 |" not in head
    assert "Columns — start: the start's number" in text and "return (r): the sum of rewards" in text
    row = next(line for line in text.splitlines() if line.startswith("| 3 | 9 |"))
    assert "| 18 steps (1.8 s) |" in row
    assert run_label(2, starts[2], runs[2]) == "start 3 (φ −1°, Ψ −5°): jack-knife (step 18, 1.8 s, Ψ +7.3°)"


def test_caravan_tables__grids_put_the_largest_phi_on_top_as_the_figures():
    _, exp = setup("caravan_thesis")
    policy = _policy(exp)
    visits = np.arange(48).reshape(6, 8)
    text = tables.visits_markdown(visits, policy, "Table 4.3.1")
    body = [line for line in text.splitlines() if line.startswith("| φ ∈")]
    assert body[0].startswith("| φ ∈ [6°, 15°)") and body[-1].startswith("| φ ∈ [-15°, -6°)")
    assert body[0].endswith("| 40 | 41 | 42 | 43 | 44 | 45 | 46 | 47 |")  # the last φ row of the array
    thesis = tables.thesis_beside(tables.THESIS_VISITS, policy, "thesis")
    first = next(line for line in thesis.splitlines() if line.startswith("| φ ∈"))
    assert first.endswith("| 1 | 11 | 14 | 247 | 308 | 485 | 156 | 0 |")  # the thesis's last row, on top
    assert tables.ROWS_NOTE in text
