"""Aggregation, SARSA(0) TD numbers, selection rules, policies (thesis 3.7, 4.2, 5.3, 5.6)."""

import hashlib
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tabular_mdp import replay_one_state

from learners.aggregation import ActionSet, Axis, Grid
from learners.errors import InputError
from learners.policy import Policy
from learners.sarsa import SarsaAgent, sarsa_error
from learners.selection import make_rule

INF = math.inf


def caravan_grid(outside="clip"):
    return Grid([Axis("φ", "°", (-INF, -2, 0, 2, INF)), Axis("Ψ", "°", (-3, 1, 3))], outside)


def test_tabular__grid_index_ravel_and_describe():
    g = caravan_grid()
    assert g.shape == (4, 2) and g.n_states == 8
    assert g.index(np.array([-1.0, 2.0])) == 1 * 2 + 1
    assert g.cell(3) == (1, 1)
    assert g.describe(3) == "φ ∈ [-2°, 0°), Ψ ∈ [1°, 3°)"
    assert g.describe(0) == "φ ∈ (-∞, -2°), Ψ ∈ [-3°, 1°)"
    for s in range(g.n_states):
        assert g.index(g.midpoint(s)) == s
    assert g.axis_midpoints(0) == [-3.0, -1.0, 1.0, 3.0]
    assert g.index([-2.0, 1.0]) == g.index([-1.5, 1.5])  # lower edges belong to the cell


def test_tabular__grid_outside_clip_or_report():
    clip, report = caravan_grid(), caravan_grid("report")
    assert clip.index([0.5, 99.0]) == clip.index([0.5, 2.9])
    assert clip.index([0.5, -99.0]) == clip.index([0.5, -3.0])
    assert clip.index([1e9, 3.0]) == clip.n_states - 1
    assert report.index([0.5, 3.0]) == -1 and report.index([0.5, -3.1]) == -1
    assert report.index([INF, 0.0]) == report.index([5.0, 0.0])
    assert report.index([math.nan, 0.0]) == -1


def test_tabular__grid_round_trip_and_bad_axes():
    g = caravan_grid("report")
    assert Grid.from_dict(g.to_dict()) == g
    with pytest.raises(InputError):
        Axis("x", "m", (0.0, 0.0, 1.0))
    with pytest.raises(InputError):
        Axis("x", "m", (0.0, INF, 5.0))


def test_tabular__action_labels():
    acts = ActionSet("Δφ", "°", (-4, -1, 1, 4))
    assert [acts.label(i) for i in range(4)] == ["-4°", "-1°", "+1°", "+4°"]
    assert ActionSet("Δα", "rad", (0.5,)).label(0) == "+0.5 rad"


def test_tabular__sarsa_error_hand_computed():
    # δ = r + γ Q(s', a') − Q(s, a) = 1 + 0.9·2 − 0.5 = 2.3
    assert sarsa_error([0.5, 0.0], 0, 1.0, 0.9, [0.0, 2.0], 1) == pytest.approx(2.3)
    assert sarsa_error([0.5, 0.0], 0, -1.0, 0.0, [0.0, 2.0], 1) == pytest.approx(-1.5)


def test_tabular__sarsa_update_hand_computed():
    ag = SarsaAgent(2, 2, rule=make_rule("greedy"), gamma=0.9)
    ag.set_q([[0.0, 0.0], [0.0, 2.0]])
    # first update, α = 1/1: Q(0,0) = 0 + 1·(0.5 + 0.9·2 − 0) = 2.3
    assert ag.update(0, 0, 0.5, 1, 1, False) == pytest.approx(2.3)
    assert ag.q[0, 0] == pytest.approx(2.3) and ag.n[0, 0] == 1
    # second, terminal, α = 1/2: δ = −1 − 2.3 = −3.3, Q = 2.3 − 1.65 = 0.65
    assert ag.update(0, 0, -1.0, 1, 1, True) == pytest.approx(-3.3)
    assert ag.q[0, 0] == pytest.approx(0.65)
    # Q is the mean of the TD targets 2.3 and −1; their sample variance is 5.445
    assert ag.targets.mean[0, 0] == pytest.approx(0.65)
    assert ag.targets.variance()[0, 0] == pytest.approx((2.3 - 0.65) ** 2 * 2)
    const = SarsaAgent(2, 2, rule=make_rule("greedy"), alpha=0.1)
    const.update(0, 1, 1.0, 1, 0, False)
    assert const.q[0, 1] == pytest.approx(0.1)
    assert const.q_row(0) == const.q[0].tolist()
    with pytest.raises(ValueError, match="read-only"):
        const.q[0, 0] = 1.0


def test_tabular__truncation_bootstraps_termination_does_not():
    a = SarsaAgent(2, 1, rule=make_rule("greedy"), alpha=1.0, gamma=0.5)
    a.set_q([[0.0], [4.0]])
    a.update(0, 0, 0.0, 1, 0, False)
    assert a.q[0, 0] == pytest.approx(2.0)
    a.update(0, 0, 0.0, 1, 0, True)
    assert a.q[0, 0] == pytest.approx(0.0)


