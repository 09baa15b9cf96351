"""Hand-worked cases for each bandit selection rule (thesis 2.1–2.7)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from learners.bandits import (
    UCB,
    ConstantAlpha,
    EpsilonGreedy,
    Greedy,
    Pursuit,
    ReinforcementComparison,
    RoundRobin,
    Softmax,
)
from learners.bandits.catalog import make_rule, parse_rules
from learners.bandits.softmax import gibbs_probabilities
from learners.bandits.ties import argmax_random_ties, sample_columns
from learners.errors import InputError


def flat(actions, epochs):
    return np.asarray(actions) * epochs + np.arange(epochs)


def test_bandit__argmax_unique_and_ties():
    values = np.array([[0.0, 1.0, np.inf], [2.0, 1.0, np.inf], [1.0, 0.0, 3.0]])
    # column 0: unique max at arm 1; column 1: arms 0 and 1 tie; column 2: arms 0 and 1 tie at +inf
    assert list(argmax_random_ties(values, np.array([0.0, 0.0, 0.0]))) == [1, 0, 0]
    assert list(argmax_random_ties(values, np.array([0.99, 0.99, 0.99]))) == [1, 1, 1]


def test_bandit__ties_are_uniform():
    values = np.zeros((4, 4000))
    values[2] = -1.0  # arms 0, 1, 3 tie at 0
    picks = argmax_random_ties(values, np.random.default_rng(3).random(4000))
    counts = np.bincount(picks, minlength=4)
    assert counts[2] == 0
    assert all(abs(c / 4000 - 1 / 3) < 0.03 for c in counts[[0, 1, 3]])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-2, 2), min_size=12, max_size=12), st.floats(0, 0.999999))
def test_bandit__argmax_picks_a_maximum(cells, u):
    values = np.array(cells, dtype=float).reshape(3, 4)
    picks = argmax_random_ties(values, np.full(4, u))
    assert np.all(values[picks, np.arange(4)] == values.max(axis=0))


def test_bandit__sample_columns_intervals():
    weights = np.array([[1.0, 1.0], [1.0, 0.0], [2.0, 3.0]])
    # column 0: cumulative 1/4, 1/2, 1; column 1: arm 1 has zero weight
    assert list(sample_columns(weights, np.array([0.1, 0.25]))) == [0, 2]
    assert list(sample_columns(weights, np.array([0.3, 0.2]))) == [1, 0]
    assert list(sample_columns(weights, np.array([0.6, 0.9999]))) == [2, 2]


def test_bandit__sample_columns_frequencies():
    weights = np.repeat(np.array([[1.0], [2.0], [0.0], [5.0]]), 16000, axis=1)
    picks = sample_columns(weights, np.random.default_rng(8).random(16000))
    assert np.allclose(np.bincount(picks, minlength=4) / 16000, [1 / 8, 2 / 8, 0, 5 / 8], atol=0.01)


def test_bandit__softmax_probabilities_2_3_3():
    q = np.array([[0.0], [math.log(3.0) * 0.5]])
    assert np.allclose(gibbs_probabilities(q, tau=0.5)[:, 0], [0.25, 0.75])


def test_bandit__sample_average_and_epsilon():
    rule = EpsilonGreedy(1.0)
    rule.start(3, 2)
    u = np.array([[0.5, 0.5], [0.1, 0.9], [0.0, 0.0]])
    assert list(rule.select(1, rule.prepare(u[None])[0])) == [0, 2]  # ε = 1: a = floor(u·A)
    rule.update(1, flat([0, 2], 2), np.array([1.0, 3.0]))
    rule.update(2, flat([0, 2], 2), np.array([2.0, 5.0]))
    assert rule.q[0, 0] == pytest.approx(1.5) and rule.q[2, 1] == pytest.approx(4.0)
    assert rule.k[0, 0] == 2 and rule.k[1, 0] == 0
    greedy = EpsilonGreedy(0.0)
    greedy.start(3, 2)
    greedy.q[:] = [[0.0, 1.0], [2.0, 0.0], [1.0, 0.0]]
    assert list(greedy.select(1, greedy.prepare(np.zeros((1, 3, 2)))[0])) == [1, 0]


def test_bandit__greedy_flags():
    rule = Greedy()
    rule.start(2, 2)
    rule.q[:] = [[1.0, 0.0], [0.0, 0.0]]
    actions = rule.select(1, np.zeros((1, 2)))
    assert list(actions) == [0, 0]
    assert list(rule.greedy(flat([1, 1], 2))) == [False, True]  # a tie counts as greedy


def test_bandit__constant_alpha_2_7_2():
    rule = ConstantAlpha(alpha=0.5, epsilon=0.1)
    rule.start(2, 1)
    rule.update(1, flat([1], 1), np.array([4.0]))
    rule.update(2, flat([1], 1), np.array([0.0]))
    assert rule.q[1, 0] == pytest.approx(1.0)  # 0 → 2 → 1


def test_bandit__ucb_plays_every_arm_once_first():
    arms, epochs = 5, 50
    rule = UCB()
    rule.start(arms, epochs)
    rng = np.random.default_rng(0)
    seen = np.zeros((arms, epochs), dtype=int)
    for t in range(1, arms + 1):
        a = rule.select(t, rng.random((1, epochs)))
        assert np.all(seen[a, np.arange(epochs)] == 0)  # never repeats an arm before all are played
        seen[a, np.arange(epochs)] += 1
        rule.update(t, flat(a, epochs), rng.standard_normal(epochs))
    assert np.all(seen == 1)
    a = rule.select(arms + 1, rng.random((1, epochs)))  # all k = 1: the bound adds the same to every arm
    assert np.array_equal(a, rule.q.argmax(axis=0))
    assert rule.bounds(arms + 1)[0, 0] == pytest.approx(rule.q[0, 0] + math.sqrt(2 * math.log(arms + 1)))


def test_bandit__pursuit_2_4_2():
    rule = Pursuit(beta=0.1)
    rule.start(3, 1)
    rule.select(1, np.array([[0.5], [0.0]]))
    rule.update(1, flat([2], 1), np.array([1.0]))  # arm 2 becomes greedy
    assert np.allclose(rule.pi[:, 0], [0.3, 0.3, 0.4])
    rng = np.random.default_rng(1)
    rule = Pursuit(beta=0.3)
    rule.start(4, 30)
    for t in range(1, 200):
        a = rule.select(t, rng.random((2, 30)))
        rule.update(t, flat(a, 30), rng.standard_normal(30))
        assert np.allclose(rule.pi.sum(axis=0), 1.0) and np.all(rule.pi >= 0)


def test_bandit__rc_moves_by_beta_r_minus_rbar():
    rule = ReinforcementComparison(alpha=0.2, beta=0.01)
    rule.start(4, 2)
    assert np.all(rule.p == 0.25) and np.all(rule.rbar == 0.25)
    rule.update(1, flat([3, 0], 2), np.array([1.25, -0.75]))
    assert rule.p[3, 0] == pytest.approx(0.25 + 0.01 * 1.0)
    assert rule.p[0, 1] == pytest.approx(0.25 - 0.01 * 1.0)
    assert rule.p[0, 0] == 0.25 and rule.p[3, 1] == 0.25  # only the played arm moves
    assert rule.rbar == pytest.approx([0.25 + 0.2, 0.25 - 0.2])


def test_bandit__round_robin_2_2_1():
    rule = RoundRobin(Softmax(0.1), cycles=2)
    rule.start(3, 4)
    played = []
    for t in range(1, 7):
        a = rule.select(t, np.zeros((1, 4)))
        played.append(int(a[0]))
        assert np.all(a == a[0])
        rule.update(t, flat(a, 4), np.ones(4))
    assert played == [0, 1, 2, 0, 1, 2]
    assert np.all(rule.inner.k == 2)  # the inner rule learnt from the forced plays


@pytest.mark.parametrize("build", [lambda: EpsilonGreedy(1.5), lambda: EpsilonGreedy(-0.1),
                                   lambda: Softmax(0.0), lambda: Softmax(-1.0), lambda: Pursuit(2.0),
                                   lambda: ReinforcementComparison(0.0, 0.01), lambda: make_rule("nope"),
                                   lambda: make_rule("ucb", round_robin=-1), lambda: parse_rules("ucb,foo"),
                                   lambda: make_rule("softmax", epsilon=0.1)])
def test_bandit__bad_parameters(build):
    with pytest.raises(InputError):
        build()


class LiteralPursuit(Pursuit):
    """(2.4.2) as printed: π pursues the arm just played, not the greedy arm."""

    def update(self, t, index, rewards):
        self.learn(index, rewards)
        self.pi *= 1.0 - self.beta
        self._pif[index] += self.beta


def test_bandit__pursuit_as_printed_learns_nothing():
    from learners.bandits import run

    literal = run(LiteralPursuit(0.01), epochs=300, plays=400, seed=4)
    pursuit = run(Pursuit(0.01), epochs=300, plays=400, seed=4)
    assert abs(literal.final_percent() - 10.0) < 4.0  # stays at chance, 1/A
    assert pursuit.final_percent() > 60.0


def test_bandit__many_arms_use_the_cumsum_path():
    from learners.bandits import run

    values = np.zeros((100, 3))
    values[[7, 42, 99], 0] = 1.0
    picks = [int(argmax_random_ties(values, np.array([u, 0.0, 0.0]))[0]) for u in (0.0, 0.5, 0.99)]
    assert picks == [7, 42, 99]
    weights = np.zeros((100, 1))
    weights[[3, 80]] = 1.0
    assert [int(sample_columns(weights, np.array([u]))[0]) for u in (0.2, 0.7)] == [3, 80]
    res = run(make_rule("softmax"), epochs=5, plays=300, arms=100, seed=1)
    assert res.arms == 100 and 0 <= res.final_percent() <= 100


def test_hunt__gibbs_weights_tiny_temperature_no_overflow_warning():
    """--rc-tau 1e-300 printed 'RuntimeWarning: overflow encountered in divide' on every run."""
    import warnings

    from learners.bandits.softmax import gibbs_weights

    values = np.array([[1.0, 0.0], [0.5, 0.0], [0.0, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = gibbs_weights(values, 1e-300)
    assert w.tolist() == [[1.0, 1.0], [0.0, 1.0], [0.0, 1.0]]
