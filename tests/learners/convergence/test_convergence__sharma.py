import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from learners.convergence.sharma import (
    MIN_SAMPLES,
    arithmetic_harmonic,
    averaged_lower_bound,
    enough_samples,
    sharma_bounds,
)
from learners.errors import InputError


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(0.01, 100), min_size=2, max_size=30))
def test_sharma__bounds_hold_for_positive_samples(y):
    lower, upper = sharma_bounds(y)
    var = float(np.var(y))
    tol = 1e-9 * max(1.0, var)
    assert lower - tol <= var <= upper + tol


def test_sharma__worked_example():
    # y = (1, 2, 4): A = 7/3, H = 3/(1 + 1/2 + 1/4) = 12/7, σ² = 14/9
    a, h = arithmetic_harmonic([1, 2, 4])
    assert (a, h) == pytest.approx((7 / 3, 12 / 7))
    lower, upper = sharma_bounds([1, 2, 4])
    assert lower == pytest.approx(1 * (a - h) * (a - 1) / (h - 1))
    assert upper == pytest.approx(4 * (a - h) * (4 - a) / (4 - h))
    assert lower <= 14 / 9 <= upper


def test_sharma__equal_values_and_bad_input():
    assert sharma_bounds([2.0, 2.0, 2.0]) == (0.0, 0.0)
    with pytest.raises(InputError):
        sharma_bounds([1.0, -1.0])
    with pytest.raises(InputError):
        sharma_bounds([])


def test_sharma__appendix_1_curve_levels_out_by_five():
    y = np.random.default_rng(4).uniform(3.0, 4.0, size=(400, 30))
    bound = averaged_lower_bound(y)
    assert bound[0] == 0.0
    assert bound[4] > 0.5 * bound[-1]
    assert np.all(bound[4:] < 1.5 * bound[4])


def test_sharma__safeguard_counts():
    assert MIN_SAMPLES == 5
    assert enough_samples(np.array([[5, 6, 7], [5, 4, 9]])).tolist() == [True, False]


def test_sharma__values_equal_to_rounding_give_valid_bounds():
    # found by hypothesis: H rounded onto min y and (2.13.2) divided by zero
    y = [0.010000000000000002, 0.01]
    lower, upper = sharma_bounds(y)
    assert lower == 0.0 and upper == 0.25 * (y[0] - y[1]) ** 2  # Popoviciu: var ≤ (max − min)²/4
    assert upper - 1e-9 <= float(np.var(y)) <= upper + 1e-9
