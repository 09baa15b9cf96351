import numpy as np
import pytest

from learners.convergence.eta_ucb import gradient_choice, gradient_choices
from learners.errors import InputError


def test_gradient_choice__larger_v_over_k2_is_played():
    # V1/k1² = 4/100 = 0.04 > V2/k2² = 1/100 → top action
    assert gradient_choice(4.0, 4.0, 10, 3.0, 1.0, 10) == 0
    # V1/k1² = 1/400 < V2/k2² = 1/100 → second action
    assert gradient_choice(4.0, 1.0, 20, 3.0, 1.0, 10) == 1


def test_gradient_choice__tie_goes_to_second():
    assert gradient_choice(4.0, 1.0, 10, 3.0, 1.0, 10) == 1


def test_gradient_choice__keeps_optimal_ratio():
    # following the rule from (2, 2) keeps k2/k1 near sqrt(V2/V1) = 2 (2.19.5)
    k = [2, 2]
    for _ in range(300):
        k[gradient_choice(1.0, 1.0, k[0], 0.0, 4.0, k[1])] += 1
    assert k[1] / k[0] == pytest.approx(2.0, abs=0.05)


def test_gradient_choice__few_samples_or_nan_picks_less_played():
    assert gradient_choice(1.0, float("nan"), 1, 0.0, 1.0, 5) == 0
    assert gradient_choice(1.0, 1.0, 5, 0.0, float("nan"), 1) == 1
    with pytest.raises(InputError):
        gradient_choice(1.0, 1.0, -1, 0.0, 1.0, 2)


def test_gradient_choices__matches_scalar():
    rng = np.random.default_rng(3)
    v1, v2 = rng.uniform(0.1, 4, 200), rng.uniform(0.1, 4, 200)
    k1, k2 = rng.integers(0, 30, 200), rng.integers(0, 30, 200)
    v1[::17] = np.nan
    got = gradient_choices(v1, k1, v2, k2)
    want = [gradient_choice(0, a, int(b), 0, c, int(d)) for a, b, c, d in zip(v1, k1, v2, k2, strict=True)]
    assert got.tolist() == want
