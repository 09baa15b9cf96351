"""Per-state P21 (5.6), d(s) (3.2.1), P̄21 (5.8.3), the stop rule, UCB's bound, η-UCB per state."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import norm
from tabular_mdp import Chain, chain_grid, replay_one_state

from learners.convergence.eta_ucb import gradient_choice
from learners.episodes import train
from learners.sarsa import SarsaAgent
from learners.selection import argmax_random, greedy_action, make_rule
from learners.state_convergence import (
    ConvergenceSummary,
    aggregate_p21,
    p21_per_state,
    visit_distribution,
)


def _agent_with_targets(targets):
    """An agent whose (s, a) pairs received the given TD targets (γ = 0, terminal updates: target = r)."""
    n_states, n_actions = len(targets), len(targets[0])
    agent = SarsaAgent(n_states, n_actions, rule=make_rule("greedy"), gamma=0.0)
    for s, row in enumerate(targets):
        for a, values in enumerate(row):
            for r in values:
                agent.update(s, a, r, 0, 0, True)
    return agent


def test_tabular__p21_per_state_hand_computed():
    agent = _agent_with_targets([
        [[1.0, 3.0], [0.0, 1.0, 2.0]],   # Q = 2, 1; s² = 2, 1; s²_μ = 1, 1/3
        [[5.0], [1.0, 2.0]],             # the top action has one sample: no estimate → 0
        [[], []],                        # unvisited → 0
    ])
    p = p21_per_state(agent)
    assert p[0] == pytest.approx(norm.cdf((2 - 1) / math.sqrt(1 + 1 / 3)))
    assert p[1] == 0.0 and p[2] == 0.0


def test_tabular__aggregate_p21_and_summary():
    p = np.array([0.99, 0.5, 0.96, 0.0])
    d = visit_distribution(np.array([[3, 1], [2, 2], [0, 2], [0, 0]]))
    assert d.tolist() == [0.4, 0.4, 0.2, 0.0]
    assert aggregate_p21(p, d) == pytest.approx(0.4 * 0.99 + 0.4 * 0.5 + 0.2 * 0.96)
    s = ConvergenceSummary.of(p, d)
    assert (s.converged, s.visited, s.n_states) == (2, 3, 4)
    assert s.share_above == 0.5 and s.mean_p21 == pytest.approx(2.45 / 4)
    assert visit_distribution(np.zeros(3)).tolist() == [0.0, 0.0, 0.0]


def test_tabular__stop_rule_stops_once_p21_bar_reached():
    env, grid = Chain(n=5, left_reward=0.1, slip=0.0), chain_grid(5)
    agent = SarsaAgent(grid.n_states, 2, rule=make_rule("ucb", rr=2))
    rec = train(env, agent, grid, episodes=3000, max_steps=50, rng=np.random.default_rng(0), stop_p21=0.9)
    assert rec.stopped_at is not None and rec.episodes == rec.stopped_at + 1 < 3000
    assert rec.p21_bar[-1] >= 0.9 and np.all(rec.p21_bar[:-1] < 0.9)
    full = aggregate_p21(p21_per_state(agent), visit_distribution(rec.visits))
    assert full == pytest.approx(rec.p21_bar[-1])


def test_tabular__ucb_bound_of_the_listing():
    agent = _agent_with_targets([[[1.0, 1.0], [0.5], []]])
    rule = make_rule("ucb")
    scores = rule.scores(agent, 0)
    u = agent.updates
    assert scores[0] == pytest.approx(1.0 + math.sqrt(2 * math.log(u + 1) / 2))
    assert scores[1] == pytest.approx(0.5 + math.sqrt(2 * math.log(u + 1) / 1))
    assert scores[2] == math.inf
    per_state = make_rule("ucb", clock="state").scores(agent, 0)
    assert per_state[1] == pytest.approx(0.5 + math.sqrt(2 * math.log(3 + 1)))


def test_tabular__eta_ucb_uses_the_gradient_rule_every_eta_visits():
    targets = [[[0.0, 2.0, 1.0, 3.0], [0.0, 1.9, 1.2, 0.9, 1.1, 1.0, 0.8, 1.1]]]
    agent = _agent_with_targets(targets)  # 12 visits, 12 % 4 == 0 → gradient step
    rule = make_rule("eta-ucb", eta=4)
    var = agent.targets.variance()[0]
    want = gradient_choice(1.5, var[0], 4, agent.q[0, 1], var[1], 8)
    picked = rule.select(agent, 0, np.random.default_rng(0))
    assert picked == (0 if want == 0 else 1)
    agent.update(0, 1, 1.0, 0, 0, True)  # 13 visits: plain UCB
    assert rule.select(agent, 0, np.random.default_rng(0)) == int(np.argmax(rule.scores(agent, 0)))
    fresh = SarsaAgent(1, 3, rule=make_rule("eta-ucb"))
    rng = np.random.default_rng(1)
    seen = replay_one_state(fresh, rng, 3)[:-1]  # the three actions learnt
    assert sorted(seen) == [0, 1, 2]  # unplayed actions first, as UCB


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 3), st.sampled_from([-1.0, 0.0, 0.5, 1.0]),
                          st.booleans()), min_size=1, max_size=60))
def test_tabular__cached_greedy_matches_a_fresh_argmax(updates):
    agent = SarsaAgent(3, 4, rule=make_rule("greedy"), alpha=0.5)
    buf = [0.999] * 500
    for s, a, r, term in updates:
        agent.update(s, a, r, (s + 1) % 3, (a + 1) % 4, term)
        for state in range(3):
            row = agent.q[state].tolist()
            choice = greedy_action(agent, state, buf)
            assert row[choice] == max(row)
            if row.count(max(row)) == 1:
                assert choice == row.index(max(row))


def test_tabular__argmax_random_covers_every_tie():
    row = [1.0, 3.0, 0.0, 3.0, 3.0]
    picks = {argmax_random(row, [u]) for u in (0.0, 0.34, 0.67, 0.99)}
    assert picks == {1, 3, 4}