def test_tabular__greedy_ties_uniform_and_egreedy_rate():
    ag = SarsaAgent(1, 4, rule=make_rule("greedy"))
    ag.set_q([[1.0, 3.0, 3.0, 0.0]])
    rng = np.random.default_rng(1)
    picks = np.bincount([ag.select_action(0, rng) for _ in range(4000)], minlength=4)
    assert picks[0] == picks[3] == 0 and abs(picks[1] - 2000) < 150
    eg = SarsaAgent(1, 4, rule=make_rule("egreedy", epsilon=0.2))
    eg.set_q([[0.0, 1.0, 0.0, 0.0]])
    picks = np.bincount([eg.select_action(0, rng) for _ in range(8000)], minlength=4)
    # P(best) = 1 − ε + ε/|A| = 0.85 (3.9.1), others ε/|A| = 0.05
    assert abs(picks[1] / 8000 - 0.85) < 0.02 and all(abs(p / 8000 - 0.05) < 0.015 for p in picks[[0, 2, 3]])


def test_tabular__ucb_tries_every_action_before_repeating():
    # one state that always returns to itself: each selection precedes the previous pair's update
    for seed in range(5):
        rng = np.random.default_rng(seed)
        ag = SarsaAgent(1, 5, rule=make_rule("ucb"))
        seen = replay_one_state(ag, rng, 4)
        assert sorted(seen) == [0, 1, 2, 3, 4]


def test_tabular__round_robin_in_front():
    rng = np.random.default_rng(0)
    ag = SarsaAgent(1, 3, rule=make_rule("egreedy", epsilon=0.0, rr=2))
    ag.set_q([[5.0, 0.0, 0.0]])
    seen = replay_one_state(ag, rng, 6)[:-1]  # the six actions learnt
    assert seen == [0, 1, 2, 0, 1, 2]
    assert ag.n[0].tolist() == [2, 2, 2]


def test_tabular__make_rule_errors():
    with pytest.raises(InputError, match="unknown name"):
        make_rule("softmax")
    with pytest.raises(InputError, match="epsilon"):
        make_rule("egreedy", epsilon=1.5)
    with pytest.raises(InputError, match="unknown parameter"):
        make_rule("ucb", epsilon=0.1)


def test_tabular__policy_ties_give_one_over_n():
    g = Grid([Axis("x", "m", (0, 1, 2))])
    acts = ActionSet("Δ", "°", (-4, -1, 1, 4))
    q = np.array([[1.0, 2.0, 2.0, 2.0], [0.0, 0.0, 0.0, 0.5]])
    pol = Policy(g, acts, q, np.ones((2, 4), dtype=int), {"seed": 1})
    assert pol.stochastic(0).tolist() == [0.0, 1 / 3, 1 / 3, 1 / 3]
    assert pol.stochastic(1).tolist() == [0.0, 0.0, 0.0, 1.0]
    assert pol.greedy(0) == 1 and pol.greedy(1) == 3
    assert pol.expected_action(0) == pytest.approx((-1 + 1 + 4) / 3)
    assert pol.act([0.5]) == -1.0 and pol.act([1.5]) == 4.0
    assert pol.act([0.5], expected=True) == pytest.approx(4 / 3)


def test_tabular__target_statistics_under_constant_alpha_and_q_init():
    ag = SarsaAgent(1, 2, rule=make_rule("greedy"), alpha=0.5, q_init=1.0, gamma=0.5)
    targets = []
    for r in (1.0, -1.0, 0.5):
        targets.append(r + 0.5 * ag.q[0, 1])
        ag.update(0, 0, r, 0, 1, False)
    assert ag.targets.mean[0, 0] == pytest.approx(np.mean(targets))
    assert ag.targets.variance()[0, 0] == pytest.approx(np.var(targets, ddof=1))
    assert ag.q[0, 0] != pytest.approx(np.mean(targets))  # constant α is not the mean
    assert ag.n[0].tolist() == [3, 0] and ag.targets.count is ag.n


def test_tabular__policy_provenance_hash():
    from learners.policy import provenance

    meta = provenance("oval", 7, "a = 1\n", rule="ucb")
    assert meta["scenario"] == "oval" and meta["seed"] == 7 and meta["rule"] == "ucb"
    assert meta["scenario_sha256"] == hashlib.sha256(b"a = 1\n").hexdigest()
    assert provenance("oval", 7, b"a = 1\n") == {k: meta[k] for k in ("scenario", "seed", "scenario_sha256")}


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(-50, 50), min_size=3, max_size=7, unique=True), st.booleans(), st.booleans(),
       st.lists(st.floats(-80, 80), min_size=2, max_size=2), st.sampled_from([1, 2, 3]))
def test_tabular__grid_index_matches_numpy(edges, open_lo, open_hi, point, n_axes):
    edges = sorted(edges)
    edges = ([-INF] if open_lo else []) + edges + ([INF] if open_hi else [])
    axes = [Axis(f"x{k}", "m", tuple(edges)) for k in range(n_axes)]
    values = (point * 2)[:n_axes]
    cells = len(edges) - 1
    raw = [int(np.searchsorted(edges, v, side="right")) - 1 for v in values]
    for outside in ("clip", "report"):
        g = Grid(axes, outside)
        inside = all(0 <= i < cells for i in raw)
        if outside == "report" and not inside:
            assert g.index(np.array(values)) == -1
            continue
        idx = np.ravel_multi_index([min(max(i, 0), cells - 1) for i in raw], g.shape)
        assert g.index(np.array(values)) == g.index(list(values)) == idx
        assert g.index(g.midpoint(idx)) == idx


def test_tabular__open_cell_midpoint_lies_inside_its_cell():
    # found by hypothesis: a neighbour narrower than -50's float spacing put the midpoint on the edge
    tight = Axis("x", "m", (-INF, -50.0, -49.99999999999999))
    assert tight.midpoints()[0] < -50.0
    halves = Axis("x", "m", (-INF, 0.0, INF))  # no finite neighbour: half-width 0
    lo, hi = halves.midpoints()
    assert lo < 0.0 <= hi
