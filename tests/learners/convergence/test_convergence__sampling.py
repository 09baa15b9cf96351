import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from learners.convergence.sampling import c_value, optimal_for_means, optimal_sample, p21_at
from learners.errors import InputError


def test_sampling__figure_2_19_1_point_8_16():
    o = optimal_sample(1.0, 1.0, 4.0)
    assert (round(o.k1), round(o.k2)) == (8, 16)
    assert o.k2 == pytest.approx(2 * o.k1)


def test_sampling__figure_2_20_1_optimum_60_60():
    o = optimal_for_means([1.0, 0.7], [1.0, 1.0])
    assert o.k1 == pytest.approx(o.k2)
    assert round(o.k1) == 60


@settings(max_examples=50, deadline=None)
@given(st.floats(0.05, 3), st.floats(0.05, 5), st.floats(0.05, 5), st.floats(0.01, 0.3))
def test_sampling__optimum_lies_on_the_contour_and_is_cheapest(dq, v1, v2, delta):
    o = optimal_sample(dq, v1, v2, delta)
    assert p21_at(o.k1, o.k2, dq, v1, v2) == pytest.approx(1 - delta, abs=1e-9)
    assert o.k == pytest.approx((v1 + 2 * (v1 * v2) ** 0.5 + v2) / c_value(dq, delta))
    # any other split of the same total falls short of 1 − δ
    for share in (0.3, 0.45, 0.55, 0.7):
        k1 = share * o.k
        if abs(k1 - o.k1) > 1e-6 * o.k:
            assert p21_at(k1, o.k - k1, dq, v1, v2) < 1 - delta


def test_sampling__equal_variances_split_evenly():
    o = optimal_sample(0.5, 2.0, 2.0)
    assert o.k1 == pytest.approx(o.k2)


@pytest.mark.parametrize("delta", [0.0, 1.0, -0.1, 1.5])
def test_sampling__delta_outside_unit_interval(delta):
    with pytest.raises(InputError):
        optimal_sample(1.0, 1.0, 1.0, delta)


def test_sampling__bad_gap_or_variance():
    with pytest.raises(InputError):
        optimal_sample(0.0, 1.0, 1.0)
    with pytest.raises(InputError):
        optimal_sample(1.0, 0.0, 1.0)


def test_hunt__kstar_for_delta_at_least_half_is_zero():
    """δ ≥ ½: P21 > ½ ≥ 1 − δ for any counts when ΔQ > 0, so k* = 0 (the squared z gave k* = 162 at δ ≈ 1)."""
    from learners.convergence.sampling import optimal_sample

    for delta in (0.5, 0.9, 0.9999999999):
        assert optimal_sample(1.0, 1.0, 1.0, delta).k == 0.0
    assert optimal_sample(1.0, 1.0, 1.0, 0.4).k > 0
