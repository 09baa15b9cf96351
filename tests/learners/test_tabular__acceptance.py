"""Acceptance on a chain MDP with known answers: Q* by value iteration, d = dP^π exactly (3.2.1, 4.2)."""

import numpy as np
import pytest
from tabular_mdp import Chain, chain_grid, q_star, stationary

from learners.episodes import train
from learners.sarsa import SarsaAgent
from learners.selection import EpsilonGreedy, make_rule
from learners.state_convergence import ConvergenceSummary


def test_tabular__q_star_has_a_mixed_optimal_policy():
    q = q_star(Chain(n=7, left_reward=0.7, slip=0.0))
    # by hand: from x=1 going left earns 0.7 at once; going right earns 0.9^4 = 0.6561 later
    assert q[1, 0] == pytest.approx(0.7) and q[1, 1] == pytest.approx(0.9 ** 4)
    assert q[2, 0] == pytest.approx(0.63) and q[2, 1] == pytest.approx(0.9 ** 3)
    assert q[1:6].argmax(axis=1).tolist() == [0, 1, 1, 1, 1]


@pytest.mark.parametrize("seed", [0, 1])
def test_tabular__sarsa_egreedy_reaches_optimal_greedy_policy(seed):
    """SARSA(0), ε = 0.2, γ = 0.9, constant α = 0.1: the greedy policy of Q equals Q*'s in every state.

    (With the thesis's α = 1/n the averaged early bootstrap targets keep state 2 on the wrong
    action for most seeds within a few thousand episodes: the 1/n average never forgets them.)
    """
    env, grid = Chain(n=7, left_reward=0.7, slip=0.0), chain_grid(7)
    agent = SarsaAgent(grid.n_states, 2, rule=make_rule("egreedy", epsilon=0.2), alpha=0.1)
    rec = train(env, agent, grid, episodes=2000, max_steps=100, rng=np.random.default_rng(seed))
    want = q_star(env)[1:6].argmax(axis=1)
    assert agent.q[1:6].argmax(axis=1).tolist() == want.tolist()
    assert set(rec.outcomes) <= {"left", "right"}
    summary = ConvergenceSummary.of_agent(agent, rec.visits)
    assert summary.visited == 5 and 0.0 <= summary.p21_bar <= 1.0


class FixedEpsilonGreedy(EpsilonGreedy):
    """ε-greedy with respect to a fixed table, so the behaviour policy π is stationary."""

    def __init__(self, table, epsilon):
        super().__init__(epsilon)
        self.table = table

    def select(self, agent, state, rng):
        buf = self.uniforms.buffer(rng)
        if buf.pop() < self.epsilon:
            return int(buf.pop() * agent.n_actions)
        return int(np.argmax(self.table[state]))


def test_tabular__visit_distribution_approaches_stationary_distribution():
    env, grid = Chain(n=7, left_reward=0.7, slip=0.2), chain_grid(7)
    qs = q_star(env)
    eps = 0.3
    pi = np.full((7, 2), eps / 2)
    pi[np.arange(7), qs.argmax(axis=1)] += 1 - eps
    d = stationary(env, pi)
    assert d.sum() == pytest.approx(1.0) and np.allclose(d @ _restart_chain(env, pi), d)
    rng = np.random.default_rng(7)
    distances = []
    for episodes in (50, 4000):
        agent = SarsaAgent(grid.n_states, 2, rule=FixedEpsilonGreedy(qs, eps))
        rec = train(env, agent, grid, episodes=episodes, max_steps=500, rng=rng)
        distances.append(0.5 * np.abs(rec.visits / rec.visits.sum() - d).sum())
    assert distances[1] < 0.015 and distances[1] < distances[0]


def _restart_chain(env, pi):
    """P^π over all positions with terminations jumping to a uniform start (a check on ``stationary``)."""
    from tabular_mdp import model

    P, _ = model(env)
    T = np.einsum("sa,sat->st", pi, P)
    start = np.zeros(env.n)
    start[1:env.n - 1] = 1 / (env.n - 2)
    for s in range(1, env.n - 1):
        T[s] += (T[s, 0] + T[s, env.n - 1]) * start
        T[s, [0, env.n - 1]] = 0.0
    T[0] = T[env.n - 1] = start
    return T
