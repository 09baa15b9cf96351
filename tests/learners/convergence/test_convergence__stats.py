import numpy as np
import pytest

from learners.convergence.stats import RunningStats


def test_stats__million_samples_mean_1e6_spread_1e_3_stay_accurate():
    rng = np.random.default_rng(1)
    x = 1e6 + 1e-3 * rng.standard_normal(1_000_000)
    rs = RunningStats(1)
    for v in x.tolist():
        rs.push(0, v)
    assert rs.count[0] == 1_000_000
    assert rs.mean[0] == pytest.approx(np.mean(x), abs=1e-7)  # 1e-4 of the spread
    assert rs.variance()[0] == pytest.approx(np.var(x, ddof=1), rel=1e-5)
    # the textbook sum-of-squares formula fails at this scale
    naive = (np.sum(x * x) - np.sum(x) ** 2 / x.size) / (x.size - 1)
    assert abs(naive - np.var(x, ddof=1)) > 0.1 * np.var(x, ddof=1)


def test_stats__push_many_matches_numpy_per_cell():
    rng = np.random.default_rng(2)
    data = rng.normal(3.0, 2.0, size=(50, 4))
    rs = RunningStats(4)
    cells = np.arange(4)
    for row in data:
        rs.push_many(cells, row)
    np.testing.assert_allclose(rs.mean, data.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(rs.variance(), data.var(axis=0, ddof=1), rtol=1e-10)
    np.testing.assert_allclose(rs.variance_of_mean(), data.var(axis=0, ddof=1) / 50, rtol=1e-10)


def test_stats__variance_nan_below_two_samples():
    rs = RunningStats((2, 2))
    rs.push((0, 0), 1.0)
    assert np.isnan(rs.variance()[0, 0]) and np.isnan(rs.variance()[1, 1])
