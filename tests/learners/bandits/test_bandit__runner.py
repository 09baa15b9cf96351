"""The lockstep runner: determinism, the testbed, the per-epoch loop, Sutton & Barto's levels."""

import numpy as np
import pytest

from learners.bandits import Testbed as Bed
from learners.bandits import run
from learners.bandits.catalog import RULES, make_rule
from learners.bandits.plays import epsilon_greedy_loop
from learners.errors import InputError


@pytest.mark.parametrize("name", sorted(RULES))
def test_bandit__same_seed_same_arrays(name):
    a = run(make_rule(name), epochs=30, plays=120, seed=5, window=20)
    b = run(make_rule(name), epochs=30, plays=120, seed=5, window=20)
    c = run(make_rule(name), epochs=30, plays=120, seed=6, window=20)
    for field in ("optimal", "reward", "nongreedy", "window_optimal"):
        assert np.array_equal(getattr(a, field), getattr(b, field))
    assert not np.array_equal(a.reward, c.reward)
    assert a.optimal.shape == (120,) and a.window_optimal.shape == (30,)
    assert np.all((a.optimal >= 0) & (a.optimal <= 1)) and np.all((a.nongreedy >= 0) & (a.nongreedy <= 1))


def test_bandit__round_robin_rule_is_deterministic_too():
    a = run(make_rule("ucb", round_robin=2), epochs=10, plays=50, seed=1)
    b = run(make_rule("ucb", round_robin=2), epochs=10, plays=50, seed=1)
    assert np.array_equal(a.optimal, b.optimal)


def test_bandit__testbed_draws():
    bed = Bed(10, 4000, np.random.default_rng(2))
    assert abs(bed.qstar.mean()) < 0.02 and abs(bed.qstar.std() - 1) < 0.02
    assert np.array_equal(bed.best, bed.qstar.argmax(axis=0))
    noise = bed.noise(50)
    r = bed.rewards(bed.flat_index(np.zeros(4000, dtype=np.intp)), noise[0])
    assert np.allclose(r - bed.qstar[0], noise[0])
    with pytest.raises(InputError):
        Bed(1, 10, np.random.default_rng(0))


def test_bandit__run_rejects_bad_sizes():
    with pytest.raises(InputError):
        run(make_rule("egreedy"), epochs=0, plays=10)
    with pytest.raises(InputError):
        run(make_rule("egreedy"), epochs=10, plays=-1)


def test_bandit__exploration_fraction_of_epsilon_greedy():
    res = run(make_rule("egreedy", epsilon=0.2), epochs=400, plays=400, seed=3)
    # late on, non-greedy plays are the random ones that miss the greedy arm: ε (1 − 1/A) = 18 %
    assert 100 * res.nongreedy[-200:].mean() == pytest.approx(18.0, abs=1.5)
    assert run(make_rule("greedy"), epochs=50, plays=50, seed=3).nongreedy.max() == 0.0


def test_bandit__vectorised_agrees_with_per_epoch_loop():
    loop = epsilon_greedy_loop(0.1, epochs=300, plays=100, seed=11)
    vec = run(make_rule("egreedy", epsilon=0.1), epochs=3000, plays=100, seed=11)
    assert loop.mean() == pytest.approx(100 * vec.optimal.mean(), abs=5.0)  # about 2.5 standard errors


def test_bandit__sutton_barto_figure_2_2_levels():
    eps = run(make_rule("egreedy", epsilon=0.1), epochs=2000, plays=1000, seed=2026)
    greedy = run(make_rule("greedy"), epochs=2000, plays=1000, seed=2026)
    assert 78.0 <= eps.final_percent() <= 82.0
    assert 33.0 <= greedy.final_percent() <= 40.0
